"""The common look of the figures: a journal-like style (serif fonts, inward ticks, thin frame), a title that
names the figure and the scenario, and saving at print resolution."""
import os

import matplotlib

matplotlib.use("Agg")  # no display: the figures only go to files
import matplotlib.pyplot as plt  # noqa: E402

from .run_results import wrapped_title  # noqa: E402

DPI = 200
STYLE = {
    "font.family": "serif",
    "font.serif": ["DejaVu Serif"],
    "mathtext.fontset": "dejavuserif",
    "font.size": 9,
    "axes.titlesize": 9,
    "axes.labelsize": 9,
    "legend.fontsize": 8,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "xtick.direction": "in",
    "ytick.direction": "in",
    "xtick.top": True,
    "ytick.right": True,
    "axes.linewidth": 0.8,
    "lines.linewidth": 1.3,
    "legend.frameon": False,
    "savefig.dpi": DPI,
}


def apply_style():
    plt.rcParams.update(STYLE)


def set_title(fig, what, scenario_title, width_inches):
    """A bold line saying what the figure shows, then the scenario's title in a smaller font, wrapped to the
    figure's width."""
    characters = int(width_inches * 13)
    fig.suptitle(wrapped_title(what, characters) + "\n" + wrapped_title(scenario_title, characters), fontsize=8.5,
                 linespacing=1.25)


def save(fig, out_dir, name):
    path = os.path.join(out_dir, name)
    fig.savefig(path, bbox_inches="tight", pad_inches=0.05)
    plt.close(fig)
    return path
