#!/usr/bin/python3
"""scripts/bench_accuracy on a tiny ladder: fdm_lame at zone_scale 0.5 and 1 (Lame's closed form) and
dem_impact_undamped at 10 and 100 steps per contact. Checks that accuracy.csv has one measured row per setting
with its error definition and reference, that the error falls with refinement (the FDM's by more than 2x for
twice the zones, second order; the DEM's by more than 10x for a ten times smaller step, second order), that
the Pareto column is filled and that accuracy.png is a PNG."""
import csv
import os
import shutil
import subprocess
import sys

SOURCE = os.environ["DEMFDM_SOURCE_DIR"]
BIN = os.environ["DEMFDM_BIN_DIR"]
OUT = os.path.abspath("tiny_ladder")


def main():
    shutil.rmtree(OUT, ignore_errors=True)
    p = subprocess.run([sys.executable, os.path.join(SOURCE, "scripts", "bench_accuracy"), "--out", OUT,
                        "--bin-dir", BIN, "--case", "fdm_lame", "--case", "dem_impact_undamped",
                        "--values", "fdm_lame:zone_scale=0.5,1", "--values", "dem_impact_undamped:steps_per_contact=10,100"],
                       stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=100)
    assert p.returncode == 0, p.stderr[-3000:]
    with open(os.path.join(OUT, "accuracy.csv"), newline="") as f:
        rows = sorted(csv.DictReader(f), key=lambda r: (r["case"], -float(r["value"])))
    # DEM rows carry the time step as a fraction of the contact duration (coarse first), FDM the zone scale.
    rows[2:] = sorted(rows[2:], key=lambda r: float(r["value"]))
    got = [(r["case"], float(r["value"])) for r in rows]
    assert got == [("dem_impact_undamped", 0.1), ("dem_impact_undamped", 0.01), ("fdm_lame", 0.5),
                   ("fdm_lame", 1.0)], got
    for r in rows:
        assert r["status"] == "ok", r
        assert r["error_definition"] and r["reference"], r
        assert float(r["wall_time_s"]) > 0 and float(r["error"]) > 0, r
    dem_coarse, dem_fine, fdm_coarse, fdm_fine = (float(r["error"]) for r in rows)
    print(f"DEM impact error {dem_coarse:.3g} -> {dem_fine:.3g}; Lame error {fdm_coarse:.3g} -> {fdm_fine:.3g}")
    assert dem_fine < dem_coarse / 10, (dem_coarse, dem_fine)
    assert fdm_fine < fdm_coarse / 2, (fdm_coarse, fdm_fine)
    # The finest setting of each case has the smallest error, so it is on that case's Pareto front.
    assert rows[1]["pareto"] == "yes" and rows[3]["pareto"] == "yes", rows
    with open(os.path.join(OUT, "accuracy.png"), "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    print("1 passed, 0 failed")


if __name__ == "__main__":
    main()
