#!/usr/bin/python3
"""Tests of scripts/demfdm (the orchestrator) against the mock sides and against fake_server.py.

Run by CTest with the paths of the build tree:
  orchestrator_test.py --demfdm SCRIPT --mock-dem EXE --mock-fdm EXE --scratch DIR [unittest names...]
"""
import argparse
import json
import os
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import time
import tomllib
import unittest

import tomli_w

HERE = os.path.dirname(os.path.abspath(__file__))
FAKE = os.path.join(HERE, "fake_server.py")
TINY = os.path.join(HERE, "tiny_scenario.toml")
CONFIG = argparse.Namespace()
SKIPPED_EXIT_CODE = 77  # the ctest entries' SKIP_RETURN_CODE


def load_package():
    """The orchestrator's own modules, for the unit tests of its pure parts."""
    sys.path.insert(0, os.path.dirname(os.path.abspath(CONFIG.demfdm)))
    import demfdm_orchestrator.progress_display as progress_display
    import demfdm_orchestrator.scenario_file as scenario_file
    import demfdm_orchestrator.toml_inline as toml_inline
    from demfdm_orchestrator.errors import OrchestratorError
    return toml_inline, scenario_file, progress_display, OrchestratorError


def scenarios_dir():
    """The repository's scenarios/ (beside scripts/, where --demfdm is)."""
    return os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(CONFIG.demfdm))), "scenarios")


def leaves(document, path=()):
    """{key path: value} of every value that is not a table (arrays, arrays of tables included)."""
    out = {}
    for key, value in document.items():
        if isinstance(value, dict):
            out.update(leaves(value, path + (key,)))
        else:
            out[path + (key,)] = value
    return out


class ScratchTestCase(unittest.TestCase):
    def setUp(self):
        os.makedirs(CONFIG.scratch, exist_ok=True)
        self.tmp = tempfile.mkdtemp(prefix=f"{self.id().rsplit('.', 1)[-1]}-", dir=CONFIG.scratch)
        self.out = os.path.join(self.tmp, "run")

    def tearDown(self):
        if not self._outcome.result.errors and not self._outcome.result.failures:
            shutil.rmtree(self.tmp, ignore_errors=True)

    def demfdm(self, *args, timeout=60, env=None):
        return subprocess.run([CONFIG.demfdm, *args], capture_output=True, text=True, timeout=timeout,
                              stdin=subprocess.DEVNULL, env=None if env is None else {**os.environ, **env})

    def start(self, *args):
        return subprocess.Popen([CONFIG.demfdm, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                stdin=subprocess.DEVNULL)

    def wait_for_pid(self, key, deadline_s=10.0):
        path = os.path.join(self.out, "pids.json")
        end = time.monotonic() + deadline_s
        while time.monotonic() < end:
            try:
                with open(path, encoding="utf-8") as f:
                    pid = json.load(f).get(key)
                if pid:
                    return pid
            except (OSError, ValueError):
                pass
            time.sleep(0.05)
        self.fail(f"no {key} pid in {path} within {deadline_s} s")

    def wait_for_file(self, name, deadline_s=10.0):
        path = os.path.join(self.out, name)
        end = time.monotonic() + deadline_s
        while not os.path.exists(path):
            if time.monotonic() > end:
                self.fail(f"no {path} within {deadline_s} s")
            time.sleep(0.05)

    def fake_bin_dir(self):
        """A directory with dem_server and fdm_server that are fake_server.py."""
        bin_dir = os.path.join(self.tmp, "bin")
        if os.path.isdir(bin_dir):
            return bin_dir
        os.makedirs(bin_dir)
        for name in ("dem_server", "fdm_server"):
            os.symlink(FAKE, os.path.join(bin_dir, name))
        return bin_dir

    def write_scenario(self, text):
        path = os.path.join(self.tmp, "scenario_under_test.toml")
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        return path


class ScenarioTomlTest(unittest.TestCase):
    """The scenario files the orchestrator writes (tomli_w) read back to the values it meant, and a [quick]
    table or a sweep variant changes exactly its keys."""

    def setUp(self):
        self.toml_inline, self.scenario_file, _, self.OrchestratorError = load_package()

    def round_trip(self, document):
        text = tomli_w.dumps(document)
        self.assertEqual(tomllib.loads(text), document, text)

    def test_scalars_and_strings(self):
        self.round_trip({"i": -7, "big": 2**62, "b": True, "f": False, "x": 0.1, "tiny": 5e-324, "huge": 1.5e300,
                         "neg_zero": -0.0, "inf": float("inf"), "ninf": float("-inf"),
                         "s": 'quote " backslash \\ tab \t newline \n bell \x07 del \x7f unicode \u00e9\u4e2d',
                         "empty": "", "key with space": 1, "dotted.key": 2, "": 3, "é": 4})

    def test_doubles_are_exact(self):
        values = [0.1 * k for k in range(50)] + [1.0 / 3.0, 2.0 / 7.0, 1e-5, 6.02214076e23]
        text = tomli_w.dumps({"v": values})
        self.assertEqual([v.hex() for v in tomllib.loads(text)["v"]], [v.hex() for v in values])
        self.assertEqual(tomllib.loads(f"v = {self.toml_inline.inline_value(values)}")["v"], values)

    def test_nesting(self):
        self.round_trip({"title": "t",
                         "a": {"b": {"c": 1, "d": [1, 2]}, "e": {}},
                         "arrays": {"nested": [[1, 2], [3.5], []], "strings": ["x", "y"],
                                    "inline": [[{"p": 1}, {"q": [2]}]]},
                         "layers": [{"name": "clay", "props": {"k": 1.0}, "sub": [{"z": 1}, {"z": 2}]},
                                    {"name": "sand"}],
                         "empty_array": []})

    def test_datetimes(self):
        doc = tomllib.loads("d = 1979-05-27\nt = 07:32:00\ndt = 1979-05-27T07:32:00Z\nl = 1979-05-27T07:32:00\n")
        self.round_trip(doc)

    def test_inline_value_is_one_line_that_reads_back(self):
        doc = tomllib.loads("d = 1979-05-27T07:32:00Z")
        for value in (0.2, -0.0, 1e-300, float("inf"), 7, True, "a \"b\" \\ \t\n\u00e9", doc["d"], [], [1, [2.5, "x"]],
                      {"column_length": 0.2, "odd key": {"z": [1, 2]}}, [{"p": 1}, {"q": "r"}]):
            text = self.toml_inline.inline_value(value)
            self.assertNotIn("\n", text)
            self.assertEqual(tomllib.loads(f"v = {text}")["v"], value, text)
        self.assertEqual(self.toml_inline.inline_value("L200"), '"L200"')  # sweep variant names strip the quotes

    def test_shipped_quick_scenarios_change_exactly_their_quick_keys(self):
        folder = scenarios_dir()
        checked = 0
        for name in sorted(os.listdir(folder)):
            path = os.path.join(folder, name)
            with open(path, "rb") as f:
                scenario = tomllib.load(f)
            if not isinstance(scenario.get(self.scenario_file.QUICK_TABLE), dict):
                continue  # no [quick] table (a sweep file's `quick = true` is not one)
            expected = leaves({k: v for k, v in scenario.items() if k != self.scenario_file.QUICK_TABLE})
            overrides = dict(self.scenario_file.quick_overrides(scenario, path))
            self.assertTrue(overrides, name)
            for key, value in overrides.items():
                self.assertIn(key, expected, name)
                expected[key] = value
            text, _ = self.scenario_file.run_scenario_text(path, scenario, quick=True)
            self.assertEqual(leaves(tomllib.loads(text)), expected, name)
            checked += 1
        self.assertGreaterEqual(checked, 1, f"no scenario with a [quick] table in {folder}")

    def test_shipped_sweep_variants_change_exactly_their_keys(self):
        sys.path.insert(0, os.path.dirname(os.path.abspath(CONFIG.demfdm)))
        from demfdm_orchestrator import sweep
        folder = scenarios_dir()
        sweeps = sorted(n for n in os.listdir(folder) if n.startswith("sweep_") and n.endswith(".toml"))
        self.assertTrue(sweeps, f"no sweep file in {folder}")
        for name in sweeps:
            path = os.path.join(folder, name)
            base, quick, _, variants = sweep.read_sweep(path)
            sweep.make_variant_texts(path, base, quick, variants)
            with open(base, "rb") as f:
                scenario = tomllib.load(f)
            start = leaves({k: v for k, v in scenario.items() if k != self.scenario_file.QUICK_TABLE})
            if quick:
                start.update(self.scenario_file.quick_overrides(scenario, base))
            for variant in variants:
                expected = dict(start)
                for key, value in variant.overrides:
                    self.assertIn(key, expected, f"{name}: {variant.name}")
                    expected[key] = value
                self.assertEqual(leaves(tomllib.loads(variant.text)), expected, f"{name}: {variant.name}")

    def test_quick_overrides_apply_and_drop_the_quick_table(self):
        with open(TINY, "rb") as f:
            scenario = tomllib.load(f)
        text, note = self.scenario_file.run_scenario_text(TINY, scenario, quick=True)
        effective = tomllib.loads(text)
        self.assertNotIn("quick", effective)
        self.assertEqual(effective["dem"]["column"]["particle_count"], 300)
        self.assertEqual(effective["fdm"]["loading"]["target_settlement"], 0.005)
        # Everything else is untouched.
        expected = {k: v for k, v in scenario.items() if k != "quick"}
        expected["dem"]["column"]["particle_count"] = 300
        expected["fdm"]["loading"]["target_settlement"] = 0.005
        self.assertEqual(effective, expected)
        self.assertIn("dem.column.particle_count = 300", note)

    def test_nested_quick_table_names_the_same_keys(self):
        scenario = tomllib.loads("[a.b]\nc = 1\nd = 2\n[quick.a.b]\nc = 5\n")
        self.assertEqual(self.scenario_file.apply_overrides(
            scenario, self.scenario_file.quick_overrides(scenario, "s.toml"), "s.toml"), {"a": {"b": {"c": 5, "d": 2}}})

    def test_unknown_and_table_keys_are_named(self):
        scenario = tomllib.loads('[a.b]\nc = 1\n[quick]\n"a.b.x" = 1\n"nope.c" = 2\n"a.b" = 3\n"a.b.c.d" = 4\n')
        with self.assertRaises(self.OrchestratorError) as caught:
            self.scenario_file.run_scenario_text("s.toml", scenario, quick=True)
        message = str(caught.exception)
        self.assertEqual(caught.exception.code, 2)
        self.assertTrue(message.startswith("scenario error: s.toml:"), message)
        for key in ("'a.b.x'", "'nope.c'", "'a.b'", "'a.b.c.d'"):
            self.assertIn(key, message)

    def test_without_quick_the_scenario_is_copied(self):
        with open(TINY, "rb") as f:
            scenario = tomllib.load(f)
        self.assertEqual(self.scenario_file.run_scenario_text(TINY, scenario, quick=False), (None, None))


class RecordingConsole:
    def __init__(self, interactive):
        self.interactive = interactive
        self.lines = []

    def status(self, text):
        self.lines.append(text)

    def end_status(self):
        pass


class FakeSide:
    """A side for the supervisor: exits with `code` once poll() has been asked `alive_polls` times (a process that
    ends between two of the supervisor's polls in one tick), or when signalled."""

    def __init__(self, name, label, code, alive_polls):
        self.name, self.label, self.code, self.alive_polls = name, label, code, alive_polls
        self.polls = 0
        self.failed_at = None
        self.killed_by_us = False
        self.note = None
        self.pid = 1

    def poll(self):
        self.polls += 1
        return None if self.polls <= self.alive_polls else self.code

    def send_signal(self, signum):
        self.code = -int(signum)
        self.alive_polls = 0


class SupervisorTest(unittest.TestCase):
    """The supervisor's tick, in process, with fake sides and a fake clock."""

    def test_a_side_ending_within_a_tick_is_not_a_crash(self):
        # Measured on CI: the FDM side's set-up failed at once; its exit landed between the tick's failure scan
        # (failed_at left None) and root_cause's poll, and `now - cause.failed_at` raised a TypeError.
        sys.path.insert(0, os.path.dirname(os.path.abspath(CONFIG.demfdm)))
        import demfdm_orchestrator.supervisor as supervisor
        dem = FakeSide("dem_server", "dem", 0, alive_polls=10 ** 9)
        fdm = FakeSide("fdm_server", "fdm", 1, alive_polls=1)  # None to the failure scan, 1 from then on
        now = [0.0]

        def clock():
            now[0] += 0.5
            return now[0]

        class Stops:
            count = 0

        notes = []
        console = argparse.Namespace(note=notes.append)
        interrupted = supervisor.supervise(dem, fdm, 1.0, Stops(), console, clock=clock)
        self.assertFalse(interrupted)
        self.assertIsNotNone(fdm.failed_at)
        self.assertTrue(dem.killed_by_us)  # ended as the root cause's peer after the grace, not after its io-timeout
        self.assertTrue(any("failed first" in n for n in notes), notes)
        self.assertIs(supervisor.root_cause((dem, fdm), lambda side: None), fdm)


class ProgressDisplayTest(unittest.TestCase):
    def setUp(self):
        _, _, self.progress, _ = load_package()
        self.now = 0.0

    def display(self, interactive):
        console = RecordingConsole(interactive)
        return self.progress.ProgressDisplay(console, clock=lambda: self.now), console

    def event(self, cycle, settlement, target=0.03, kind="progress"):
        return {"event": kind, "cycle": cycle, "settlement": settlement, "target": target}

    def test_terminal_redraws_at_most_four_times_a_second(self):
        display, console = self.display(interactive=True)
        for k in range(1000):  # 1000 events over 2 s
            self.now = k * 0.002
            display.on_event(self.event(k, 0.03 * k / 1000))
        self.assertLessEqual(len(console.lines), 2 * 4 + 1)
        self.assertGreaterEqual(len(console.lines), 2 * 4 - 1)

    def test_plain_output_every_tenth_or_ten_seconds(self):
        display, console = self.display(interactive=False)
        # 0 .. 50 % in 1 s: a line at the start and at each 10 %, however many events.
        for k in range(501):
            self.now = k * 0.002
            display.on_event(self.event(k, 0.03 * k / 1000))
        self.assertEqual(len(console.lines), 6, console.lines)
        # Then no progress for 35 s, an event every second: a line every 10 s.
        for k in range(1, 36):
            self.now = 1.0 + k
            display.on_event(self.event(500 + k, 0.015))
        self.assertEqual(len(console.lines), 6 + 3, console.lines)

    def test_fraction_rate_and_eta(self):
        display, console = self.display(interactive=False)
        display.on_event(self.event(0, 0.0))
        self.now = 10.0
        display.on_event(self.event(1000, 0.01))
        line = console.lines[-1]
        # 1/3 of 30 mm after 10 s at 100 cycles/s: 20 s to go.
        self.assertIn("settlement 10 mm of 30 mm (33.3 %)", line)
        self.assertIn("100 cycles/s", line)
        self.assertIn("ETA 20.0s", line)

    def test_done_event_and_events_without_target(self):
        display, console = self.display(interactive=False)
        display.on_event({"event": "progress", "cycle": 10})
        self.now = 2.0
        display.on_event({"event": "progress", "cycle": 30})
        self.now = 10.0
        display.on_event({"event": "progress", "cycle": 50})
        self.assertEqual(len(console.lines), 2)
        self.assertNotIn("settlement", console.lines[-1])
        self.assertIn("cycle 50, 4 cycles/s", console.lines[-1])
        self.now = 20.0
        display.on_event({"event": "progress", "cycle": 55})
        self.assertIn("cycle 55, 2.25 cycles/s", console.lines[-1])
        display.on_event({"event": "done", "cycle": 60, "settlement": 0.03})
        self.assertTrue(console.lines[-1].startswith("demfdm: done: "), console.lines[-1])
        display.on_event(self.event(70, 0.03))
        self.assertEqual(len(console.lines), 4)

    def test_done_names_an_unusual_completion(self):
        display, console = self.display(interactive=False)
        display.on_event({"event": "done", "cycle": 60, "settlement": 0.01, "completion": "interrupted"})
        self.assertTrue(console.lines[-1].startswith("demfdm: done (interrupted): settlement 10 mm"),
                        console.lines[-1])

    def test_only_event_lines_are_events(self):
        parse = self.progress.parse_event
        self.assertEqual(parse('{"event": "progress", "cycle": 1}'), {"event": "progress", "cycle": 1})
        for line in ("mock_fdm: 300 cycles", "{not json", '{"cycle": 1}', "[1, 2]", '{"event": 5}', ""):
            self.assertIsNone(parse(line), line)

    def test_bad_numbers_are_ignored(self):
        display, console = self.display(interactive=False)
        display.on_event({"event": "progress", "cycle": "many", "settlement": None, "target": True})
        display.on_event({"event": "other"})
        self.assertEqual(console.lines, [])


class MockRunTest(ScratchTestCase):
    """Whole runs of the two mocks, which speak the real protocol."""

    def check_run(self, transport, out=None):
        out = out or self.out
        done = self.demfdm("run", TINY, "--quick", "--out", out, "--transport", transport, "--io-timeout", "10",
                           "--dem-cmd", CONFIG.mock_dem, "--fdm-cmd", CONFIG.mock_fdm, "--no-plots")
        self.assertEqual(done.returncode, 0, done.stderr)
        mode = stat.S_IMODE(os.stat(os.path.join(out, "session.token")).st_mode)
        self.assertEqual(mode, 0o600)
        with open(os.path.join(out, "session.token"), encoding="utf-8") as f:
            token = f.read().strip()
        self.assertRegex(token, r"^[0-9a-f]{32}$")
        with open(os.path.join(out, "scenario.toml"), "rb") as f:
            self.assertEqual(tomllib.load(f)["dem"]["column"]["particle_count"], 300)
        for log in ("dem.log", "fdm.log"):
            self.assertTrue(os.path.isfile(os.path.join(out, log)), log)
        with open(os.path.join(out, "fdm.log"), encoding="utf-8") as f:
            self.assertIn("mock_fdm: 300 cycles", f.read())
        self.assertIn("[fdm] mock_fdm: 300 cycles", done.stdout)
        self.assertIn("exit 0 (ok); FDM side (mock_fdm): exit 0 (ok) -> exit 0", done.stderr)
        with open(os.path.join(out, "run.json"), encoding="utf-8") as f:
            self.assertEqual(json.load(f)["last_result"], {"exit_code": 0, "dem_exit": 0, "fdm_exit": 0,
                                                           "interrupted": False, "resumed": False})
        self.assertFalse(os.path.exists(os.path.join(out, "demfdm.sock")))
        return done

    def test_tcp(self):
        self.check_run("tcp")

    def test_unix(self):
        self.check_run("unix")

    def test_unix_long_directory_uses_a_short_socket_path(self):
        out = os.path.join(self.tmp, "d" * 120)
        self.check_run("unix", out)

    def test_mpi(self):
        self.check_run("mpi")
        self.assertTrue(os.path.isfile(os.path.join(self.out, "mpirun.log")))


class PeerLossTest(ScratchTestCase):
    """A side that dies mid-run: the other notices (exit 3) or is ended by the orchestrator 2 s later; the run's
    exit code is the dead side's (a signal counts as 1), which is named as the first failure."""

    IO_TIMEOUT = 3.0

    def kill_side_mid_run(self, victim, transport="tcp"):
        run = self.start("run", TINY, "--out", self.out, "--transport", transport, "--io-timeout",
                         f"{self.IO_TIMEOUT:g}", "--dem-cmd", CONFIG.mock_dem,
                         "--fdm-cmd", f"{CONFIG.mock_fdm} --cycles 100000000", "--no-plots")
        try:
            pid = self.wait_for_pid(victim)
            time.sleep(1.0)
            self.assertIsNone(run.poll(), "the run ended before the side was killed")
            os.kill(pid, signal.SIGKILL)
            killed_at = time.monotonic()
            _, stderr = run.communicate(timeout=self.IO_TIMEOUT + 15)
            elapsed = time.monotonic() - killed_at
        finally:
            if run.poll() is None:
                run.kill()
        self.assertEqual(run.returncode, 1, stderr)
        survivor = "FDM side (mock_fdm)" if victim == "dem" else "DEM side (mock_dem)"
        self.assertTrue(f"{survivor}: exit 3 (protocol or peer error)" in stderr or "stopped by demfdm" in stderr,
                        stderr)
        self.assertIn(f"first failure: the {victim.upper()} side (mock_{victim}), killed by SIGKILL", stderr)
        self.assertLess(elapsed, self.IO_TIMEOUT + 10.0)
        with open(os.path.join(self.out, "run.json"), encoding="utf-8") as f:
            result = json.load(f)["last_result"]
        self.assertEqual((result["exit_code"], result[f"{victim}_exit"]), (1, -signal.SIGKILL))

    def test_dem_killed_fdm_exits_3(self):
        self.kill_side_mid_run("dem")

    def test_fdm_killed_dem_exits_3(self):
        self.kill_side_mid_run("fdm")

    def test_dem_killed_over_mpi(self):
        self.kill_side_mid_run("dem", "mpi")


class HungPeerTest(ScratchTestCase):
    def test_side_outliving_its_failed_peer_is_stopped_at_once(self):
        # It would wait for its peer forever (--ignore-lost-peer): the orchestrator ends it 2 s after the peer
        # failed, not after io-timeout + 10 s.
        io_timeout = 0.5
        run = self.start("run", TINY, "--out", self.out, "--io-timeout", f"{io_timeout:g}",
                         "--dem-cmd", f"{FAKE} --role dem",
                         "--fdm-cmd", f"{FAKE} --role fdm --cycles 100000 --ignore-lost-peer", "--no-plots")
        try:
            pid = self.wait_for_pid("dem")
            time.sleep(0.5)
            os.kill(pid, signal.SIGKILL)
            killed_at = time.monotonic()
            _, stderr = run.communicate(timeout=io_timeout + 25)
            elapsed = time.monotonic() - killed_at
        finally:
            if run.poll() is None:
                run.kill()
        self.assertEqual(run.returncode, 1, stderr)
        self.assertIn("the DEM side failed first (killed by SIGKILL)", stderr)
        self.assertIn("stopped by demfdm", stderr)
        self.assertGreater(elapsed, 2.0)
        self.assertLess(elapsed, 2.0 + 8.0)


class InterruptTest(ScratchTestCase):
    def test_sigint_ends_the_session_through_the_fdm_side(self):
        run = self.start("run", TINY, "--out", self.out, "--io-timeout", "5", "--dem-cmd", f"{FAKE} --role dem",
                         "--fdm-cmd", f"{FAKE} --role fdm --cycles 100000", "--no-plots")
        try:
            self.wait_for_file("fake_fdm.ready")
            time.sleep(0.5)
            run.send_signal(signal.SIGINT)
            stdout, stderr = run.communicate(timeout=15)
        finally:
            if run.poll() is None:
                run.kill()
        self.assertEqual(run.returncode, 0, stderr)
        self.assertIn("[fdm] fake fdm: interrupted after cycle", stdout)
        self.assertIn("[dem] fake dem: session ended (interrupted)", stderr)
        self.assertIn("interrupted by the user", stderr)
        # SIGINT went to the FDM side only.
        self.assertFalse(os.path.exists(os.path.join(self.out, "fake_dem.sigint")))

    def test_second_sigint_terminates_both(self):
        run = self.start("run", TINY, "--out", self.out, "--io-timeout", "30", "--dem-cmd", f"{FAKE} --role dem",
                         "--fdm-cmd", f"{FAKE} --role fdm --cycles 100000 --ignore-lost-peer", "--no-plots")
        try:
            dem = self.wait_for_pid("dem")
            self.wait_for_file("fake_fdm.ready")
            time.sleep(0.5)
            # An FDM side that ignores the first request: kill the DEM side so the FDM side hangs.
            os.kill(dem, signal.SIGKILL)
            time.sleep(1.0)
            run.send_signal(signal.SIGINT)
            time.sleep(0.5)
            run.send_signal(signal.SIGINT)
            _, stderr = run.communicate(timeout=10)
        finally:
            if run.poll() is None:
                run.kill()
        self.assertEqual(run.returncode, 1, stderr)
        self.assertIn("interrupted again: terminating", stderr)


def process_ended(pid):
    """True when pid is gone or a zombie (dead, not yet reaped by whoever adopted it)."""
    try:
        with open(f"/proc/{pid}/stat", encoding="utf-8") as f:
            return f.read().rsplit(")", 1)[1].split()[0] in ("Z", "X")
    except OSError:
        return True


class OrphanTest(ScratchTestCase):
    def test_sides_end_when_the_orchestrator_is_killed(self):
        run = self.start("run", TINY, "--out", self.out, "--io-timeout", "30", "--dem-cmd", CONFIG.mock_dem,
                         "--fdm-cmd", f"{CONFIG.mock_fdm} --cycles 100000000", "--no-plots")
        try:
            pids = [self.wait_for_pid("dem"), self.wait_for_pid("fdm")]
            time.sleep(0.5)
            self.assertFalse(any(process_ended(p) for p in pids))
            run.kill()
            run.communicate(timeout=10)
            end = time.monotonic() + 5.0
            while time.monotonic() < end and not all(process_ended(p) for p in pids):
                time.sleep(0.05)
            self.assertTrue(all(process_ended(p) for p in pids), "a side outlived the killed orchestrator")
        finally:
            if run.poll() is None:
                run.kill()


class PlotStepTest(ScratchTestCase):
    """After a successful run scripts/plot_results DIR runs; its failure is reported and changes nothing."""

    def setUp(self):
        super().setUp()
        sys.path.insert(0, os.path.dirname(os.path.abspath(CONFIG.demfdm)))
        from demfdm_orchestrator import cli
        from demfdm_orchestrator.console import Console
        self.cli = cli
        self.repo = os.path.join(self.tmp, "repo")
        os.makedirs(os.path.join(self.repo, "scripts"))
        os.makedirs(self.out)
        self.messages = []
        sink = open(os.devnull, "w", encoding="utf-8")
        self.addCleanup(sink.close)
        self.console = Console(out=sink, err=sink, interactive=False)
        self.console.note = self.messages.append

    def plot_script(self, body):
        path = os.path.join(self.repo, "scripts", "plot_results")
        with open(path, "w", encoding="utf-8") as f:
            f.write("#!/usr/bin/python3\nimport sys, os\n" + body)
        os.chmod(path, 0o755)

    def test_plot_script_gets_the_output_directory(self):
        self.plot_script("open(os.path.join(sys.argv[1], 'plotted'), 'w').close()\n")
        self.cli._plot(self.repo, self.out, self.console)
        self.assertTrue(os.path.exists(os.path.join(self.out, "plotted")))
        self.assertFalse(any("failed" in m for m in self.messages), self.messages)

    def test_plot_failure_is_reported(self):
        self.plot_script("sys.exit(4)\n")
        self.cli._plot(self.repo, self.out, self.console)
        self.assertTrue(any("plotting failed with exit code 4" in m for m in self.messages), self.messages)

    def test_no_plot_script_no_step(self):
        self.cli._plot(self.repo, self.out, self.console)
        self.assertEqual(self.messages, [])


class BadInputTest(ScratchTestCase):
    def check_usage_error(self, args, *expected):
        done = self.demfdm(*args)
        self.assertEqual(done.returncode, 2, done.stderr)
        for text in expected:
            self.assertIn(text, done.stderr)
        self.assertFalse(os.path.exists(self.out), "nothing may be created for a bad invocation")
        return done

    def mocks(self):
        return ["--dem-cmd", CONFIG.mock_dem, "--fdm-cmd", CONFIG.mock_fdm, "--out", self.out]

    def test_missing_scenario(self):
        missing = os.path.join(self.tmp, "nope.toml")
        self.check_usage_error(["run", missing, *self.mocks()], f"scenario error: {missing}: no such file")

    def test_toml_syntax_error_names_file_line_and_column(self):
        bad = self.write_scenario("[dem]\nparticle_count = 3\nfriction = = 0.5\n")
        self.check_usage_error(["run", bad, *self.mocks()], f"scenario error: {bad}: invalid TOML", "line 3",
                               "column")

    def test_unknown_quick_key(self):
        bad = self.write_scenario('[dem.column]\nparticle_count = 3\n[quick]\n"dem.column.particle_cuont" = 1\n')
        self.check_usage_error(["run", bad, "--quick", *self.mocks()], bad, "'dem.column.particle_cuont'")
        self.check_usage_error(["validate", bad, "--quick", "--dem-cmd", CONFIG.mock_dem, "--fdm-cmd",
                                CONFIG.mock_fdm], "'dem.column.particle_cuont'")

    def test_unknown_transport(self):
        self.check_usage_error(["run", TINY, "--transport", "carrier-pigeon", *self.mocks()],
                               "invalid choice: 'carrier-pigeon'")

    def test_other_usage_errors(self):
        self.check_usage_error(["run", TINY, "--io-timeout", "0", *self.mocks()], "--io-timeout")
        self.check_usage_error(["run", TINY, "--dem-cmd", os.path.join(self.tmp, "no_such_program"),
                                "--fdm-cmd", CONFIG.mock_fdm, "--out", self.out], "no such executable file")
        self.check_usage_error(["run", TINY, "--bin-dir", self.tmp, "--out", self.out], "dem_server: not built")
        self.check_usage_error(["run", TINY, "--dem-cmd", CONFIG.mock_dem], "--out")
        self.check_usage_error([], "usage: demfdm")
        self.check_usage_error(["resume", self.tmp], "has no scenario.toml and no session.token")
        self.check_usage_error(["resume", os.path.join(self.tmp, "absent")], "no such directory")

    def test_help_documents_everything(self):
        done = self.demfdm("--help")
        self.assertEqual(done.returncode, 0)
        for text in ("run [SCENARIO.toml] --out DIR", "resume DIR", "validate SCENARIO.toml", "session.token",
                     "exit codes", "--dem-cmd", "Ctrl-C"):
            self.assertIn(text, done.stdout)
        for sub in ("run", "resume", "validate"):
            self.assertEqual(self.demfdm(sub, "--help").returncode, 0)


class ServerValidationTest(ScratchTestCase):
    """Our own servers (here fake_server.py linked as dem_server and fdm_server) validate before the launch."""

    def test_valid_scenario_runs_with_our_own_servers(self):
        bin_dir = self.fake_bin_dir()
        done = self.demfdm("run", TINY, "--out", self.out, "--bin-dir", bin_dir, "--no-plots")
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("[fdm] fake fdm: complete after cycle 20", done.stdout)
        self.assertEqual(self.demfdm("validate", TINY, "--bin-dir", bin_dir, "--quick").returncode, 0)

    def test_a_continuum_column_scene_is_refused_naming_column_model(self):
        # column.model = "continuum" puts the column in the FDM grid (`fdm_server run`): nothing to couple.
        bin_dir = self.fake_bin_dir()
        scene = self.write_scenario(open(TINY, encoding="utf-8").read() + '\n[column]\nmodel = "continuum"\n')
        for args in (["run", scene, "--out", self.out], ["validate", scene]):
            done = self.demfdm(*args, "--bin-dir", bin_dir)
            self.assertEqual(done.returncode, 2, done.stderr)
            self.assertIn(f"scenario error: {scene}: key 'column.model' = \"continuum\"", done.stderr)
            self.assertIn("fdm_server run", done.stderr)
            self.assertFalse(os.path.exists(self.out))

    def test_invalid_scenario_stops_before_launch_with_the_servers_message(self):
        bin_dir = self.fake_bin_dir()
        bad = self.write_scenario('[fake]\ninvalid = ["fdm"]\n')
        for args in (["run", bad, "--out", self.out], ["validate", bad]):
            done = self.demfdm(*args, "--bin-dir", bin_dir)
            self.assertEqual(done.returncode, 2, done.stderr)
            self.assertIn(f"scenario error: {bad}: key 'fake.invalid'", done.stderr)
            self.assertIn("rejects the fdm side", done.stderr)
            self.assertFalse(os.path.exists(self.out))
        # A swapped FDM side is not asked.
        done = self.demfdm("validate", bad, "--bin-dir", bin_dir, "--fdm-cmd", CONFIG.mock_fdm)
        self.assertEqual(done.returncode, 0, done.stderr)

    def test_server_without_validate_is_noted_and_run(self):
        bin_dir = self.fake_bin_dir()
        old = self.write_scenario("[fake]\nno_validate = true\n")
        done = self.demfdm("run", old, "--out", self.out, "--bin-dir", bin_dir, "--no-plots")
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("dem_server cannot validate scenarios", done.stderr)


class TableOwnershipTest(ScratchTestCase):
    """Every table of a scenario has one owner: a side (`SERVER validate --print-owned-tables`), the
    orchestrator (title, [quick], ...) or the shared list (empty today: the FDM side owns [cell], [loading] and
    [coupling], which it alone reads)."""

    def check_refused(self, scenario, needles, env=None, also_run=False):
        bin_dir = self.fake_bin_dir()
        scene = self.write_scenario(scenario)
        runs = [["run", scene, "--out", self.out, "--no-plots"]] if also_run else []
        for args in [["validate", scene]] + runs:
            done = self.demfdm(*args, "--bin-dir", bin_dir, env=env)
            self.assertEqual(done.returncode, 2, done.stderr)
            self.assertIn(f"scenario error: {scene}: table ", done.stderr)
            for needle in needles:
                self.assertIn(needle, done.stderr)
            self.assertFalse(os.path.exists(self.out))

    def test_owned_tables_pass(self):
        bin_dir = self.fake_bin_dir()
        scene = self.write_scenario('title = "t"\n[dem]\na = 1\n[fdm.grid]\nb = 2\n'
                                    '[quick]\n"dem.a" = 2\n')
        done = self.demfdm("validate", scene, "--bin-dir", bin_dir, "--quick")
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertNotIn("ownership", done.stderr)

    def test_table_nobody_owns_stops_before_launch(self):
        self.check_refused("[dem]\na = 1\n[colum]\nb = 2\n", ["table 'colum' is owned by no side",
                                                             "dem_server owns dem", "fdm_server owns fdm, fake"],
                           also_run=True)
        # A top-level key outside every table too (a typo of the orchestrator's title).
        self.check_refused('titel = "x"\n[dem]\na = 1\n', ["table 'titel' is owned by no side"])

    def test_table_two_sides_own_stops_before_launch(self):
        owners = json.dumps({"dem": ["dem", "fdm.grid"], "fdm": ["fdm"]})
        self.check_refused("[fdm.grid]\nzones = 4\n", ["table 'fdm.grid' is owned by both dem_server and fdm_server"],
                           env={"FAKE_OWNED_TABLES": owners})
        # A whole table claimed by both sides: each would refuse the other's keys.
        owners = json.dumps({"dem": ["dem", "cell"], "fdm": ["fdm", "cell"]})
        self.check_refused("[cell]\nheight = 1.0\n", ["table 'cell' is owned by both dem_server and fdm_server"],
                           env={"FAKE_OWNED_TABLES": owners})

    def test_part_of_a_table_owned_leaves_the_rest_unowned(self):
        owners = json.dumps({"dem": ["dem.column"], "fdm": ["fdm"]})
        self.check_refused("[dem.column]\nn = 4\n[dem.ball]\nkn = 1.0\n", ["table 'dem.ball' is owned by no side"],
                           env={"FAKE_OWNED_TABLES": owners})

    def test_servers_that_do_not_declare_tables_are_noted(self):
        bin_dir = self.fake_bin_dir()
        scene = self.write_scenario("[nobody]\na = 1\n")
        done = self.demfdm("validate", scene, "--bin-dir", bin_dir, env={"FAKE_OWNED_TABLES": "old"})
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("dem_server does not declare its tables", done.stderr)
        # A swapped side declares nothing: the check is left out.
        done = self.demfdm("validate", scene, "--bin-dir", bin_dir, "--fdm-cmd", CONFIG.mock_fdm)
        self.assertEqual(done.returncode, 0, done.stderr)


class ProgressRunTest(ScratchTestCase):
    def test_progress_events_drive_the_display_and_other_lines_pass_through(self):
        done = self.demfdm("run", TINY, "--out", self.out, "--dem-cmd", f"{FAKE} --role dem",
                           "--fdm-cmd", f"{FAKE} --role fdm --cycles 100 --progress 5 --cycle-time 0.002",
                           "--no-plots")
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertNotIn('"event"', done.stdout)
        self.assertIn("[fdm] fake fdm: complete after cycle 100", done.stdout)
        plain = [line for line in done.stderr.splitlines() if line.startswith("demfdm: settlement")]
        # Not a TTY: one line at the first event and one per 10 % (the run is far shorter than 10 s).
        self.assertEqual(len(plain), 11, done.stderr)
        self.assertIn("demfdm: done: settlement 5 mm of 5 mm (100.0 %), cycle 100", done.stderr)
        with open(os.path.join(self.out, "fdm.log"), encoding="utf-8") as f:
            log = f.read()
        self.assertNotIn('"event"', log)
        self.assertIn("fake fdm: complete", log)


class TerminalProgressTest(ScratchTestCase):
    """The progress line on a terminal: needs a pseudo-terminal, which some containers and CI runners lack
    (then skipped, and ctest reports it skipped with the reason)."""

    def test_terminal_gets_one_line_redrawn_in_place(self):
        import pty
        try:
            primary, secondary = pty.openpty()
        except OSError as e:
            self.skipTest(f"no pseudo-terminal on this machine: {e}")
        started = time.monotonic()
        run = subprocess.Popen([CONFIG.demfdm, "run", TINY, "--out", self.out, "--dem-cmd", f"{FAKE} --role dem",
                                "--fdm-cmd", f"{FAKE} --role fdm --cycles 300 --progress 1 --cycle-time 0.005",
                                "--no-plots"], stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=secondary)
        os.close(secondary)
        chunks = []
        while True:
            try:
                data = os.read(primary, 65536)
            except OSError:  # EIO: the terminal's other end is closed
                break
            if not data:
                break
            chunks.append(data)
        os.close(primary)
        self.assertEqual(run.wait(timeout=30), 0)
        elapsed = time.monotonic() - started
        text = b"".join(chunks).decode("utf-8", errors="replace")
        redraws = text.count("\r\x1b[K")
        # 300 progress events in about 1.5 s: at most 4 redraws a second (plus the final one and the clearing
        # around the two echoed lines), and at least one.
        self.assertGreater(redraws, 1, text)
        self.assertLessEqual(redraws, 4 * elapsed + 4, text)
        self.assertRegex(text, r"\(\d+\.\d %\) \[(?=[#.]{20}\])#+\.*\], cycle \d+")
        self.assertIn("demfdm: done: settlement 5 mm of 5 mm (100.0 %)", text)


class ResumeTest(ScratchTestCase):
    def test_resume_relaunches_the_pair_with_resume(self):
        bin_dir = self.fake_bin_dir()
        first = self.demfdm("run", TINY, "--quick", "--out", self.out, "--bin-dir", bin_dir,
                            "--transport", "unix", "--io-timeout", "7", "--no-plots")
        self.assertEqual(first.returncode, 0, first.stderr)
        token_path = os.path.join(self.out, "session.token")
        with open(token_path, encoding="utf-8") as f:
            token = f.read()
        with open(os.path.join(self.out, "scenario.toml"), encoding="utf-8") as f:
            scene = f.read()
        # The fake sides write no checkpoints: a pair that passes the orchestrator's checks (resume_check.py).
        with open(os.path.join(self.out, "checkpoint.toml"), "w", encoding="utf-8") as f:
            f.write('cycle = 10\nfdm = "fdm_checkpoint.bin"\ndem = "dem_checkpoint.bin"\n')
        load_package()  # the orchestrator's modules on the path
        from demfdm_orchestrator import resume_check
        for name, (offset, magic) in (("fdm_checkpoint.bin", resume_check.FDM_MAGIC),
                                      ("dem_checkpoint.bin", resume_check.DEM_MAGIC)):
            with open(os.path.join(self.out, name), "wb") as f:
                f.write(bytes(offset) + magic)
        again = self.demfdm("resume", self.out, "--no-plots")
        self.assertEqual(again.returncode, 0, again.stderr)
        with open(token_path, encoding="utf-8") as f:
            self.assertEqual(f.read(), token)
        with open(os.path.join(self.out, "scenario.toml"), encoding="utf-8") as f:
            self.assertEqual(f.read(), scene)
        for role, address_option in (("dem", "--listen"), ("fdm", "--connect")):
            with open(os.path.join(self.out, f"fake_{role}.argv.json"), encoding="utf-8") as f:
                argv = json.load(f)
            self.assertEqual(argv[-1], "--resume")
            self.assertTrue(argv[argv.index(address_option) + 1].startswith("unix://"), argv)
            self.assertEqual(argv[argv.index("--io-timeout") + 1], "7")
            self.assertEqual(argv[argv.index("--scene") + 1], os.path.join(self.out, "scenario.toml"))
            self.assertEqual(argv[argv.index("--token-file") + 1], token_path)
            with open(os.path.join(self.out, f"{role}.log"), encoding="utf-8") as f:
                self.assertIn("--- demfdm resume ---", f.read())


class RealServerTest(ScratchTestCase):
    """The contract with our own servers: fdm_server's progress lines and Ctrl-C handling (against
    continuum_column, an elastic continuum playing the DEM side), and both servers' validate subcommand."""

    def setUp(self):
        super().setUp()
        if not (CONFIG.bin_dir and CONFIG.continuum_column and CONFIG.source_dir):
            self.skipTest("needs --bin-dir, --continuum-column and --source-dir")

    def scenario(self, name, changes):
        """scenarios/NAME with dotted keys changed; a key that is gone from the scenario fails the test."""
        with open(os.path.join(CONFIG.source_dir, "scenarios", name), "rb") as f:
            document = tomllib.load(f)
        for dotted, value in changes.items():
            *parents, leaf = dotted.split(".")
            table = document
            for part in parents:
                table = table[part]
            self.assertIn(leaf, table, f"scenarios/{name} has no key {dotted}")
            table[leaf] = value
        return self.write_scenario(tomli_w.dumps(document))

    def test_fdm_server_progress_and_interrupt(self):
        # Held for ten million cycles after the target: only Ctrl-C ends this run in time.
        scene = self.scenario("elastic_unit_cell_coupled.toml", {"loading.hold_cycles": 10_000_000})
        run = subprocess.Popen([CONFIG.demfdm, "run", scene, "--out", self.out, "--bin-dir", CONFIG.bin_dir,
                                "--dem-cmd", CONFIG.continuum_column, "--io-timeout", "10", "--no-plots"],
                               stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        lines = []
        try:
            # Wait for the progress line of the target (the hold starts there): by then fdm_server has its stop
            # handler installed, however slowly a loaded machine got it there.
            for line in run.stderr:
                lines.append(line)
                if line.startswith("demfdm: settlement") and "(100.0 %)" in line:
                    break
            time.sleep(0.5)
            run.send_signal(signal.SIGINT)
            lines += run.stderr.readlines()
            run.wait(timeout=30)
        finally:
            if run.poll() is None:
                run.kill()
                run.wait()
        stderr = "".join(lines)
        self.assertEqual(run.returncode, 0, stderr)
        self.assertIn("demfdm: done (interrupted): settlement 0.4 mm of 0.4 mm (100.0 %)", stderr)
        self.assertIn("DEM side (continuum_column): exit 0 (ok); FDM side (fdm_server): exit 0 (ok) -> exit 0",
                      stderr)
        self.assertIn("interrupted by the user", stderr)

    def test_servers_reject_bad_scenarios_before_launch(self):
        cases = (("elastic_unit_cell_coupled.toml", {"clay.elastic.young": -1.0}, "clay.elastic.young", "fdm"),
                 ("stone_column_unit_cell.toml", {"dem.ball.kn": -1.0}, "dem.ball.kn", "dem"))
        for name, changes, key, side in cases:
            scene = self.scenario(name, changes)
            swap = ["--fdm-cmd", CONFIG.mock_fdm] if side == "dem" else ["--dem-cmd", CONFIG.mock_dem]
            for args in (["validate", scene], ["run", scene, "--out", self.out, "--no-plots"]):
                done = self.demfdm(*args, "--bin-dir", CONFIG.bin_dir, *swap)
                self.assertEqual(done.returncode, 2, done.stderr)
                self.assertIn(f"scenario error: {scene}: key '{key}' = -1", done.stderr)
                self.assertFalse(os.path.exists(self.out))

    def owned_tables(self, server):
        done = subprocess.run([os.path.join(CONFIG.bin_dir, server), "validate", "--print-owned-tables"],
                              capture_output=True, text=True, timeout=60, stdin=subprocess.DEVNULL)
        return done.returncode, done.stdout.split()

    def test_fdm_server_owns_the_tables_it_checks_and_no_shared_one(self):
        sys.path.insert(0, os.path.dirname(os.path.abspath(CONFIG.demfdm)))
        import demfdm_orchestrator.server_validation as server_validation
        code, owned = self.owned_tables("fdm_server")
        self.assertEqual(code, 0)
        for table in ("clay", "cell", "column", "loading", "coupling"):
            self.assertIn(table, owned)
        for name in owned:
            self.assertNotIn(name.split(".")[0], server_validation.SHARED_TABLES + server_validation.ORCHESTRATOR_TABLES)
        # An unknown key in an owned table is refused by fdm_server itself: a typo in [loading] is named too.
        for table, refused in (("clay", True), ("loading", True), ("coupling", True)):
            scene = self.scenario("stone_column_unit_cell.toml", {})
            with open(scene, "a", encoding="utf-8") as f:
                f.write(f"\n[{table}.probe]\nunknown_probe_key = 1\n")
            done = subprocess.run([os.path.join(CONFIG.bin_dir, "fdm_server"), "validate", scene],
                                  capture_output=True, text=True, timeout=60, stdin=subprocess.DEVNULL)
            self.assertEqual(done.returncode, 2 if refused else 0, done.stderr)

    def test_every_table_of_the_shipped_scenarios_has_one_owner(self):
        if self.owned_tables("dem_server")[0] != 0:
            self.skipTest("this dem_server does not declare its tables (validate --print-owned-tables)")
        for name in ("stone_column_unit_cell.toml", "stone_column_floating.toml", "stone_column_end_bearing.toml"):
            done = self.demfdm("validate", os.path.join(CONFIG.source_dir, "scenarios", name), "--bin-dir",
                               CONFIG.bin_dir)
            self.assertEqual(done.returncode, 0, done.stderr)
        scene = self.scenario("stone_column_unit_cell.toml", {})
        with open(scene, "a", encoding="utf-8") as f:
            f.write("\n[colum]\nlayers = 3\n")
        done = self.demfdm("validate", scene, "--bin-dir", CONFIG.bin_dir)
        self.assertEqual(done.returncode, 2, done.stderr)
        self.assertIn(f"scenario error: {scene}: table 'colum' is owned by no side", done.stderr)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--demfdm", required=True)
    parser.add_argument("--mock-dem", required=True)
    parser.add_argument("--mock-fdm", required=True)
    parser.add_argument("--scratch", required=True)
    parser.add_argument("--bin-dir", help="where our own dem_server and fdm_server are")
    parser.add_argument("--continuum-column", help="the continuum stand-in for the DEM side")
    parser.add_argument("--source-dir", help="the repository (for its scenarios/)")
    known, rest = parser.parse_known_args()
    vars(CONFIG).update(vars(known))
    program = unittest.main(argv=[sys.argv[0]] + rest, verbosity=2, exit=False)
    result = program.result
    if not result.wasSuccessful():
        sys.exit(1)
    # Every test that ran was skipped (the reason is printed above): ctest's SKIP_RETURN_CODE.
    sys.exit(SKIPPED_EXIT_CODE if result.testsRun > 0 and len(result.skipped) == result.testsRun else 0)


if __name__ == "__main__":
    main()
