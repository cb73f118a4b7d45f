# Packing ensembles (scripts/demfdm ensemble, scripts/ensemble_results): the statistics in process on synthetic
# curves, and the small coupled cell end to end over Open MPI (the sweep's pairs).
add_test(NAME ensemble.Statistics
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ensemble_statistics_test.py
          --source-dir ${CMAKE_SOURCE_DIR} --work-dir ${CMAKE_CURRENT_BINARY_DIR}/statistics
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(ensemble.Statistics PROPERTIES LABELS unit TIMEOUT 30)

set(ensemble_env
  DEMFDM_SOURCE_DIR=${CMAKE_SOURCE_DIR}
  DEMFDM_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
  DEMFDM_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_plm=isolated)
foreach(suite ThreePackings TargetReached BadSettings)
  add_test(NAME ensemble.${suite}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ensemble_test.py -v ${suite}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # Packings under mpirun: the mpi tier (tests/README.md), as the sweeps.
  set_tests_properties(ensemble.${suite} PROPERTIES ENVIRONMENT "${ensemble_env}" LABELS mpi TIMEOUT 180)
endforeach()
# Refused before anything is started (no mpirun): a system test.
set_tests_properties(ensemble.BadSettings PROPERTIES LABELS system TIMEOUT 60)
