"""Where the children's output goes. Each side's stderr (and any stdout line that is not a progress event) is
written to DIR/dem.log or DIR/fdm.log and echoed to our terminal prefixed "[dem] " / "[fdm] "; progress events
on the FDM side's stdout go to the progress display. One reader thread per stream, so a side that writes a lot
never blocks on a full pipe."""
import re
import threading

from .progress_display import parse_event


class LogFile:
    """DIR/dem.log or fdm.log. A log that can no longer be written (disk full) is reported once and then skipped:
    the reader threads must go on draining the child's pipes, and the lines still reach our terminal."""

    def __init__(self, path, append, console=None):
        self.path = path
        self._file = open(path, "a" if append else "w", encoding="utf-8", errors="replace")
        self._lock = threading.Lock()
        self._console = console
        self.failed = None  # the OSError that stopped the log

    def line(self, text):
        with self._lock:
            if self.failed is not None:
                return
            try:
                self._file.write(text + "\n")
                self._file.flush()
            except (OSError, ValueError) as e:
                self.failed = e
                if self._console is not None:
                    self._console.note(f"warning: {self.path}: {getattr(e, 'strerror', None) or e}: "
                                       "this log stops here")

    def close(self):
        with self._lock:
            try:
                self._file.close()
            except OSError:
                pass


class SideOutput:
    """Routes the lines of one side: label 'dem' or 'fdm'."""

    def __init__(self, label, log, console, progress=None):
        self.label = label
        self.log = log
        self.console = console
        self.progress = progress
        self.last_error_line = None

    def stderr_line(self, text):
        self.log.line(text)
        if text.startswith("error:") or text.startswith("scenario error:"):
            self.last_error_line = text
        self.console.stderr_line(f"[{self.label}] {text}")

    def stdout_line(self, text):
        if self.progress is not None:
            event = parse_event(text)
            if event is not None:
                self.progress.on_event(event)
                return
        self.log.line(text)
        self.console.stdout_line(f"[{self.label}] {text}")


def _read_lines(stream, handle):
    # Bytes, decoded per line: a child's invalid UTF-8 must not stop the reader (and so block the child).
    with stream:
        for raw in iter(stream.readline, b""):
            handle(raw.decode("utf-8", errors="replace").rstrip("\r\n"))


def start_reader(stream, handle, name):
    thread = threading.Thread(target=_read_lines, args=(stream, handle), name=name, daemon=True)
    thread.start()
    return thread


# mpirun --tag-output prefixes every line of a rank with "[JOB,RANK]<stdout>:" or "<stderr>:".
_TAGGED_LINE = re.compile(r"^\[(\d+),(\d+)\]<(stdout|stderr|stddiag)>:(.*)$")


class MpiOutputDemux:
    """Splits mpirun's tagged output by rank (0 the DEM side, 1 the FDM side); mpirun's own lines go to
    DIR/mpirun.log and are echoed prefixed "[mpirun] "."""

    def __init__(self, by_rank, mpirun_log, console):
        self.by_rank = by_rank
        self.mpirun_log = mpirun_log
        self.console = console

    def line(self, text):
        m = _TAGGED_LINE.match(text)
        side = self.by_rank.get(int(m.group(2))) if m else None
        if side is None:
            self.mpirun_log.line(text)
            self.console.stderr_line(f"[mpirun] {text}")
        elif m.group(3) == "stdout":
            side.stdout_line(m.group(4))
        else:
            side.stderr_line(m.group(4))
