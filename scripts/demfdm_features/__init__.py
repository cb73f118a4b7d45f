"""scripts/bench_features: what each optional feature costs per cycle, on each side and in the coupled run.

engine_rows   the engines' Google Benchmarks (bench_dem, bench_fdm): feature on against off, interleaved
coupled_rows  the coupled unit cell with a feature on against off (scripts/demfdm runs, two targets)
cli           the command line, features.csv and features.md
"""
