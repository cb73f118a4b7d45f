"""Feature rows of bench_dem and bench_fdm: each benchmark is run on its own, all of them in turn, `repetitions`
times (interleaved, so a slow spell of the shared machine hits every variant alike); the median time per cycle
of each is compared with its baseline's."""
import json
import os
import statistics
import subprocess

# (side, feature, benchmark with the feature on, benchmark with it off)
DEM_ROWS = [
    ("DEM", "rotation", "BM_Pack20k_Reference", "BM_Pack20k_NoRotation"),
    ("DEM", "shear spring with history", "BM_Pack20k_Reference", "BM_Pack20k_NoShearHistory"),
    ("DEM", "rolling resistance", "BM_Pack20k_Rolling", "BM_Pack20k_Reference"),
    ("DEM", "viscous damping", "BM_Pack20k_Reference", "BM_Pack20k_NoViscous"),
    ("DEM", "energy tracking", "BM_Pack20k_Energy", "BM_Pack20k_Reference"),
    ("DEM", "local damping", "BM_Pack20k_LocalDamping", "BM_Pack20k_Reference"),
]
FDM_ROWS = [
    ("FDM", "gravity", "BM_elastic_gravity/142", "BM_elastic/142"),
    ("FDM", "pore fluid", "BM_elastic_pore_fluid/142", "BM_elastic/142"),
    ("FDM", "large strain", "BM_elastic_large_strain/142", "BM_elastic/142"),
    ("FDM", "histories", "BM_elastic_histories/142", "BM_elastic/142"),
    ("FDM", "Mohr-Coulomb (never yielding) instead of elastic", "BM_mohr_coulomb_never_yielding/142",
     "BM_elastic/142"),
]
# Per-cycle cost that does not scale with the model: bounds what a switched-off feature can cost.
FIXED = {"DEM": ("BM_FixedCostPerCycle", "BM_Pack20k_Reference"), "FDM": ("BM_fixed_cost_per_cycle/2", "BM_elastic/142")}


def _run_one(binary, name, extra):
    argv = [binary, f"--benchmark_filter=^{name}(/iterations:[0-9]+)?$", "--benchmark_format=json"] + extra
    done = subprocess.run(argv, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=900)
    if done.returncode != 0:
        raise RuntimeError(f"{os.path.basename(binary)} {name}: exit {done.returncode}: {done.stderr[-500:]}")
    results = json.loads(done.stdout)["benchmarks"]
    if not results:
        raise RuntimeError(f"{os.path.basename(binary)}: no benchmark matches {name}")
    b = results[0]
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
    # CPU time, not wall: the benchmarks are single-threaded, and on a shared machine the wall clock also counts
    # the time the process waited for a core.
    return b["cpu_time"] * scale  # s per iteration = per cycle


def measure(bin_dir, repetitions, note, fdm_min_time):
    """{(side, benchmark): [seconds per cycle, one per repetition]}."""
    jobs = []
    for side, binary, rows, extra in (
            ("DEM", "bench_dem", DEM_ROWS, []),
            ("FDM", "bench_fdm", FDM_ROWS, [f"--benchmark_min_time={fdm_min_time:g}"])):
        names = list(dict.fromkeys([r[2] for r in rows] + [r[3] for r in rows] + list(FIXED[side])))
        jobs += [(side, os.path.join(bin_dir, binary), n, extra) for n in names]
    times = {}
    for rep in range(repetitions):
        for side, binary, name, extra in jobs:
            t = _run_one(binary, name, extra)
            times.setdefault((side, name), []).append(t)
            note(f"repetition {rep + 1}/{repetitions}: {side} {name}: {t * 1e6:.2f} us per cycle")
    return times


def rows(times):
    med = {k: statistics.median(v) for k, v in times.items()}
    out = []
    for side, feature, on, off in DEM_ROWS + FDM_ROWS:
        out.append({"side": side, "feature": feature, "on_us": med[(side, on)] * 1e6, "off_us": med[(side, off)] * 1e6,
                    "cost_on_pct": (med[(side, on)] / med[(side, off)] - 1) * 100,
                    "spread_pct": _spread(times[(side, on)], times[(side, off)]),
                    "how": f"{on} against {off}"})
    for side, (fixed, full) in FIXED.items():
        out.append({"side": side, "feature": "any switched-off feature (bound: the fixed per-cycle cost)",
                    "on_us": med[(side, fixed)] * 1e6, "off_us": med[(side, full)] * 1e6,
                    "cost_on_pct": med[(side, fixed)] / med[(side, full)] * 100,
                    "spread_pct": _spread(times[(side, fixed)], times[(side, full)]),
                    "how": f"{fixed} (whole cycle of a tiny model) as a share of {full}"})
    return out


def _spread(a, b):
    """Half the range of the per-repetition ratios, in % of the median ratio: how much the ratio moved."""
    ratios = [x / y for x, y in zip(a, b)]
    return (max(ratios) - min(ratios)) / 2 / statistics.median(ratios) * 100
