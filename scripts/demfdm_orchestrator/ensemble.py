"""`demfdm ensemble [SCENARIO.toml] --out DIR`: a scenario's results as the mean and 95 % confidence band over K
packings of its column (the same cell with dem.seed, dem.seed + 1, ...), K chosen by a stopping rule.

The packings run as the sweep's variants (build/bin/demfdm_sweep under `mpirun -np N`: one FDM rank and one DEM
rank per packing running, N/2 at once), in batches: first at least ensemble.min_packings (rounded up to fill
every pair), then one per pair, until the band's half width on the stress concentration ratio n at the final
settlement is at most ensemble.target_half_width times n, or ensemble.max_packings packings have run. After each
batch scripts/ensemble_results (Debian's python3: numpy, h5py) writes DIR/summary.json and DIR/results.h5 and
gives the verdict. The untreated reference (the clay alone) runs once, after the first batch.

The scenario's optional [ensemble] table (its keys may also be given on the command line, which wins):
    [ensemble]
    min_packings = 3           # 2-1000: packings complete before the rule may stop (one has no spread)
    max_packings = 32          # min_packings-1000: packings run at most (failed ones count)
    target_half_width = 0.1    # (0, 1]: the band's half width on n at the final settlement, as a fraction of n
"""
import csv
import json
import math
import os
import subprocess
import sys
import time

from demfdm_ensemble import stopping_rule

from . import coupled_run, plot_step, scenario_file, sweep, untreated_reference
from .errors import EXIT_OK, EXIT_RUNTIME_FAILURE, OrchestratorError
from .output_lock import OutputLock

ENSEMBLE_TABLE = "ensemble"
PACKINGS_DIR = "packings"
PACKINGS_TABLE = "packings.csv"
SEED_KEY = ("dem", "seed")
ENSEMBLE_OUTPUTS = ("summary.json", "results.h5", PACKINGS_TABLE)


def read_settings(scenario, source, overrides):
    """The [ensemble] settings of `scenario` (defaults for keys it does not give), `overrides` (name -> value
    or None, from the command line) on top; OrchestratorError (exit 2) naming each key out of range."""
    table = scenario.get(ENSEMBLE_TABLE, {})
    if not isinstance(table, dict):
        raise OrchestratorError(f"scenario error: {source}: '{ENSEMBLE_TABLE}' must be a table")
    unknown = [k for k in table if k not in stopping_rule.DEFAULTS]
    if unknown:
        raise OrchestratorError(f"scenario error: {source}: [{ENSEMBLE_TABLE}]: unknown key(s) "
                                f"{', '.join(repr(k) for k in unknown)}; allowed: {', '.join(stopping_rule.DEFAULTS)}")
    settings = dict(stopping_rule.DEFAULTS, **table)
    given = {k: v for k, v in overrides.items() if v is not None}
    settings.update(given)
    problems = stopping_rule.settings_problems(**settings)
    if problems:
        where = (" (with the command line's " + ", ".join(f"--{k.replace('_', '-')}" for k in given) + ")"
                 if given else "")
        raise OrchestratorError(f"scenario error: {source}{where}: " + "; ".join(problems))
    return settings


def first_seed(scenario, source):
    dem = scenario.get(SEED_KEY[0])
    seed = dem.get(SEED_KEY[1]) if isinstance(dem, dict) else None
    if not isinstance(seed, int) or isinstance(seed, bool):
        raise OrchestratorError(f"scenario error: {source}: an ensemble varies '{'.'.join(SEED_KEY)}', which the "
                                f"scenario must set to an integer (it is {seed!r})")
    return seed


def packing_variants(seed, count):
    """The packings as sweep variants: seed-<s> with dem.seed = s, for s = seed, seed + 1, ..."""
    return [sweep.Variant(f"seed-{s}", [(SEED_KEY, s)]) for s in range(seed, seed + count)]


def batch_size(done, settings, pairs):
    """How many packings the next batch runs: the first at least min_packings, rounded up to a multiple of
    the pairs (a pair left idle would cost as much wall time); later ones one per pair; never past max."""
    if done == 0:
        size = pairs * math.ceil(settings["min_packings"] / pairs)
    else:
        size = pairs
    return max(0, min(size, settings["max_packings"] - done))


def append_batch_rows(packings_dir, table_path):
    """Adds the rows of the batch's sweep.csv to DIR/packings.csv (the header once); the rows as dicts."""
    with open(os.path.join(packings_dir, sweep.TABLE_FILE), newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows:
        return []
    new = not os.path.exists(table_path)
    with open(table_path, "a", newline="", encoding="utf-8") as f:
        writer = csv.writer(f)
        if new:
            writer.writerow(rows[0])
        writer.writerows(rows[1:])
    return [dict(zip(rows[0], r)) for r in rows[1:]]


def first_complete_packing(packings_dir):
    """The folder of the first packing of the batch's sweep.csv that ended with exit 0 and completed."""
    with open(os.path.join(packings_dir, sweep.TABLE_FILE), newline="", encoding="utf-8") as f:
        for row in csv.DictReader(f):
            if row.get("exit_code") == "0" and row.get("completion") == "complete":
                return os.path.join(packings_dir, row["variant"])
    return None


def _python_script(repo_root, name, arguments):
    python = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
    return [python, os.path.join(repo_root, "scripts", name), *arguments]


def _aggregate(repo_root, out_dir, settings, started, console):
    """scripts/ensemble_results on what has run; the verdict's stopping_rule dict, or None when it failed."""
    command = _python_script(repo_root, "ensemble_results", [
        out_dir, "--min-packings", str(settings["min_packings"]), "--max-packings", str(settings["max_packings"]),
        "--target-half-width", repr(float(settings["target_half_width"])),
        "--wall-time", f"{time.monotonic() - started:.3f}"])
    try:
        done = subprocess.run(command, stdin=subprocess.DEVNULL)
    except OSError as e:
        console.note(f"ensemble results failed: cannot run {command[1]}: {e.strerror}")
        return None
    if done.returncode != 0:
        console.note(f"ensemble results failed with exit code {done.returncode}")
        return None
    summary = _read_json(os.path.join(out_dir, "summary.json"))
    rule = summary.get("stopping_rule") if isinstance(summary, dict) else None
    return rule if isinstance(rule, dict) else None


def _read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def command_ensemble(args, repo_root, console):
    if sweep.mpi_world() is not None:
        raise OrchestratorError("an ensemble starts its own mpirun (--np N): run `scripts/demfdm ensemble` "
                                "without mpirun")
    source = args.scenario or os.path.join(repo_root, "scenarios", "stone_column_unit_cell.toml")
    scenario = scenario_file.load_scenario(source)
    settings = read_settings(scenario, source, {"min_packings": args.min_packings,
                                                "max_packings": args.max_packings,
                                                "target_half_width": args.target_half_width})
    text, note = scenario_file.run_scenario_text(source, scenario, args.quick)
    effective = scenario_file.apply_overrides(
        scenario, scenario_file.quick_overrides(scenario, source) if args.quick else [], source)
    seed = first_seed(effective, source)
    commands, program = sweep.sweep_programs(args.bin_dir or os.path.join(repo_root, "build", "bin"))
    mpirun = coupled_run.find_mpirun()
    np_ = args.np if args.np is not None else 2 * max(1, os.cpu_count() or 1)
    if np_ < 2 or np_ % 2:
        raise OrchestratorError(f"--np {np_}: an ensemble needs an even number of ranks (two per packing running)")
    pairs = np_ // 2
    variants = packing_variants(seed, settings["max_packings"])
    sweep.make_variant_texts(source, source, args.quick, variants)
    out_dir = os.path.abspath(args.out)
    packings_dir = os.path.join(out_dir, PACKINGS_DIR)
    # Every packing differs from the first by its seed alone: the servers check the first.
    sweep.validate_variants(variants[:1], commands, console.note, packings_dir)
    io_timeout = args.io_timeout if args.io_timeout is not None else 30.0
    with OutputLock(out_dir, "--out") as lock:
        lock.record_holder()
        return _run_locked(args, repo_root, console, source, text, note, settings, variants, program, mpirun,
                           pairs, io_timeout, commands["fdm"][0], out_dir, packings_dir)


def _run_locked(args, repo_root, console, source, text, note, settings, variants, program, mpirun, pairs,
                io_timeout, fdm_server, out_dir, packings_dir):
    started = time.monotonic()
    os.makedirs(packings_dir, exist_ok=True)
    for name in ENSEMBLE_OUTPUTS:  # an earlier ensemble's must not pass for this one's
        if os.path.exists(os.path.join(out_dir, name)):
            os.unlink(os.path.join(out_dir, name))
    scene = os.path.join(out_dir, "scenario.toml")
    scenario_file.write_run_scenario(source, text, scene)
    if note:
        console.note(note)
    console.note(f"ensemble of {settings['min_packings']}-{settings['max_packings']} packings (seeds from "
                 f"{variants[0].overrides[0][1]}), until the 95 % band's half width on n at the final settlement is "
                 f"<= {100 * settings['target_half_width']:g} % of n; {pairs} pair(s) of ranks, output in {out_dir}")
    table = os.path.join(out_dir, PACKINGS_TABLE)
    worst, done, untreated_done = EXIT_OK, 0, args.no_untreated
    rule = None
    while True:
        size = batch_size(done, settings, pairs)
        if size == 0:
            break
        batch = variants[done:done + size]
        plan = sweep.write_sweep_files(packings_dir, batch, io_timeout, source)
        console.note(f"packings {batch[0].name} to {batch[-1].name} on {min(pairs, size)} pair(s)")
        interrupts = []
        raw = sweep.run_plan(mpirun, 2 * min(pairs, size), program, plan, on_interrupt=lambda: interrupts.append(1))
        worst = max(worst, raw if raw >= 0 else EXIT_RUNTIME_FAILURE)
        if interrupts and not os.path.exists(os.path.join(packings_dir, sweep.TABLE_FILE)):
            console.note(f"ensemble interrupted by the user during packings {batch[0].name} to {batch[-1].name}: "
                         f"{os.path.join(out_dir, 'summary.json')} holds the {done} packing(s) before them"
                         if done else "ensemble interrupted by the user during its first packings: no results")
            return max(worst, EXIT_RUNTIME_FAILURE)
        if not os.path.exists(os.path.join(packings_dir, sweep.TABLE_FILE)):
            raise OrchestratorError(f"demfdm_sweep wrote no {sweep.TABLE_FILE} (exit status {raw})",
                                    EXIT_RUNTIME_FAILURE)
        batch_rows = append_batch_rows(packings_dir, table)
        done += len(batch_rows)
        # Ctrl-C reaches every server of the batch: each ends its session as interrupted, and so does the ensemble.
        interrupted = bool(interrupts) or any(r.get("completion") == "interrupted" for r in batch_rows)
        if not untreated_done:
            first = first_complete_packing(packings_dir)
            if first is not None:
                untreated_done = True
                outcome = untreated_reference.run_untreated(
                    fdm_server, scene, first, os.path.join(out_dir, untreated_reference.UNTREATED_DIR), console)
                if outcome is untreated_reference.Outcome.INTERRUPTED:
                    return EXIT_RUNTIME_FAILURE
        rule = _aggregate(repo_root, out_dir, settings, started, console)
        if interrupted:
            console.note("ensemble interrupted by the user: the results of the packings so far are in "
                         f"{os.path.join(out_dir, 'summary.json')}")
            return worst   # as `run`: 0 when every side ended its interrupted session cleanly
        if rule is None or rule.get("stop"):
            break
    if rule is None:
        return max(worst, EXIT_RUNTIME_FAILURE)
    console.note(f"ensemble ended after {time.monotonic() - started:.1f} s: {rule.get('reason')}; exit code "
                 f"{worst} (the worst packing's); {os.path.join(out_dir, 'summary.json')}")
    if not args.no_plots:
        plot_step.run_plot_script(repo_root, "plot_ensemble", out_dir, console, "the ensemble's")
    return worst
