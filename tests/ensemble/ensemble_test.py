#!/usr/bin/python3
"""`scripts/demfdm ensemble` end to end on the small coupled cell (tests/coupled/small_cell.toml, seconds a run).

ThreePackings    K = 3 on one pair: a first batch of two packings whose band is too wide for the target, then one
                 more, then the maximum stops it (the stopping rule honoured, and said so). The outputs exist:
                 summary.json with K, the band (finite, lower <= mean <= upper, half width = t s / sqrt(K) of the
                 per-packing values), each packing's values; results.h5 /ensemble whose mean and band are those of
                 its per-packing curves; the untreated reference run once; the three figures. Each packing's
                 curve is that packing's own results.h5 on the common axis, and its seed is the scenario's + i.
TargetReached    a loose target (100 % of n) stops after the first batch: min_packings 3 rounded up to the two
                 pairs, four packings at once.
BadSettings      [ensemble] keys out of range, unknown ones, or --np odd: exit 2 naming the key, nothing written.

Environment: DEMFDM_SOURCE_DIR (repository), DEMFDM_BIN_DIR (build/bin), DEMFDM_WORK_DIR (scratch).
"""
import json
import math
import os
import shutil
import subprocess
import sys
import unittest

import h5py
import numpy as np

SOURCE = os.environ["DEMFDM_SOURCE_DIR"]
BIN = os.environ["DEMFDM_BIN_DIR"]
WORK = os.environ.get("DEMFDM_WORK_DIR", os.getcwd())
DEMFDM = ["/usr/bin/python3", os.path.join(SOURCE, "scripts", "demfdm")]
SCENE = os.path.join(SOURCE, "tests", "coupled", "small_cell.toml")
FIRST_SEED = 7   # small_cell.toml's dem.seed
T_975 = {1: 12.706, 2: 4.303}   # t_(0.975, K-1), the printed table (NIST/SEMATECH e-Handbook 1.3.6.7.2)


def ensemble(name, *options, scene=SCENE, timeout=240):
    out = os.path.join(WORK, name)
    shutil.rmtree(out, ignore_errors=True)
    cmd = [*DEMFDM, "ensemble", scene, "--out", out, "--bin-dir", BIN, "--io-timeout", "10", *options]
    return subprocess.run(cmd, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=timeout), out


def read_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


class ThreePackings(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.proc, cls.out = ensemble("three", "--np", "2", "--min-packings", "2", "--max-packings", "3",
                                     "--target-half-width", "0.001")
        cls.summary = read_json(os.path.join(cls.out, "summary.json")) if cls.proc.returncode == 0 else None

    def setUp(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr[-3000:])

    def test_stopping_rule_ran_two_batches_and_stopped_at_the_maximum(self):
        s = self.summary
        self.assertEqual(s["packings"], 3)
        self.assertEqual(s["packings_run"], 3)
        rule = s["stopping_rule"]
        self.assertEqual((rule["min_packings"], rule["max_packings"], rule["target_half_width"]), (2, 3, 0.001))
        self.assertTrue(rule["stop"])
        self.assertFalse(rule["met"])
        self.assertGreater(rule["half_width_ratio"], 0.001)
        self.assertIn("maximum of 3 packings reached", rule["reason"])
        self.assertIn("maximum of 3 packings reached", self.proc.stderr)
        # Two batches: packings seed-7 and seed-8 first, then seed-9 alone.
        self.assertIn("packings seed-7 to seed-8", self.proc.stderr)
        self.assertIn("packings seed-9 to seed-9", self.proc.stderr)
        self.assertEqual([p["seed"] for p in s["per_packing"]], [FIRST_SEED, FIRST_SEED + 1, FIRST_SEED + 2])

    def test_band_is_finite_and_the_t_interval_of_the_packings(self):
        s = self.summary
        self.assertAlmostEqual(s["t_quantile"], T_975[2], delta=6e-4)
        for key in ("stress_total_Pa", "stress_column_Pa", "stress_clay_Pa", "stress_concentration_ratio",
                    "improvement_factor"):
            band = s[key]
            values = [p[key] for p in s["per_packing"]]
            for field in ("mean", "half_width", "lower", "upper", "std"):
                self.assertTrue(math.isfinite(band[field]), (key, field, band))
            self.assertAlmostEqual(band["mean"], float(np.mean(values)), delta=1e-12 * abs(band["mean"]))
            self.assertAlmostEqual(band["std"], float(np.std(values, ddof=1)), delta=1e-9 * abs(band["mean"]))
            self.assertAlmostEqual(band["half_width"], T_975[2] * band["std"] / math.sqrt(3),
                                   delta=2e-4 * band["half_width"] + 1e-12)
            self.assertLessEqual(band["lower"], band["mean"])
            self.assertLessEqual(band["mean"], band["upper"])
        self.assertAlmostEqual(s["stopping_rule"]["half_width_ratio"],
                               s["stress_concentration_ratio"]["half_width"] / s["stress_concentration_ratio"]["mean"])
        # The column carries more than the clay; the treated cell more than the untreated one.
        self.assertGreater(s["stress_concentration_ratio"]["mean"], 1.0)
        self.assertGreater(s["improvement_factor"]["mean"], 1.0)

    def test_results_h5_holds_mean_band_and_each_packings_own_curve(self):
        sys.path.insert(0, os.path.join(SOURCE, "scripts"))
        from demfdm_plots.run_results import read_run_results, value_at_settlement
        with h5py.File(os.path.join(self.out, "results.h5"), "r") as f:
            g = f["ensemble"]
            s = g["settlement"][()]
            self.assertEqual(s[0], 0.0)
            self.assertAlmostEqual(s[-1], self.summary["final_settlement_m"])
            names = [x.decode() if isinstance(x, bytes) else x for x in g["packing_names"][()]]
            self.assertEqual(names, ["seed-7", "seed-8", "seed-9"])
            for name in ("stress_total", "stress_column", "stress_clay", "stress_concentration_ratio",
                         "improvement_factor"):
                q = g[name]
                per = q["per_packing"][()]
                self.assertEqual(per.shape, (3, len(s)))
                mean = q["mean"][()]
                np.testing.assert_allclose(mean, per.mean(axis=0), rtol=1e-12)
                np.testing.assert_allclose(q["upper"][()] - mean, mean - q["lower"][()], rtol=1e-9, atol=1e-12)
                np.testing.assert_allclose(q["half_width"][()], T_975[2] * per.std(axis=0, ddof=1) / math.sqrt(3),
                                           rtol=2e-4)
            total = g["stress_total"]["per_packing"][()]
            for i, name in enumerate(names):
                run = read_run_results(os.path.join(self.out, "packings", name, "results.h5"))
                for j in (len(s) // 3, len(s) - 1):
                    self.assertAlmostEqual(total[i, j], value_at_settlement(run, "stress_total", s[j]),
                                           delta=1e-9 * abs(total[i, j]))

    def test_each_packing_ran_its_own_seed_and_the_untreated_reference_once(self):
        for i in range(3):
            with open(os.path.join(self.out, "packings", f"seed-{FIRST_SEED + i}", "scenario.toml")) as f:
                self.assertIn(f"seed = {FIRST_SEED + i}\n", f.read())
        self.assertEqual(self.proc.stderr.count("untreated reference: "), 1)
        untreated = read_json(os.path.join(self.out, "untreated", "summary.json"))
        self.assertAlmostEqual(self.summary["untreated_stress_total_Pa"] / untreated["stress_total_Pa"], 1.0,
                               delta=0.05)

    def test_figures_exist(self):
        for name in ("ensemble_load_settlement.png", "ensemble_stress_concentration.png",
                     "ensemble_improvement_factor.png"):
            path = os.path.join(self.out, "plots", name)
            self.assertTrue(os.path.isfile(path), path)
            self.assertGreater(os.path.getsize(path), 10_000)


class TargetReached(unittest.TestCase):
    def test_loose_target_stops_after_the_first_batch(self):
        proc, out = ensemble("loose", "--np", "4", "--min-packings", "3", "--max-packings", "8",
                             "--target-half-width", "1.0", "--no-plots", "--no-untreated")
        self.assertEqual(proc.returncode, 0, proc.stderr[-3000:])
        s = read_json(os.path.join(out, "summary.json"))
        self.assertEqual(s["packings"], 4)
        self.assertEqual(proc.stderr.count("demfdm: packings "), 1, proc.stderr)
        self.assertIn("packings seed-7 to seed-10 on 2 pair(s)", proc.stderr)
        self.assertTrue(s["stopping_rule"]["met"])
        self.assertLessEqual(s["stopping_rule"]["half_width_ratio"], 1.0)
        self.assertNotIn("improvement_factor", s)
        self.assertFalse(os.path.exists(os.path.join(out, "plots")))


class BadSettings(unittest.TestCase):
    def check_refused(self, name, options, *expected, scene=SCENE):
        proc, out = ensemble(name, *options, scene=scene)
        self.assertEqual(proc.returncode, 2, proc.stderr)
        for text in expected:
            self.assertIn(text, proc.stderr)
        self.assertFalse(os.path.exists(out), "nothing may be written for a refused ensemble")

    def scene_with(self, name, table):
        path = os.path.join(WORK, f"{name}.toml")
        with open(SCENE, encoding="utf-8") as f, open(path, "w", encoding="utf-8") as g:
            g.write(f.read() + "\n[ensemble]\n" + table)
        return path

    def test_command_line_values_out_of_range(self):
        self.check_refused("bad_max", ["--max-packings", "1"], "ensemble.max_packings = 1", "allowed",
                           "--max-packings")
        self.check_refused("bad_target", ["--target-half-width", "0"], "ensemble.target_half_width = 0.0")
        self.check_refused("bad_min", ["--min-packings", "1"], "ensemble.min_packings = 1")

    def test_scenario_keys_out_of_range_or_unknown(self):
        self.check_refused("bad_table", [], "ensemble.target_half_width = 1.5", "allowed a number above 0 up to 1",
                           scene=self.scene_with("bad_table", "target_half_width = 1.5\n"))
        self.check_refused("bad_key", [], "unknown key(s) 'packings'",
                           scene=self.scene_with("bad_key", "packings = 4\n"))

    def test_odd_rank_count(self):
        self.check_refused("bad_np", ["--np", "3"], "--np 3", "even")


if __name__ == "__main__":
    unittest.main()
