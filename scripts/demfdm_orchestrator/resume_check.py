"""What `demfdm resume DIR` checks before it launches anything (and so before either side touches DIR): that DIR
holds a checkpoint pair, that both files of it are there and start as checkpoints of our servers do, and that
DIR/scenario.toml is the scenario the checkpoint was written with. Each failure is exit 2, DIR unchanged.

DIR/checkpoint.toml, written by the FDM side (the commit point of a pair):
    cycle = 3000
    fdm = "fdm_checkpoint_cycle-0000003000.bin"
    dem = "dem_checkpoint_cycle-0000003000.bin"
    scenario_hash = "9f0c..."   # FNV-1a 64 of the scenario text, as results.h5's /scenario_hash attribute
An index without scenario_hash (written before it was recorded) is accepted without that check.
"""
import os
import tomllib

from .errors import EXIT_USAGE_ERROR, OrchestratorError

CHECKPOINT_INDEX = "checkpoint.toml"
# The first bytes of each side's checkpoint file: fdm::write_checkpoint's magic; on the DEM side the wall
# group (8 bytes) and then dem::Model::save's magic.
FDM_MAGIC = (0, b"demfdm-fdm-ckpt\0")
DEM_MAGIC = (8, b"DEMCKPT4")  # format 4: ModelSettings.density_scaling


def fnv1a_64_hex(data):
    """FNV-1a 64 of bytes as 16 hex digits: the scenario hash of common/src/text_hash.cpp."""
    h = 14695981039346656037
    for b in data:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return f"{h:016x}"


def _refuse(out_dir, message):
    return OrchestratorError(f"resume: {out_dir}: {message}; nothing was changed", EXIT_USAGE_ERROR)


def _check_file(out_dir, key, name, magic):
    if not isinstance(name, str) or not name or os.sep in name or name.startswith("."):
        raise _refuse(out_dir, f"{CHECKPOINT_INDEX}: '{key}' = {name!r} is not a file name in the directory")
    path = os.path.join(out_dir, name)
    offset, expected = magic
    try:
        with open(path, "rb") as f:
            f.seek(offset)
            head = f.read(len(expected))
    except OSError as e:
        raise _refuse(out_dir, f"the {key} checkpoint {name} cannot be read: {e.strerror}") from None
    if head != expected:
        raise _refuse(out_dir, f"the {key} checkpoint {name} is not a checkpoint of our {key}_server "
                               "(truncated or overwritten)")


def check_resumable(out_dir, scene):
    """Raises OrchestratorError (exit 2) unless `out_dir` can be resumed with the scenario file `scene`."""
    index_path = os.path.join(out_dir, CHECKPOINT_INDEX)
    try:
        with open(index_path, "rb") as f:
            index = tomllib.load(f)
    except FileNotFoundError:
        raise _refuse(out_dir, f"no checkpoint to resume from (no {CHECKPOINT_INDEX}: the run wrote none; "
                               "coupling.checkpoint_interval > 0 makes it write them)") from None
    except OSError as e:
        raise _refuse(out_dir, f"{CHECKPOINT_INDEX} cannot be read: {e.strerror}") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError, RecursionError) as e:
        raise _refuse(out_dir, f"{CHECKPOINT_INDEX} is unreadable: {e}") from None
    cycle = index.get("cycle")
    if isinstance(cycle, bool) or not isinstance(cycle, int) or cycle < 0:
        raise _refuse(out_dir, f"{CHECKPOINT_INDEX}: 'cycle' = {cycle!r} is not a cycle number")
    _check_file(out_dir, "fdm", index.get("fdm"), FDM_MAGIC)
    _check_file(out_dir, "dem", index.get("dem"), DEM_MAGIC)
    recorded = index.get("scenario_hash")
    if recorded is None:
        return
    try:
        with open(scene, "rb") as f:
            actual = fnv1a_64_hex(f.read())
    except OSError as e:
        raise _refuse(out_dir, f"{scene} cannot be read: {e.strerror}") from None
    if actual != recorded:
        raise _refuse(out_dir, f"{os.path.basename(scene)} is not the scenario the checkpoint of cycle {cycle} was "
                               f"written with (scenario hash {actual}, checkpoint's {recorded}): a resumed run "
                               "must continue the same scenario")
