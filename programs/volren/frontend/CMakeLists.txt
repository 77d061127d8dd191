# The renderer's host side: shear maths, view transform, volumes, the golden model, filter
# error, images (sim/image_file). Plain C++ (no SystemC): the MPL renderer's front end and `mpsim render` link it.
add_library(mpsim_volren STATIC
  shear.cpp
  lattice_permutation.cpp
  view.cpp
  volume.cpp
  golden.cpp
  filter_error.cpp
  image_io.cpp
)
target_include_directories(mpsim_volren PUBLIC ${MPSIM_SOURCE_DIR})
target_link_libraries(mpsim_volren PUBLIC mpsim_image_file mpsim_isa)

# The golden model from the command line: renders, decompositions, C tables, filter error.
add_executable(volren-host volren_host.cpp)
target_link_libraries(volren-host PRIVATE mpsim_volren mpsim_version)
