"""results.h5 of the FDM side of a coupled run (or of an untreated run): the history, the cell's geometry, the
column-side profiles and the scenario's title."""
import os
import textwrap
import tomllib
from dataclasses import dataclass, field

import h5py
import numpy as np

from .errors import BadInput
from .loading_branch import values_at_settlements
from .output_files import open_hdf5

HISTORY_COLUMNS = ("cycle", "time", "settlement", "stress_total", "stress_column", "stress_clay")


def _text(value):
    return value.decode("utf-8", "replace") if isinstance(value, bytes) else str(value)


@dataclass
class InterfaceProfile:
    """Column-side node positions (m), bottom to top, at one snapshot."""
    index: int
    settlement: float   # m
    cycle: int
    x: np.ndarray
    y: np.ndarray
    # The column side's outward displacement averaged over the run's bulging window (m, against depth below the
    # top, m), as fdm_server computes it; None in files written before it did.
    averaged_depth: np.ndarray = None
    averaged_bulging: np.ndarray = None


@dataclass
class RunResults:
    path: str
    title: str                      # the scenario's title (or its file name)
    history: dict                   # column name -> numpy array (SI units)
    geometry: dict                  # /geometry attributes (m)
    profiles: list = field(default_factory=list)   # InterfaceProfile, in snapshot order

    @property
    def column_half_width(self):
        return float(self.geometry.get("column_half_width", 0.0))


def scenario_title(attrs, fallback):
    """The scenario's `title` key from the scenario text stored on "/", else its file name, else `fallback`."""
    text = attrs.get("scenario")
    if text is not None:
        try:
            title = tomllib.loads(_text(text)).get("title")
            if isinstance(title, str) and title.strip():
                return title.strip()
        except tomllib.TOMLDecodeError:
            pass
    source = attrs.get("scenario_file")
    if source is not None and _text(source).strip():
        return os.path.basename(_text(source))
    return fallback


def wrapped_title(title, width):
    return "\n".join(textwrap.wrap(title, width=max(width, 20)))


def read_run_results(path, need_history_columns=HISTORY_COLUMNS):
    """Reads results.h5. Raises BadInput when the file is missing, not HDF5 or lacks the history."""
    with open_hdf5(path, "a coupled run") as f:
        if "history" not in f:
            raise BadInput(f"{path}: no /history group")
        missing = [c for c in need_history_columns if c not in f["history"]]
        if missing:
            raise BadInput(f"{path}: /history lacks {', '.join(missing)}")
        history = {name: np.asarray(ds[()], dtype=float).ravel() for name, ds in f["history"].items()
                   if isinstance(ds, h5py.Dataset) and ds.ndim == 1}
        lengths = {len(history[c]) for c in need_history_columns}
        if len(lengths) != 1:
            raise BadInput(f"{path}: /history columns of different lengths")
        geometry = {k: float(v) for k, v in f["geometry"].attrs.items()} if "geometry" in f else {}
        profiles = []
        if "interface" in f:
            for name in sorted(f["interface"].keys()):
                g = f["interface"][name]
                if "x" not in g or "y" not in g:
                    continue
                profiles.append(InterfaceProfile(index=int(name) if name.isdigit() else len(profiles),
                                                 settlement=float(g.attrs.get("settlement", np.nan)),
                                                 cycle=int(g.attrs.get("cycle", -1)),
                                                 x=np.asarray(g["x"][()], dtype=float),
                                                 y=np.asarray(g["y"][()], dtype=float),
                                                 averaged_depth=_optional_array(g, "averaged_depth"),
                                                 averaged_bulging=_optional_array(g, "averaged_bulging")))
            if "bulging_window" in f["interface"].attrs:
                geometry["bulging_window"] = float(f["interface"].attrs["bulging_window"])
        title = scenario_title(dict(f.attrs), os.path.basename(os.path.dirname(os.path.abspath(path))))
    return RunResults(path=path, title=title, history=history, geometry=geometry, profiles=profiles)


def _optional_array(group, name):
    return np.asarray(group[name][()], dtype=float) if name in group else None


def value_at_settlement(results, column, settlement):
    """`column` of the history interpolated at `settlement` (m) on the loading branch (the first pass of the
    settlement through that value); NaN when the run never got there."""
    h = results.history
    return float(values_at_settlements(h["settlement"], h[column], settlement)[0])
