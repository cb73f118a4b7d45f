# Tests of the core layer (core/): the instability error's messages (ctest names `core.*`).
include(GoogleTest)
add_executable(core_tests instability_error_test.cpp)
target_link_libraries(core_tests PRIVATE demfdm_core GTest::gtest_main)
gtest_discover_tests(core_tests TEST_PREFIX "core." PROPERTIES LABELS unit TIMEOUT 60)
