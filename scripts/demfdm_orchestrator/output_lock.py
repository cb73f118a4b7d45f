"""One run per output directory: DIR/.lock, held with flock(2) for as long as the run, resume or sweep lasts.

The orchestrator holds it exclusively (LOCK_EX) and writes its pid into it; our servers, started by it, see
that the holder is their ancestor and go on; a server started by hand on the same DIR takes it shared (the two
sides of one session share their --out) and so cannot write into a directory an orchestrator holds, nor an
orchestrator into one that servers hold. flock is released by the kernel when its holder dies (even by
SIGKILL), so a dead run's lock is free without any clean-up. The holders are read from /proc/locks (Linux),
which lists every flock with its owner's pid, also shared ones whose holders wrote nothing into the file.
"""
import fcntl
import os

from .errors import EXIT_USAGE_ERROR, OrchestratorError

LOCK_NAME = ".lock"


def lock_holders(path):
    """Pids holding a flock on `path` (from /proc/locks), or [] when none or unknown."""
    try:
        st = os.stat(path)
        with open("/proc/locks", encoding="ascii", errors="replace") as f:
            lines = f.readlines()
    except OSError:
        return []
    wanted = (os.major(st.st_dev), os.minor(st.st_dev), st.st_ino)
    pids = []
    for line in lines:
        fields = line.split()
        # "1: FLOCK  ADVISORY  WRITE 12030 fe:00:10953911 0 EOF" (blocked waiters are marked "->").
        if len(fields) < 6 or fields[1] != "FLOCK":
            continue
        try:
            major, minor, inode = fields[5].split(":")
            key = (int(major, 16), int(minor, 16), int(inode))
            pid = int(fields[4])
        except ValueError:
            continue
        if key == wanted and pid not in pids:
            pids.append(pid)
    return pids


def _holder_text(path, fd):
    pids = lock_holders(path)
    if not pids:
        try:
            text = os.pread(fd, 64, 0).decode("ascii", errors="replace").strip()
            pids = [int(text)] if text.isdigit() else []
        except (OSError, ValueError):
            pids = []
    if not pids:
        return "another process"
    return ("pid " if len(pids) == 1 else "pids ") + ", ".join(str(p) for p in pids)


class OutputLock:
    """The exclusive lock of one output directory, taken before anything else is written there."""

    def __init__(self, out_dir, what):
        """Creates DIR if needed and takes DIR/.lock. OrchestratorError (exit 2) when DIR cannot be made or
        written, or when another run holds it (naming the holder's pid; nothing of DIR is touched then)."""
        self.path = os.path.join(out_dir, LOCK_NAME)
        try:
            os.makedirs(out_dir, exist_ok=True)
            self._fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
        except OSError as e:
            raise OrchestratorError(f"{what} {out_dir}: cannot create the directory's lock file {self.path}: "
                                    f"{e.strerror}", EXIT_USAGE_ERROR) from None
        try:
            fcntl.flock(self._fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = _holder_text(self.path, self._fd)
            os.close(self._fd)
            raise OrchestratorError(f"{what} {out_dir}: the directory is in use by another run ({holder}); "
                                    "wait for it to end or choose another directory", EXIT_USAGE_ERROR) from None
        except OSError as e:
            os.close(self._fd)
            raise OrchestratorError(f"{what} {out_dir}: cannot lock {self.path}: {e.strerror}",
                                    EXIT_USAGE_ERROR) from None

    def record_holder(self):
        """Writes our pid into the lock file (for people; /proc/locks names the holder anyway). Separate from
        taking the lock so that a resume refused by its checks leaves every file of DIR as it was."""
        try:
            os.ftruncate(self._fd, 0)
            os.pwrite(self._fd, f"{os.getpid()}\n".encode(), 0)
        except OSError:
            pass  # the pid is for people; the flock itself is the lock

    def __enter__(self):
        return self

    def __exit__(self, *_exc):
        self.release()

    def release(self):
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None
