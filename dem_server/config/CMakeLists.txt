# The DEM side's scenario reader: every dem_server entry point (run, the coupled server, validate) reads its
# scenario through it; it also declares which tables of a coupled scenario the DEM side owns.
file(GLOB demfdm_dem_config_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(demfdm_dem_config ${demfdm_dem_config_sources})
target_include_directories(demfdm_dem_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(demfdm_dem_config PUBLIC demfdm_dem demfdm_unit_cell demfdm_common PRIVATE fmt::fmt)
