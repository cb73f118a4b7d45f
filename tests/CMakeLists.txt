# Each subfolder with a CMakeLists.txt is one test layer (common, protocol, dem, fdm, coupled, ...).
file(GLOB demfdm_test_layers RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT demfdm_test_layers)
foreach(layer_file IN LISTS demfdm_test_layers)
  get_filename_component(layer ${layer_file} DIRECTORY)
  add_subdirectory(${layer})
endforeach()
