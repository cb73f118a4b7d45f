"""Classifies one finished run from its exit codes, its logs and DIR/summary.json (see run_classes.py)."""
import json
import math
import os
import re

from . import run_classes as rc

_INSTABILITY = re.compile(r"instability at cycle \d+: .*")
_SIDES = ("dem", "fdm")
# A number printed as nan or inf by printf ("nan", "-inf") or streams; not words like "information".
_NON_FINITE_WORD = re.compile(r"(?<![A-Za-z_])[-+]?(nan|inf)(inity)?(?![A-Za-z_])", re.IGNORECASE)
_GUARD = re.compile(r"time step \S+ s exceeds the critical time step .*")


def _read_text(path):
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            return f.read()
    except OSError:
        return ""


def _non_finite_entries(value, path=""):
    """Paths of every NaN or infinite number in a parsed JSON value (json reads NaN and Infinity literals)."""
    if isinstance(value, bool):
        return []
    if isinstance(value, (int, float)):
        return [] if math.isfinite(value) else [path or "(top)"]
    if isinstance(value, dict):
        return [p for k, v in value.items() for p in _non_finite_entries(v, f"{path}.{k}" if path else k)]
    if isinstance(value, list):
        return [p for i, v in enumerate(value) for p in _non_finite_entries(v, f"{path}[{i}]")]
    return []


def side_exit_codes(run_dir):
    """(dem, fdm) exit codes from DIR/run.json's last_result (negative: the signal), None where unknown."""
    try:
        with open(os.path.join(run_dir, "run.json"), encoding="utf-8") as f:
            result = json.load(f).get("last_result", {})
    except (OSError, ValueError, AttributeError):
        return None, None
    codes = [result.get(f"{s}_exit") for s in _SIDES]
    return tuple(c if isinstance(c, int) else None for c in codes)


def first_instability(texts):
    """The first "instability at cycle ..." line in the given texts, or ""."""
    for text in texts:
        m = _INSTABILITY.search(text)
        if m:
            return m.group(0).strip()
    return ""


def _scenario_message(stderr):
    """The line of the orchestrator's stderr that says what the validation refused."""
    lines = [ln.strip() for ln in stderr.splitlines() if ln.strip()]
    for ln in lines:
        if "scenario error" in ln or "not allowed" in ln or "key '" in ln:
            return ln
    return lines[0] if lines else ""


def _error_message(texts):
    for text in texts:
        for ln in text.splitlines():
            if ln.strip().startswith("error:") or "error" in ln:
                return ln.strip()
    return ""


def classify(run_dir, exit_code, timed_out, stderr_text, summary_name="summary.json", logs=("dem.log", "fdm.log"),
             h5_check=None):
    """(class, detail, diagnostic) of one run. `exit_code` is the launched program's (negative: signal).
    `h5_check(run_dir)`, when given, looks into the run's HDF5 files: None when every number is finite (or
    nothing could be checked), else what is not. `summary_name` None: the run writes no summary."""
    log_texts = [_read_text(os.path.join(run_dir, name)) for name in logs]
    diagnostic = first_instability(log_texts + [stderr_text])
    if timed_out:
        return rc.HANG, "timeout", diagnostic
    if exit_code is None or exit_code < 0:
        return rc.CRASH, f"signal {-exit_code}" if exit_code is not None else "no exit code", diagnostic
    sides = side_exit_codes(run_dir)
    if any(c is not None and c < 0 for c in sides):
        signals = ", ".join(f"{s} signal {-c}" for s, c in zip(_SIDES, sides) if c is not None and c < 0)
        return rc.CRASH, signals, diagnostic
    if exit_code == 0:
        if summary_name is not None:
            try:
                with open(os.path.join(run_dir, summary_name), encoding="utf-8") as f:
                    summary = json.load(f)
            except (OSError, ValueError) as e:
                return rc.SILENT_NAN, f"exit 0 but no readable {summary_name}: {e}", ""
            bad = _non_finite_entries(summary)
            if bad:
                return rc.SILENT_NAN, "non-finite " + ", ".join(bad[:5]), ""
        printed = _NON_FINITE_WORD.search(stderr_text)
        if printed:
            return rc.SILENT_NAN, f"printed {printed.group(0)!r}", ""
        where = h5_check(run_dir) if h5_check else None
        if where:
            return rc.SILENT_NAN, f"non-finite {where}", ""
        return rc.STABLE, "", ""
    if diagnostic and exit_code in (1, 3):
        # A side stopped by its detector exits 1; its peer may then report the vanished session (3).
        return rc.DETECTOR, rc.detector_kind(diagnostic), diagnostic
    if exit_code == 2:
        return rc.REFUSED, "validation", _scenario_message(stderr_text)
    guard = _GUARD.search("\n".join(log_texts))
    if guard and exit_code in (1, 3):
        # The DEM side refuses a fixed step above its critical one (dem.force_timestep = false) before cycling.
        return rc.REFUSED, "time-step guard", guard.group(0).strip()
    if exit_code in (1, 3):
        return rc.FAILED, f"exit {exit_code}", _error_message(log_texts + [stderr_text])
    return rc.CRASH, f"exit {exit_code}", _error_message(log_texts + [stderr_text])
