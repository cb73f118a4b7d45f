# DEM side: the engine library (2D disks, PFC2D-class linear contact model), its benchmark and the server.
file(GLOB demfdm_dem_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp)
add_library(demfdm_dem ${demfdm_dem_sources})
target_include_directories(demfdm_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/engine/include)
target_link_libraries(demfdm_dem PUBLIC demfdm_common fmt::fmt)

add_subdirectory(bench)
