"""A running side of a coupled run, seen the same way whether it is our own child process (TCP, Unix sockets)
or one rank of an mpirun job (MPI): its pid, whether and how it has exited, and signals to it."""
import os
import signal


class ProcessSide:
    """A side started directly, in its own session (so a terminal Ctrl-C reaches only the orchestrator)."""

    def __init__(self, label, name, popen):
        self.label, self.name, self.popen = label, name, popen
        self.note = None
        self.killed_by_us = False
        self.failed_at = None   # monotonic time the supervisor saw it fail (supervisor.root_cause)

    @property
    def pid(self):
        return self.popen.pid

    def poll(self):
        return self.popen.poll()

    def send_signal(self, signum):
        if self.popen.poll() is None:
            try:
                self.popen.send_signal(signum)
            except ProcessLookupError:
                pass


def _read_int(path):
    try:
        with open(path, encoding="utf-8") as f:
            return int(f.read().strip())
    except (OSError, ValueError):
        return None


class MpiRankSide:
    """One rank of `mpirun ... : ...`, started through mpi_rank.py, which records the server's pid and exit code
    in files (mpirun reports neither per rank)."""

    def __init__(self, label, name, mpirun, pid_file, exit_file):
        self.label, self.name, self.mpirun = label, name, mpirun
        self.pid_file, self.exit_file = pid_file, exit_file
        self.note = None
        self.killed_by_us = False
        self.failed_at = None   # monotonic time the supervisor saw it fail (supervisor.root_cause)
        self._pid = None
        self._code = None

    @property
    def pid(self):
        if self._pid is None:
            self._pid = _read_int(self.pid_file)
        return self._pid

    def poll(self):
        if self._code is not None:
            return self._code
        code = _read_int(self.exit_file)
        if code is None and self.mpirun.poll() is not None:
            # The job ended without the rank's record (mpirun tore it down, or it never started).
            code = _read_int(self.exit_file)
            if code is None:
                code = 1
                self.note = f"exit code unknown: the MPI job ended (mpirun exit {self.mpirun.returncode}) without it"
        self._code = code
        return code

    def send_signal(self, signum):
        pid = self.pid
        if pid is None or self.poll() is not None:
            # Not started yet or gone: ending the job is the only way left to stop it.
            if signum != signal.SIGINT and self.mpirun.poll() is None:
                self.mpirun.send_signal(signum)
            return
        try:
            os.kill(pid, signum)
        except ProcessLookupError:
            pass
