# The continuum stand-in for the DEM side (checks the coupling itself; see continuum_column.cpp).
add_executable(continuum_column continuum_column.cpp)
target_link_libraries(continuum_column PRIVATE demfdm_fdm demfdm_protocol demfdm_common)
