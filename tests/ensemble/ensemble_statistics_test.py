#!/usr/bin/python3
"""The statistics of a packing ensemble (scripts/demfdm_ensemble), in process, on synthetic curves whose mean and
band are worked out here by hand.

StudentT          the two-sided 95 % and 99 % quantiles against the printed table (NIST/SEMATECH e-Handbook of
                  Statistical Methods, table 1.3.6.7.2, critical values of Student's t)
MeanAndBand       mean, sample standard deviation (divisor K-1) and half width t s / sqrt(K) of 4 and 3 curves
CommonAxis        curves sampled at different settlements land on one axis (0 to the smallest final
                  settlement): a linear history stays exact; n and the improvement factor are formed per
                  packing, NaN in the seating part
StoppingRule      stop once the half width on n is within the target with min_packings complete, or at
                  max_packings (saying what was reached); the [ensemble] keys out of range are named
EnsembleResults   scripts/ensemble_results' main on a folder of three synthetic packings and an untreated run:
                  summary.json and results.h5 /ensemble hold the hand-computed mean and band

Arguments: --source-dir (repository), --work-dir (scratch), then unittest's.
"""
import argparse
import csv
import json
import math
import os
import shutil
import sys
import unittest

import h5py
import numpy as np

ARGS = None


def modules():
    sys.path.insert(0, os.path.join(ARGS.source_dir, "scripts"))
    from demfdm_ensemble import cli, ensemble_band, packing_curves, stopping_rule, student_t
    return cli, ensemble_band, packing_curves, stopping_rule, student_t


class StudentT(unittest.TestCase):
    # t_{0.975, nu} and t_{0.995, nu}, three decimals, from the printed table.
    TABLE_95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 9: 2.262, 10: 2.228, 19: 2.093, 29: 2.045,
                30: 2.042, 100: 1.984}
    TABLE_99 = {1: 63.657, 3: 5.841, 10: 3.169, 30: 2.750}

    def test_95_percent_quantiles_match_the_table(self):
        student_t = modules()[4]
        for nu, t in self.TABLE_95.items():
            self.assertAlmostEqual(student_t.quantile_two_sided(0.95, nu), t, delta=6e-4, msg=f"nu = {nu}")

    def test_99_percent_quantiles_match_the_table(self):
        student_t = modules()[4]
        for nu, t in self.TABLE_99.items():
            self.assertAlmostEqual(student_t.quantile_two_sided(0.99, nu), t, delta=6e-4, msg=f"nu = {nu}")

    def test_closed_forms_of_one_and_two_degrees_of_freedom(self):
        # nu = 1 (Cauchy): t = tan(pi c / 2); nu = 2: t = 2 c / sqrt(2 (1 - c^2)) (A&S 26.7.4 with one term).
        student_t = modules()[4]
        for c in (0.5, 0.9, 0.95, 0.99):
            self.assertAlmostEqual(student_t.quantile_two_sided(c, 1), math.tan(math.pi * c / 2), delta=1e-7 *
                                   math.tan(math.pi * c / 2))
            self.assertAlmostEqual(student_t.quantile_two_sided(c, 2), c * math.sqrt(2.0 / (1.0 - c * c)), places=9)

    def test_large_degrees_of_freedom_approach_the_normal_quantile(self):
        student_t = modules()[4]
        self.assertAlmostEqual(student_t.quantile_two_sided(0.95, 100000), 1.95996, delta=1e-4)

    def test_probability_is_monotone_and_bounded(self):
        student_t = modules()[4]
        for nu in (1, 2, 3, 8, 25):
            a = [student_t.two_sided_probability(t, nu) for t in np.linspace(0.0, 50.0, 200)]
            self.assertEqual(a[0], 0.0)
            self.assertTrue(all(x <= y + 1e-15 for x, y in zip(a, a[1:])))   # round-off where A is 1
            self.assertLess(a[-1], 1.0 + 1e-12)

    def test_bad_arguments_are_refused(self):
        student_t = modules()[4]
        with self.assertRaises(ValueError):
            student_t.quantile_two_sided(1.0, 3)
        with self.assertRaises(ValueError):
            student_t.two_sided_probability(1.0, 0)


class MeanAndBand(unittest.TestCase):
    def test_four_curves_by_hand(self):
        band_of = modules()[1].mean_and_band
        # At each point the four values are 1, 2, 3, 4 times the point's scale: mean 2.5 scale, s^2 = 5/3 scale^2
        # (squared deviations 2.25 + 0.25 + 0.25 + 2.25 = 5 over K-1 = 3), half width 3.182 s / 2.
        scale = np.array([0.5, 1.0, 4.0])
        samples = np.array([k * scale for k in (1.0, 2.0, 3.0, 4.0)])
        band = band_of(samples)
        s = math.sqrt(5.0 / 3.0) * scale
        np.testing.assert_allclose(band.mean, 2.5 * scale, rtol=1e-12)
        np.testing.assert_allclose(band.std, s, rtol=1e-12)
        np.testing.assert_allclose(band.half_width, 3.182 * s / 2.0, rtol=2e-4)
        np.testing.assert_allclose(band.lower, 2.5 * scale - band.half_width, rtol=1e-12)
        np.testing.assert_allclose(band.upper, 2.5 * scale + band.half_width, rtol=1e-12)
        self.assertEqual(band.samples, 4)
        self.assertAlmostEqual(band.t_quantile, 3.182, delta=6e-4)

    def test_three_curves_and_a_point_without_spread(self):
        band_of = modules()[1].mean_and_band
        # 10, 12, 17: mean 13, deviations -3, -1, 4, s^2 = 26 / 2 = 13; half width 4.303 sqrt(13) / sqrt(3).
        samples = np.array([[10.0, 5.0], [12.0, 5.0], [17.0, 5.0]])
        band = band_of(samples)
        self.assertAlmostEqual(band.mean[0], 13.0, places=12)
        self.assertAlmostEqual(band.half_width[0], 4.303 * math.sqrt(13.0) / math.sqrt(3.0), delta=2e-3)
        self.assertEqual(band.half_width[1], 0.0)   # all packings agree: no band
        self.assertEqual(band.mean[1], 5.0)

    def test_a_missing_value_leaves_its_point_undefined(self):
        band_of = modules()[1].mean_and_band
        band = band_of(np.array([[1.0, np.nan], [2.0, 3.0]]))
        self.assertTrue(np.isfinite(band.mean[0]) and np.isnan(band.mean[1]) and np.isnan(band.half_width[1]))

    def test_one_curve_has_no_band(self):
        band_of = modules()[1].mean_and_band
        with self.assertRaises(ValueError):
            band_of(np.array([[1.0, 2.0]]))


def linear_history(final, rows, total_slope, column_slope, clay_slope, seating_rows=5):
    """A history with `seating_rows` at settlement 0 first, then `rows` up to `final` (m): stresses linear in the
    settlement (Pa per m)."""
    s = np.concatenate([np.zeros(seating_rows), np.linspace(final / rows, final, rows)])
    return {"settlement": s, "stress_total": total_slope * s, "stress_column": column_slope * s,
            "stress_clay": clay_slope * s}


class CommonAxis(unittest.TestCase):
    def test_linear_curves_are_exact_on_the_common_axis(self):
        packing_curves = modules()[2]
        histories = [linear_history(0.030, 77, 8e6, 20e6, 7e6), linear_history(0.0302, 131, 9e6, 30e6, 8e6),
                     linear_history(0.0301, 40, 10e6, 40e6, 9e6)]
        axis = packing_curves.common_axis([h["settlement"][-1] for h in histories], points=31)
        self.assertEqual(axis[0], 0.0)
        self.assertEqual(axis[-1], 0.030)     # the smallest final settlement
        untreated = linear_history(0.0305, 60, 6e6, 0.0, 6e6)
        curves, reference = packing_curves.curves_on_axis(histories, axis, untreated)
        np.testing.assert_allclose(curves["stress_total"], np.outer([8e6, 9e6, 10e6], axis), rtol=1e-12, atol=1e-6)
        np.testing.assert_allclose(reference, 6e6 * axis, rtol=1e-12, atol=1e-6)
        # n = 20/7, 30/8, 40/9 and the improvement factor 8/6, 9/6, 10/6 wherever the denominator carries load.
        loaded = axis > 0.05 * axis[-1]
        np.testing.assert_allclose(curves["stress_concentration_ratio"][:, loaded],
                                   np.repeat([[20 / 7], [30 / 8], [40 / 9]], loaded.sum(), axis=1), rtol=1e-12)
        np.testing.assert_allclose(curves["improvement_factor"][:, loaded],
                                   np.repeat([[8 / 6], [9 / 6], [10 / 6]], loaded.sum(), axis=1), rtol=1e-12)
        self.assertTrue(np.all(np.isnan(curves["stress_concentration_ratio"][:, ~loaded])))
        band = modules()[1].mean_and_band(curves["stress_concentration_ratio"])
        mean_n = (20 / 7 + 30 / 8 + 40 / 9) / 3
        self.assertAlmostEqual(band.mean[-1], mean_n, places=12)

    def test_a_packing_that_never_moved_gives_no_axis(self):
        packing_curves = modules()[2]
        from demfdm_plots.errors import BadInput
        with self.assertRaises(BadInput):
            packing_curves.common_axis([0.03, 0.0])


class StoppingRule(unittest.TestCase):
    def test_stops_when_the_band_is_narrow_enough(self):
        rule = modules()[3]
        v = rule.verdict(3.0, 0.29, complete=4, run=4, min_packings=3, max_packings=32, target_half_width=0.1)
        self.assertTrue(v.stop and v.met)
        self.assertAlmostEqual(v.half_width_ratio, 0.29 / 3.0)

    def test_goes_on_while_the_band_is_too_wide(self):
        rule = modules()[3]
        v = rule.verdict(3.0, 0.31, complete=4, run=4, min_packings=3, max_packings=32, target_half_width=0.1)
        self.assertFalse(v.stop or v.met)

    def test_goes_on_below_the_minimum_even_when_narrow(self):
        rule = modules()[3]
        v = rule.verdict(3.0, 0.01, complete=2, run=2, min_packings=3, max_packings=32, target_half_width=0.1)
        self.assertFalse(v.stop)

    def test_stops_at_the_maximum_and_says_what_it_reached(self):
        rule = modules()[3]
        v = rule.verdict(2.0, 0.5, complete=7, run=8, min_packings=3, max_packings=8, target_half_width=0.1)
        self.assertTrue(v.stop)
        self.assertFalse(v.met)
        self.assertIn("maximum of 8 packings reached", v.reason)
        self.assertIn("25.0 %", v.reason)
        self.assertIn("K = 7", v.reason)

    def test_failed_packings_count_against_the_maximum(self):
        rule = modules()[3]
        v = rule.verdict(float("nan"), float("nan"), complete=1, run=3, min_packings=2, max_packings=3,
                         target_half_width=0.1)
        self.assertTrue(v.stop and not v.met)
        self.assertIn("undefined", v.reason)

    def test_settings_out_of_range_are_named(self):
        rule = modules()[3]
        self.assertEqual(rule.settings_problems(3, 32, 0.1), [])
        cases = [((1, 32, 0.1), "ensemble.min_packings = 1"), ((3, 2, 0.1), "ensemble.max_packings = 2"),
                 ((3, 32, 0.0), "ensemble.target_half_width = 0.0"), ((3, 32, 1.5), "ensemble.target_half_width"),
                 ((3.5, 32, 0.1), "ensemble.min_packings = 3.5"), ((3, 32, True), "ensemble.target_half_width"),
                 ((3, 2000, 0.1), "ensemble.max_packings = 2000")]
        for settings, named in cases:
            problems = rule.settings_problems(*settings)
            self.assertEqual(len(problems), 1, (settings, problems))
            self.assertIn(named, problems[0])
            self.assertIn("allowed", problems[0])


def write_history(path, history, title="synthetic cell"):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with h5py.File(path, "w") as f:
        f.attrs["scenario"] = f'title = "{title}"\n'
        g = f.create_group("history")
        n = len(history["settlement"])
        g.create_dataset("cycle", data=np.arange(n, dtype=float))
        g.create_dataset("time", data=np.arange(n, dtype=float) * 1e-6)
        for k, v in history.items():
            g.create_dataset(k, data=v)


class ColumnOnlyEnsemble(unittest.TestCase):
    """A column-only footing covers no clay: the packings' stress_clay is NaN, so there is no n. The rule is then on
    the column's stress: three packings of column slopes 1.00, 1.05, 1.10 x 30 MPa/m (mean 1.05, s 0.05: half width
    4.303 x 0.05 / sqrt(3) = 0.124, 11.8 % of the mean) stop at a target of 0.15 and go on at 0.10."""

    def setUp(self):
        self.out = os.path.join(ARGS.work_dir, "ensemble_column_only")
        shutil.rmtree(self.out, ignore_errors=True)
        os.makedirs(self.out)
        with open(os.path.join(self.out, "packings.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["variant", "dem.seed", "final_settlement_m", "cycles", "wall_time_s", "exit_code", "completion"])
            for seed, factor in ((1, 1.00), (2, 1.05), (3, 1.10)):
                w.writerow([f"seed-{seed}", seed, 0.01, 100, 1.5, 0, "complete"])
                h = linear_history(0.01, 50, 30e6 * factor, 30e6 * factor, 0.0)
                h["stress_clay"] = np.full_like(h["settlement"], np.nan)
                write_history(os.path.join(self.out, "packings", f"seed-{seed}", "results.h5"), h)

    def verdict(self, target):
        cli = modules()[0]
        self.assertEqual(cli.main([self.out, "--min-packings", "3", "--max-packings", "10", "--target-half-width",
                                   str(target)]), 0)
        with open(os.path.join(self.out, "summary.json")) as f:
            return json.load(f)

    def test_the_rule_is_on_the_columns_stress(self):
        summary = self.verdict(0.15)
        rule = summary["stopping_rule"]
        self.assertEqual(rule["quantity"], "stress_column")
        self.assertAlmostEqual(rule["half_width_ratio"], 4.303 * 0.05 / math.sqrt(3.0) / 1.05, delta=1e-3)
        self.assertTrue(rule["stop"] and rule["met"])
        self.assertFalse(self.verdict(0.10)["stopping_rule"]["stop"])


class EnsembleResults(unittest.TestCase):
    """Three packings with n = 2, 3, 4 throughout (column 2, 3, 4 x the clay), one failed packing that is left
    out, an untreated cell carrying 0.9 of the clay stress of the first packing."""

    def setUp(self):
        self.out = os.path.join(ARGS.work_dir, "ensemble_results")
        shutil.rmtree(self.out, ignore_errors=True)
        rows = [("seed-1", 1, 0, "complete", 2.0, 3.0), ("seed-2", 2, 0, "complete", 3.0, 4.0),
                ("seed-3", 3, 1, "failed", 0.0, 0.0), ("seed-4", 4, 0, "complete", 4.0, 5.0)]
        os.makedirs(self.out)
        with open(os.path.join(self.out, "packings.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["variant", "dem.seed", "final_settlement_m", "cycles", "wall_time_s", "exit_code", "completion"])
            for name, seed, code, completion, n, _ in rows:
                w.writerow([name, seed, 0.01, 100, 1.5, code, completion])
                if code == 0:
                    clay = 5e6
                    write_history(os.path.join(self.out, "packings", name, "results.h5"),
                                  linear_history(0.01 + 1e-4 * seed, 50, clay * 1.1, clay * n, clay))
        write_history(os.path.join(self.out, "untreated", "results.h5"), linear_history(0.011, 40, 4.5e6, 0.0, 4.5e6))

    def run_main(self, *extra):
        cli = modules()[0]
        return cli.main([self.out, "--min-packings", "3", "--max-packings", "4", "--target-half-width", "0.1",
                         "--wall-time", "12.5", *extra])

    def test_summary_and_results_hold_the_hand_computed_band(self):
        self.assertEqual(self.run_main(), 0)
        with open(os.path.join(self.out, "summary.json")) as f:
            summary = json.load(f)
        self.assertEqual(summary["packings"], 3)
        self.assertEqual(summary["packings_run"], 4)
        self.assertAlmostEqual(summary["final_settlement_m"], 0.0101)
        # n = 2, 3, 4: mean 3, s = 1, half width 4.303 / sqrt(3) = 2.484: 83 % of n, above the target, with all
        # four packings run (max 4): stop, not met.
        n = summary["stress_concentration_ratio"]
        self.assertAlmostEqual(n["mean"], 3.0, places=9)
        self.assertAlmostEqual(n["std"], 1.0, places=9)
        self.assertAlmostEqual(n["half_width"], 4.303 / math.sqrt(3.0), delta=1e-3)
        self.assertAlmostEqual(n["lower"], 3.0 - n["half_width"], places=9)
        rule = summary["stopping_rule"]
        self.assertTrue(rule["stop"])
        self.assertFalse(rule["met"])
        self.assertAlmostEqual(rule["half_width_ratio"], n["half_width"] / 3.0, places=9)
        # Total 1.1 x 5 MPa/m x settlement, the same for every packing: no spread; improvement factor 5.5/4.5.
        s_end = 0.0101
        self.assertAlmostEqual(summary["stress_total_Pa"]["mean"], 5.5e6 * s_end, delta=1e-6)
        self.assertEqual(summary["stress_total_Pa"]["half_width"], 0.0)
        self.assertAlmostEqual(summary["improvement_factor"]["mean"], 5.5 / 4.5, places=9)
        self.assertAlmostEqual(summary["untreated_stress_total_Pa"], 4.5e6 * s_end, delta=1e-6)
        self.assertEqual(summary["wall_time_s"], 12.5)
        per = {p["name"]: p for p in summary["per_packing"]}
        self.assertFalse(per["seed-3"]["included"])
        self.assertEqual(per["seed-3"]["exit_code"], 1)
        self.assertAlmostEqual(per["seed-4"]["stress_concentration_ratio"], 4.0, places=9)
        with h5py.File(os.path.join(self.out, "results.h5"), "r") as f:
            g = f["ensemble"]
            self.assertEqual(g.attrs["packings"], 3)
            self.assertEqual([x.decode() if isinstance(x, bytes) else x for x in g["packing_names"][()]],
                             ["seed-1", "seed-2", "seed-4"])
            s = g["settlement"][()]
            self.assertAlmostEqual(s[-1], s_end)
            for name in ("stress_total", "stress_column", "stress_clay", "stress_concentration_ratio",
                         "improvement_factor"):
                q = g[name]
                self.assertEqual(q["per_packing"].shape, (3, len(s)))
                for field in ("mean", "lower", "upper", "half_width", "std"):
                    self.assertEqual(q[field].shape, (len(s),))
            column = g["stress_column"]
            np.testing.assert_allclose(column["mean"][()], 3.0 * 5e6 * s, rtol=1e-12, atol=1e-6)
            np.testing.assert_allclose(column["std"][()], 5e6 * s, rtol=1e-12, atol=1e-6)

    def test_a_narrow_enough_band_stops_with_the_target_met(self):
        self.assertEqual(modules()[0].main([self.out, "--min-packings", "3", "--max-packings", "10",
                                            "--target-half-width", "0.9"]), 0)
        with open(os.path.join(self.out, "summary.json")) as f:
            rule = json.load(f)["stopping_rule"]
        self.assertTrue(rule["stop"] and rule["met"])

    def test_too_wide_below_the_maximum_goes_on(self):
        self.assertEqual(modules()[0].main([self.out, "--min-packings", "3", "--max-packings", "10",
                                            "--target-half-width", "0.5"]), 0)
        with open(os.path.join(self.out, "summary.json")) as f:
            rule = json.load(f)["stopping_rule"]
        self.assertFalse(rule["stop"])

    def test_bad_setting_or_folder_exits_2(self):
        self.assertEqual(modules()[0].main([self.out, "--min-packings", "1", "--max-packings", "4",
                                            "--target-half-width", "0.1"]), 2)
        self.assertEqual(modules()[0].main([os.path.join(self.out, "absent"), "--min-packings", "3",
                                            "--max-packings", "4", "--target-half-width", "0.1"]), 2)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--source-dir", required=True)
    parser.add_argument("--work-dir", required=True)
    ARGS, rest = parser.parse_known_args()
    os.makedirs(ARGS.work_dir, exist_ok=True)
    unittest.main(argv=[sys.argv[0], *rest])
