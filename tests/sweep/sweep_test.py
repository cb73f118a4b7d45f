#!/usr/bin/python3
"""Parameter sweeps over Open MPI: `mpirun -np N scripts/demfdm sweep SWEEP.toml --out DIR` (and the --np form
that starts mpirun itself) on variants of the small coupled cell (tests/coupled/small_cell.toml).

Checked: one row of DIR/sweep.csv per variant, matching each variant's summary.json; every variant's histories
(results.h5 and dem.h5) equal bit for bit those of the same variant run alone with `scripts/demfdm run`, also
for a variant that ran second on its pair; lower clay strength gives a lower footing stress; an invalid
variant is refused with exit 2 naming it and the key before anything runs, by every rank alike; a variant
that goes unstable is recorded with its exit codes and the variant after it on the same pair still finishes.

Environment: DEMFDM_SOURCE_DIR (repository), DEMFDM_BIN_DIR (build/bin), DEMFDM_WORK_DIR (scratch), MPIEXEC.
"""
import csv
import json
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
MPIEXEC = os.environ.get("MPIEXEC") or shutil.which("mpirun")
DEMFDM = [sys.executable, os.path.join(SOURCE, "scripts", "demfdm")]
SCENE = os.path.join(SOURCE, "tests", "coupled", "small_cell.toml")


def write_sweep(name, body):
    path = os.path.join(WORK, f"{name}.toml")
    with open(path, "w", encoding="utf-8") as f:
        f.write(f'base = "{SCENE}"\nio_timeout = 10.0\n' + body)
    return path


def sweep_under_mpirun(name, body, ranks, timeout=240):
    """`mpirun -np RANKS scripts/demfdm sweep SWEEP --out WORK/NAME`: (process, output directory)."""
    out = os.path.join(WORK, name)
    shutil.rmtree(out, ignore_errors=True)
    cmd = [MPIEXEC, "--oversubscribe", "-np", str(ranks), *DEMFDM, "sweep", write_sweep(name, body), "--out", out,
           "--bin-dir", BIN]
    p = subprocess.run(cmd, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=timeout)
    return p, out


def table(out):
    with open(os.path.join(out, "sweep.csv"), newline="") as f:
        return list(csv.DictReader(f))


def history(path, group="/history"):
    with h5py.File(path, "r") as f:
        return {k: f[group][k][()] for k in f[group].keys()}


class SweepMatchesSingleRuns(unittest.TestCase):
    # Three variants on two pairs: pair 0 runs "base" then "L80" (its second session), pair 1 "c10".
    BODY = """
[[variant]]
name = "base"

[[variant]]
name = "c10"
overrides = { "clay.mohr_coulomb.cohesion" = 10.0e3 }

[[variant]]
name = "L80"
overrides = { "cell.column_length" = 0.08 }
"""

    @classmethod
    def setUpClass(cls):
        cls.proc, cls.out = sweep_under_mpirun("sweep3", cls.BODY, ranks=4)

    def test_sweep_succeeds_with_one_row_per_variant(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr[-3000:])
        rows = table(self.out)
        self.assertEqual([r["variant"] for r in rows], ["base", "c10", "L80"])
        self.assertEqual([r["clay.mohr_coulomb.cohesion"] for r in rows], ["", "10000.0", ""])
        self.assertEqual([r["cell.column_length"] for r in rows], ["", "", "0.08"])
        for r in rows:
            self.assertEqual((r["exit_code"], r["fdm_exit"], r["dem_exit"], r["completion"]), ("0", "0", "0", "complete"))
            self.assertGreater(float(r["wall_time_s"]), 0.0)
            for f in ("results.h5", "summary.json", "dem.h5", "fdm.h5", "fdm.log", "dem.log", "scenario.toml"):
                self.assertTrue(os.path.exists(os.path.join(self.out, r["variant"], f)), f"{r['variant']}/{f}")

    def test_table_equals_each_variants_summary(self):
        for r in table(self.out):
            with open(os.path.join(self.out, r["variant"], "summary.json")) as f:
                s = json.load(f)
            self.assertEqual(float(r["final_settlement_m"]), s["final_settlement_m"])
            self.assertEqual(float(r["stress_total_Pa"]), s["stress_total_Pa"])
            self.assertEqual(float(r["stress_column_Pa"]), s["stress_column_Pa"])
            self.assertEqual(float(r["stress_clay_Pa"]), s["stress_clay_Pa"])
            self.assertEqual(float(r["stress_concentration_ratio"]), s["stress_concentration_ratio"])
            self.assertEqual(int(r["cycles"]), s["cycles"])
            self.assertAlmostEqual(s["final_settlement_m"], 0.002, places=12)

    def test_weaker_clay_carries_less(self):
        # Mohr-Coulomb clay yielding under the footing: a lower cohesion, a lower stress at the same settlement.
        rows = {r["variant"]: r for r in table(self.out)}
        self.assertLess(float(rows["c10"]["stress_clay_Pa"]), float(rows["base"]["stress_clay_Pa"]))
        self.assertLess(float(rows["c10"]["stress_total_Pa"]), float(rows["base"]["stress_total_Pa"]))

    def test_each_variant_equals_its_run_alone(self):
        for name in ("L80", "c10"):  # L80: a pair's second session; c10: the other pair
            with self.subTest(variant=name):
                alone = os.path.join(WORK, f"alone_{name}")
                shutil.rmtree(alone, ignore_errors=True)
                cmd = DEMFDM + ["run", os.path.join(self.out, name, "scenario.toml"), "--out", alone, "--no-plots",
                                "--no-untreated", "--bin-dir", BIN, "--io-timeout", "10"]
                p = subprocess.run(cmd, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=240)
                self.assertEqual(p.returncode, 0, p.stderr[-3000:])
                for file in ("results.h5", "dem.h5"):
                    mine = history(os.path.join(self.out, name, file))
                    theirs = history(os.path.join(alone, file))
                    self.assertEqual(sorted(mine), sorted(theirs))
                    self.assertGreater(len(mine["cycle"]), 100)
                    for k in theirs:
                        np.testing.assert_array_equal(mine[k], theirs[k], err_msg=f"{name}/{file}: /history/{k}")

    def test_plot_drawn(self):
        path = os.path.join(self.out, "sweep_load_settlement.png")
        self.assertTrue(os.path.exists(path), self.proc.stderr[-2000:])
        self.assertGreater(os.path.getsize(path), 10000)


class SweepFileForms(unittest.TestCase):
    """The sweep file alone (nothing runs): the grid form, names, and refusals naming the key."""

    @classmethod
    def setUpClass(cls):
        sys.path.insert(0, os.path.join(SOURCE, "scripts"))
        from demfdm_orchestrator import errors, sweep
        cls.sweep, cls.errors = sweep, errors

    def read(self, name, body):
        return self.sweep.read_sweep(write_sweep(name, body))

    def test_grid_gives_every_combination_after_the_listed_variants(self):
        _, quick, io_timeout, variants = self.read("grid", """
quick = false
[[variant]]
name = "first"
overrides = { cell = { column_length = 0.09 } }
[grid]
"cell.column_length" = [0.08, 0.1]
"clay.mohr_coulomb.cohesion" = [10.0e3, 15.0e3, 20.0e3]
""")
        self.assertEqual((quick, io_timeout), (False, 10.0))
        self.assertEqual(len(variants), 1 + 2 * 3)
        self.assertEqual(variants[0].dotted(), {"cell.column_length": 0.09})
        self.assertEqual(variants[1].name, "column_length-0.08_cohesion-10000.0")
        self.assertEqual(variants[-1].dotted(), {"cell.column_length": 0.1, "clay.mohr_coulomb.cohesion": 20.0e3})
        self.assertEqual(len({v.name for v in variants}), len(variants))
        self.assertEqual(self.sweep.override_keys(variants), ["cell.column_length", "clay.mohr_coulomb.cohesion"])

    def test_refusals_name_the_key(self):
        cases = {
            "no_variants": ("", "no variants"),
            "unknown_key": ("repeats = 2\n[[variant]]\nname = 'a'\n", "'repeats'"),
            "bad_name": ("[[variant]]\nname = '../x'\n", "variant[0].name"),
            "twice": ("[[variant]]\nname = 'a'\n[[variant]]\nname = 'a'\n", "'a' is used twice"),
            "empty_axis": ("[grid]\n'cell.column_length' = []\n", "grid key 'cell.column_length'"),
        }
        for name, (body, words) in cases.items():
            with self.subTest(case=name):
                with self.assertRaises(self.errors.OrchestratorError) as caught:
                    self.read(name, body)
                self.assertIn(words, str(caught.exception))
                self.assertEqual(caught.exception.code, 2)


class InvalidVariant(unittest.TestCase):
    def check_refused(self, name, body, words):
        p, out = sweep_under_mpirun(name, body, ranks=4, timeout=120)
        self.assertEqual(p.returncode, 2, p.stderr[-3000:])
        for w in words:
            self.assertIn(w, p.stderr)
        self.assertEqual(p.stderr.count("variant 'bad'"), 1, "rank 0 alone reports it")
        self.assertFalse(os.path.exists(os.path.join(out, "sweep_plan.toml")), "nothing is written or run")
        self.assertFalse(os.path.exists(os.path.join(out, "good")))

    def test_value_out_of_range(self):
        body = """
[[variant]]
name = "good"
[[variant]]
name = "bad"
overrides = { "clay.mohr_coulomb.cohesion" = -5.0 }
"""
        self.check_refused("invalid_value", body, ["variant 'bad'", "cohesion"])

    def test_key_not_in_the_scenario(self):
        body = """
[[variant]]
name = "good"
[[variant]]
name = "bad"
overrides = { "clay.mohr_coulomb.cohesoin" = 1.0e4 }
"""
        self.check_refused("invalid_key", body, ["variant 'bad'", "clay.mohr_coulomb.cohesoin"])


class UnstableVariant(unittest.TestCase):
    def test_unstable_variant_recorded_and_the_next_one_finishes(self):
        # One pair (started by scripts/demfdm itself with --np 2): "unstable" first, then "after" on the same
        # pair, over the next MPI session.
        name = "unstable"
        out = os.path.join(WORK, name)
        shutil.rmtree(out, ignore_errors=True)
        sweep = write_sweep(name, """
[[variant]]
name = "unstable"
overrides = { "loading.footing_velocity" = 9.0 }   # 30 times faster: grains overlap past the limit

[[variant]]
name = "after"
""")
        cmd = DEMFDM + ["sweep", sweep, "--out", out, "--np", "2", "--bin-dir", BIN, "--no-plots"]
        p = subprocess.run(cmd, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=240)
        rows = {r["variant"]: r for r in table(out)}
        self.assertEqual(rows["unstable"]["dem_exit"], "1", p.stderr[-3000:])
        self.assertEqual(rows["unstable"]["fdm_exit"], "3")
        self.assertEqual(rows["unstable"]["exit_code"], "3")  # the worst of the two sides, as `demfdm run` says
        with open(os.path.join(out, "unstable", "dem.log")) as f:
            self.assertIn("overlap ratio", f.read())
        self.assertEqual(rows["after"]["exit_code"], "0")
        self.assertEqual(rows["after"]["completion"], "complete")
        self.assertEqual(p.returncode, 3)


if __name__ == "__main__":
    unittest.main()
