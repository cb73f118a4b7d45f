# demfdm_test_support: closed forms only tests compare against (the exact linear-elastic plane-strain unit cell,
# Lame constants from E and nu), and the tests of those closed forms themselves (ctest names `support.*`).
add_library(demfdm_test_support ${CMAKE_CURRENT_SOURCE_DIR}/src/exact_unit_cell.cpp
                                ${CMAKE_CURRENT_SOURCE_DIR}/src/lame_constants.cpp)
target_include_directories(demfdm_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(demfdm_test_support PRIVATE fmt::fmt)

include(GoogleTest)
add_executable(support_tests exact_unit_cell_test.cpp)
# Eigen: the closed form is checked against a direct solve of the cell's linear equations.
target_link_libraries(support_tests PRIVATE demfdm_test_support GTest::gtest_main Eigen3::Eigen)
gtest_discover_tests(support_tests TEST_PREFIX "support." PROPERTIES LABELS unit TIMEOUT 60)
