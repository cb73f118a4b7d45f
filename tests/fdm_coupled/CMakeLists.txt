# Tests of the FDM side's unit-cell library (names prefixed fdm_coupled.).
file(GLOB fdm_coupled_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(fdm_coupled_tests ${fdm_coupled_test_sources})
target_link_libraries(fdm_coupled_tests PRIVATE demfdm_fdm_coupled GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(fdm_coupled_tests TEST_PREFIX "fdm_coupled." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS unit TIMEOUT 60)
