# The DEM side of the coupled unit cell: session handler and output (the scene: demfdm_dem_config).
file(GLOB demfdm_dem_coupled_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(demfdm_dem_coupled ${demfdm_dem_coupled_sources})
target_include_directories(demfdm_dem_coupled PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(demfdm_dem_coupled PUBLIC demfdm_dem_runner demfdm_dem_config demfdm_protocol_session demfdm_common)
