"""The coupled continuum stand-in: fdm_server (clay) + continuum_column (an elastic column playing the DEM side)
on scenarios/elastic_unit_cell_coupled.toml, against the exact elastic plane-strain unit cell of VERIFICATION.md
(as tests/continuum_column/elastic_coupling_test.py), over zone size and time-step safety.

zone_scale f multiplies clay.grid.zones_across, clay.grid.zones_along_column and column.elastic.zones_across
(across_ratio ^ 1/f); coupling.time_step_safety multiplies the step the sides report. The footing's hold phase
(loading.hold_cycles) is scaled by f x 0.8 / safety so that each run relaxes for the same number of wave
crossings of the grid."""
import os

import h5py

from . import runs
from .ladder import Row

SCENARIO = "elastic_unit_cell_coupled.toml"
DEFINITION = "max(|q / q_exact - 1|, |n / n_exact - 1|)"
REFERENCE = "exact elastic unit cell (M_eq, n)"
DEFAULT_SAFETY = 0.8
FULL = {"zone_scale": [0.5, 1.0, 1.5, 2.0], "coupling.time_step_safety": [0.4, 0.6, 0.8, 1.0]}
QUICK = {"zone_scale": [0.5, 1.0], "coupling.time_step_safety": [0.8, 1.0]}


def _lame(E, nu):
    return E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))


def variant(base, knob, value):
    s = runs.deep_copy(base)
    f = value if knob == "zone_scale" else 1.0
    safety = value if knob == "coupling.time_step_safety" else DEFAULT_SAFETY
    grid = s["clay"]["grid"]
    grid["zones_across"] = max(1, round(grid["zones_across"] * f))
    grid["zones_along_column"] = max(1, round(grid["zones_along_column"] * f))
    if "across_ratio" in grid:
        grid["across_ratio"] = grid["across_ratio"] ** (1.0 / f)
    col = s["column"]["elastic"]
    col["zones_across"] = max(1, round(col["zones_across"] * f))
    if knob == "coupling.time_step_safety":
        runs.set_key(s, "coupling.time_step_safety", value)
    s["loading"]["hold_cycles"] = int(round(s["loading"]["hold_cycles"] * f * DEFAULT_SAFETY / safety))
    return s


def error_of(scenario, results_path):
    lc, Gc = _lame(scenario["column"]["elastic"]["young"], scenario["column"]["elastic"]["poisson"])
    ls, Gs = _lame(scenario["clay"]["elastic"]["young"], scenario["clay"]["elastic"]["poisson"])
    Mc, Ms = lc + 2 * Gc, ls + 2 * Gs
    with h5py.File(results_path, "r") as f:
        g = f["/geometry"].attrs
        a = g["column_half_width"] / g["cell_half_width"]
        h = f["/history"]
        eps = h["settlement"][-1] / g["height"]
        q, sc, ss = h["stress_total"][-1], h["stress_column"][-1], h["stress_clay"][-1]
        ratio = h["unbalanced_force_ratio"][-1]
        cycles = int(h["cycle"][-1])
    Meq = a * Mc + (1 - a) * Ms - a * (1 - a) * (lc - ls) ** 2 / ((1 - a) * Mc + a * Ms)
    exc = (ls - lc) * eps * (1 - a) / ((1 - a) * Mc + a * Ms)
    exs = -a * exc / (1 - a)
    n_exact = (lc * exc + Mc * eps) / (ls * exs + Ms * eps)
    q_err, n_err = q / (Meq * eps) - 1, (sc / ss) / n_exact - 1
    return max(abs(q_err), abs(n_err)), f"q {q_err:+.2e}, n {n_err:+.2e}, final ratio {ratio:.1e}, {cycles} cycles"


def run_case(ctx, ladders):
    base = ctx.load_toml(os.path.join(ctx.repo_root, "scenarios", SCENARIO))
    rows = []
    for knob, values in ladders.items():
        for value in values:
            s = variant(base, knob, value)
            run_dir = os.path.join(ctx.out_dir, "runs", "continuum_column", f"{knob}_{runs.slug(value)}")
            path = os.path.join(run_dir, "variant.toml")
            runs.write_scenario(s, path, f"scripts/bench_accuracy: scenarios/{SCENARIO} with {knob} = {value}")
            argv = ctx.demfdm_run(path, run_dir) + ["--dem-cmd", os.path.join(ctx.bin_dir, "continuum_column")]
            out = runs.timed_run(argv, os.path.join(run_dir, "bench.log"), ctx.timeout_s)
            row = Row("continuum_column", knob, value, out.wall_time_s, error_definition=DEFINITION,
                      reference=REFERENCE, cpu_time_s=out.cpu_time_s)
            if not out.ok:
                row.status, row.note = "failed", f"exit {out.returncode}: {out.last_error}"
            else:
                row.error, row.note = error_of(s, os.path.join(run_dir, "results.h5"))
            ctx.report(row)
            rows.append(row)
    return rows
