# fdm_server: the FDM engine library (demfdm_fdm), its benchmark and the standalone/coupled executable.
file(GLOB demfdm_fdm_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/src/*.cpp)
add_library(demfdm_fdm ${demfdm_fdm_sources})
target_include_directories(demfdm_fdm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/engine/include)
target_link_libraries(demfdm_fdm PUBLIC demfdm_common)

add_executable(bench_fdm ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_fdm.cpp)
target_link_libraries(bench_fdm PRIVATE demfdm_fdm benchmark::benchmark)
