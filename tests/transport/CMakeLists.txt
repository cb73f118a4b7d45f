# Transport layer: address parsing and the transport contract over TCP, Unix domain sockets and MPI.
include(GoogleTest)

set(demfdm_transport_scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch)
file(MAKE_DIRECTORY ${demfdm_transport_scratch})

add_executable(transport_tests address_test.cpp stream_contract_test.cpp stream_kind_test.cpp)
target_link_libraries(transport_tests PRIVATE demfdm_protocol_transport GTest::gtest_main GTest::gmock)
gtest_discover_tests(transport_tests TEST_PREFIX "transport." WORKING_DIRECTORY ${demfdm_transport_scratch}
                     PROPERTIES LABELS system TIMEOUT 60)

# Own executable: it replaces the global operator new to count allocations.
add_executable(transport_allocation_tests steady_state_allocation_test.cpp)
target_link_libraries(transport_allocation_tests PRIVATE demfdm_protocol_transport GTest::gtest_main)
gtest_discover_tests(transport_allocation_tests TEST_PREFIX "transport." WORKING_DIRECTORY ${demfdm_transport_scratch}
                     PROPERTIES LABELS system TIMEOUT 60)

# The MPI contract runs as one two-rank MPMD job, the way the solvers are started. Open MPI 4.1 refuses
# to start as root (CI runs as root) unless told twice, and must not count slots or probe network
# interfaces in a container: the environment below is the test's, not the user's.
set(demfdm_transport_mpi_environment
    "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;OMPI_MCA_btl=self,vader;OMPI_MCA_btl_vader_single_copy_mechanism=none;OMPI_MCA_plm=isolated")
add_executable(transport_mpi_tests mpi_contract_test.cpp)
target_link_libraries(transport_mpi_tests PRIVATE demfdm_protocol_transport GTest::gtest_main)
add_test(NAME transport.mpi_contract
         COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 1 $<TARGET_FILE:transport_mpi_tests> --gtest_filter=MpiContract.*
                 : ${MPIEXEC_NUMPROC_FLAG} 1 $<TARGET_FILE:transport_mpi_tests> --gtest_filter=MpiContract.*
         WORKING_DIRECTORY ${demfdm_transport_scratch})
set_tests_properties(transport.mpi_contract PROPERTIES
  LABELS mpi TIMEOUT 120
  ENVIRONMENT "${demfdm_transport_mpi_environment}")
# The transports of a sweep's pairs: one job of 4 ranks split into two pair communicators.
add_executable(transport_mpi_pair_tests mpi_pair_test.cpp)
target_link_libraries(transport_mpi_pair_tests PRIVATE demfdm_protocol_transport GTest::gtest_main)
add_test(NAME transport.mpi_pairs
         COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 4 $<TARGET_FILE:transport_mpi_pair_tests>
         WORKING_DIRECTORY ${demfdm_transport_scratch})
set_tests_properties(transport.mpi_pairs PROPERTIES
  LABELS mpi TIMEOUT 120
  ENVIRONMENT "${demfdm_transport_mpi_environment}")
# Without a launcher MPI starts as a world of one rank, where mpi:// must be refused as a usage error.
add_test(NAME transport.mpi_outside_launcher
         COMMAND $<TARGET_FILE:transport_mpi_tests> --gtest_filter=MpiOutsideLauncher.*
         WORKING_DIRECTORY ${demfdm_transport_scratch})
set_tests_properties(transport.mpi_outside_launcher PROPERTIES LABELS mpi TIMEOUT 60
  ENVIRONMENT "${demfdm_transport_mpi_environment}")

# The benchmark still runs end to end (a few iterations of each case, no timing asserted): exit 0 and the
# Unix-socket row printed.
if(TARGET bench_protocol)
  add_test(NAME transport.bench_protocol_runs
           COMMAND /usr/bin/python3 ${DEMFDM_EXPECT_EXIT_AND_OUTPUT} --exit-code 0 --stdout-regex "unix +100 "
                   -- $<TARGET_FILE:bench_protocol> --benchmark_min_time=0.01 --benchmark_filter=/100)
  set_tests_properties(transport.bench_protocol_runs PROPERTIES LABELS system TIMEOUT 60)
endif()
