"""The FDM verification scenes of scenarios/ over zone size, each against its closed form of VERIFICATION.md.

The knob is a refinement factor f: every zone count of the scene's grid blocks is multiplied by f (rounded, at
least 1) and every grading ratio r becomes r^(1/f), so the refined grid has the same grading, only finer. The
scene is otherwise unchanged and run by `fdm_server run`; the error is read from its fdm.h5.
"""
import math
import os

import h5py
import numpy as np

from . import runs
from .ladder import Row


def _scaled(zones, f):
    return max(1, int(round(zones * f)))


def refine_grid(scene, f):
    """The scene with its [fdm.grid] refined by factor f; returns (scene, zone count)."""
    s = runs.deep_copy(scene)
    grid = s["fdm"]["grid"]
    kind = grid.get("kind", "rectangular")
    counts = []
    if kind == "rectangular":
        for axis in ("x_blocks", "y_blocks"):
            total = 0
            for block in grid[axis]:
                block["zones"] = _scaled(block["zones"], f)
                if "ratio" in block:
                    block["ratio"] = block["ratio"] ** (1.0 / f)
                total += block["zones"]
            counts.append(total)
    elif kind == "quarter_annulus":
        grid["tangential_zones"] = _scaled(grid["tangential_zones"], f)
        total = 0
        for block in grid["radial_blocks"]:
            block["zones"] = _scaled(block["zones"], f)
            if "ratio" in block:
                block["ratio"] = block["ratio"] ** (1.0 / f)
            total += block["zones"]
        counts = [total, grid["tangential_zones"]]
    else:
        raise ValueError(f"grid kind {kind!r} has no refinement rule here")
    return s, counts[0] * counts[1]


def _last_snapshot(f):
    names = sorted(f["/snapshots"].keys())
    return f["/snapshots/" + names[-1]]


def _zone_centres(f):
    nodes = f["/grid/nodes"][...]
    zones = f["/grid/zones"][...]
    c = nodes[zones].mean(axis=1)
    return c[:, 0], c[:, 1]


# Each error function returns (error, note) from the run's fdm.h5; the closed forms are VERIFICATION.md's.

def lame_error(f):
    a, b, p, E, nu = 1.0, 4.0, 1.0e6, 2.0e8, 0.3
    ur_exact = p * a * a * (1 + nu) / (E * (b * b - a * a)) * ((1 - 2 * nu) * a + b * b / a)
    nodes = f["/grid/nodes"][...]
    u = _last_snapshot(f)["displacement"][...]
    r = np.hypot(nodes[:, 0], nodes[:, 1])
    hole = np.abs(r - a) < 1e-9
    ur = (u[hole, 0] * nodes[hole, 0] + u[hole, 1] * nodes[hole, 1]) / a
    return float(np.max(np.abs(ur / ur_exact - 1.0))), f"{int(hole.sum())} hole nodes"


def prandtl_error(f):
    cu, half_width = 1.0e4, 1.0
    load = -f["/history"]["reaction_y:footing"][-1] / half_width
    q = load / cu
    return abs(q / (2.0 + math.pi) - 1.0), f"q_u = {q:.4f} c_u"


def salencon_error(f):
    # Plastic radius R0 and boundary stress sigma_re from the elastic zone's Kirsch field A + B / r^2, fitted
    # between r = 2 and 6 m and extrapolated to where it reaches yield (as tests/fdm/test_salencon.cpp).
    a, p0, c = 1.0, 30.0e6, 3.45e6
    phi = math.radians(30.0)
    kp = (1 + math.sin(phi)) / (1 - math.sin(phi))
    sigma_c = 2 * c * math.cos(phi) / (1 - math.sin(phi))
    sigma_re_exact = (2 * p0 - sigma_c) / (kp + 1)
    r0_exact = a * ((2 / (kp + 1)) * (p0 + sigma_c / (kp - 1)) / (sigma_c / (kp - 1))) ** (1 / (kp - 1))
    snap = _last_snapshot(f)
    cx, cy = _zone_centres(f)
    rr = np.hypot(cx, cy)
    cc, ss, cs = cx * cx / rr ** 2, cy * cy / rr ** 2, cx * cy / rr ** 2
    sxx, syy, sxy = snap["stress_xx"][...], snap["stress_yy"][...], snap["stress_xy"][...]
    sr = -(cc * sxx + ss * syy + 2 * cs * sxy)
    st = -(ss * sxx + cc * syy - 2 * cs * sxy)
    fy = st - kp * sr - sigma_c
    sel = (rr > 2.0) & (rr < 6.0)
    x = 1.0 / rr[sel] ** 2
    f_slope, f_const = np.polyfit(x, fy[sel], 1)
    s_slope, s_const = np.polyfit(x, sr[sel], 1)
    r0 = math.sqrt(-f_slope / f_const)
    sigma_re = s_const + s_slope / r0 ** 2
    e_r0, e_s = r0 / r0_exact - 1, sigma_re / sigma_re_exact - 1
    return max(abs(e_r0), abs(e_s)), f"R0 {e_r0:+.2e}, sigma_re {e_s:+.2e}"


def patch_error(f):
    K, G, exx, eyy = 2.0e7, 8.0e6, 1.0e-3, -4.0e-4
    sxx_exact = (K + 4 * G / 3) * exx + (K - 2 * G / 3) * eyy
    syy_exact = (K - 2 * G / 3) * exx + (K + 4 * G / 3) * eyy
    snap = _last_snapshot(f)
    e = max(np.max(np.abs(snap["stress_xx"][...] / sxx_exact - 1)), np.max(np.abs(snap["stress_yy"][...] / syy_exact - 1)))
    return float(e), "every zone"


def elastic_cell_error(f):
    # Exact plane-strain unit cell (VERIFICATION.md): a = b / B = 0.2, column K 40 MPa G 20 MPa, soil K 5 MPa
    # G 1.5 MPa, settlement 4 mm over H = 2 m; B = 1 m, so q = plate reaction / 1 m.
    a = 0.2
    lc, Gc = 4.0e7 - 2 * 2.0e7 / 3, 2.0e7
    ls, Gs = 5.0e6 - 2 * 1.5e6 / 3, 1.5e6
    Mc, Ms = lc + 2 * Gc, ls + 2 * Gs
    eps = 0.004 / 2.0
    Meq = a * Mc + (1 - a) * Ms - a * (1 - a) * (lc - ls) ** 2 / ((1 - a) * Mc + a * Ms)
    q = -f["/history"]["reaction_y:plate"][-1] / 1.0
    return abs(q / (Meq * eps) - 1), f"q = {q:.1f} Pa"


CASES = {
    "fdm_lame": ("fdm_lame.toml", lame_error, "max |u_r / u_r,exact - 1| over the hole nodes",
                 "Lame cylinder closed form"),
    "fdm_prandtl": ("fdm_prandtl.toml", prandtl_error, "|q_u / (2 + pi) c_u - 1|", "Prandtl 5.142 c_u"),
    "fdm_salencon": ("fdm_salencon.toml", salencon_error, "max(|R0 / R0,exact - 1|, |sigma_re / exact - 1|)",
                     "Salencon R0 = 1.735 m, sigma_re = 12.01 MPa"),
    "fdm_patch": ("fdm_patch.toml", patch_error, "max |sigma / sigma_exact - 1| over zones", "uniform strain field"),
    "fdm_elastic_unit_cell": ("fdm_elastic_unit_cell.toml", elastic_cell_error, "|q / M_eq eps - 1|",
                              "exact elastic unit cell"),
}

FULL_FACTORS = {"fdm_lame": [0.5, 1.0, 1.5, 2.0], "fdm_prandtl": [0.5, 1.0, 1.5, 2.0],
                "fdm_salencon": [0.5, 0.75, 1.0, 1.5], "fdm_patch": [1.0, 2.0, 4.0],
                "fdm_elastic_unit_cell": [0.5, 1.0, 2.0]}
QUICK_FACTORS = {"fdm_lame": [0.5, 1.0], "fdm_prandtl": [0.5, 1.0], "fdm_salencon": [0.5, 0.75],
                 "fdm_patch": [1.0, 2.0], "fdm_elastic_unit_cell": [0.5, 1.0]}


def run_case(ctx, name, factors):
    scene_file, error_of, definition, reference = CASES[name]
    base = ctx.load_toml(os.path.join(ctx.repo_root, "scenarios", scene_file))
    rows = []
    for f in factors:
        scene, zone_count = refine_grid(base, f)
        run_dir = os.path.join(ctx.out_dir, "runs", name, f"zone_scale_{runs.slug(f)}")
        path = os.path.join(run_dir, "scene.toml")
        runs.write_scenario(scene, path, f"scripts/bench_accuracy: scenarios/{scene_file} with every zone count "
                                         f"x {f} (grading ratios ^ 1/{f}): {zone_count} zones")
        out = runs.timed_run([os.path.join(ctx.bin_dir, "fdm_server"), "run", path, "--out", run_dir, "--quiet"],
                             os.path.join(run_dir, "run.log"), ctx.timeout_s)
        row = Row(name, "zone_scale", f, out.wall_time_s, error_definition=definition, reference=reference,
                  cpu_time_s=out.cpu_time_s)
        if not out.ok:
            row.status, row.note = "failed", f"exit {out.returncode}: {out.last_error}"
        else:
            with h5py.File(os.path.join(run_dir, "fdm.h5"), "r") as h5:
                row.error, detail = error_of(h5)
            row.note = f"{zone_count} zones; {detail}"
        ctx.report(row)
        rows.append(row)
    return rows
