"""The orchestrator behind scripts/demfdm: launches the DEM and FDM sides of a coupled run; computes no physics.

cli                the command line (run, resume, validate) and the order of the steps
scenario_file      reading the scenario, [quick] overrides, DIR/scenario.toml
toml_inline        one value as one line of TOML (documents are written with tomli_w)
server_validation  `dem_server validate SCENE` / `fdm_server validate SCENE`; every table owned once
coupled_run        transports, command lines, DIR/session.token, DIR/pids.json, launching the pair
sides              a running side: a child process, or an MPI rank
mpi_rank           wrapper of one MPI rank that records its pid and exit code
supervisor         waiting for both sides; Ctrl-C, lost peers, timeouts, exit codes
child_output       logs and echo of the children's output; mpirun's tagged output by rank
progress_display   the progress bar from the FDM side's JSON progress lines
console            our terminal output, shared by threads
errors             exit codes and the orchestrator's error
"""
