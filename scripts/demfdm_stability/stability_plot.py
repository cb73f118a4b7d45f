#!/usr/bin/python3
"""stability_plot.py CSV PNG: the picture of a stability map (scripts/stability_map writes the CSV). Needs
matplotlib (Debian's /usr/bin/python3). Panels: the time-step safety factor against the stiffness ratio (the
2-D map), then one panel per 1-D sweep (the knob against the run's wall time); colour and marker per class."""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

STYLE = {  # class: (colour, marker)
    "stable": ("tab:green", "o"),
    "stopped by detector": ("tab:orange", "s"),
    "refused": ("tab:gray", "x"),
    "failed": ("tab:purple", "P"),
    "silent NaN": ("tab:red", "*"),
    "crash": ("black", "X"),
    "hang": ("tab:brown", "v"),
}

# 1-D panels: (title, sweeps, CSV column of the knob, axis label, log scale)
PANELS = (
    ("time-step safety factor", ("time_step", "baseline"), "time_step_safety",
     "coupling.time_step_safety (2 = DEM critical step)", True),
    ("stiffness ratio (clay modulus swept)", ("clay_modulus", "baseline"), "stiffness_ratio",
     "dem.wall.kn / (clay E x 1 m)", True),
    ("loading rate", ("loading_rate", "baseline"), "footing_velocity", "loading.footing_velocity (m/s)", True),
    ("grid distortion", ("distortion", "baseline"), "distortion", "clay.grid.distortion", False),
    ("grid distortion, 45 % settlement", ("distortion_deep",), "distortion", "clay.grid.distortion", False),
    ("DEM alone (biaxial test)", ("dem_alone",), "time_step_safety", "dem.safety_factor (1 = critical step)", True),
    ("FDM alone (patch test, dynamic mode)", ("fdm_alone",), "time_step_safety",
     "fdm.dynamic_safety (1 = row-sum bound)", True),
)


def number(text):
    try:
        value = float(text)
    except (TypeError, ValueError):
        return math.nan
    return value


def scatter_by_class(ax, rows, x_of, y_of, annotate=True):
    seen = set()
    for row in rows:
        x, y = x_of(row), y_of(row)
        if not (math.isfinite(x) and math.isfinite(y)):
            continue
        colour, marker = STYLE.get(row["class"], ("magenta", "d"))
        label = row["class"] if row["class"] not in seen else None
        seen.add(row["class"])
        edge = {"edgecolors": "black", "linewidths": 1.2} if row.get("baseline") == "1" else {}
        ax.scatter([x], [y], c=colour, marker=marker, s=60, label=label, zorder=3, **edge)
        if row["class"] != "stable" and row.get("detail") and annotate:
            # Which detector stopped the run, or what refused it (alternately above and below, so neighbours
            # do not overwrite each other).
            above = len(ax.texts) % 2 == 0
            ax.annotate(row["detail"], (x, y), textcoords="offset points", xytext=(4, 5 if above else -10),
                        fontsize=6.5, color=colour)
    return seen


def plain_log_ticks(axis, low, high):
    axis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    if high > 100.0 * low:
        axis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        return
    # Minor labels at 2 and 5 x 10^k, so a range of about one decade still has numbers.
    axis.set_minor_formatter(matplotlib.ticker.FuncFormatter(
        lambda v, _: f"{v:g}" if v > 0 and round(v / 10.0 ** math.floor(math.log10(v))) in (2, 5) else ""))


def main(argv):
    if len(argv) != 2:
        print("usage: stability_plot.py STABILITY.csv OUT.png", file=sys.stderr)
        return 2
    with open(argv[0], newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    map_rows = [r for r in rows if r["sweep"] == "time_step_x_stiffness"]
    panels = [p for p in PANELS if any(r["sweep"] in p[1] and r["sweep"] != "baseline" for r in rows)]
    count = (1 if map_rows else 0) + len(panels)
    if count == 0:
        print("stability_plot.py: no rows to draw", file=sys.stderr)
        return 1
    cols = min(3, count)
    nrows = math.ceil(count / cols)
    fig, axes = plt.subplots(nrows, cols, figsize=(5.2 * cols, 4.2 * nrows), squeeze=False)
    flat = [ax for line in axes for ax in line]
    classes = set()
    k = 0
    if map_rows:
        ax = flat[k]
        k += 1
        classes |= scatter_by_class(ax, map_rows, lambda r: number(r["time_step_safety"]),
                                    lambda r: number(r["stiffness_ratio"]), annotate=False)
        for r in map_rows:
            # How far a stable run's footing stress is from the baseline's (x 1.00 = the same): the mean over the
            # second half of the settlement (the final value is one sample of a noisy signal), else the final.
            ratio = number(r.get("stress_total_mean_vs_baseline") or r.get("stress_total_vs_baseline"))
            if r["class"] == "stable" and math.isfinite(ratio) and abs(ratio - 1.0) > 0.05:
                ax.annotate(f"x{ratio:.2f}", (number(r["time_step_safety"]), number(r["stiffness_ratio"])),
                            textcoords="offset points", xytext=(-8, 7), fontsize=6, color="tab:green")
        ax.axvline(2.0, color="gray", linestyle="--", linewidth=1)
        ax.text(2.0, 1.0, " DEM critical\n estimate", transform=ax.get_xaxis_transform(), va="top", fontsize=8,
                color="gray")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.margins(x=0.06, y=0.14)  # room for the labels of the top row
        ax.set_xlabel("coupling.time_step_safety (2 = DEM critical step)")
        ax.set_ylabel("dem.wall.kn / (clay E x 1 m)")
        ax.set_title("time step x stiffness ratio (xN: mean footing stress / baseline)", fontsize=10)
    for title, sweeps, column, label, log in panels:
        ax = flat[k]
        k += 1
        chosen = [r for r in rows if r["sweep"] in sweeps]
        if column == "time_step_safety" and "time_step" in sweeps:
            # The 2-D map's row at the baseline's stiffness ratio belongs to this sweep too.
            base = [r["stiffness_ratio"] for r in rows if r.get("baseline") == "1"]
            chosen += [r for r in map_rows if base and r["stiffness_ratio"] == base[0]]
        classes |= scatter_by_class(ax, chosen, lambda r, c=column: number(r[c]),
                                    lambda r: number(r["wall_time_s"]))
        if log:
            ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(label)
        ax.set_ylabel("wall time of the run (s)")
        ax.set_title(title)
    for ax in flat[k:]:
        ax.axis("off")
    for ax in flat[:k]:
        ax.grid(True, which="major", alpha=0.3)
        if ax.get_xscale() == "log":
            plain_log_ticks(ax.xaxis, *ax.get_xlim())
        if ax.get_yscale() == "log":
            plain_log_ticks(ax.yaxis, *ax.get_ylim())
    handles = [plt.Line2D([], [], linestyle="none", marker=STYLE[c][1], color=STYLE[c][0], markersize=8, label=c)
               for c in STYLE if c in classes]
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), frameon=False)
    counts = ", ".join(f"{c} {sum(1 for r in rows if r['class'] == c)}" for c in STYLE if c in classes)
    fig.suptitle(f"Stability map: coupled unit cell and engines alone ({len(rows)} runs: {counts}); black edge: baseline")
    fig.tight_layout(rect=(0, 0.05, 1, 0.96))
    fig.savefig(argv[1], dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
