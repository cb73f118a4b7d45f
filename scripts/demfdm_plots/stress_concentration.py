"""stress_concentration.png: the stress concentration ratio n = sigma_column / sigma_clay against settlement.
The seating part, where the clay carries almost nothing and n is meaningless, is left out."""
import matplotlib.pyplot as plt
import numpy as np

from .errors import SkippedPlot
from .figure_style import save, set_title
from .loading_branch import loaded_part

WIDTH, HEIGHT = 5.0, 3.4


def stress_concentration(history):
    """(settlement m, n) over the loaded part."""
    mask = loaded_part(history)
    return history["settlement"][mask], history["stress_column"][mask] / history["stress_clay"][mask]


def plot_stress_concentration(results, out_dir):
    s, n = stress_concentration(results.history)
    if len(s) < 2:
        raise SkippedPlot("stress_concentration.png: the clay never carried load (no stress concentration)")
    fig, ax = plt.subplots(figsize=(WIDTH, HEIGHT), constrained_layout=True)
    ax.plot(s * 1e3, n, color="black", label=r"$n = \sigma_\mathrm{column} / \sigma_\mathrm{clay}$")
    ax.axhline(1.0, color="0.5", linewidth=0.8, linestyle=":", label="n = 1 (no concentration)")
    ax.set_xlabel("settlement of the footing (mm)")
    ax.set_ylabel("stress concentration ratio n (-)")
    ax.set_xlim(left=0.0)
    top = np.nanpercentile(n, 99.5)
    ax.set_ylim(0.0, max(1.2, 1.1 * top))
    ax.grid(True, linewidth=0.3, color="0.85")
    ax.legend(loc="best")
    set_title(fig, "Stress concentration ratio", results.title, WIDTH)
    return save(fig, out_dir, "stress_concentration.png")
