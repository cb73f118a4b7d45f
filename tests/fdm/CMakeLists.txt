# FDM engine verification tests (GoogleTest, names prefixed fdm.).
file(GLOB fdm_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(fdm_tests ${fdm_test_sources})
target_link_libraries(fdm_tests PRIVATE demfdm_fdm demfdm_fdm_runner GTest::gtest_main)
target_compile_definitions(fdm_tests PRIVATE DEMFDM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
include(GoogleTest)
gtest_discover_tests(fdm_tests TEST_PREFIX "fdm." DISCOVERY_TIMEOUT 60)
