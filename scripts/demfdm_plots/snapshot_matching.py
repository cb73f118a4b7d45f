"""Which DEM and FDM snapshot shows the state of which results.h5 interface profile (and so which settlement).

The FDM side writes, in this order: an FDM grid snapshot of the initial state (coupled cycle 0); then, whenever
the settlement passes one of the scenario's snapshot settlements, an interface profile /interface/NNNNNN
(attributes settlement, cycle) and an FDM grid snapshot, and asks the DEM side for a DEM snapshot in the same
cycle; at the end, a last profile, grid snapshot and DEM snapshot of the final state. The DEM side also writes a
snapshot of the column as built, before the first coupled cycle.

Matching rule (the same for both files): a snapshot shows the state of an interface profile when the positions it
holds for the interface contain every point of the profile exactly (to POSITION_TOLERANCE): the FDM snapshot's
node_position has the clay's side nodes themselves, and the DEM walls follow those nodes, so the DEM snapshot's
walls/node_position holds the very same numbers. The cycle attributes choose the candidate first:
  FDM  the FDM model counts coupled cycles from 0: the snapshot whose `cycle` equals the profile's;
  DEM  the DEM model's counter includes the cycles spent building the column: the snapshot whose `cycle` minus
       that of DEM snapshot 000000 (the as-built state, coupled cycle 0) equals the profile's.
When the candidate's positions disagree (e.g. a resumed run, whose output files restart with the state at the
checkpoint), every snapshot is searched for one whose positions do agree; a profile no snapshot shows gets none.
The profile written at the target settlement and the final one fall on the same cycle when the run ends there:
one state, kept once (the first profile of that cycle).
"""
import os
from dataclasses import dataclass
from typing import Optional

import h5py
import numpy as np

from .run_results import InterfaceProfile


@dataclass
class MatchedSnapshot:
    profile: InterfaceProfile
    dem_group: Optional[str]   # e.g. "/snapshots/000002" in dem.h5, or None
    fdm_group: Optional[str]   # in fdm.h5, or None

    @property
    def settlement(self):
        return self.profile.settlement


POSITION_TOLERANCE = 1e-9   # m; the positions agree bit for bit, and move micrometres between snapshots


def _snapshots(path, positions):
    """[(group path, cycle, positions [n, 2])] of an output file's /snapshots, in order; [] when the file or the
    group is missing. `positions`: the dataset of the interface positions inside a snapshot group."""
    if not os.path.isfile(path):
        return []
    try:
        with h5py.File(path, "r") as f:
            if "snapshots" not in f:
                return []
            found = []
            for name in sorted(f["snapshots"].keys()):
                g = f["snapshots"][name]
                xy = np.asarray(g[positions][()], dtype=float).reshape(-1, 2) if positions in g else \
                    np.zeros((0, 2))
                found.append((f"/snapshots/{name}", int(g.attrs.get("cycle", -1)), xy))
            return found
    except OSError:
        return []


def shows_profile(positions, profile):
    """Whether every point of the profile is one of `positions` [n, 2]."""
    if len(positions) == 0 or len(profile.x) == 0:
        return False
    for x, y in zip(profile.x, profile.y):
        if np.min(np.hypot(positions[:, 0] - x, positions[:, 1] - y)) > POSITION_TOLERANCE:
            return False
    return True


def _match(profiles, snapshots, offset):
    """profile index -> group: the snapshot of the profile's cycle (snapshot cycle - offset) if it shows the
    profile, else the first snapshot that does."""
    by_cycle = {}
    for group, cycle, xy in snapshots:
        by_cycle.setdefault(cycle - offset, (group, xy))
    found = {}
    for i, p in enumerate(profiles):
        candidate = by_cycle.get(p.cycle)
        if candidate is not None and shows_profile(candidate[1], p):
            found[i] = candidate[0]
            continue
        for group, _, xy in snapshots:
            if shows_profile(xy, p):
                found[i] = group
                break
    return found


def distinct_profiles(profiles):
    """The profiles with one per cycle (the first), in order."""
    seen, kept = set(), []
    for p in profiles:
        if p.cycle in seen:
            continue
        seen.add(p.cycle)
        kept.append(p)
    return kept


def match_snapshots(run_dir, profiles):
    """One MatchedSnapshot per distinct interface profile, in order of settlement snapshots."""
    profiles = distinct_profiles(profiles)
    dem = _snapshots(os.path.join(run_dir, "dem.h5"), "walls/node_position")
    fdm = _snapshots(os.path.join(run_dir, "fdm.h5"), "node_position")
    dem_match = _match(profiles, dem, dem[0][1]) if dem else {}
    fdm_match = _match(profiles, fdm, 0) if fdm else {}
    return [MatchedSnapshot(p, dem_match.get(i), fdm_match.get(i)) for i, p in enumerate(profiles)]


def settlement_label(settlement_m):
    """File-name label of a settlement: millimetres to 0.1 mm, no trailing zeros ("5", "2.5")."""
    return f"{round(settlement_m * 1000.0, 1):g}"
