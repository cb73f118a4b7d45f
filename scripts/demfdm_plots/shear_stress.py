"""shear_stress_<s>mm.png: the clay's shear stress sigma_xy on the deformed FDM grid at one snapshot (each quad
zone coloured by its own value, no smoothing), with the column's outline from the matching interface profile."""
import h5py
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import PolyCollection
from matplotlib.colors import Normalize
from matplotlib.patches import Polygon

from .errors import SkippedPlot
from .figure_style import save, set_title

WIDTH_IN = 4.6
COLOUR_MAP = "RdBu_r"
# The colour scale ends at this percentile of |sigma_xy|: a few zones at the footing's corner would otherwise
# wash out the field.
SCALE_PERCENTILE = 99.0


def read_shear_field(fdm_path, group):
    """(node positions [n,2] m, zones [z,4], sigma_xy [z] Pa) of one FDM snapshot."""
    with h5py.File(fdm_path, "r") as f:
        zones = np.asarray(f["grid/zones"][()]).reshape(-1, 4)
        g = f[group]
        nodes = np.asarray(g["node_position"][()], dtype=float).reshape(-1, 2)
        sxy = np.asarray(g["stress_xy"][()], dtype=float).ravel()
    if len(sxy) != len(zones) or (len(zones) and (zones.min() < 0 or zones.max() >= len(nodes))):
        raise SkippedPlot(f"{fdm_path}{group}: stress_xy and /grid/zones do not fit the node positions")
    return nodes, zones, sxy


def shear_scale(fields):
    values = np.concatenate([np.abs(f[2]) for f in fields]) if fields else np.zeros(0)
    values = values[np.isfinite(values)]
    return float(np.percentile(values, SCALE_PERCENTILE)) if len(values) else 0.0


def plot_shear_stress(field, profile, settlement, title, scale_pa, out_dir, name):
    nodes, zones, sxy = field
    if len(zones) == 0:
        raise SkippedPlot(f"{name}: the FDM grid has no zones")
    scale_kpa = scale_pa / 1e3 if scale_pa > 0.0 else 1.0
    mm = nodes * 1e3
    x0, x1 = 0.0, float(np.max(mm[:, 0]))
    y0, y1 = float(np.min(mm[:, 1])), float(np.max(mm[:, 1]))
    height_in = (WIDTH_IN - 1.6) * (y1 - y0) / (x1 - x0) + 1.0  # 1.6 in: colour bar and labels
    fig, ax = plt.subplots(figsize=(WIDTH_IN, min(max(height_in, 3.5), 11.0)), constrained_layout=True)
    norm = Normalize(vmin=-scale_kpa, vmax=scale_kpa)
    quads = PolyCollection(mm[zones], array=sxy / 1e3, cmap=COLOUR_MAP, norm=norm, edgecolors="0.35",
                           linewidths=0.15)
    ax.add_collection(quads)
    if profile is not None and len(profile.x) > 1:
        order = np.argsort(profile.y)
        px, py = profile.x[order] * 1e3, profile.y[order] * 1e3
        outline = np.column_stack([np.concatenate([[0.0], px, [0.0]]), np.concatenate([[py[0]], py, [py[-1]]])])
        ax.add_patch(Polygon(outline, closed=True, facecolor="0.88", edgecolor="black", linewidth=1.0,
                             hatch="....", label="stone column (DEM)"))
        ax.legend(loc="lower right", frameon=True, framealpha=0.9)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x, distance from the column axis (mm)")
    ax.set_ylabel("y, height above the cell base (mm)")
    fig.colorbar(quads, ax=ax, shrink=0.7, pad=0.02, extend="both",
                 label=r"shear stress $\sigma_{xy}$ (kPa, tension-positive convention)")
    set_title(fig, f"Shear stress in the clay at {settlement * 1e3:.1f} mm settlement (deformed grid)", title,
              WIDTH_IN)
    return save(fig, out_dir, name)
