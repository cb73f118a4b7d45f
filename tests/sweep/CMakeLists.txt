# Parameter sweeps over Open MPI (scripts/demfdm sweep + build/bin/demfdm_sweep) on the small coupled cell.
set(sweep_env
  DEMFDM_SOURCE_DIR=${CMAKE_SOURCE_DIR}
  DEMFDM_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
  DEMFDM_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
  MPIEXEC=${MPIEXEC_EXECUTABLE}
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_plm=isolated)
foreach(suite SweepMatchesSingleRuns SweepFileForms InvalidVariant UnstableVariant)
  add_test(NAME sweep.${suite}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.py -v ${suite}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(sweep.${suite} PROPERTIES ENVIRONMENT "${sweep_env}" LABELS mpi TIMEOUT 90)
endforeach()
# Three sweeps under mpirun (58 s under load); the test's own limit per sweep is 240 s.
set_tests_properties(sweep.SweepMatchesSingleRuns PROPERTIES TIMEOUT 240)
# The sweep file's forms: the orchestrator's reader called in process, nothing started.
set_tests_properties(sweep.SweepFileForms PROPERTIES LABELS unit TIMEOUT 30)
