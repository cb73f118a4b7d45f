"""What an ensemble writes: DIR/summary.json (the ensemble's mean and band at the final settlement, K, the
stopping rule's verdict, each packing's own values) and DIR/results.h5 (/ensemble: the settlement axis, mean,
band and per-packing curves of each quantity). Both are written to a temporary name and renamed, so a reader
never sees half a file."""
import json
import math
import os

import h5py
import numpy as np

QUANTITIES = {  # name in the outputs: (unit, what it is)
    "stress_total": ("Pa", "mean vertical stress under the footing, treated cell"),
    "stress_column": ("Pa", "mean vertical stress on the column's top"),
    "stress_clay": ("Pa", "mean vertical stress on the clay under the footing"),
    "stress_concentration_ratio": ("-", "n = stress_column / stress_clay"),
    "improvement_factor": ("-", "treated stress_total / untreated stress_total at the same settlement"),
}
BAND_TEXT = ("Student-t {c:g} % confidence interval of the ensemble mean: mean +- t_(0.975, K-1) s / sqrt(K), "
             "s the sample standard deviation over the K packings (divisor K-1); curves interpolated onto a "
             "common settlement axis (0 to the smallest final settlement) before averaging")


def _finite(value):
    value = float(value)
    return value if math.isfinite(value) else None


def _json_key(name):
    return f"{name}_Pa" if QUANTITIES[name][0] == "Pa" else name


def final_values(band):
    """The band's numbers at the last point of the axis (the final settlement)."""
    return {"mean": _finite(band.mean[-1]), "half_width": _finite(band.half_width[-1]),
            "lower": _finite(band.lower[-1]), "upper": _finite(band.upper[-1]), "std": _finite(band.std[-1])}


def summary_document(ensemble, bands, verdict, rule, wall_time):
    """The ensemble's summary.json as a dict. `bands`: quantity -> Band (None when K < 2), `rule`: the
    [ensemble] settings, `wall_time`: s of the whole ensemble so far (None when not known)."""
    k = len(ensemble.names)
    any_band = next((b for b in bands.values() if b is not None), None)
    document = {
        "kind": "ensemble",
        "packings": k,
        "packings_run": len(ensemble.rows),
        "final_settlement_m": _finite(ensemble.settlement[-1]),
        "confidence": any_band.confidence if any_band else None,
        "t_quantile": any_band.t_quantile if any_band else None,
        "band": BAND_TEXT.format(c=100 * (any_band.confidence if any_band else 0.95)),
    }
    for name in QUANTITIES:
        if name in bands:
            document[_json_key(name)] = final_values(bands[name]) if bands[name] is not None else None
    if ensemble.untreated_stress_total is not None:
        document["untreated_stress_total_Pa"] = _finite(ensemble.untreated_stress_total[-1])
    document["stopping_rule"] = dict(rule, half_width_ratio=_finite(verdict.half_width_ratio), met=verdict.met,
                                     stop=verdict.stop, reason=verdict.reason)
    document["wall_time_s"] = wall_time
    included = {name: i for i, name in enumerate(ensemble.names)}
    document["per_packing"] = []
    for row in ensemble.rows:
        entry = {"name": row.name, "seed": row.seed, "exit_code": row.exit_code, "completion": row.completion,
                 "included": row.name in included, "wall_time_s": _finite(row.wall_time), "cycles": row.cycles}
        if row.name in included:
            for name, curve in ensemble.curves.items():
                entry[_json_key(name)] = _finite(curve[included[row.name], -1])
        document["per_packing"].append(entry)
    return document


def write_summary(path, document):
    with open(path + ".tmp", "w", encoding="utf-8") as f:
        json.dump(document, f, indent=2)
        f.write("\n")
    os.replace(path + ".tmp", path)


def write_results(path, ensemble, bands, document):
    """DIR/results.h5 with the group /ensemble: settlement (m), and per quantity a group with mean, lower,
    upper, half_width, std (P) and per_packing (K x P, rows in the order of /ensemble/packing_names)."""
    with h5py.File(path + ".tmp", "w") as f:
        g = f.create_group("ensemble")
        g.attrs["packings"] = len(ensemble.names)
        g.attrs["band"] = document["band"]
        if document["confidence"] is not None:
            g.attrs["confidence"] = document["confidence"]
            g.attrs["t_quantile"] = document["t_quantile"]
        g.attrs["title"] = ensemble.title
        g.attrs["stopping_rule"] = json.dumps(document["stopping_rule"])
        g.create_dataset("settlement", data=ensemble.settlement).attrs["unit"] = "m"
        g.create_dataset("packing_names", data=np.array(ensemble.names, dtype=h5py.string_dtype()))
        g.create_dataset("packing_seeds", data=np.array(ensemble.seeds, dtype=np.int64))
        if ensemble.untreated_stress_total is not None:
            g.create_dataset("untreated_stress_total", data=ensemble.untreated_stress_total).attrs["unit"] = "Pa"
        for name, curve in ensemble.curves.items():
            q = g.create_group(name)
            q.attrs["unit"], q.attrs["description"] = QUANTITIES[name]
            q.create_dataset("per_packing", data=curve)
            band = bands.get(name)
            if band is not None:
                for field in ("mean", "lower", "upper", "half_width", "std"):
                    q.create_dataset(field, data=getattr(band, field))
    os.replace(path + ".tmp", path)
