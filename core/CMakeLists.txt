# demfdm_core: what every layer may depend on, header-only and free of I/O libraries: the exit codes of all
# executables and the instability error the engines throw. The engines (demfdm_dem, demfdm_fdm) and the
# protocol link this instead of demfdm_common, so they pull neither HDF5 nor toml++.
add_library(demfdm_core INTERFACE)
target_include_directories(demfdm_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(demfdm_core INTERFACE fmt::fmt)
