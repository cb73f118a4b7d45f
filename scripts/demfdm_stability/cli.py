"""The command line of scripts/stability_map: runs the cases of sweep_plan.py, writes DIR/stability.csv, draws
DIR/stability.png (stability_plot.py under /usr/bin/python3) and prints the counts per class."""
import argparse
import csv
import os
import subprocess
import sys
import time

from . import run_case, run_classes, scenario_overrides, sweep_plan

DESCRIPTION = """\
stability_map: sweeps the coupled DEM-FDM unit cell over the time-step safety factor (up to and beyond the
DEM's critical step), the DEM/FDM stiffness ratio, the loading rate and the grid distortion, runs each case
with `scripts/demfdm run`, and classifies it: stable, stopped by detector (a server's instability diagnostic),
refused (the scenario validation or the DEM's time-step guard refused the value), and the classes that must
never happen: failed (exit 1 without a diagnostic), silent NaN, crash, hang (killed by our timeout)."""

EPILOG = """\
output in DIR: stability.csv (one row per run: knobs, class, exit codes, diagnostic, wall time), stability.png
(needs /usr/bin/python3 with matplotlib), runs/NAME.toml and runs/NAME/ (each run's scenario and outputs),
runs/NAME.log (the orchestrator's output).
exit codes: 0 no run in a must-never class; 1 some run is; 2 usage error."""

CSV_COLUMNS = ("name", "sweep", "engine", "baseline", "time_step_safety", "beyond_critical", "force_timestep", "wall_kn",
               "ball_kn", "clay_young", "stiffness_ratio", "footing_velocity", "distortion", "target_settlement",
               "class", "detail", "exit_code", "dem_exit", "fdm_exit", "diagnostic", "wall_time_s", "cycles",
               "stress_total_Pa", "stress_column_Pa", "stress_total_vs_baseline", "stress_column_vs_baseline",
               "stress_total_mean_Pa", "stress_total_mean_vs_baseline", "stress_column_mean_vs_baseline")


def knob_values(case, scenario):
    get = scenario_overrides.get
    if case.engine != "coupled":
        # Standalone: the engine's own safety factor; 1 is its critical step (DEM: dt_crit; FDM: the row-sum
        # bound 2 sqrt(m / K)).
        key, default = (sweep_plan.DEM_SAFETY, 0.8) if case.engine == "dem" else (sweep_plan.FDM_SAFETY, 0.5)
        safety = get(scenario, key, default)
        return {"engine": case.engine, "time_step_safety": safety, "beyond_critical": int(safety > 1.0),
                "force_timestep": int(bool(get(scenario, sweep_plan.FORCE, False)))}
    safety = get(scenario, sweep_plan.SAFETY, sweep_plan.DEFAULTS[sweep_plan.SAFETY])
    wall_kn = get(scenario, sweep_plan.WALL_KN)
    young = get(scenario, sweep_plan.YOUNG)
    thickness = get(scenario, "cell.thickness", 1.0)  # a coupled cell's thickness (dem.thickness is standalone only)
    ratio = wall_kn / (young * thickness) if wall_kn and young else ""
    return {
        "engine": "coupled",
        "time_step_safety": safety,
        "beyond_critical": int(safety > sweep_plan.CRITICAL_SAFETY),
        "force_timestep": int(bool(get(scenario, sweep_plan.FORCE, sweep_plan.DEFAULTS[sweep_plan.FORCE]))),
        "wall_kn": wall_kn,
        "ball_kn": get(scenario, "dem.ball.kn"),
        "clay_young": young,
        "stiffness_ratio": ratio,
        "footing_velocity": get(scenario, sweep_plan.VELOCITY),
        "distortion": get(scenario, sweep_plan.DISTORTION, sweep_plan.DEFAULTS[sweep_plan.DISTORTION]),
        "target_settlement": get(scenario, "loading.target_settlement"),
    }


def _relative(value, reference):
    return f"{value / reference:.4f}" if value != "" and reference else ""


def _row(result, baseline):
    s = result.summary
    total = run_case.finite_or_blank(s.get("stress_total_Pa"))
    column = run_case.finite_or_blank(s.get("stress_column_Pa"))
    total_mean = run_case.finite_or_blank(s.get("stress_total_mean_Pa"))
    column_mean = run_case.finite_or_blank(s.get("stress_column_mean_Pa"))
    return {
        "name": result.case.name, "sweep": result.case.sweep, "baseline": int(result.case.baseline),
        **result.knobs,
        "class": result.run_class, "detail": result.detail,
        "exit_code": result.exit_code, "dem_exit": "" if result.dem_exit is None else result.dem_exit,
        "fdm_exit": "" if result.fdm_exit is None else result.fdm_exit,
        "diagnostic": result.diagnostic, "wall_time_s": f"{result.wall_time:.2f}",
        "cycles": run_case.finite_or_blank(s.get("cycles")),
        "stress_total_Pa": total,
        "stress_column_Pa": column,
        # Footing stresses at the end against the baseline run's: how far a stable run's answer moved (the
        # physics of a stiffer grain or a faster footing, or the error of a larger step).
        "stress_total_vs_baseline": _relative(total, baseline.get("stress_total_Pa")),
        "stress_column_vs_baseline": _relative(column, baseline.get("stress_column_Pa")),
        # The same over the second half of the settlement (stress_mean.py): the final column stress is one
        # sample of a noisy signal, the mean is what a larger step moves systematically.
        "stress_total_mean_Pa": total_mean,
        "stress_total_mean_vs_baseline": _relative(total_mean, baseline.get("stress_total_mean_Pa")),
        "stress_column_mean_vs_baseline": _relative(column_mean, baseline.get("stress_column_mean_Pa")),
    }


def write_csv(path, results):
    baseline = next((r for r in results if r.case.baseline and r.run_class == run_classes.STABLE), None)
    keys = ("stress_total_Pa", "stress_column_Pa", "stress_total_mean_Pa", "stress_column_mean_Pa")
    reference = {k: run_case.finite_or_blank(baseline.summary.get(k)) or None for k in keys} if baseline else {}
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=CSV_COLUMNS)
        writer.writeheader()
        for r in results:
            writer.writerow(_row(r, reference))


def draw(csv_path, png_path, python):
    script = os.path.join(os.path.dirname(os.path.realpath(__file__)), "stability_plot.py")
    try:
        done = subprocess.run([python, script, csv_path, png_path], capture_output=True, text=True)
    except OSError as e:
        return f"no picture: cannot run {python}: {e.strerror}"
    if done.returncode != 0:
        return f"no picture: {python} {script} failed: {done.stderr.strip().splitlines()[-1:]}"
    return None


def build_parser():
    p = argparse.ArgumentParser(prog="stability_map", description=DESCRIPTION, epilog=EPILOG,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", required=True, metavar="DIR", help="output directory (created if needed)")
    p.add_argument("--quick", action="store_true", help="about ten short runs (under a minute) instead of the map")
    p.add_argument("--scenario", metavar="FILE",
                   help="base scenario (default: tests/coupled/small_cell.toml of this repository)")
    p.add_argument("--bin-dir", metavar="DIR", help="where dem_server and fdm_server are (default: build/bin)")
    p.add_argument("--timeout", type=float, default=None, metavar="S",
                   help="seconds one run may take before it is killed and counted as a hang "
                        "(default 60 with --quick, 300 otherwise)")
    p.add_argument("--only", metavar="SWEEP", action="append",
                   help="run only the cases of this sweep (repeatable; the baseline always runs)")
    p.add_argument("--plot-python", default="/usr/bin/python3", metavar="PYTHON",
                   help="the Python with matplotlib (and h5py, numpy) that draws stability.png and checks the "
                        "runs' HDF5 files (default /usr/bin/python3)")
    p.add_argument("--no-plot", action="store_true", help="do not draw stability.png")
    p.add_argument("--no-h5-check", action="store_true",
                   help="do not look for NaN / Inf in the runs' HDF5 files (done with --plot-python's h5py)")
    return p


def main(argv, repo_root):
    args = build_parser().parse_args(argv)
    base_path = args.scenario or os.path.join(repo_root, "tests", "coupled", "small_cell.toml")
    try:
        base = scenario_overrides.load(base_path)
    except (OSError, ValueError) as e:
        print(f"stability_map: {base_path}: {e}", file=sys.stderr)
        return 2
    cases = sweep_plan.quick_plan() if args.quick else sweep_plan.full_plan()
    if args.only:
        cases = [c for c in cases if c.baseline or c.sweep in args.only]
    timeout_s = args.timeout if args.timeout is not None else (60.0 if args.quick else 300.0)
    os.makedirs(args.out, exist_ok=True)
    check_python = None if args.no_h5_check else args.plot_python
    setup = run_case.Setup(base, base_path, repo_root, args.bin_dir, timeout_s, check_python, knob_values)
    results = []
    start = time.monotonic()
    for k, case in enumerate(cases, 1):
        r = run_case.run(case, setup, args.out)
        results.append(r)
        note = f" [{r.detail}]" if r.detail else ""
        diag = f": {r.diagnostic}" if r.diagnostic else ""
        print(f"[{k}/{len(cases)}] {case.name}: {r.run_class}{note} ({r.wall_time:.1f} s){diag}", flush=True)
    csv_path = os.path.join(args.out, "stability.csv")
    write_csv(csv_path, results)
    print(f"wrote {csv_path} ({len(results)} runs, {time.monotonic() - start:.0f} s)")
    if not args.no_plot:
        problem = draw(csv_path, os.path.join(args.out, "stability.png"), args.plot_python)
        print(problem or f"wrote {os.path.join(args.out, 'stability.png')}")
    counts = {c: sum(1 for r in results if r.run_class == c) for c in run_classes.ALL}
    print("counts: " + ", ".join(f"{c} {n}" for c, n in counts.items()))
    bad = [r for r in results if r.run_class in run_classes.MUST_NEVER]
    for r in bad:
        print(f"MUST NEVER HAPPEN: {r.case.name}: {r.run_class} ({r.detail}) {r.diagnostic}", file=sys.stderr)
    return 1 if bad else 0
