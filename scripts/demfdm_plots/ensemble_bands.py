"""The figures of a packing ensemble (`demfdm ensemble ... --out DIR`), from DIR/results.h5 /ensemble: each mean
curve with its 95 % confidence band (shaded) and every packing's own curve (thin):
  ensemble_load_settlement.png       footing (total), column and clay stresses, the untreated clay
  ensemble_stress_concentration.png  n = column / clay
  ensemble_improvement_factor.png    treated total / untreated total (when there is an untreated reference)"""
from dataclasses import dataclass

import h5py
import matplotlib.pyplot as plt
import numpy as np

from .errors import BadInput, SkippedPlot
from .figure_style import save, set_title
from .output_files import open_hdf5

WIDTH, HEIGHT = 5.0, 3.8
BAND_ALPHA, PACKING_ALPHA = 0.25, 0.35
BAND_LABEL = "95 % band of the mean"


@dataclass
class QuantityBand:
    mean: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    per_packing: np.ndarray   # K x P


@dataclass
class EnsembleResults:
    title: str
    packings: int
    settlement: np.ndarray    # m
    quantities: dict          # name -> QuantityBand
    untreated_stress_total: np.ndarray = None


def read_ensemble_results(path):
    with open_hdf5(path, "an ensemble") as f:
        if "ensemble" not in f:
            raise BadInput(f"{path}: no /ensemble group (not the output of demfdm ensemble?)")
        g = f["ensemble"]
        quantities = {}
        for name, q in g.items():
            if isinstance(q, h5py.Group) and "mean" in q:
                quantities[name] = QuantityBand(*(np.asarray(q[k][()], dtype=float)
                                                  for k in ("mean", "lower", "upper", "per_packing")))
        if "stress_total" not in quantities:
            raise BadInput(f"{path}: /ensemble has no band (fewer than two packings completed)")
        title = g.attrs.get("title", "")
        untreated = np.asarray(g["untreated_stress_total"][()], dtype=float) if "untreated_stress_total" in g else None
        return EnsembleResults(title=title.decode() if isinstance(title, bytes) else str(title),
                               packings=int(g.attrs.get("packings", 0)),
                               settlement=np.asarray(g["settlement"][()], dtype=float), quantities=quantities,
                               untreated_stress_total=untreated)


def _draw(ax, s_mm, band, scale, color, label, packings_label=None, band_label=None):
    for i, curve in enumerate(band.per_packing):
        ax.plot(s_mm, curve * scale, color=color, linewidth=0.5, alpha=PACKING_ALPHA,
                label=packings_label if i == 0 else None)
    ax.fill_between(s_mm, band.lower * scale, band.upper * scale, color=color, alpha=BAND_ALPHA, linewidth=0,
                    label=band_label)
    ax.plot(s_mm, band.mean * scale, color=color, label=label)


def _finish(fig, ax, what, results, ylabel, name, out_dir):
    ax.set_xlabel("settlement of the footing (mm)")
    ax.set_ylabel(ylabel)
    ax.set_xlim(left=0.0)
    ax.grid(True, linewidth=0.3, color="0.85")
    ax.legend(loc="best")
    set_title(fig, f"{what}: mean and 95 % band over {results.packings} packings", results.title, WIDTH)
    return save(fig, out_dir, name)


def plot_ensemble_load_settlement(results, out_dir):
    fig, ax = plt.subplots(figsize=(WIDTH, HEIGHT), constrained_layout=True)
    s_mm = results.settlement * 1e3
    q = results.quantities
    _draw(ax, s_mm, q["stress_total"], 1e-3, "black", "treated: footing (mean)", None, BAND_LABEL)
    _draw(ax, s_mm, q["stress_column"], 1e-3, "tab:red", "treated: on the column", "one packing")
    _draw(ax, s_mm, q["stress_clay"], 1e-3, "tab:blue", "treated: on the clay")
    if results.untreated_stress_total is not None:
        ax.plot(s_mm, results.untreated_stress_total / 1e3, color="0.45", linestyle=":", linewidth=1.8,
                label="untreated clay")
    ax.set_ylim(bottom=min(0.0, ax.get_ylim()[0]))
    return _finish(fig, ax, "Load-settlement response", results, "mean vertical stress under the footing (kPa)",
                   "ensemble_load_settlement.png", out_dir)


def _plot_ratio(results, out_dir, name, what, ylabel, figure):
    band = results.quantities.get(name)
    if band is None or not np.any(np.isfinite(band.mean)):
        raise SkippedPlot(f"{figure}: no {name} in the ensemble")
    fig, ax = plt.subplots(figsize=(WIDTH, HEIGHT * 0.9), constrained_layout=True)
    _draw(ax, results.settlement * 1e3, band, 1.0, "black", "mean", "one packing", BAND_LABEL)
    ax.axhline(1.0, color="0.5", linewidth=0.8, linestyle=":")
    top = np.nanpercentile(band.per_packing, 99.5)
    ax.set_ylim(0.0, max(1.2, 1.1 * top))
    return _finish(fig, ax, what, results, ylabel, figure, out_dir)


def plot_ensemble_stress_concentration(results, out_dir):
    return _plot_ratio(results, out_dir, "stress_concentration_ratio", "Stress concentration ratio",
                       r"$n = \sigma_\mathrm{column} / \sigma_\mathrm{clay}$ (-)", "ensemble_stress_concentration.png")


def plot_ensemble_improvement_factor(results, out_dir):
    return _plot_ratio(results, out_dir, "improvement_factor", "Improvement factor",
                       "treated / untreated footing stress (-)", "ensemble_improvement_factor.png")
