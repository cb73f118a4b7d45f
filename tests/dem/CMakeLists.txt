# DEM engine verification: single contacts against closed forms, invariants, determinism, checkpoint.
file(GLOB demfdm_dem_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(dem_tests ${demfdm_dem_test_sources})
target_link_libraries(dem_tests PRIVATE demfdm_dem demfdm_dem_config demfdm_dem_runner GTest::gtest_main)
# scenario_reader_test.cpp runs `dem_server validate --print-owned-tables`.
add_dependencies(dem_tests dem_server)
target_compile_definitions(dem_tests PRIVATE DEMFDM_DEM_SERVER="$<TARGET_FILE:dem_server>")
include(GoogleTest)
gtest_discover_tests(dem_tests TEST_PREFIX "dem." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS engine TIMEOUT 120)
# The shipped scenes are run by scene_files_test.cpp.
target_compile_definitions(dem_tests PRIVATE DEMFDM_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios")
# ParaView sees the column as the force-chain plots do: dem.xmf's balls, contact network and walls against dem.h5.
add_test(NAME dem.XdmfContactNetwork
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_dem_xmf.py $<TARGET_FILE:dem_server>
          ${CMAKE_SOURCE_DIR}/scenarios/dem_column_in_box.toml ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(dem.XdmfContactNetwork PROPERTIES LABELS system TIMEOUT 180)
