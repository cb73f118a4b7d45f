configure_file(src/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)
add_library(demfdm_common
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
)
target_include_directories(demfdm_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(demfdm_common PUBLIC fmt::fmt)
