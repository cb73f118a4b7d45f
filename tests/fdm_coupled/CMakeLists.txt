# Tests of the FDM side's unit-cell library (names prefixed fdm_coupled.).
file(GLOB fdm_coupled_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(fdm_coupled_tests ${fdm_coupled_test_sources})
target_link_libraries(fdm_coupled_tests PRIVATE demfdm_fdm_coupled GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(fdm_coupled_tests TEST_PREFIX "fdm_coupled." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS unit TIMEOUT 60)

# The untreated clay cell and the continuum column's cell run as `fdm_server run` runs them, against their closed
# forms (VERIFICATION.md): an
# engine driven in process, tens of seconds, so the engine tier.
add_executable(fdm_coupled_closed_form_tests ${CMAKE_CURRENT_SOURCE_DIR}/closed_form/untreated_clay_cell_test.cpp
                                             ${CMAKE_CURRENT_SOURCE_DIR}/closed_form/column_only_footing_test.cpp
                                             ${CMAKE_CURRENT_SOURCE_DIR}/closed_form/continuum_column_test.cpp)
target_link_libraries(fdm_coupled_closed_form_tests PRIVATE demfdm_fdm_coupled demfdm_test_support GTest::gtest_main)
target_compile_definitions(fdm_coupled_closed_form_tests PRIVATE DEMFDM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(fdm_coupled_closed_form_tests TEST_PREFIX "fdm_coupled." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS engine TIMEOUT 180)
