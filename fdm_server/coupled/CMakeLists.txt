# The FDM side of the coupled unit cell: the clay cell, the session handler and its parts, results.
file(GLOB demfdm_fdm_coupled_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(demfdm_fdm_coupled ${demfdm_fdm_coupled_sources})
target_include_directories(demfdm_fdm_coupled PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(demfdm_fdm_coupled PUBLIC demfdm_fdm demfdm_fdm_config demfdm_fdm_runner demfdm_unit_cell
                      demfdm_protocol_session demfdm_common)
