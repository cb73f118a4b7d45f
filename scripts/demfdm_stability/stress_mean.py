#!/usr/bin/python3
"""stress_mean.py RESULTS.h5: prints, as JSON, the mean footing stresses of a coupled run over the second half of
its settlement ({"stress_total_mean_Pa": ..., "stress_column_mean_Pa": ...}; exit 2 when the file cannot be
read). The final value of the small cell's column stress is one sample of a signal that a few force chains under
the plate make noisy (it touches zero now and then), so the map also compares runs by these means. Run by the
stability map under Debian's /usr/bin/python3 (h5py, numpy)."""
import json
import sys

import h5py
import numpy as np


def second_half_means(path):
    with h5py.File(path, "r") as f:
        h = f["history"]
        settlement = np.asarray(h["settlement"][()], dtype=float)
        total = np.asarray(h["stress_total"][()], dtype=float)
        column = np.asarray(h["stress_column"][()], dtype=float)
    if settlement.size == 0:
        return {}
    late = settlement > 0.5 * settlement.max()
    if not late.any():
        return {}
    return {"stress_total_mean_Pa": float(total[late].mean()), "stress_column_mean_Pa": float(column[late].mean())}


def main(argv):
    try:
        print(json.dumps(second_half_means(argv[0])))
    except (OSError, KeyError, IndexError) as e:
        print(f"{argv[0] if argv else '(no file)'}: cannot read: {e}")
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
