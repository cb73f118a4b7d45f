# Tests of the shared layer (common/): scenario reading, HDF5/XDMF output, progress, signals, run metadata.
include(GoogleTest)
file(GLOB demfdm_common_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(common_tests ${demfdm_common_test_sources})
target_link_libraries(common_tests PRIVATE demfdm_common GTest::gtest_main)
# Every test runs in its own scratch folder under the build tree.
set(demfdm_common_test_scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch)
file(MAKE_DIRECTORY ${demfdm_common_test_scratch})
gtest_discover_tests(common_tests TEST_PREFIX "common." WORKING_DIRECTORY ${demfdm_common_test_scratch}
                     PROPERTIES LABELS unit TIMEOUT 60)

# XDMF output checked as ParaView would read it: a small example file written by the library, parsed with
# Python's xml.etree and compared dataset by dataset with the HDF5 file (h5py).
add_executable(common_xdmf_example xdmf_example.cpp)
target_link_libraries(common_xdmf_example PRIVATE demfdm_common)
set(demfdm_xdmf_example_dir ${CMAKE_CURRENT_BINARY_DIR}/xdmf_example)
file(MAKE_DIRECTORY ${demfdm_xdmf_example_dir})
add_test(NAME common.xdmf.example_writes COMMAND common_xdmf_example ${demfdm_xdmf_example_dir})
set_tests_properties(common.xdmf.example_writes PROPERTIES FIXTURES_SETUP demfdm_xdmf_example LABELS unit TIMEOUT 60)
add_test(NAME common.xdmf.parses_and_matches_hdf5
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_xdmf.py ${demfdm_xdmf_example_dir})
set_tests_properties(common.xdmf.parses_and_matches_hdf5 PROPERTIES FIXTURES_REQUIRED demfdm_xdmf_example
                     LABELS unit TIMEOUT 60)
