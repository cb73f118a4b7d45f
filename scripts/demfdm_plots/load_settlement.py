"""load_settlement.png: mean vertical stress under the footing against settlement; the treated cell's total,
column and clay stresses, the untreated cell's when there is one, and measured points when given."""
import matplotlib.pyplot as plt

from .figure_style import save, set_title

WIDTH, HEIGHT = 5.0, 3.8


def plot_load_settlement(results, out_dir, untreated=None, measured=None, measured_label="measured"):
    h = results.history
    fig, ax = plt.subplots(figsize=(WIDTH, HEIGHT), constrained_layout=True)
    s_mm = h["settlement"] * 1e3
    ax.plot(s_mm, h["stress_total"] / 1e3, color="black", label="treated: footing (mean)")
    ax.plot(s_mm, h["stress_column"] / 1e3, color="tab:red", linestyle="--", label="treated: on the column")
    ax.plot(s_mm, h["stress_clay"] / 1e3, color="tab:blue", linestyle="-.", label="treated: on the clay")
    if untreated is not None:
        u = untreated.history
        ax.plot(u["settlement"] * 1e3, u["stress_total"] / 1e3, color="0.45", linestyle=":", linewidth=1.8,
                label="untreated clay")
    if measured is not None:
        ax.plot(measured[0], measured[1], linestyle="none", marker="o", markersize=4, markerfacecolor="white",
                markeredgecolor="black", label=measured_label)
    ax.set_xlabel("settlement of the footing (mm)")
    ax.set_ylabel("mean vertical stress under the footing (kPa)")
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom=min(0.0, ax.get_ylim()[0]))
    ax.grid(True, linewidth=0.3, color="0.85")
    ax.legend(loc="best")
    set_title(fig, "Load-settlement response", results.title, WIDTH)
    return save(fig, out_dir, "load_settlement.png")
