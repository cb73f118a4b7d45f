"""force_chains_<s>mm.png: the contact force network of the column at one DEM snapshot. A line joins the centres
of two touching balls (a ball and a wall: the ball's centre and the contact point), its width and colour
proportional to the normal force; balls are faint circles; the DEM walls (column side, footing, base) are drawn
in black.

The plane-strain column is some 60 times taller than wide, so at equal aspect one strip would be a hairline:
the column is cut into equal lengths laid side by side like cores in a core box, top left, depth increasing to
the right, each panel at the same scale."""
import math

import h5py
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import EllipseCollection, LineCollection
from matplotlib.colors import Normalize

from .errors import SkippedPlot
from .figure_style import save, set_title

PANEL_HEIGHT_IN = 6.0
PANEL_SLENDERNESS = 8.0     # height / width of one core-box panel
MAX_PANELS = 10
MIN_LINE_WIDTH, MAX_LINE_WIDTH = 0.15, 2.6   # points
COLOUR_MAP = "inferno_r"


def read_force_network(dem_path, group):
    """Ball circles, force segments and wall segments of one DEM snapshot, in metres."""
    with h5py.File(dem_path, "r") as f:
        g = f[group]
        ids = np.asarray(g["balls/id"][()])
        position = np.asarray(g["balls/position"][()], dtype=float).reshape(-1, 3)[:, :2]
        radius = np.asarray(g["balls/radius"][()], dtype=float)
        c = g["contacts"]
        first = np.asarray(c["first"][()])
        second = np.asarray(c["second"][()])
        with_wall = np.asarray(c["with_wall"][()]).astype(bool)
        point = np.asarray(c["point"][()], dtype=float).reshape(-1, 2)
        force = np.asarray(c["normal_force"][()], dtype=float)
        w = g["walls"]
        nodes = np.asarray(w["node_position"][()], dtype=float).reshape(-1, 2)
        segment_nodes = np.asarray(w["segment_nodes"][()]).reshape(-1, 2)
    index = {int(i): k for k, i in enumerate(ids)}
    starts, ends, forces = [], [], []
    for k in range(len(first)):
        a = index.get(int(first[k]))
        if a is None or not force[k] > 0.0:
            continue
        if with_wall[k]:
            end = point[k]
        else:
            b = index.get(int(second[k]))
            if b is None:
                continue
            end = position[b]
        starts.append(position[a])
        ends.append(end)
        forces.append(force[k])
    segments = np.stack([np.array(starts).reshape(-1, 2), np.array(ends).reshape(-1, 2)], axis=1)
    walls = np.stack([nodes[segment_nodes[:, 0]], nodes[segment_nodes[:, 1]]], axis=1) if len(segment_nodes) else \
        np.zeros((0, 2, 2))
    return {"position": position, "radius": radius, "segments": segments, "force": np.array(forces),
            "walls": walls}


def plot_force_chains(network, settlement, title, out_dir, name):
    """Width and colour scale with the snapshot's own largest normal force (the colour bar says how large):
    on a common scale the early snapshots, with forces a tenth of the final ones, would show no chains."""
    if len(network["position"]) == 0:
        raise SkippedPlot(f"{name}: the DEM snapshot holds no balls")
    force_scale = float(np.max(network["force"])) if len(network["force"]) else 0.0
    if not force_scale > 0.0:
        raise SkippedPlot(f"{name}: no compressive contact in the DEM snapshot")
    pos, r = network["position"], network["radius"]
    top = float(np.max(pos[:, 1] + r))
    bottom = float(np.min(pos[:, 1] - r))
    width = float(np.max(pos[:, 0] + r))
    left = min(0.0, float(np.min(pos[:, 0] - r)))
    # Drawing coordinates: x across (mm), depth below the column's top (mm).
    def to_mm(xy):
        return np.column_stack([xy[..., 0].ravel() * 1e3, (top - xy[..., 1].ravel()) * 1e3])
    pad = 0.04 * (width - left) * 1e3
    x_range = (left * 1e3 - pad, width * 1e3 + pad)
    depth = (top - bottom) * 1e3
    panels = int(min(MAX_PANELS, max(1, math.ceil(depth / (PANEL_SLENDERNESS * (x_range[1] - x_range[0]))))))
    panel_depth = depth / panels
    panel_width_in = PANEL_HEIGHT_IN * (x_range[1] - x_range[0]) / panel_depth
    fig_width = max(4.2, panels * panel_width_in * 1.3 + 1.5)
    fig, axes = plt.subplots(1, panels, figsize=(fig_width, PANEL_HEIGHT_IN + 1.3), squeeze=False,
                             constrained_layout=True)
    axes = axes[0]
    norm = Normalize(vmin=0.0, vmax=force_scale)
    cmap = plt.get_cmap(COLOUR_MAP)
    order = np.argsort(network["force"])  # the strongest chains drawn last, on top
    force = network["force"][order]
    segments = network["segments"][order]
    seg_mm = np.stack([to_mm(segments[:, 0, :]), to_mm(segments[:, 1, :])], axis=1) if len(segments) else \
        np.zeros((0, 2, 2))
    wall_mm = np.stack([to_mm(network["walls"][:, 0, :]), to_mm(network["walls"][:, 1, :])], axis=1) \
        if len(network["walls"]) else np.zeros((0, 2, 2))
    centres = to_mm(pos)
    line_widths = MIN_LINE_WIDTH + (MAX_LINE_WIDTH - MIN_LINE_WIDTH) * np.clip(force / force_scale, 0.0, 1.0)
    for k, ax in enumerate(axes):
        ax.add_collection(EllipseCollection(2e3 * r, 2e3 * r, np.zeros_like(r), units="xy", offsets=centres,
                                            offset_transform=ax.transData, facecolors="none",
                                            edgecolors="0.72", linewidths=0.35))
        ax.add_collection(LineCollection(seg_mm, linewidths=line_widths, colors=cmap(norm(force)),
                                         capstyle="round"))
        ax.add_collection(LineCollection(wall_mm, colors="black", linewidths=0.9))
        ax.set_xlim(*x_range)
        ax.set_ylim((k + 1) * panel_depth, k * panel_depth)
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel("x (mm)")
        ax.tick_params(labelsize=7)
        if k == 0:
            ax.set_ylabel("depth below the top of the column (mm)")
    mappable = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(mappable, ax=list(axes), shrink=0.6, pad=0.02, label="contact normal force (N)")
    set_title(fig, f"Contact force chains in the column at {settlement * 1e3:.1f} mm settlement "
                   f"({len(r)} balls, {len(force)} loaded contacts, largest normal force {force_scale:.0f} N)",
              title, fig_width)
    return save(fig, out_dir, name)
