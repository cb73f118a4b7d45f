# Figures of a coupled run (scripts/plot_results, scripts/plot_column_comparison) and the untreated reference run
# by scripts/demfdm: the small coupled cell end to end, with Debian's python3 (matplotlib, h5py, numpy). One CTest
# entry per test class.
set(demfdm_plots_work ${CMAKE_CURRENT_BINARY_DIR}/work)
foreach(test_class PlotsOfCoupledRun MockDemSide UntreatedSkipped ColumnComparison MeasuredCsv)
  add_test(NAME plots.${test_class}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plots_test.py
                   --source-dir ${CMAKE_SOURCE_DIR} --bin-dir ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                   --work-dir ${demfdm_plots_work}/${test_class} ${test_class}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(plots.${test_class} PROPERTIES LABELS system TIMEOUT 120
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endforeach()
# The coupled run and every figure of it: about 150 s under load.
set_tests_properties(plots.PlotsOfCoupledRun PROPERTIES TIMEOUT 450)
