"""Running one executable with a wall-clock timer and a log file; variant scenario files."""
import os
import resource
import subprocess
import time

import tomli_w


class RunOutcome:
    def __init__(self, returncode, wall_time_s, last_error, cpu_time_s=float("nan")):
        self.returncode = returncode
        self.wall_time_s = wall_time_s
        self.cpu_time_s = cpu_time_s  # user + system time of the run's processes (both sides of a coupled run)
        self.last_error = last_error  # last non-empty stderr line, for the table's note

    @property
    def ok(self):
        return self.returncode == 0


def _children_cpu_s():
    u = resource.getrusage(resource.RUSAGE_CHILDREN)
    return u.ru_utime + u.ru_stime


def timed_run(argv, log_path, timeout_s, env=None):
    """Runs argv with stdout and stderr into log_path; (exit code, wall time, last stderr line, CPU time). The CPU
    time is that of every process of the run (RUSAGE_CHILDREN counts descendants once they are reaped): on a
    shared machine it moves far less with the load than the wall time does. A timeout counts as exit code 1."""
    os.makedirs(os.path.dirname(log_path), exist_ok=True)
    cpu_start = _children_cpu_s()
    start = time.perf_counter()
    with open(log_path, "w", encoding="utf-8") as log:
        log.write("$ " + " ".join(argv) + "\n")
        log.flush()
        try:
            done = subprocess.run(argv, stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT,
                                  timeout=timeout_s, env=env)
            code = done.returncode
        except subprocess.TimeoutExpired:
            code = None
    wall = time.perf_counter() - start
    cpu = _children_cpu_s() - cpu_start
    if code is None:
        return RunOutcome(1, wall, f"timed out after {timeout_s:g} s", cpu)
    return RunOutcome(code, wall, last_error_line(log_path) if code != 0 else "", cpu)


def last_error_line(log_path):
    """The first "error:" line of a failed run's log: the cause (the orchestrator's closing line only sums up the
    exit codes); else the last line."""
    with open(log_path, encoding="utf-8", errors="replace") as f:
        lines = [ln.strip() for ln in f if ln.strip()]
    for line in lines:
        if "error:" in line and "peer reported" not in line:
            return line[-300:]
    return lines[-1][-300:] if lines else ""


def stdout_of(argv, timeout_s):
    """(exit code, stdout, wall time s) of a short command."""
    start = time.perf_counter()
    done = subprocess.run(argv, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=timeout_s)
    return done.returncode, done.stdout, time.perf_counter() - start, done.stderr


def get_key(document, dotted, default=None):
    node = document
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            return default
        node = node[part]
    return node


def set_key(document, dotted, value):
    """Sets a dotted key, creating tables on the way (a key the base scenario lacks, such as
    coupling.time_step_safety, is added; the servers then accept or refuse it)."""
    parts = dotted.split(".")
    node = document
    for part in parts[:-1]:
        node = node.setdefault(part, {})
    node[parts[-1]] = value


def write_scenario(document, path, header):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write("".join(f"# {line}\n" for line in header.splitlines()) + "\n")
        f.write(tomli_w.dumps(document))


def deep_copy(value):
    if isinstance(value, dict):
        return {k: deep_copy(v) for k, v in value.items()}
    if isinstance(value, list):
        return [deep_copy(v) for v in value]
    return value


def slug(value):
    """A directory-name form of a ladder value."""
    text = str(value).replace("/", "-").replace(" ", "")
    return "".join(ch if ch.isalnum() or ch in "-_." else "_" for ch in text)


def save_outcome(run_dir, outcome):
    """Records how a run ended (bench_outcome.json) so a later --reuse can take it instead of running again."""
    import json
    with open(os.path.join(run_dir, "bench_outcome.json"), "w", encoding="utf-8") as f:
        json.dump({"returncode": outcome.returncode, "wall_time_s": outcome.wall_time_s,
                   "cpu_time_s": outcome.cpu_time_s, "last_error": outcome.last_error}, f)


def reusable_outcome(run_dir, path, document, header):
    """The recorded outcome of an earlier run of exactly this variant in run_dir, or None."""
    import json
    text = "".join(f"# {line}\n" for line in header.splitlines()) + "\n" + tomli_w.dumps(document)
    try:
        with open(path, encoding="utf-8") as f:
            same = f.read() == text
        with open(os.path.join(run_dir, "bench_outcome.json"), encoding="utf-8") as f:
            d = json.load(f)
    except (OSError, ValueError):
        return None
    if not same or d.get("returncode") != 0:
        return None
    return RunOutcome(d["returncode"], d["wall_time_s"], d.get("last_error", ""), d.get("cpu_time_s", float("nan")))
