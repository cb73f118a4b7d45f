"""Waiting for both sides of a run, and ending them in order when something goes wrong.

- Ctrl-C or SIGTERM to the orchestrator: SIGINT goes to the FDM side only (it ends the session with
  SHUTDOWN(interrupted), and both sides exit cleanly); after io-timeout + 10 s both get SIGTERM, 5 s later
  SIGKILL. A second Ctrl-C skips the wait and sends SIGTERM at once.
- One side failed (a non-zero exit or a signal): the root cause comes first. The other side is given
  PEER_FAILURE_GRACE_S to end by itself (it usually does: it received the failed side's ERROR frame, or saw the
  connection close) and is then terminated, rather than left waiting out its io-timeout for a peer that is gone;
  the run's exit code is the root cause's (root_cause). Only when the failed side says the other one reported an
  error first ("error: peer reported ...": it is the consequence) does the other get the full wait below.
- One side exited cleanly: the other must notice by itself (its peer closed, or is silent for its io-timeout:
  exit 3); if it is still running io-timeout + 10 s later it is terminated the same way, a failure.
"""
import signal
import time

from .errors import EXIT_MEANINGS, EXIT_RUNTIME_FAILURE

KILL_AFTER_TERM_S = 5.0
POLL_INTERVAL_S = 0.05
# Time a side gets to end by itself after its peer failed (flushing its files; it has the peer's ERROR or a
# closed connection in hand by then).
PEER_FAILURE_GRACE_S = 2.0
PEER_REPORTED_PREFIX = "error: peer reported"


class StopRequests:
    """Counts SIGINT/SIGTERM to the orchestrator while installed."""

    def __init__(self):
        self.count = 0
        self._previous = {}

    def _handler(self, signum, _frame):
        self.count += 1

    def install(self):
        for s in (signal.SIGINT, signal.SIGTERM):
            self._previous[s] = signal.signal(s, self._handler)

    def restore(self):
        for s, h in self._previous.items():
            signal.signal(s, h)
        self._previous.clear()


def exit_code_of(side):
    """A side's code for the run's: its exit code, 1 when a signal ended it, at least 1 when we had to."""
    code = side.poll()
    code = EXIT_RUNTIME_FAILURE if code < 0 else code
    return max(code, EXIT_RUNTIME_FAILURE) if side.killed_by_us else code


def failed(side):
    """True once a side has ended with a non-zero code, by a signal, or by our hand."""
    code = side.poll()
    return code is not None and (code != 0 or side.killed_by_us)


def is_consequence(side, last_error):
    """A failure caused by the other side: stopped by us, or the other side's ERROR frame relayed."""
    line = last_error(side) or ""
    return side.killed_by_us or line.startswith(PEER_REPORTED_PREFIX)


def root_cause(sides, last_error):
    """The side whose failure explains the run's, or None when neither failed. Order of preference: a failure of
    its own over one the other side caused (is_consequence); then an exit 1 or 2 or a signal over an exit 3 (a
    protocol or peer fault is usually what the other side's death looks like from here); then the earlier one
    (side.failed_at, the monotonic time we saw it)."""
    candidates = [s for s in sides if failed(s)]
    if not candidates:
        return None
    return min(candidates, key=lambda s: (is_consequence(s, last_error), s.poll() == 3,
                                          s.failed_at if s.failed_at is not None else float("inf")))


def run_exit_code(sides, last_error):
    """The run's exit code: the root cause's (exit_code_of), 0 when neither side failed."""
    cause = root_cause(sides, last_error)
    return 0 if cause is None else max(exit_code_of(cause), 1)


def describe_exit(side):
    code = side.poll()
    if code < 0:
        try:
            name = signal.Signals(-code).name
        except ValueError:
            name = f"signal {-code}"
        text = f"killed by {name}"
    else:
        text = f"exit {code} ({EXIT_MEANINGS.get(code, 'unexpected exit code')})"
    if side.killed_by_us:
        text += ", stopped by demfdm"
    if side.note:
        text += f"; {side.note}"
    return text


def supervise(dem, fdm, io_timeout, stops, console, extra_process=None, on_tick=None, clock=time.monotonic,
              last_error=lambda side: None):
    """Waits until both sides have exited. `extra_process` (mpirun) is ended after both ranks are done;
    `last_error(side)` is the last `error:` line the side printed so far. Sets side.failed_at on each side that
    fails. Returns True when the user interrupted the run."""
    grace = io_timeout + 10.0
    sides = (dem, fdm)
    first_exit = None
    interrupt_at = None
    term_at = None
    handled_stops = 0
    sigint_pending = False

    def terminate(alive, reason):
        nonlocal term_at, sigint_pending
        sigint_pending = False
        console.note(reason)
        for s in alive:
            s.killed_by_us = True
            s.send_signal(signal.SIGTERM)
        term_at = clock()

    while True:
        if on_tick is not None:
            on_tick()
        now = clock()
        for s in sides:
            if s.failed_at is None and failed(s):
                s.failed_at = now
        alive = [s for s in sides if s.poll() is None]
        if not alive:
            break
        if stops.count > handled_stops:
            repeated = interrupt_at is not None or stops.count - handled_stops > 1
            handled_stops = stops.count
            if interrupt_at is None:
                interrupt_at = now
                sigint_pending = fdm.poll() is None
                if sigint_pending and not repeated:
                    console.note(f"interrupted: asking the FDM side to end the session; waiting up to {grace:g} s "
                                 "(Ctrl-C again to stop both sides at once)")
            if repeated and term_at is None:
                terminate(alive, "interrupted again: terminating " + " and ".join(s.name for s in alive))
        # An MPI rank's pid is known only once it has started: the request waits for it.
        if sigint_pending and fdm.poll() is None and fdm.pid is not None:
            fdm.send_signal(signal.SIGINT)
            sigint_pending = False
        if first_exit is None and len(alive) < len(sides):
            first_exit = now
        cause = root_cause(sides, last_error)
        if term_at is None:
            # failed_at is None for a side that exited between this tick's failure scan and root_cause's poll: it
            # is stamped on the next tick (measured: a TypeError here when the FDM side's set-up failed at once).
            if (cause is not None and cause.poll() is not None and interrupt_at is None
                    and cause.failed_at is not None and now - cause.failed_at > PEER_FAILURE_GRACE_S
                    and not is_consequence(cause, last_error)):
                terminate(alive, f"the {cause.label.upper()} side failed first ({describe_exit(cause)}): ending "
                                 f"{alive[0].name} now rather than after its io-timeout")
            elif first_exit is not None and now - first_exit > grace:
                terminate(alive, f"{alive[0].name} still runs {grace:g} s after its peer exited: terminating it")
            elif interrupt_at is not None and now - interrupt_at > grace:
                terminate(alive, f"still running {grace:g} s after the interrupt: terminating " +
                          " and ".join(s.name for s in alive))
        elif now - term_at > KILL_AFTER_TERM_S:
            for s in alive:
                s.send_signal(signal.SIGKILL)
        time.sleep(POLL_INTERVAL_S)

    if extra_process is not None:
        _end_process(extra_process, KILL_AFTER_TERM_S, clock)
    return interrupt_at is not None


def _end_process(process, wait_s, clock):
    """Gives a process (mpirun, once its ranks are done) wait_s to exit, then SIGTERM, then SIGKILL."""
    for signum in (None, signal.SIGTERM, signal.SIGKILL):
        if signum is not None and process.poll() is None:
            process.send_signal(signum)
        deadline = clock() + wait_s
        while process.poll() is None and clock() < deadline:
            time.sleep(POLL_INTERVAL_S)
        if process.poll() is not None:
            return
