"""ensemble_results DIR --min-packings N --max-packings M --target-half-width X [--wall-time S]: the results of
the packings of DIR so far (DIR/packings.csv, DIR/packings/<name>/results.h5, DIR/untreated/results.h5) as an
ensemble: DIR/summary.json and DIR/results.h5, and the stopping rule's verdict (summary.json "stopping_rule":
"stop" true when K is enough or max_packings packings have run). scripts/demfdm ensemble runs it after each
batch of packings.

Exit codes: 0 ok, 2 DIR is not an ensemble's output (or a setting out of range), 1 other failures."""
import argparse
import math
import os
import sys

from demfdm_plots.errors import BadInput

from . import ensemble_outputs, packing_curves, stopping_rule
from .ensemble_band import mean_and_band

EXIT_OK, EXIT_FAILURE, EXIT_BAD_INPUT = 0, 1, 2


def note(text):
    print(f"ensemble_results: {text}", file=sys.stderr, flush=True)


def build_parser():
    p = argparse.ArgumentParser(prog="ensemble_results", description=__doc__.partition("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dir", metavar="DIR", help="output directory of scripts/demfdm ensemble")
    p.add_argument("--min-packings", type=int, required=True, metavar="N")
    p.add_argument("--max-packings", type=int, required=True, metavar="M")
    p.add_argument("--target-half-width", type=float, required=True, metavar="X",
                   help="largest half width of n's band at the final settlement, as a fraction of n")
    p.add_argument("--wall-time", type=float, default=None, metavar="S", help="the ensemble's wall time so far")
    return p


def _check_rule(args):
    # The options carry the [ensemble] keys of the same names.
    problems = stopping_rule.settings_problems(args.min_packings, args.max_packings, args.target_half_width)
    if problems:
        raise BadInput("; ".join(problems))


def bands_of(ensemble):
    """quantity -> Band over the packings (None for every quantity when fewer than 2 completed)."""
    if len(ensemble.names) < 2:
        return {name: None for name in ensemble.curves}
    return {name: mean_and_band(curve) for name, curve in ensemble.curves.items()}


def headline(document):
    """One line: K, n with its band, the improvement factor, the verdict."""
    n = document.get("stress_concentration_ratio")
    text = f"K = {document['packings']} packing(s) at {1e3 * document['final_settlement_m']:.2f} mm"
    if n and n.get("mean") is not None:
        text += f": n = {n['mean']:.3g} +- {n['half_width']:.2g} (95 %)"
    column = document.get("stress_column_Pa")
    if (not n or n.get("mean") is None) and column and column.get("mean") is not None:
        # A column-only footing covers no clay: no n, the column's own stress instead.
        text += f": column stress {column['mean'] / 1e3:.1f} +- {column['half_width'] / 1e3:.2g} kPa (95 %)"
    factor = document.get("improvement_factor")
    if factor and factor.get("mean") is not None:
        text += f", improvement factor {factor['mean']:.3g} +- {factor['half_width']:.2g}"
    total = document.get("stress_total_Pa")
    if total and total.get("mean") is not None:
        text += f", total stress {total['mean'] / 1e3:.1f} +- {total['half_width'] / 1e3:.2g} kPa"
    return text + "; " + document["stopping_rule"]["reason"]


def main(argv):
    args = build_parser().parse_args(argv)
    try:
        _check_rule(args)
        ensemble = packing_curves.read_ensemble(args.dir, note)
    except BadInput as e:
        note(str(e))
        return EXIT_BAD_INPUT
    bands = bands_of(ensemble)
    # The rule is on n; a column-only footing covers no clay, so it has no n: then on the column's stress (the
    # plate's), the quantity that footing measures.
    ruled = "stress_concentration_ratio"
    n_band = bands.get(ruled)
    if n_band is None or not math.isfinite(float(n_band.mean[-1])):
        ruled = "stress_column"
        n_band = bands.get(ruled)
    n_mean = float(n_band.mean[-1]) if n_band is not None else float("nan")
    n_half = float(n_band.half_width[-1]) if n_band is not None else float("nan")
    verdict = stopping_rule.verdict(n_mean, n_half, len(ensemble.names), len(ensemble.rows), args.min_packings,
                                    args.max_packings, args.target_half_width)
    rule = {"min_packings": args.min_packings, "max_packings": args.max_packings,
            "target_half_width": args.target_half_width, "quantity": ruled}
    document = ensemble_outputs.summary_document(ensemble, bands, verdict, rule, args.wall_time)
    ensemble_outputs.write_results(os.path.join(args.dir, "results.h5"), ensemble, bands, document)
    ensemble_outputs.write_summary(os.path.join(args.dir, "summary.json"), document)
    note(headline(document))
    return EXIT_OK
