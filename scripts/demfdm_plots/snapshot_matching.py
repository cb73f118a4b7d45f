"""Which DEM and FDM snapshot shows the state of which results.h5 interface profile (and so which settlement).

The FDM side writes, in this order: an FDM grid snapshot of the initial state (coupled cycle 0); then, whenever
the settlement passes one of the scenario's snapshot settlements, an interface profile /interface/NNNNNN
(attributes settlement, cycle) and an FDM grid snapshot, and asks the DEM side for a DEM snapshot in the same
cycle; at the end, a last profile, grid snapshot and DEM snapshot of the final state. The DEM side also writes a
snapshot of the column as built, before the first coupled cycle.

Matching rule:
  FDM  an FDM snapshot belongs to the profile whose `cycle` equals its own `cycle` attribute (the FDM model
       counts coupled cycles from 0).
  DEM  the DEM model's cycle counter includes the cycles spent building the column, so a DEM snapshot's
       coupled cycle is its `cycle` attribute minus that of DEM snapshot 000000 (the as-built state, coupled
       cycle 0); it belongs to the profile with that cycle.
  When no cycle matches (e.g. a resumed run whose counters restarted), the order decides: FDM snapshot k + 1
  and DEM snapshot k + 1 belong to profile k, as written.
The profile written at the target settlement and the final one fall on the same cycle when the run ends there:
one state, kept once (the first profile of that cycle).
"""
import os
from dataclasses import dataclass
from typing import Optional

import h5py

from .run_results import InterfaceProfile


@dataclass
class MatchedSnapshot:
    profile: InterfaceProfile
    dem_group: Optional[str]   # e.g. "/snapshots/000002" in dem.h5, or None
    fdm_group: Optional[str]   # in fdm.h5, or None

    @property
    def settlement(self):
        return self.profile.settlement


def _snapshot_cycles(path):
    """[(group path, cycle)] of an output file's /snapshots, in order; [] when the file or group is missing."""
    if not os.path.isfile(path):
        return []
    try:
        with h5py.File(path, "r") as f:
            if "snapshots" not in f:
                return []
            return [(f"/snapshots/{name}", int(f["snapshots"][name].attrs.get("cycle", -1)))
                    for name in sorted(f["snapshots"].keys())]
    except OSError:
        return []


def _match(profiles, snapshots, offset):
    """profile index -> group, by cycle (snapshot cycle - offset), else by order (snapshot k + 1 -> profile k)."""
    by_cycle = {}
    for group, cycle in snapshots:
        by_cycle.setdefault(cycle - offset, group)
    if all(p.cycle in by_cycle for p in profiles):
        return {i: by_cycle[p.cycle] for i, p in enumerate(profiles)}
    return {i: snapshots[i + 1][0] for i in range(len(profiles)) if i + 1 < len(snapshots)}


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
    dem = _snapshot_cycles(os.path.join(run_dir, "dem.h5"))
    fdm = _snapshot_cycles(os.path.join(run_dir, "fdm.h5"))
    dem_match = _match(profiles, dem, dem[0][1]) if dem else {}
    fdm_match = _match(profiles, fdm, 0) if fdm else {}
    return [MatchedSnapshot(p, dem_match.get(i), fdm_match.get(i)) for i, p in enumerate(profiles)]


def settlement_label(settlement_m):
    """File-name label of a settlement: millimetres to 0.1 mm, no trailing zeros ("5", "2.5")."""
    return f"{round(settlement_m * 1000.0, 1):g}"
