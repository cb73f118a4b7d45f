"""sweep_load_settlement.png: the load-settlement curves (mean vertical stress under the footing against
settlement) of every variant of a sweep overlaid, from DIR/<variant>/results.h5; a variant that did not end
with exit code 0 is drawn dashed with its code in the legend, one without results is listed as missing."""
import os

import matplotlib.pyplot as plt

from .errors import BadInput
from .figure_style import save, set_title
from .output_files import read_csv_rows
from .run_results import read_run_results

WIDTH, HEIGHT = 5.5, 4.0
TABLE = "sweep.csv"
FIGURE = "sweep_load_settlement.png"


def read_sweep_table(out_dir):
    """The rows of DIR/sweep.csv as dicts (column name -> text)."""
    path = os.path.join(out_dir, TABLE)
    rows = read_csv_rows(path, "a sweep", "variant")
    if not rows:
        raise BadInput(f"{path}: no variant rows")
    return rows


def plot_sweep_load_settlement(out_dir, note):
    rows = read_sweep_table(out_dir)
    fig, ax = plt.subplots(figsize=(WIDTH, HEIGHT), constrained_layout=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    title = None
    drawn = 0
    for i, row in enumerate(rows):
        name = row["variant"]
        code = row.get("exit_code", "")
        try:
            results = read_run_results(os.path.join(out_dir, name, "results.h5"))
        except BadInput as e:
            note(f"variant {name}: not drawn: {e}")
            continue
        title = title or results.title
        h = results.history
        failed = code != "0"
        label = name if not failed else f"{name} (exit {code})"
        ax.plot(h["settlement"] * 1e3, h["stress_total"] / 1e3, color=colors[i % len(colors)],
                linestyle="--" if failed else "-", label=label)
        drawn += 1
    if drawn == 0:
        plt.close(fig)
        raise BadInput(f"{out_dir}: no variant has a readable results.h5")
    ax.set_xlabel("settlement of the footing (mm)")
    ax.set_ylabel("mean vertical stress under the footing (kPa)")
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom=min(0.0, ax.get_ylim()[0]))
    ax.grid(True, linewidth=0.3, color="0.85")
    ax.legend(loc="best", ncol=2 if drawn > 8 else 1)
    set_title(fig, f"Load-settlement response: {drawn} variant(s) of a sweep", title or "", WIDTH)
    return save(fig, out_dir, FIGURE)
