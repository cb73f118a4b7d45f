# Tests of the shared layer (common/): scenario reading, HDF5/XDMF output, progress, signals, conversions.
include(GoogleTest)
file(GLOB demfdm_common_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(common_tests ${demfdm_common_test_sources})
target_link_libraries(common_tests PRIVATE demfdm_common GTest::gtest_main Eigen3::Eigen)
# Every test runs in its own scratch folder under the build tree.
set(demfdm_common_test_scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch)
file(MAKE_DIRECTORY ${demfdm_common_test_scratch})
gtest_discover_tests(common_tests TEST_PREFIX "common." WORKING_DIRECTORY ${demfdm_common_test_scratch}
                     PROPERTIES TIMEOUT 60)
