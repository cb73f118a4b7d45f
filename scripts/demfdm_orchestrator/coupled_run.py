"""Launching the two sides of a coupled run over one transport and waiting for them.

The DEM side listens and the FDM side connects (it retries until the DEM side listens, within its io-timeout):
  tcp   a free port on 127.0.0.1, found by binding port 0;
  unix  the socket DIR/demfdm.sock, or one in the temporary directory when that path is too long for AF_UNIX;
  mpi   one MPMD job `mpirun -np 1 DEM --listen mpi:// : -np 1 FDM --connect mpi://`.
Both get --token-file DIR/session.token --io-timeout S --scene DIR/scenario.toml --out DIR (and --resume when
resuming). The pids land in DIR/pids.json as soon as they are known (tests and users can signal a side).
"""
import json
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field

from . import child_output, sides, supervisor
from .errors import EXIT_USAGE_ERROR, OrchestratorError

TRANSPORTS = ("tcp", "unix", "mpi")
# sun_path holds 108 bytes on Linux; stay clear of it.
UNIX_SOCKET_PATH_LIMIT = 100
PID_FILE_WAIT_S = 15.0
# What the MPI transport tests found necessary for a two-rank job on one host, in a container, and as root.
# Defaults only: the user's environment wins.
MPI_ENVIRONMENT = {
    "OMPI_MCA_rmaps_base_oversubscribe": "1",
    "OMPI_MCA_btl": "self,vader",
    "OMPI_MCA_btl_vader_single_copy_mechanism": "none",
    "OMPI_MCA_plm": "isolated",
}
MPI_ROOT_ENVIRONMENT = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1"}


@dataclass
class RunPlan:
    out_dir: str                 # absolute
    scene: str                   # absolute: DIR/scenario.toml
    token_file: str              # absolute: DIR/session.token
    io_timeout: float
    transport: str
    dem_command: list
    fdm_command: list
    resume: bool = False
    extra_env: dict = field(default_factory=dict)


def write_session_token(path):
    """A fresh random token, readable by the owner only."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    try:
        os.fchmod(fd, 0o600)  # also when the file existed with a wider mode
        os.write(fd, (secrets.token_hex(16) + "\n").encode())
    finally:
        os.close(fd)


def free_tcp_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def unix_socket_path(out_dir):
    path = os.path.join(out_dir, "demfdm.sock")
    if len(os.fsencode(path)) <= UNIX_SOCKET_PATH_LIMIT:
        return path
    return os.path.join(tempfile.gettempdir(), f"demfdm-{os.getpid()}-{secrets.token_hex(4)}.sock")


def side_arguments(plan, address_option, address):
    args = [address_option, address, "--token-file", plan.token_file, "--io-timeout", f"{plan.io_timeout:g}",
            "--scene", plan.scene, "--out", plan.out_dir]
    return args + (["--resume"] if plan.resume else [])


def _write_json_atomically(path, value):
    tmp = f"{path}.tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(value, f, indent=2)
        f.write("\n")
    os.replace(tmp, path)


def _end_with_parent():
    """In the child before exec: SIGTERM when the orchestrator dies (even by SIGKILL), so that no side is left
    running on its own. Linux only; elsewhere a no-op."""
    parent = _ORCHESTRATOR_PID
    try:
        import ctypes
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)
    except (OSError, AttributeError):
        return
    if os.getppid() != parent:  # the orchestrator died before prctl took effect
        os._exit(1)


_PR_SET_PDEATHSIG = 1
_ORCHESTRATOR_PID = os.getpid()


def _popen(command, env, label):
    # Popen runs before any reader thread starts (see _launch_pair), so preexec_fn is safe here.
    try:
        return subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                start_new_session=True, env=env, preexec_fn=_end_with_parent)
    except OSError as e:
        raise OrchestratorError(f"cannot start the {label} side ({command[0]}): {e.strerror}", EXIT_USAGE_ERROR) \
            from None


class CoupledRun:
    def __init__(self, plan, console, progress):
        self.plan = plan
        self.console = console
        self.progress = progress
        self.pids_path = os.path.join(plan.out_dir, "pids.json")
        self._pids_written = None
        self.dem = self.fdm = None
        self.mpirun = None
        self.interrupted = False
        self._extra_logs = []
        self._scratch_files = []   # removed after the run
        self._outputs = {}

    def _name(self, command):
        return os.path.basename(command[0])

    def _write_pids(self):
        pids = {"orchestrator": os.getpid(), "transport": self.plan.transport,
                "dem": self.dem.pid if self.dem else None, "fdm": self.fdm.pid if self.fdm else None}
        if self.mpirun is not None:
            pids["mpirun"] = self.mpirun.pid
        if pids != self._pids_written:
            self._pids_written = pids
            try:
                _write_json_atomically(self.pids_path, pids)
            except OSError as e:  # for people and tests only: the run goes on without it
                self.console.note(f"warning: {self.pids_path}: {e.strerror}")

    def run(self):
        """Runs both sides to the end. Returns the run's exit code: the root cause's (supervisor.root_cause; a
        side ended by a signal counts as 1), 0 when neither failed."""
        plan = self.plan
        append = plan.resume
        if os.path.exists(self.pids_path):
            os.unlink(self.pids_path)  # an earlier run's pids must not be taken for this one's
        logs = {label: child_output.LogFile(os.path.join(plan.out_dir, f"{label}.log"), append, self.console)
                for label in ("dem", "fdm")}
        if append:
            for log in logs.values():
                log.line("--- demfdm resume ---")
        outputs = {"dem": child_output.SideOutput("dem", logs["dem"], self.console),
                   "fdm": child_output.SideOutput("fdm", logs["fdm"], self.console, self.progress)}
        self._outputs = outputs
        stops = supervisor.StopRequests()
        readers = []
        socket_path = None
        env = dict(os.environ)
        env.update(plan.extra_env)
        stops.install()
        try:
            if plan.transport == "mpi":
                readers += self._launch_mpi(env, outputs, append)
            else:
                if plan.transport == "tcp":
                    address = f"tcp://127.0.0.1:{free_tcp_port()}"
                else:
                    socket_path = unix_socket_path(plan.out_dir)
                    address = f"unix://{socket_path}"
                readers += self._launch_pair(address, env, outputs)
            self._write_pids()
            self.interrupted = supervisor.supervise(self.dem, self.fdm, plan.io_timeout, stops, self.console,
                                                    extra_process=self.mpirun, on_tick=self._write_pids,
                                                    last_error=self.last_error)
        finally:
            stops.restore()
            for t in readers:
                t.join(timeout=5.0)
            self.progress.finish()
            for log in list(logs.values()) + self._extra_logs:
                log.close()
            for path in self._scratch_files + ([socket_path] if socket_path else []):
                try:
                    os.unlink(path)
                except OSError:
                    pass
        return supervisor.run_exit_code((self.dem, self.fdm), self.last_error)

    def last_error(self, side):
        """The last `error:` (or `scenario error:`) line a side printed, or None."""
        output = self._outputs.get(side.label) if side is not None else None
        return output.last_error_line if output is not None else None

    def root_cause(self):
        """The side whose failure the run's exit code is (supervisor.root_cause), or None."""
        return supervisor.root_cause((self.dem, self.fdm), self.last_error)

    def _launch_pair(self, address, env, outputs):
        plan = self.plan
        dem_popen = _popen(plan.dem_command + side_arguments(plan, "--listen", address), env, "DEM")
        self.dem = sides.ProcessSide("dem", self._name(plan.dem_command), dem_popen)
        try:
            fdm_popen = _popen(plan.fdm_command + side_arguments(plan, "--connect", address), env, "FDM")
        except OrchestratorError:
            self.dem.send_signal(signal.SIGTERM)
            dem_popen.wait()
            raise
        self.fdm = sides.ProcessSide("fdm", self._name(plan.fdm_command), fdm_popen)
        return [child_output.start_reader(dem_popen.stderr, outputs["dem"].stderr_line, "dem-stderr"),
                child_output.start_reader(dem_popen.stdout, outputs["dem"].stdout_line, "dem-stdout"),
                child_output.start_reader(fdm_popen.stderr, outputs["fdm"].stderr_line, "fdm-stderr"),
                child_output.start_reader(fdm_popen.stdout, outputs["fdm"].stdout_line, "fdm-stdout")]

    def _launch_mpi(self, env, outputs, append):
        plan = self.plan
        mpirun = find_mpirun()
        for k, v in MPI_ENVIRONMENT.items():
            env.setdefault(k, v)
        if os.geteuid() == 0:
            for k, v in MPI_ROOT_ENVIRONMENT.items():
                env.setdefault(k, v)
        rank_script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "mpi_rank.py")
        files = {}
        for label in ("dem", "fdm"):
            files[label] = (os.path.join(plan.out_dir, f".{label}.rank.pid"),
                            os.path.join(plan.out_dir, f".{label}.rank.exit"))
            for f in files[label]:
                if os.path.exists(f):
                    os.unlink(f)
            self._scratch_files += files[label]
        command = [mpirun, "--tag-output", "--mca", "orte_abort_on_non_zero_status", "0",
                   "-np", "1", sys.executable, rank_script, *files["dem"], *plan.dem_command,
                   *side_arguments(plan, "--listen", "mpi://"),
                   ":", "-np", "1", sys.executable, rank_script, *files["fdm"], *plan.fdm_command,
                   *side_arguments(plan, "--connect", "mpi://")]
        self.mpirun = _popen(command, env, "MPI")
        self.dem = sides.MpiRankSide("dem", self._name(plan.dem_command), self.mpirun, *files["dem"])
        self.fdm = sides.MpiRankSide("fdm", self._name(plan.fdm_command), self.mpirun, *files["fdm"])
        mpirun_log = child_output.LogFile(os.path.join(plan.out_dir, "mpirun.log"), append, self.console)
        self._extra_logs.append(mpirun_log)
        demux = child_output.MpiOutputDemux({0: outputs["dem"], 1: outputs["fdm"]}, mpirun_log, self.console)
        readers = [child_output.start_reader(self.mpirun.stdout, demux.line, "mpirun-stdout"),
                   child_output.start_reader(self.mpirun.stderr, demux.line, "mpirun-stderr")]
        return readers


def find_mpirun():
    for name in ("mpirun", "mpiexec"):
        path = shutil.which(name)
        if path:
            return path
    raise OrchestratorError("--transport mpi needs mpirun (Open MPI) on PATH", EXIT_USAGE_ERROR)
