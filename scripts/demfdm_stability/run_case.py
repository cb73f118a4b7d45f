"""Runs one case of the map: writes its scenario, launches `scripts/demfdm run` on it with a timeout of our
own, and classifies how it ended."""
import json
import math
import os
import signal
import subprocess
import time

from . import classify, scenario_overrides

ORCHESTRATOR_OPTIONS = ("--no-plots", "--no-untreated", "--transport", "unix", "--io-timeout", "10")


class CaseResult:
    def __init__(self, case, knobs, run_class, detail, diagnostic, exit_code, dem_exit, fdm_exit, wall_time,
                 summary):
        self.case = case
        self.knobs = knobs
        self.run_class = run_class
        self.detail = detail
        self.diagnostic = diagnostic
        self.exit_code = exit_code
        self.dem_exit = dem_exit
        self.fdm_exit = fdm_exit
        self.wall_time = wall_time
        self.summary = summary


def _end_group(process, run_dir):
    """Ends a run that outlived its timeout: SIGTERM to the process group we started it in, then SIGKILL; then
    SIGKILL to the servers the orchestrator started in sessions of their own, by the pids it recorded in
    DIR/pids.json (they also get SIGTERM when the orchestrator dies, but a hung one may not act on it)."""
    for sig, wait_s in ((signal.SIGTERM, 15.0), (signal.SIGKILL, 5.0)):
        try:
            os.killpg(process.pid, sig)
        except ProcessLookupError:
            break
        try:
            process.wait(timeout=wait_s)
            break
        except subprocess.TimeoutExpired:
            continue
    try:
        with open(os.path.join(run_dir, "pids.json"), encoding="utf-8") as f:
            pids = json.load(f)
    except (OSError, ValueError):
        return
    for key, pid in (pids.items() if isinstance(pids, dict) else ()):
        if key != "orchestrator" and isinstance(pid, int) and pid > 1 and _runs_in(pid, run_dir):
            try:
                os.kill(pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass


def _runs_in(pid, run_dir):
    """True when process `pid` still is one of this run's servers (its command line names run_dir), so that a
    recycled pid is never signalled."""
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return os.fsencode(run_dir) in f.read()
    except OSError:
        return False


def _summary(run_dir):
    try:
        with open(os.path.join(run_dir, "summary.json"), encoding="utf-8") as f:
            value = json.load(f)
        return value if isinstance(value, dict) else {}
    except (OSError, ValueError):
        return {}


class Setup:
    """What every case needs: the coupled base scenario (parsed, and its path), the repository, the servers'
    folder, the timeout, the Python that checks HDF5 files (None: not checked) and the knob columns."""

    def __init__(self, base_scenario, base_path, repo_root, bin_dir, timeout_s, check_python, knob_values):
        self.base_scenario = base_scenario
        self.base_path = base_path
        self.repo_root = repo_root
        self.bin_dir = bin_dir or os.path.join(repo_root, "build", "bin")
        self.timeout_s = timeout_s
        self.check_python = check_python
        self.knob_values = knob_values


# HDF5 files each kind of run writes (all checked for NaN / Inf when a checker Python is given).
H5_FILES = {"coupled": ("results.h5", "dem.h5", "fdm.h5"), "dem": ("dem.h5",), "fdm": ("fdm.h5",)}


def _h5_checker(setup, engine):
    if not setup.check_python:
        return None
    script = os.path.join(os.path.dirname(os.path.realpath(__file__)), "finite_check.py")

    def check(run_dir):
        files = [os.path.join(run_dir, f) for f in H5_FILES[engine] if os.path.exists(os.path.join(run_dir, f))]
        if not files:
            return None
        try:
            done = subprocess.run([setup.check_python, script, *files], capture_output=True, text=True,
                                  timeout=120)
        except (OSError, subprocess.TimeoutExpired):
            return None  # no checker: summary.json and the printed output are all we look at
        if done.returncode == 1:
            return done.stdout.strip() or "values in an HDF5 file"
        if done.returncode == 2:
            return "(unreadable HDF5 output) " + done.stdout.strip()
        return None

    return check


def _stress_means(setup, run_dir):
    """The mean footing stresses over the second half of the settlement (stress_mean.py), {} when unknown."""
    results = os.path.join(run_dir, "results.h5")
    if not setup.check_python or not os.path.exists(results):
        return {}
    script = os.path.join(os.path.dirname(os.path.realpath(__file__)), "stress_mean.py")
    try:
        done = subprocess.run([setup.check_python, script, results], capture_output=True, text=True, timeout=120)
        value = json.loads(done.stdout) if done.returncode == 0 else {}
    except (OSError, subprocess.TimeoutExpired, ValueError):
        return {}
    return value if isinstance(value, dict) else {}


def _command(case, setup, scenario_path, run_dir):
    if case.engine == "coupled":
        return [os.path.join(setup.repo_root, "scripts", "demfdm"), "run", scenario_path, "--out", run_dir,
                *ORCHESTRATOR_OPTIONS, "--bin-dir", setup.bin_dir]
    server = os.path.join(setup.bin_dir, f"{case.engine}_server")
    return [server, "run", scenario_path, "--out", run_dir] + (["--quiet"] if case.engine == "fdm" else [])


def run(case, setup, out_dir):
    """Runs `case` in out_dir/runs/<name>; returns a CaseResult."""
    runs = os.path.join(out_dir, "runs")
    os.makedirs(runs, exist_ok=True)
    if case.engine == "coupled":
        base, base_path = setup.base_scenario, setup.base_path
    else:
        base_path = os.path.join(setup.repo_root, *case.scene)
        base = scenario_overrides.load(base_path)
    scenario = scenario_overrides.with_overrides(base, case.overrides)
    scenario_path = os.path.join(runs, f"{case.name}.toml")
    listed = ", ".join(f"{k} = {v!r}" for k, v in case.overrides.items()) or "none"
    scenario_overrides.write(scenario, scenario_path,
                             f"# stability map case {case.name}: {base_path} with {listed}\n\n")
    run_dir = os.path.join(runs, case.name)
    os.makedirs(run_dir, exist_ok=True)
    command = _command(case, setup, scenario_path, run_dir)
    timeout_s = setup.timeout_s
    log_path = os.path.join(runs, f"{case.name}.log")
    start = time.monotonic()
    timed_out = False
    with open(log_path, "w", encoding="utf-8") as log:
        process = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT,
                                   start_new_session=True)
        try:
            process.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            timed_out = True
            _end_group(process, run_dir)
    wall_time = time.monotonic() - start
    with open(log_path, encoding="utf-8", errors="replace") as f:
        output = f.read()
    code = process.returncode
    coupled = case.engine == "coupled"
    run_class, detail, diagnostic = classify.classify(
        run_dir, code, timed_out, output, summary_name="summary.json" if coupled else None,
        logs=("dem.log", "fdm.log") if coupled else (), h5_check=_h5_checker(setup, case.engine))
    if coupled:
        dem_exit, fdm_exit = classify.side_exit_codes(run_dir)
    else:
        dem_exit, fdm_exit = (code, None) if case.engine == "dem" else (None, code)
    summary = {**_summary(run_dir), **_stress_means(setup, run_dir)} if code == 0 and coupled else {}
    return CaseResult(case, setup.knob_values(case, scenario), run_class, detail, diagnostic, code, dem_exit,
                      fdm_exit, wall_time, summary)


def finite_or_blank(value):
    return value if isinstance(value, (int, float)) and math.isfinite(value) else ""
