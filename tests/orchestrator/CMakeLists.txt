# Orchestrator layer: scripts/demfdm (Python: the standard library and tomli_w, run by Debian's /usr/bin/python3)
# against the mock sides, which speak the real protocol, and against fake_server.py, which plays our own servers
# (validate subcommand, progress lines, --resume, Ctrl-C behaviour). One CTest entry per test class.
set(demfdm_orchestrator_scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch)
file(MAKE_DIRECTORY ${demfdm_orchestrator_scratch})

set(demfdm_orchestrator_tests
  ScenarioTomlTest ProgressDisplayTest SupervisorTest MockRunTest PeerLossTest HungPeerTest InterruptTest BadInputTest
  ServerValidationTest TableOwnershipTest ProgressRunTest TerminalProgressTest ResumeTest OrphanTest PlotStepTest)
foreach(test_class IN LISTS demfdm_orchestrator_tests)
  add_test(NAME orchestrator.${test_class}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/orchestrator_test.py
                   --demfdm ${CMAKE_SOURCE_DIR}/scripts/demfdm
                   --mock-dem $<TARGET_FILE:mock_dem> --mock-fdm $<TARGET_FILE:mock_fdm>
                   --scratch ${demfdm_orchestrator_scratch} ${test_class}
           WORKING_DIRECTORY ${demfdm_orchestrator_scratch})
  set_tests_properties(orchestrator.${test_class} PROPERTIES LABELS system TIMEOUT 60 SKIP_RETURN_CODE 77)
endforeach()
# These two also launch a run as one mpirun job (--transport mpi).
set_tests_properties(orchestrator.MockRunTest orchestrator.PeerLossTest PROPERTIES LABELS mpi)
# These two call the orchestrator's pure parts in process: nothing is started.
set_tests_properties(orchestrator.ScenarioTomlTest orchestrator.ProgressDisplayTest orchestrator.SupervisorTest
                     PROPERTIES LABELS unit)

# The contract with our own servers, where they are built in this tree.
if(TARGET dem_server AND TARGET fdm_server AND TARGET continuum_column)
  add_test(NAME orchestrator.RealServerTest
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/orchestrator_test.py
                   --demfdm ${CMAKE_SOURCE_DIR}/scripts/demfdm
                   --mock-dem $<TARGET_FILE:mock_dem> --mock-fdm $<TARGET_FILE:mock_fdm>
                   --scratch ${demfdm_orchestrator_scratch}
                   --bin-dir $<TARGET_FILE_DIR:fdm_server> --continuum-column $<TARGET_FILE:continuum_column>
                   --source-dir ${CMAKE_SOURCE_DIR} RealServerTest
           WORKING_DIRECTORY ${demfdm_orchestrator_scratch})
  set_tests_properties(orchestrator.RealServerTest PROPERTIES LABELS system TIMEOUT 60 SKIP_RETURN_CODE 77)
endif()
