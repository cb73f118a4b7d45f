"""scripts/bench_accuracy: run time against error for the verification cases and the coupled unit cell.
Runs the built executables at a ladder of settings and measures each result against its reference; computes no
physics itself (the errors are differences between a run's output and a closed form or a reference run).

cli             the command line, the order of the cases, accuracy.csv / accuracy.md
runs            running one executable with a timer and a log; variant scenario files (TOML)
ladder          a row of the table; the ladders of values; the Pareto front of a case
fdm_cases       the FDM verification scenes over zone size (Lame, Prandtl, Salencon, patch, elastic cell)
dem_cases       DEM normal impacts over the time step (build/bin/dem_impact)
continuum_case  fdm_server + continuum_column against the exact elastic unit cell
unit_cell_case  the DEM-FDM stone-column unit cell: load-settlement curves against the finest of each ladder
pareto_plot     accuracy.png (matplotlib)
"""
