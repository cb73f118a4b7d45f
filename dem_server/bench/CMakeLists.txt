# Google Benchmark of the DEM cycle on the shared settled packings (the physics LAMMPS was timed with).
add_executable(bench_dem bench_dem.cpp packing_file.cpp)
target_link_libraries(bench_dem PRIVATE demfdm_dem benchmark::benchmark)
# Where the packings live by default; the environment variable DEMFDM_BENCH_DATA overrides it at run time.
target_compile_definitions(bench_dem PRIVATE DEMFDM_BENCH_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/bench")

# One normal impact at a chosen time step against its closed form (scripts/bench_accuracy's DEM cases).
add_executable(dem_impact dem_impact.cpp)
target_link_libraries(dem_impact PRIVATE demfdm_dem CLI11::CLI11 fmt::fmt)
