"""Feature rows of the coupled unit cell: scenarios/stone_column_unit_cell.toml with its [quick] table, run by
scripts/demfdm with one feature switched against the scenario's own setting. The time per loading cycle is the
difference of two runs, to four times the [quick] target settlement (20 mm) and to the target itself (5 mm),
divided by the difference of their cycle counts, so the column's generation, the start-up and the scenario's
own snapshots (at 2.5 and 5 mm) cancel out; the snapshot variant adds two inside that window. The time is the CPU time of both sides
(user + system of the run's processes), which a shared machine's load moves far less than the wall clock; in the
serial coupling the sides take turns, so it is about the wall time of the run on an idle machine. Runs are
interleaved over the variants and repeated; medians are reported."""
import json
import os
import resource
import statistics
import subprocess
import sys
import tomllib

SCRIPTS_DIR = os.path.dirname(os.path.dirname(os.path.realpath(__file__)))
if SCRIPTS_DIR not in sys.path:
    sys.path.insert(0, SCRIPTS_DIR)

import tomli_w  # noqa: E402
from demfdm_orchestrator import scenario_file  # noqa: E402

# (feature, overrides with the feature on, overrides with it off); {} is the scenario as it is.
VARIANTS = [
    ("DEM energy tracking (dem.energy_tracking)", {"dem.energy_tracking": True}, {}),
    ("node stiffness in the clay's mass scaling (coupling.use_node_stiffness)", {},
     {"coupling.use_node_stiffness": False}),
    ("snapshots at two settlements (coupling.snapshot_settlements)",
     {"coupling.snapshot_settlements": [0.01, 0.015]}, {}),
    ("history every 10 cycles instead of 100 (coupling.history_interval)", {"coupling.history_interval": 10}, {}),
    ("interface positions every cycle instead of every 100 (coupling.position_interval)",
     {"coupling.position_interval": 1}, {}),
]


def _set(doc, dotted, value):
    node = doc
    parts = dotted.split(".")
    for p in parts[:-1]:
        node = node.setdefault(p, {})
    node[parts[-1]] = value


def _base(repo_root):
    path = os.path.join(repo_root, "scenarios", "stone_column_unit_cell.toml")
    with open(path, "rb") as f:
        scenario = tomllib.load(f)
    return scenario_file.apply_overrides(scenario, scenario_file.quick_overrides(scenario, path), path)


def _run(repo_root, bin_dir, doc, run_dir):
    os.makedirs(run_dir, exist_ok=True)
    path = os.path.join(run_dir, "variant.toml")
    with open(path, "w", encoding="utf-8") as f:
        f.write(tomli_w.dumps(doc))
    argv = [sys.executable, os.path.join(repo_root, "scripts", "demfdm"), "run", path, "--out", run_dir,
            "--no-plots", "--no-untreated", "--bin-dir", bin_dir, "--transport", "unix"]
    u0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    done = subprocess.run(argv, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=1800)
    u1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (u1.ru_utime + u1.ru_stime) - (u0.ru_utime + u0.ru_stime)
    if done.returncode != 0:
        errors = [ln.strip() for ln in done.stderr.splitlines() if "error:" in ln and "peer reported" not in ln]
        raise RuntimeError(f"exit {done.returncode}: {(errors or [done.stderr.strip()[-300:]])[0]}")
    with open(os.path.join(run_dir, "summary.json"), encoding="utf-8") as f:
        cycles = json.load(f)["cycles"]
    return cpu, cycles


def measure(repo_root, bin_dir, out_dir, repetitions, note):
    base = _base(repo_root)
    target = base["loading"]["target_settlement"]
    settings = {}
    for feature, on, off in VARIANTS:
        for overrides in (on, off):
            key = tuple(sorted((k, repr(v)) for k, v in overrides.items()))
            settings.setdefault(key, overrides)
    per_cycle, failures = {}, {}
    for rep in range(repetitions):
        for key, overrides in settings.items():
            if key in failures:
                continue
            walls = []
            for fraction in (4.0, 1.0):
                doc = tomllib.loads(tomli_w.dumps(base))  # a deep copy
                for k, v in overrides.items():
                    _set(doc, k, v)
                doc["loading"]["target_settlement"] = target * fraction
                name = "_".join(f"{k.split('.')[-1]}-{v}" for k, v in key) or "scenario"
                run_dir = os.path.join(out_dir, "runs", "features", f"{name}_{fraction:g}")
                try:
                    walls.append(_run(repo_root, bin_dir, doc, run_dir))
                except RuntimeError as e:
                    # A setting the cell cannot run with (e.g. unstable without the node stiffness) is reported as
                    # such in its row; the other variants go on.
                    failures[key] = str(e)[-300:]
                    note(f"coupled {dict(key)}: failed: {failures[key]}")
                    break
            if key in failures:
                continue
            (w1, c1), (w2, c2) = walls
            per_cycle.setdefault(key, []).append((w1 - w2) / (c1 - c2))
            note(f"repetition {rep + 1}/{repetitions}: coupled {dict(key) or 'scenario'}: "
                 f"{per_cycle[key][-1] * 1e6:.1f} us per loading cycle ({c1 - c2} cycles)")
    rows = []
    for feature, on, off in VARIANTS:
        k_on = tuple(sorted((k, repr(v)) for k, v in on.items()))
        k_off = tuple(sorted((k, repr(v)) for k, v in off.items()))
        how = f"on {on or 'as the scenario'} against off {off or 'as the scenario'}"
        failed = [k for k in (k_on, k_off) if k in failures]
        if failed:
            rows.append({"side": "coupled", "feature": feature, "on_us": float("nan"), "off_us": float("nan"),
                         "cost_on_pct": float("nan"), "spread_pct": float("nan"),
                         "how": how + f"; {'on' if failed[0] == k_on else 'off'} fails: {failures[failed[0]]}"})
            continue
        t_on, t_off = statistics.median(per_cycle[k_on]), statistics.median(per_cycle[k_off])
        ratios = [a / b for a, b in zip(per_cycle[k_on], per_cycle[k_off])]
        rows.append({"side": "coupled", "feature": feature, "on_us": t_on * 1e6, "off_us": t_off * 1e6,
                     "cost_on_pct": (t_on / t_off - 1) * 100,
                     "spread_pct": (max(ratios) - min(ratios)) / 2 / statistics.median(ratios) * 100,
                     "how": how})
    return rows
