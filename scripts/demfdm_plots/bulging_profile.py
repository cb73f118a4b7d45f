"""bulging_profile.png: lateral displacement of the column side (x - b) against depth below the column's
current top, one line per interface snapshot: thin with markers the node values, thick the average over the
run's bulging window (coupling.bulging_window), which is what the summary's bulging numbers describe."""
import matplotlib.pyplot as plt
import numpy as np

from .errors import SkippedPlot
from .figure_style import save, set_title
from .snapshot_matching import distinct_profiles

WIDTH, HEIGHT = 4.2, 5.2


def plot_bulging_profile(results, out_dir):
    profiles = [p for p in distinct_profiles(results.profiles) if p.settlement > 0.0 and len(p.x) > 1]
    if not profiles:
        raise SkippedPlot("bulging_profile.png: results.h5 has no column-side profile after loading began")
    b = results.column_half_width
    fig, ax = plt.subplots(figsize=(WIDTH, HEIGHT), constrained_layout=True)
    colours = plt.cm.viridis(np.linspace(0.0, 0.85, len(profiles)))
    for p, colour in zip(profiles, colours):
        order = np.argsort(-p.y)
        depth_mm = (np.max(p.y) - p.y[order]) * 1e3
        averaged = p.averaged_bulging is not None and len(p.averaged_bulging) == len(p.x)
        ax.plot((p.x[order] - b) * 1e3, depth_mm, color=colour, marker="o", markersize=2.2,
                linewidth=0.6 if averaged else 1.5, alpha=0.45 if averaged else 1.0,
                label=None if averaged else f"settlement {p.settlement * 1e3:.1f} mm")
        if averaged:
            ax.plot(p.averaged_bulging * 1e3, p.averaged_depth * 1e3, color=colour, linewidth=2.0,
                    label=f"settlement {p.settlement * 1e3:.1f} mm")
    ax.axvline(0.0, color="0.5", linewidth=0.8, linestyle=":")
    ax.invert_yaxis()
    ax.set_ylim(bottom=max(np.ptp(p.y) for p in profiles) * 1e3, top=0.0)
    ax.set_xlabel(r"lateral displacement of the column side $x - b$ (mm)")
    ax.set_ylabel("depth below the top of the column (mm)")
    ax.grid(True, linewidth=0.3, color="0.85")
    ax.legend(loc="lower right")
    window = results.geometry.get("bulging_window")
    note = f", thick: {window * 1e3:.0f} mm window mean" if window else ""
    set_title(fig, f"Bulging of the column (b = {b * 1e3:.2f} mm{note})", results.title, WIDTH)
    return save(fig, out_dir, "bulging_profile.png")
