# What both solver sides share (and only that): version stamp, scenario reading, HDF5/XDMF output, run
# metadata, progress display, stop signals. Exit codes and the instability error are in core/, the unit cell in
# unit_cell/.
configure_file(src/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)
file(GLOB demfdm_common_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(demfdm_common ${demfdm_common_sources} ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
target_include_directories(demfdm_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(demfdm_common SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(demfdm_common PUBLIC fmt::fmt spdlog::spdlog tomlplusplus::tomlplusplus ${HDF5_C_LIBRARIES})
