"""The untreated reference of a coupled run: the same cell's clay alone (no column, same clay and loading),
`fdm_server run SCENE --out TARGET --quiet --time-step DT`, DT the coupled run's time step per cycle, so that
both cells are loaded at the same rate per cycle. `demfdm run` runs it after a successful run, `demfdm ensemble`
once per ensemble (the clay alone does not depend on the column's packing)."""
import enum
import math
import os
import shlex
import subprocess
import sys

UNTREATED_DIR = "untreated"
UNTREATED_OUTPUTS = ("results.h5", "summary.json", "fdm.h5", "fdm.xdmf")


class Outcome(enum.Enum):
    DONE = "done"
    SKIPPED_OR_FAILED = "skipped or failed"   # noted; the coupled run's results are unaffected
    INTERRUPTED = "interrupted"


def coupled_time_step(out_dir):
    """(s per cycle of the coupled run, None) from results.h5: /history/time[-1] / /history/cycle[-1]; or
    (None, why not)."""
    path = os.path.join(out_dir, "results.h5")
    if not os.path.isfile(path):
        return None, f"{path} is missing"
    try:
        import h5py
    except ImportError:
        return None, f"h5py is not available to {sys.executable} to read {path}"
    try:
        with h5py.File(path, "r") as f:
            time, cycle = float(f["history/time"][-1]), float(f["history/cycle"][-1])
    except (OSError, KeyError, IndexError, TypeError, ValueError) as e:
        return None, f"cannot read /history/time and /history/cycle of {path}: {e}"
    step = time / cycle if cycle > 0 else math.nan
    if not (math.isfinite(step) and step > 0.0):
        return None, f"{path}: no time step from time {time:g} s at cycle {cycle:g}"
    return step, None


def run_untreated(fdm_server, scene, coupled_dir, target, console):
    """Runs the clay of `scene` alone into `target`, at the time step of the coupled run in `coupled_dir`. Its
    failure is noted and changes nothing else."""
    step, why_not = coupled_time_step(coupled_dir)
    if step is None:
        console.note(f"untreated reference skipped: {why_not}")
        return Outcome.SKIPPED_OR_FAILED
    log_path = os.path.join(target, "fdm.log")
    command = [fdm_server, "run", scene, "--out", target, "--quiet", "--time-step", repr(step)]
    console.note(f"untreated reference: {' '.join(shlex.quote(c) for c in command)}")
    try:
        os.makedirs(target, exist_ok=True)
        for name in UNTREATED_OUTPUTS:  # an earlier reference must not pass for this run's if this one fails
            if os.path.exists(os.path.join(target, name)):
                os.unlink(os.path.join(target, name))
        with open(log_path, "w", encoding="utf-8") as log:
            done = subprocess.run(command, stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT)
    except OSError as e:
        console.note(f"untreated reference failed: {e.strerror} (the run's results are unaffected)")
        return Outcome.SKIPPED_OR_FAILED
    except KeyboardInterrupt:
        console.note("untreated reference interrupted (the run's results are unaffected)")
        return Outcome.INTERRUPTED
    if done.returncode != 0:
        console.note(f"untreated reference failed with exit code {done.returncode}, see {log_path} "
                     "(the run's results are unaffected)")
        return Outcome.SKIPPED_OR_FAILED
    return Outcome.DONE
