# Each subfolder with a CMakeLists.txt is one test layer (common, protocol, dem, fdm, coupled, ...).
# Every test gets exactly one tier label (LABELS unit, engine, system, mpi or fuzz; tests/README.md says which
# is which), so `ctest -L TIER` runs one tier; tests.every_test_has_one_tier checks it.
# A test that must end with one particular exit code and print one particular thing runs under this script
# (WILL_FAIL and PASS_REGULAR_EXPRESSION each check only half of that).
set(DEMFDM_EXPECT_EXIT_AND_OUTPUT ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit_and_output.py)
file(GLOB demfdm_test_layers RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT demfdm_test_layers)
foreach(layer_file IN LISTS demfdm_test_layers)
  get_filename_component(layer ${layer_file} DIRECTORY)
  add_subdirectory(${layer})
endforeach()

# The tier check lists the tests (ctest --show-only, nothing run): milliseconds, so it sits in the unit tier,
# where a test added without a label is noticed first.
add_test(NAME tests.every_test_has_one_tier
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_test_tiers.py ${CMAKE_CTEST_COMMAND}
                 ${CMAKE_BINARY_DIR})
set_tests_properties(tests.every_test_has_one_tier PROPERTIES LABELS unit TIMEOUT 30)
