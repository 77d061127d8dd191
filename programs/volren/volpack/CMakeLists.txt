# volpack-compare: the golden model's head image against VolPack (the paper's reference [17]).
# Only this tool links VolPack, so that nothing else depends on it.
add_executable(volpack-compare volpack_compare.cpp)
target_link_libraries(volpack-compare PRIVATE mpsim_volren mpsim_version ${MPSIM_VOLPACK_LIBRARY})
target_include_directories(volpack-compare PRIVATE ${MPSIM_VOLPACK_INCLUDE_DIR})
