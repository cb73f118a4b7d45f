#!/usr/bin/python3
"""finite_check.py FILE.h5 ...: prints the first dataset (or attribute) holding NaN or Inf in the given HDF5
files and exits 1; exits 0 when every number is finite, 2 when a file cannot be read. Run by the stability
map under Debian's /usr/bin/python3 (h5py, numpy), so that a run which exits 0 with NaN in its histories or
snapshots is caught even where summary.json looks fine."""
import sys

import h5py
import numpy as np


def first_non_finite(path):
    found = []

    def visit(name, obj):
        if found:
            return
        for key, value in obj.attrs.items():
            a = np.asarray(value)
            if a.dtype.kind == "f" and not np.all(np.isfinite(a)):
                found.append(f"{path}:/{name} attribute {key}")
                return
        if isinstance(obj, h5py.Dataset) and obj.dtype.kind == "f":
            data = obj[()]
            if not np.all(np.isfinite(data)):
                found.append(f"{path}:/{name}")

    with h5py.File(path, "r") as f:
        visit("", f)
        f.visititems(visit)
    return found[0] if found else None


def main(paths):
    for path in paths:
        try:
            where = first_non_finite(path)
        except OSError as e:
            print(f"{path}: cannot read: {e}")
            return 2
        if where:
            print(where)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
