#!/usr/bin/python3
"""The stability map: `scripts/stability_map --quick` on the small coupled cell (about ten runs of a few
seconds, plus each engine alone on a tiny scene) must put no run in a must-never class (failed, silent NaN, crash, hang), must see the detectors stop
at least one run beyond the DEM's critical step (so this fails when the detectors stop working), must find the
baseline stable, and must have the out-of-range and grid-folding values refused naming their keys. The
classifier itself is checked on made-up run folders (signal, timeout, NaN in summary.json, ...).

Environment: DEMFDM_SOURCE_DIR (repository), DEMFDM_BIN_DIR (build/bin), DEMFDM_WORK_DIR (scratch).
"""
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

SOURCE = os.environ["DEMFDM_SOURCE_DIR"]
BIN = os.environ.get("DEMFDM_BIN_DIR", os.path.join(SOURCE, "build", "bin"))
WORK = os.environ.get("DEMFDM_WORK_DIR", os.getcwd())
sys.path.insert(0, os.path.join(SOURCE, "scripts"))

from demfdm_stability import classify, cli, run_case, run_classes, sweep_plan  # noqa: E402


class QuickMap(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.out = os.path.join(WORK, "quick_map")
        shutil.rmtree(cls.out, ignore_errors=True)
        cls.proc = subprocess.run([sys.executable, os.path.join(SOURCE, "scripts", "stability_map"), "--quick",
                                   "--out", cls.out, "--bin-dir", BIN], stdin=subprocess.DEVNULL,
                                  capture_output=True, text=True, timeout=280)
        with open(os.path.join(cls.out, "stability.csv"), newline="", encoding="utf-8") as f:
            cls.rows = list(csv.DictReader(f))

    def test_exit_zero_and_no_run_in_a_must_never_class(self):
        bad = [(r["name"], r["class"], r["detail"], r["diagnostic"]) for r in self.rows
               if r["class"] in run_classes.MUST_NEVER or r["class"] not in run_classes.ALL]
        self.assertEqual(bad, [])
        self.assertEqual(self.proc.returncode, 0, self.proc.stdout + self.proc.stderr)

    def test_baseline_is_stable_with_finite_results(self):
        baseline = [r for r in self.rows if r["baseline"] == "1"]
        self.assertEqual(len(baseline), 1)
        self.assertEqual(baseline[0]["class"], run_classes.STABLE, baseline[0])
        self.assertGreater(float(baseline[0]["stress_total_Pa"]), 0.0)
        for name in ("dem_alone_safety0.8", "fdm_alone_safety0.5"):
            self.assertEqual(next(r for r in self.rows if r["name"] == name)["class"], run_classes.STABLE, name)

    def test_a_run_beyond_critical_is_stopped_by_a_detector(self):
        # The coupled cell (dem.force_timestep = true, so the detectors decide, not the guard) and each engine
        # alone (the DEM biaxial test, the FDM patch in dynamic mode).
        for engine in ("coupled", "dem", "fdm"):
            with self.subTest(engine=engine):
                stopped = [r for r in self.rows if r["engine"] == engine and r["beyond_critical"] == "1"
                           and r["class"] == run_classes.DETECTOR]
                self.assertTrue(stopped, [(r["name"], r["class"]) for r in self.rows if r["engine"] == engine])
        stopped = [r for r in self.rows if r["class"] == run_classes.DETECTOR]
        for r in stopped:
            # The diagnostic names the cycle, the entity and the quantity.
            self.assertRegex(r["diagnostic"], r"^instability at cycle \d+: \w+ ")
            self.assertNotEqual(r["detail"], "other", r["diagnostic"])

    def test_values_outside_the_allowed_ranges_are_refused_naming_the_key(self):
        expect = {"safety_12.0": "coupling.time_step_safety", "velocity_100": "loading.footing_velocity",
                  "distortion_0.5": "clay.grid.distortion", "distortion_0.45": "clay.grid.distortion",
                  "dem_alone_safety1.5_guard": "dem.safety_factor"}
        by_name = {r["name"]: r for r in self.rows}
        for name, key in expect.items():
            with self.subTest(name=name):
                self.assertEqual(by_name[name]["class"], run_classes.REFUSED)
                self.assertEqual(by_name[name]["exit_code"], "2")
                self.assertIn(f"'{key}'", by_name[name]["diagnostic"])
        # Beyond critical without dem.force_timestep the DEM side's guard refuses the step.
        self.assertEqual(by_name["safety_4.0_guard"]["detail"], "time-step guard")

    def test_distorted_grid_within_range_runs(self):
        row = next(r for r in self.rows if r["name"] == "distortion_0.2")
        self.assertEqual(row["class"], run_classes.STABLE, row)

    def test_counts_printed_and_picture_written(self):
        self.assertRegex(self.proc.stdout, r"counts: stable \d+, stopped by detector \d+, refused \d+")
        self.assertTrue(os.path.getsize(os.path.join(self.out, "stability.png")) > 10000)


class Classifier(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(dir=WORK)

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def write(self, name, text):
        with open(os.path.join(self.dir, name), "w", encoding="utf-8") as f:
            f.write(text)

    def run_json(self, dem, fdm):
        self.write("run.json", json.dumps({"last_result": {"dem_exit": dem, "fdm_exit": fdm}}))

    def test_finite_summary_is_stable_and_nan_is_silent_nan(self):
        self.run_json(0, 0)
        self.write("summary.json", '{"stress_total_Pa": 1.0, "cycles": 5, "completion": "complete"}')
        self.assertEqual(classify.classify(self.dir, 0, False, "")[0], run_classes.STABLE)
        self.write("summary.json", '{"stress_total_Pa": NaN, "cycles": 5}')
        cls, detail, _ = classify.classify(self.dir, 0, False, "")
        self.assertEqual(cls, run_classes.SILENT_NAN)
        self.assertIn("stress_total_Pa", detail)
        self.write("summary.json", '{"profile": [1.0, Infinity]}')
        self.assertEqual(classify.classify(self.dir, 0, False, "")[0], run_classes.SILENT_NAN)
        os.remove(os.path.join(self.dir, "summary.json"))
        self.assertEqual(classify.classify(self.dir, 0, False, "")[0], run_classes.SILENT_NAN)

    def test_detector_diagnostic_and_its_kind(self):
        self.run_json(3, 1)
        self.write("fdm.log", "error: instability at cycle 74974: zone 120 area -1.04e-10 m^2 <= 0 (inverted)\n")
        cls, kind, diagnostic = classify.classify(self.dir, 3, False, "")
        self.assertEqual((cls, kind), (run_classes.DETECTOR, "inverted zone"))
        self.assertTrue(diagnostic.startswith("instability at cycle 74974: zone 120"))
        for text, expected in (("ball 7 overlap ratio 0.2 > 0.1", "overlap"),
                               ("node 3 velocity nan is not finite", "non-finite"),
                               ("assembly kinetic + strain energy (J) 5 > 4 grew", "energy growth"),
                               ("node 9 displacement per cycle 0.3 > 0.1", "node speed"),
                               ("ball 309 (omega dt)^2 of its motion 2.16 > 2 (over cycles 29790-29800 its velocity "
                                "reverses from cycle to cycle)", "motion frequency")):
            self.assertEqual(run_classes.detector_kind(text), expected)

    def test_signal_timeout_exit_1_without_diagnostic_and_odd_codes(self):
        self.run_json(-11, 3)
        self.assertEqual(classify.classify(self.dir, 1, False, "")[0], run_classes.CRASH)
        self.assertEqual(classify.classify(self.dir, -9, False, "")[0], run_classes.CRASH)
        self.assertEqual(classify.classify(self.dir, None, True, "")[0], run_classes.HANG)
        self.run_json(1, 3)
        self.write("dem.log", "error: something went wrong\n")
        self.assertEqual(classify.classify(self.dir, 3, False, "")[0], run_classes.FAILED)
        self.assertEqual(classify.classify(self.dir, 7, False, "")[0], run_classes.CRASH)
        self.assertEqual(classify.classify(self.dir, 2, False, "scenario error: key 'x' = 1 is out of range")[0],
                         run_classes.REFUSED)
        for c in (run_classes.FAILED, run_classes.SILENT_NAN, run_classes.CRASH, run_classes.HANG):
            self.assertIn(c, run_classes.MUST_NEVER)


    def test_stress_means_over_the_second_half_of_the_settlement(self):
        # Stresses linear in the settlement s (0.005 ... 1.995 mm every 0.01 mm): the second half, s > 0.9975 mm,
        # is 1.005 ... 1.995 mm, whose mean is the value at 1.5 mm.
        import h5py
        import numpy as np
        sys.path.insert(0, os.path.join(SOURCE, "scripts", "demfdm_stability"))
        import stress_mean
        path = os.path.join(self.dir, "results.h5")
        s = (np.arange(200) + 0.5) * 1e-5
        with h5py.File(path, "w") as f:
            f["history/settlement"] = s
            f["history/stress_total"] = 4e7 * s
            f["history/stress_column"] = 1e8 * s + 1.0
        means = stress_mean.second_half_means(path)
        self.assertAlmostEqual(means["stress_total_mean_Pa"], 4e7 * 1.5e-3, delta=1e-6)
        self.assertAlmostEqual(means["stress_column_mean_Pa"], 1e8 * 1.5e-3 + 1.0, delta=1e-6)
        self.assertEqual(stress_mean.main([os.path.join(self.dir, "missing.h5")]), 2)


class Runner(unittest.TestCase):
    """run_case.run on stand-in servers that hang, crash, print NaN or report an instability: the map's own
    timeout, signal and output checks, which the real servers (rightly) never exercise."""

    def setUp(self):
        self.bin = tempfile.mkdtemp(dir=WORK)
        self.out = tempfile.mkdtemp(dir=WORK)

    def tearDown(self):
        shutil.rmtree(self.bin, ignore_errors=True)
        shutil.rmtree(self.out, ignore_errors=True)

    def run_with(self, script, timeout_s=30.0):
        path = os.path.join(self.bin, "dem_server")
        with open(path, "w", encoding="utf-8") as f:
            f.write("#!/bin/sh\n" + script + "\n")
        os.chmod(path, 0o755)
        setup = run_case.Setup({}, "", SOURCE, self.bin, timeout_s, None, cli.knob_values)
        case = next(c for c in sweep_plan.quick_plan() if c.engine == "dem")
        return run_case.run(case, setup, self.out)

    def test_a_run_past_the_timeout_is_a_hang_and_is_ended(self):
        start = time.monotonic()
        r = self.run_with("sleep 120", timeout_s=1.0)
        self.assertEqual(r.run_class, run_classes.HANG)
        self.assertLess(time.monotonic() - start, 30.0)

    def test_a_signal_is_a_crash(self):
        self.assertEqual(self.run_with("kill -SEGV $$").run_class, run_classes.CRASH)

    def test_nan_printed_by_a_run_that_exits_0_is_a_silent_nan(self):
        r = self.run_with('echo "biaxial: 118 balls, peak friction angle nan deg"')
        self.assertEqual((r.run_class, r.exit_code), (run_classes.SILENT_NAN, 0))

    def test_an_instability_diagnostic_is_a_detector_stop(self):
        r = self.run_with('echo "error: instability at cycle 3: ball 24 overlap ratio 1.2 > 0.1" >&2; exit 1')
        self.assertEqual((r.run_class, r.detail), (run_classes.DETECTOR, "overlap"))
        self.assertEqual(r.dem_exit, 1)


if __name__ == "__main__":
    unittest.main()
