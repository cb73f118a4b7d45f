"""Opening the files of an output directory for reading, with the one-line BadInput (exit 2) that says which
file and what it should have been."""
import csv
import os

import h5py

from .errors import BadInput


def open_hdf5(path, what):
    """`path` opened read-only; `what` names the directory it belongs to, e.g. "a coupled run"."""
    if not os.path.isfile(path):
        raise BadInput(f"{path}: no such file (not the output directory of {what}?)")
    try:
        return h5py.File(path, "r")
    except OSError as e:
        raise BadInput(f"{path}: not a readable HDF5 file: {e}") from None


def read_csv_rows(path, what, key_column):
    """The rows of a CSV table with a header line as dicts (column name -> text); BadInput when it cannot be
    read or has rows without `key_column`. An empty table (header only) gives []."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise BadInput(f"{path}: cannot read: {e.strerror} (not the output directory of {what}?)") from None
    if rows and key_column not in rows[0]:
        raise BadInput(f"{path}: no '{key_column}' column")
    return rows
