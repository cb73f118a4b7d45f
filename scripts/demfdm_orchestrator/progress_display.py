"""Progress of a run from the FDM side's progress events (JSON lines on its stdout):
    {"event": "progress", "cycle": 1200, "settlement": 0.0041, "target": 0.03, "stress_total": 51234.0}
    {"event": "done", "cycle": 9000, "settlement": 0.03, "completion": "complete"}
The FDM side drives the run to a target settlement, so the fraction done is settlement / target. On a terminal
one status line is redrawn in place at most 4 times a second; elsewhere (logs, CI) a plain line is printed at
every 10 % of progress or every 10 s. Events without settlement and target give cycles and rate only; a side
that sends no events gets no progress display at all.
"""
import json
import math
import time

REDRAW_INTERVAL_S = 0.25
PLAIN_FRACTION_STEP = 0.1
PLAIN_INTERVAL_S = 10.0
BAR_WIDTH = 20


def format_duration(seconds):
    """'3.2s', '4m05s', '1h02m03s', '2d03h'; '?' when unknown."""
    if seconds is None or not math.isfinite(seconds) or seconds < 0:
        return "?"
    if seconds < 60:
        return f"{seconds:.1f}s"
    s = int(round(seconds))
    if s < 3600:
        return f"{s // 60}m{s % 60:02d}s"
    if s < 86400:
        return f"{s // 3600}h{s % 3600 // 60:02d}m{s % 60:02d}s"
    return f"{s // 86400}d{s % 86400 // 3600:02d}h"


def format_length_mm(metres):
    return f"{metres * 1e3:.3g} mm"


def parse_event(line):
    """The event dict of a progress line, or None for any other line (which is passed through)."""
    text = line.strip()
    if not text.startswith("{"):
        return None
    try:
        value = json.loads(text)
    except ValueError:
        return None
    if isinstance(value, dict) and isinstance(value.get("event"), str):
        return value
    return None


def _number(event, key):
    value = event.get(key)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        return None
    return float(value)


class ProgressDisplay:
    def __init__(self, console, clock=time.monotonic):
        self.console = console
        self.clock = clock
        self.start = clock()
        self.first = None          # (time, cycle, settlement) of the first event
        self.last_draw = None
        self.drawn_steps = 0       # whole PLAIN_FRACTION_STEPs of progress already shown
        self.target = None
        self.done = False
        self.draw_count = 0

    def on_event(self, event):
        kind = event.get("event")
        if kind not in ("progress", "done") or self.done:
            return
        now = self.clock()
        cycle = _number(event, "cycle")
        settlement = _number(event, "settlement")
        target = _number(event, "target")
        if target is not None and target > 0:
            self.target = target
        if self.first is None:
            self.first = (now, cycle, settlement)
        if kind == "done":
            self.done = True
            completion = event.get("completion")
            self._draw(now, cycle, settlement, final=True,
                       completion=completion if isinstance(completion, str) and completion != "complete" else None)
            self.console.end_status()
            return
        fraction = self._fraction(settlement)
        if self.console.interactive:
            due = self.last_draw is None or now - self.last_draw >= REDRAW_INTERVAL_S
        else:
            due = (self.last_draw is None or now - self.last_draw >= PLAIN_INTERVAL_S or
                   (fraction is not None and self._steps(fraction) > self.drawn_steps))
        if due:
            self._draw(now, cycle, settlement, final=False)

    def finish(self):
        """The run is over (with or without a done event): keep the last line on screen."""
        self.console.end_status()

    @staticmethod
    def _steps(fraction):
        # The small allowance keeps 0.3 from counting as 0.29999... when settlement / target rounds down.
        return math.floor(fraction / PLAIN_FRACTION_STEP + 1e-9)

    def _fraction(self, settlement):
        if settlement is None or self.target is None:
            return None
        return min(max(settlement / self.target, 0.0), 1.0)

    def _draw(self, now, cycle, settlement, final, completion=None):
        if cycle is None and settlement is None:
            return
        t0, c0, s0 = self.first
        elapsed = now - self.start
        parts = []
        fraction = self._fraction(settlement)
        if fraction is not None:
            parts.append(f"settlement {format_length_mm(settlement)} of {format_length_mm(self.target)} "
                         f"({100.0 * fraction:.1f} %)")
            if self.console.interactive and not final:
                filled = int(round(fraction * BAR_WIDTH))
                parts[-1] += " [" + "#" * filled + "." * (BAR_WIDTH - filled) + "]"
            self.drawn_steps = max(self.drawn_steps, self._steps(fraction))
        elif settlement is not None:
            parts.append(f"settlement {format_length_mm(settlement)}")
        if cycle is not None:
            parts.append(f"cycle {int(cycle)}")
            if c0 is not None and now > t0 and cycle > c0:
                rate = (cycle - c0) / (now - t0)
                parts.append(f"{rate:.0f} cycles/s" if rate >= 100 else f"{rate:.3g} cycles/s")
        parts.append(f"elapsed {format_duration(elapsed)}")
        if not final and fraction is not None and s0 is not None and now > t0 and settlement > s0:
            rate = (settlement - s0) / (now - t0)
            parts.append(f"ETA {format_duration((self.target - settlement) / rate)}")
        prefix = "demfdm: " if not final else f"demfdm: done ({completion}): " if completion else "demfdm: done: "
        self.console.status(prefix + ", ".join(parts))
        self.last_draw = now
        self.draw_count += 1
