"""column_comparison.png: two unit-cell runs of the same cell side by side, typically the DEM column (a coupled
run, `scripts/demfdm run`) and the continuum column (`fdm_server run` of a column.model = "continuum" scene):
(a) the footing's, the column's and the clay's mean vertical stress against settlement, (b) the stress
concentration ratio n, (c) the column side's window-averaged bulging at the last profile of each run."""
import argparse
import os
import sys

import matplotlib.pyplot as plt
import numpy as np

from .errors import BadInput
from .figure_style import apply_style, save, set_title
from .run_results import read_run_results
from .stress_concentration import stress_concentration

WIDTH, HEIGHT = 10.5, 3.8
STYLES = ({"linestyle": "-"}, {"linestyle": "--"})


def last_profile(results):
    """(bulging m, depth m) of the last window-averaged profile after loading began; None when there is none."""
    for p in reversed(results.profiles):
        if p.settlement > 0.0 and p.averaged_bulging is not None and len(p.averaged_bulging) > 1:
            return p.averaged_bulging, p.averaged_depth, p.settlement
    return None


def plot_column_comparison(runs, labels, out_dir):
    fig, (ax_s, ax_n, ax_b) = plt.subplots(1, 3, figsize=(WIDTH, HEIGHT), constrained_layout=True,
                                           gridspec_kw={"width_ratios": [1.3, 1.0, 0.8]})
    for results, label, style in zip(runs, labels, STYLES):
        h = results.history
        s_mm = h["settlement"] * 1e3
        ax_s.plot(s_mm, h["stress_total"] / 1e3, color="black", label=f"{label}: footing", **style)
        ax_s.plot(s_mm, h["stress_column"] / 1e3, color="tab:red", label=f"{label}: column", **style)
        ax_s.plot(s_mm, h["stress_clay"] / 1e3, color="tab:blue", label=f"{label}: clay", **style)
        s, n = stress_concentration(h)
        ax_n.plot(s * 1e3, n, color="black", label=label, **style)
        profile = last_profile(results)
        if profile is not None:
            bulging, depth, settlement = profile
            ax_b.plot(bulging * 1e3, depth * 1e3, color="black", label=f"{label} ({settlement * 1e3:.0f} mm)", **style)
    ax_s.set_xlabel("settlement of the footing (mm)")
    ax_s.set_ylabel("mean vertical stress (kPa)")
    ax_s.set_xlim(left=0.0)
    ax_s.legend(loc="upper left", fontsize=6.5)
    ax_n.set_xlabel("settlement of the footing (mm)")
    ax_n.set_ylabel(r"$n = \sigma_\mathrm{column} / \sigma_\mathrm{clay}$ (-)")
    ax_n.set_xlim(left=0.0)
    ax_n.axhline(1.0, color="0.5", linewidth=0.8, linestyle=":")
    ax_n.legend(loc="best", fontsize=6.5)
    ax_b.set_xlabel(r"bulging $x - b$, window mean (mm)")
    ax_b.set_ylabel("depth below the top of the column (mm)")
    ax_b.invert_yaxis()
    ax_b.axvline(0.0, color="0.5", linewidth=0.8, linestyle=":")
    ax_b.legend(loc="lower right", fontsize=6.5)
    for ax in (ax_s, ax_n, ax_b):
        ax.grid(True, linewidth=0.3, color="0.85")
    set_title(fig, "The column as DEM and as continuum: load-settlement, n, bulging", runs[0].title, WIDTH)
    return save(fig, out_dir, "column_comparison.png")


def main(argv):
    parser = argparse.ArgumentParser(prog="plot_column_comparison", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("first", metavar="DIR1", help="a unit-cell run's output directory (holds results.h5)")
    parser.add_argument("second", metavar="DIR2", help="the other run's (drawn dashed)")
    parser.add_argument("--labels", nargs=2, default=["DEM column", "continuum column"], metavar=("L1", "L2"))
    parser.add_argument("--out", default=None, help="directory of the figure (default DIR2/plots)")
    args = parser.parse_args(argv)
    try:
        runs = [read_run_results(os.path.join(d, "results.h5")) for d in (args.first, args.second)]
    except BadInput as e:
        print(f"plot_column_comparison: {e}", file=sys.stderr)
        return 2
    out_dir = args.out or os.path.join(args.second, "plots")
    os.makedirs(out_dir, exist_ok=True)
    apply_style()
    print(f"plot_column_comparison: {plot_column_comparison(runs, args.labels, out_dir)}")
    return 0
