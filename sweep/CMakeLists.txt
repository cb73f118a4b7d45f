# demfdm_sweep: many coupled runs at once, one DEM-FDM pair of MPI ranks per run (scripts/demfdm sweep).
file(GLOB demfdm_sweep_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(demfdm_sweep_lib ${demfdm_sweep_sources})
target_include_directories(demfdm_sweep_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(demfdm_sweep_lib PUBLIC demfdm_fdm_coupled demfdm_dem_coupled demfdm_protocol_session demfdm_common
                      tomlplusplus::tomlplusplus)

add_executable(demfdm_sweep ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
target_link_libraries(demfdm_sweep PRIVATE demfdm_sweep_lib CLI11::CLI11)
