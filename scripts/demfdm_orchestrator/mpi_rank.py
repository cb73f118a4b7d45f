"""One rank of the MPMD job `mpirun -np 1 DEM : -np 1 FDM`: runs the server as a child and records its pid and
exit code in files, because mpirun reports neither per rank (it returns one code for the job, and a rank that
dies on a signal makes it tear down the other rank instead of letting it detect the lost peer itself).

Usage: python3 mpi_rank.py PID_FILE EXIT_FILE COMMAND [ARGS...]

The child inherits stdin/stdout/stderr, so mpirun's --tag-output still labels its lines with the rank. SIGINT
is ignored here (the orchestrator signals the child directly, by the pid in PID_FILE); SIGTERM and SIGHUP are
passed on to the child, so tearing down the job still ends the server.
"""
import os
import signal
import subprocess
import sys


def write_atomically(path, text):
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


def main(argv):
    if len(argv) < 4:
        sys.stderr.write("usage: mpi_rank.py PID_FILE EXIT_FILE COMMAND [ARGS...]\n")
        return 2
    pid_file, exit_file, command = argv[1], argv[2], argv[3:]
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        # The child gets the default SIGINT action back (Popen restores only SIGPIPE), so restore it explicitly.
        child = subprocess.Popen(command, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    except OSError as e:
        sys.stderr.write(f"error: cannot start {command[0]}: {e}\n")
        write_atomically(exit_file, "2\n")
        return 2

    def pass_on(signum, _frame):
        try:
            child.send_signal(signum)
        except ProcessLookupError:
            pass

    signal.signal(signal.SIGTERM, pass_on)
    signal.signal(signal.SIGHUP, pass_on)
    write_atomically(pid_file, f"{child.pid}\n")
    code = child.wait()
    write_atomically(exit_file, f"{code}\n")
    return code if code >= 0 else 128 - code


if __name__ == "__main__":
    sys.exit(main(sys.argv))
