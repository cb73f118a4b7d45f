"""The packings of an ensemble read from their folders onto one settlement axis.

DIR/packings.csv (written by scripts/demfdm ensemble: the rows of each batch's sweep.csv, one per packing run)
names the packings and how each ended; DIR/packings/<name>/results.h5 holds each one's history, and
DIR/untreated/results.h5 the untreated reference (the clay alone, run once per ensemble: the clay does not
depend on the packing). A packing is part of the ensemble when it ended with exit code 0 and completed.

The common axis runs from 0 to the smallest final settlement of the packings in AXIS_POINTS equal steps; every
curve is interpolated onto it on its loading branch (demfdm_plots.loading_branch). n = column / clay and the
improvement factor = treated total / untreated total at the same settlement are formed per packing on the axis
(NaN in the seating part, where the denominator carries no load yet), then averaged.
"""
import os
from dataclasses import dataclass, field

import numpy as np

from demfdm_plots.errors import BadInput
from demfdm_plots.output_files import read_csv_rows
from demfdm_plots.loading_branch import ratio_where_loaded, values_at_settlements
from demfdm_plots.run_results import read_run_results

PACKINGS_TABLE = "packings.csv"
PACKINGS_DIR = "packings"
UNTREATED_DIR = "untreated"
SEED_COLUMN = "dem.seed"
AXIS_POINTS = 301
STRESSES = ("stress_total", "stress_column", "stress_clay")


@dataclass
class PackingRow:
    """One row of DIR/packings.csv."""
    name: str
    seed: int
    exit_code: int
    completion: str
    wall_time: float
    cycles: int

    @property
    def complete(self):
        return self.exit_code == 0 and self.completion == "complete"


@dataclass
class EnsembleCurves:
    """The complete packings' curves on the common axis: each K x P (packings x points)."""
    settlement: np.ndarray
    names: list
    seeds: list
    curves: dict                       # stress_total, stress_column, stress_clay, stress_concentration_ratio,
                                       # and improvement_factor when there is an untreated reference
    untreated_stress_total: np.ndarray = None
    title: str = ""
    rows: list = field(default_factory=list)   # every packing run, complete or not


def _integer(text, default=-1):
    try:
        return int(float(text))
    except (TypeError, ValueError):
        return default


def _float(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return float("nan")


def read_packings_table(out_dir):
    rows = read_csv_rows(os.path.join(out_dir, PACKINGS_TABLE), "an ensemble", "variant")
    return [PackingRow(name=r["variant"], seed=_integer(r.get(SEED_COLUMN)), exit_code=_integer(r.get("exit_code")),
                       completion=r.get("completion", ""), wall_time=_float(r.get("wall_time_s")),
                       cycles=_integer(r.get("cycles"), 0))
            for r in rows]


def common_axis(final_settlements, points=AXIS_POINTS):
    """0 to the smallest final settlement (m), `points` values: every packing reached all of them."""
    end = float(np.min(final_settlements))
    if not end > 0.0:
        raise BadInput(f"a packing ended at settlement {end:g} m: no common settlement axis")
    return np.linspace(0.0, end, points)


def curves_on_axis(histories, axis, untreated=None):
    """{quantity: K x P} from K histories (dicts of /history arrays) on `axis`; `untreated`, the untreated
    reference's history or None. Returns (curves, the untreated total on the axis or None)."""
    curves = {q: np.array([values_at_settlements(h["settlement"], h[q], axis) for h in histories])
              for q in STRESSES}
    curves["stress_concentration_ratio"] = np.array(
        [ratio_where_loaded(axis, column, clay) for column, clay in zip(curves["stress_column"], curves["stress_clay"])])
    reference = None
    if untreated is not None:
        reference = values_at_settlements(untreated["settlement"], untreated["stress_total"], axis)
        curves["improvement_factor"] = np.array([ratio_where_loaded(axis, total, reference)
                                                 for total in curves["stress_total"]])
    return curves, reference


def read_ensemble(out_dir, note):
    """EnsembleCurves of DIR. BadInput when the table is missing or no packing completed."""
    rows = read_packings_table(out_dir)
    histories, names, seeds, title = [], [], [], ""
    for row in rows:
        if not row.complete:
            note(f"packing {row.name}: left out (exit code {row.exit_code}, {row.completion or 'no summary'})")
            continue
        results = read_run_results(os.path.join(out_dir, PACKINGS_DIR, row.name, "results.h5"))
        histories.append(results.history)
        names.append(row.name)
        seeds.append(row.seed)
        title = title or results.title
    if not histories:
        raise BadInput(f"{out_dir}: no packing completed")
    untreated = None
    untreated_path = os.path.join(out_dir, UNTREATED_DIR, "results.h5")
    if os.path.isfile(untreated_path):
        untreated = read_run_results(untreated_path, need_history_columns=("settlement", "stress_total")).history
    else:
        note(f"no untreated reference ({untreated_path}): no improvement factor")
    axis = common_axis([np.nanmax(h["settlement"]) for h in histories])
    curves, reference = curves_on_axis(histories, axis, untreated)
    return EnsembleCurves(settlement=axis, names=names, seeds=seeds, curves=curves,
                          untreated_stress_total=reference, title=title, rows=rows)
