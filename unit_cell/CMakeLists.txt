# demfdm_unit_cell: the stone-column unit cell both coupled sides agree on: the [cell] table of a coupled
# scenario (cell radius, column radius, height, column length, thickness, half-width) and the conversion of the
# axisymmetric cell into the equivalent plane-strain one. Domain code, so not in common/; the cell's FDM mesh
# stays in the FDM engine (fdm/unit_cell.hpp), the only side that grids the cell.
file(GLOB demfdm_unit_cell_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(demfdm_unit_cell ${demfdm_unit_cell_sources})
target_include_directories(demfdm_unit_cell PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# unit_cell_dimensions.hpp reads a ScenarioTable.
target_link_libraries(demfdm_unit_cell PUBLIC demfdm_common PRIVATE fmt::fmt)
