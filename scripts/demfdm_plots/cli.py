"""plot_results DIR [--measured CSV] [--untreated DIR2]: the figures of a coupled run, written to DIR/plots/.

Exit codes: 0 ok (figures whose inputs are missing are skipped with a note), 2 bad DIR or CSV, 1 other
failures."""
import argparse
import os
import sys
import traceback

from . import figure_style
from .errors import BadInput, SkippedPlot

EXIT_OK, EXIT_FAILURE, EXIT_BAD_INPUT = 0, 1, 2
FIXED_FIGURES = ("load_settlement.png", "stress_concentration.png", "bulging_profile.png")
PER_SNAPSHOT_PREFIXES = ("force_chains_", "shear_stress_")

DESCRIPTION = """\
Paper-quality figures of a coupled DEM-FDM stone-column run (the output directory DIR of `demfdm run`), written
to DIR/plots/:
  load_settlement.png         mean vertical stress under the footing against settlement: treated (footing,
                              column, clay), untreated (DIR/untreated/results.h5 or --untreated), --measured
  stress_concentration.png    n = stress on the column / stress on the clay, past the seating part
  force_chains_<s>mm.png      contact force chains of the column at each DEM snapshot after loading began
  shear_stress_<s>mm.png      shear stress sigma_xy of the clay on the deformed FDM grid at each FDM snapshot
  bulging_profile.png         lateral displacement of the column side against depth, per snapshot
<s> is the snapshot's settlement in mm. A figure whose inputs are missing (e.g. no DEM snapshots because the
DEM side was a mock) is skipped with a note."""

EPILOG = """\
measured data (--measured): a CSV file with a header line naming the columns settlement_mm and stress_kPa, then
one row per point; '#' lines and blank lines are skipped.
exit codes: 0 ok, 2 bad DIR or CSV, 1 other failures."""


def build_parser():
    p = argparse.ArgumentParser(prog="plot_results", description=DESCRIPTION, epilog=EPILOG,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dir", metavar="DIR", help="output directory of a coupled run (holds results.h5)")
    p.add_argument("--measured", metavar="CSV", help="measured load-settlement points to overlay")
    p.add_argument("--measured-label", metavar="TEXT", default="measured",
                   help="legend entry of the measured points (default: measured)")
    p.add_argument("--untreated", metavar="DIR2",
                   help="output directory of the untreated run (default: DIR/untreated when it has results.h5)")
    return p


def note(text):
    print(f"plot_results: {text}", file=sys.stderr, flush=True)


class Plotter:
    """Makes each figure in turn; a SkippedPlot only skips that one."""

    def __init__(self, out_dir):
        self.out_dir = out_dir
        self.written = []
        self.skipped = []

    def attempt(self, make, *args):
        try:
            path = make(*args)
        except SkippedPlot as e:
            self.skipped.append(str(e))
            note(f"skipped {e}")
            return
        if isinstance(path, list):
            self.written += path
        elif path:
            self.written.append(path)


def remove_earlier_figures(out_dir):
    """Our figures of an earlier plotting of DIR go first, so that DIR/plots/ shows this run only (a rerun
    with other snapshot settlements would leave figures of settlements it no longer has)."""
    for name in os.listdir(out_dir):
        if name in FIXED_FIGURES or (name.endswith("mm.png") and name.startswith(PER_SNAPSHOT_PREFIXES)):
            try:
                os.unlink(os.path.join(out_dir, name))
            except OSError:
                pass


def _dem_figures(run_dir, matched, title, out_dir):
    from .force_chains import plot_force_chains, read_force_network
    from .snapshot_matching import settlement_label
    dem_path = os.path.join(run_dir, "dem.h5")
    chosen = [m for m in matched if m.dem_group is not None and m.settlement > 0.0]
    if not os.path.isfile(dem_path) or not chosen:
        raise SkippedPlot("force_chains_*mm.png: no DEM snapshots after loading began in DIR/dem.h5 "
                          "(was the DEM side a mock?)")
    written, names = [], set()
    for m in chosen:
        name = f"force_chains_{settlement_label(m.settlement)}mm.png"
        if name in names:
            continue
        names.add(name)
        network = read_force_network(dem_path, m.dem_group)
        written.append(plot_force_chains(network, m.settlement, title, out_dir, name))
    return written


def _fdm_figures(run_dir, matched, title, out_dir):
    from .shear_stress import plot_shear_stress, read_shear_field, shear_scale
    from .snapshot_matching import settlement_label
    fdm_path = os.path.join(run_dir, "fdm.h5")
    chosen = [m for m in matched if m.fdm_group is not None and m.settlement > 0.0]
    if not os.path.isfile(fdm_path) or not chosen:
        raise SkippedPlot("shear_stress_*mm.png: no FDM snapshots after loading began in DIR/fdm.h5")
    fields = [read_shear_field(fdm_path, m.fdm_group) for m in chosen]
    scale = shear_scale(fields)
    written, names = [], set()
    for m, field in zip(chosen, fields):
        name = f"shear_stress_{settlement_label(m.settlement)}mm.png"
        if name in names:
            continue
        names.add(name)
        written.append(plot_shear_stress(field, m.profile, m.settlement, title, scale, out_dir, name))
    return written


def make_figures(args):
    from .bulging_profile import plot_bulging_profile
    from .load_settlement import plot_load_settlement
    from .measured_csv import read_measured_curve
    from .run_results import read_run_results
    from .snapshot_matching import match_snapshots
    from .stress_concentration import plot_stress_concentration

    run_dir = args.dir
    if not os.path.isdir(run_dir):
        raise BadInput(f"{run_dir}: no such directory")
    results = read_run_results(os.path.join(run_dir, "results.h5"))
    measured = read_measured_curve(args.measured) if args.measured else None
    untreated = None
    if args.untreated:
        untreated = read_run_results(os.path.join(args.untreated, "results.h5"),
                                     need_history_columns=("settlement", "stress_total"))
    elif os.path.isfile(os.path.join(run_dir, "untreated", "results.h5")):
        # Found, not asked for: an unreadable one (an untreated run that failed) only loses its curve.
        try:
            untreated = read_run_results(os.path.join(run_dir, "untreated", "results.h5"),
                                         need_history_columns=("settlement", "stress_total"))
        except BadInput as e:
            note(f"untreated run left out: {e}")
    out_dir = os.path.join(run_dir, "plots")
    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as e:
        raise BadInput(f"{out_dir}: cannot create the directory: {e.strerror}") from None

    remove_earlier_figures(out_dir)
    figure_style.apply_style()
    plotter = Plotter(out_dir)
    if untreated is None:
        note("no untreated run (DIR/untreated/results.h5 or --untreated): load_settlement.png shows the treated "
             "cell only")
    plotter.attempt(plot_load_settlement, results, out_dir, untreated, measured, args.measured_label)
    plotter.attempt(plot_stress_concentration, results, out_dir)
    plotter.attempt(plot_bulging_profile, results, out_dir)
    matched = match_snapshots(run_dir, results.profiles)
    plotter.attempt(_dem_figures, run_dir, matched, results.title, out_dir)
    plotter.attempt(_fdm_figures, run_dir, matched, results.title, out_dir)
    note(f"{len(plotter.written)} figure(s) in {out_dir}"
         + (f", {len(plotter.skipped)} skipped" if plotter.skipped else ""))
    return plotter


def main(argv):
    args = build_parser().parse_args(argv)
    try:
        make_figures(args)
    except BadInput as e:
        note(f"error: {e}")
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        note("interrupted")
        return EXIT_FAILURE
    except Exception as e:  # a figure that fails for another reason: say where, exit 1
        traceback.print_exc(file=sys.stderr)
        note(f"failed: {type(e).__name__}: {e}")
        return EXIT_FAILURE
    return EXIT_OK
