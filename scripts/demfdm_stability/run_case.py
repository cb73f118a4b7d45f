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


def _end_group(process):
    """SIGTERM to the run's own process group (the orchestrator and both servers), then SIGKILL."""
    for sig, wait_s in ((signal.SIGTERM, 15.0), (signal.SIGKILL, 5.0)):
        try:
            os.killpg(process.pid, sig)
        except ProcessLookupError:
            return
        try:
            process.wait(timeout=wait_s)
            return
        except subprocess.TimeoutExpired:
            continue


def _summary(run_dir):
    try:
        with open(os.path.join(run_dir, "summary.json"), encoding="utf-8") as f:
            value = json.load(f)
        return value if isinstance(value, dict) else {}
    except (OSError, ValueError):
        return {}


def run(case, base_scenario, base_path, out_dir, demfdm, bin_dir, timeout_s, knob_values):
    """Runs `case` in out_dir/runs/<name>; returns a CaseResult. `knob_values(scenario)` gives the CSV's knob
    columns of the effective scenario."""
    runs = os.path.join(out_dir, "runs")
    os.makedirs(runs, exist_ok=True)
    scenario = scenario_overrides.with_overrides(base_scenario, case.overrides)
    scenario_path = os.path.join(runs, f"{case.name}.toml")
    listed = ", ".join(f"{k} = {v!r}" for k, v in case.overrides.items()) or "none"
    scenario_overrides.write(scenario, scenario_path,
                             f"# stability map case {case.name}: {base_path} with {listed}\n\n")
    run_dir = os.path.join(runs, case.name)
    command = [demfdm, "run", scenario_path, "--out", run_dir, *ORCHESTRATOR_OPTIONS]
    if bin_dir:
        command += ["--bin-dir", bin_dir]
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
            _end_group(process)
    wall_time = time.monotonic() - start
    with open(log_path, encoding="utf-8", errors="replace") as f:
        output = f.read()
    code = process.returncode
    run_class, detail, diagnostic = classify.classify(run_dir, code, timed_out, output)
    dem_exit, fdm_exit = classify.side_exit_codes(run_dir)
    summary = _summary(run_dir) if code == 0 else {}
    return CaseResult(case, knob_values(scenario), run_class, detail, diagnostic, code, dem_exit, fdm_exit,
                      wall_time, summary)


def finite_or_blank(value):
    return value if isinstance(value, (int, float)) and math.isfinite(value) else ""
