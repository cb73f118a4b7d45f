"""Our terminal output, shared by the threads that echo the children's lines and the progress display: one lock,
and a status line (the progress bar) that is cleared before any other line is written and drawn again after,
so log lines never land in the middle of the bar.

A terminal or pipe that goes away (e.g. `demfdm run ... | head`) is ignored: the reader threads must go on
draining the children's pipes, and the logs in DIR still get every line."""
import os
import sys
import threading


class Console:
    def __init__(self, out=None, err=None, interactive=None):
        self.out = out or sys.stdout
        self.err = err or sys.stderr
        self.interactive = self.err.isatty() if interactive is None else interactive
        self._lock = threading.Lock()
        self._status = ""

    def _clear_status(self):
        if self.interactive and self._status:
            self.err.write("\r\x1b[K")

    def _draw_status(self):
        if self.interactive and self._status:
            self.err.write(self._status)
            self.err.flush()

    def _width(self):
        try:
            columns = os.get_terminal_size(self.err.fileno()).columns
        except (OSError, ValueError, AttributeError):
            columns = 0
        return columns if columns > 0 else 120  # 0: a terminal that does not know its size

    def _write(self, stream, text):
        with self._lock:
            try:
                self._clear_status()
                if self.interactive and self._status and stream is not self.err:
                    self.err.flush()
                stream.write(text if text.endswith("\n") else text + "\n")
                stream.flush()
                self._draw_status()
            except (OSError, ValueError):
                pass

    def stderr_line(self, text):
        self._write(self.err, text)

    def stdout_line(self, text):
        self._write(self.out, text)

    def note(self, text):
        self._write(self.err, f"demfdm: {text}")

    def status(self, text):
        """On a terminal: replace the status line in place. Elsewhere: print it as a plain line."""
        with self._lock:
            try:
                if self.interactive:
                    self._clear_status()
                    # A status line that wraps could not be redrawn in place with a carriage return.
                    width = self._width()
                    self._status = text if len(text) < width else text[:max(width - 2, 1)] + "~"
                    self._draw_status()
                else:
                    self.err.write(text + "\n")
                    self.err.flush()
            except (OSError, ValueError):
                pass

    def end_status(self):
        """Leave the last status line on screen (a terminal) and stop redrawing it."""
        with self._lock:
            try:
                if self.interactive and self._status:
                    self.err.write("\n")
                    self.err.flush()
            except (OSError, ValueError):
                pass
            self._status = ""
