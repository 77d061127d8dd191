# The report pipeline (reports/): its logic, cells on a two-worker Dask cluster, the quick mode
# against the committed report's model figures, the render path through a stand-in renderer, and
# the charts' panels, scales and legends.
set(PY ${CMAKE_CURRENT_SOURCE_DIR}/with_python.sh ${CMAKE_BINARY_DIR})
set(MPSIM $<TARGET_FILE:mpsim>)
set(OUT ${CMAKE_CURRENT_BINARY_DIR})
# Generous: the quick mode takes well under a minute on an idle two-core machine.
set(REPORT_TEST_TIMEOUT_SECONDS 900)

# Makes the Python environment once, before the tests that use it.
add_test(NAME report.python_env COMMAND ${PY} -c "import dask, distributed, matplotlib, scipy, cloudpickle")
set_tests_properties(report.python_env PROPERTIES FIXTURES_SETUP report_python LABELS report)

add_test(NAME report.pipeline_logic COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_pipeline.py)
add_test(NAME report.dask_two_workers COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_dask_cluster.py)
add_test(NAME report.render_path_stand_in COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_render_path.py)
add_test(NAME report.charts COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_charts.py)
# The quick mode simulates its cells afresh (--no-cache) and must reproduce the committed model
# figures exactly; host timings are not compared.
add_test(NAME report.quick_matches_committed
         COMMAND ${PY} ${MPSIM_SOURCE_DIR}/reports/make_report.py --mode quick --quiet --no-cache
                 --mpsim ${MPSIM} --out ${OUT}/quick --cache ${OUT}/quick-cache
                 --compare-with ${MPSIM_SOURCE_DIR}/reports/data/model_figures.json)
set_tests_properties(report.pipeline_logic report.dask_two_workers report.render_path_stand_in report.charts
                     report.quick_matches_committed
                     PROPERTIES FIXTURES_REQUIRED report_python LABELS report ENVIRONMENT "MPSIM=${MPSIM}"
                                TIMEOUT ${REPORT_TEST_TIMEOUT_SECONDS})
