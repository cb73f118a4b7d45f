"""The command line of scripts/demfdm: run, resume and validate."""
import argparse
import errno
import json
import math
import os
import shlex
import shutil
import sys
import tempfile

from . import (coupled_run, ensemble, plot_step, resume_check, scenario_file, server_validation, sweep,
               untreated_reference)
from .console import Console
from .errors import EXIT_MEANINGS, EXIT_OK, EXIT_RUNTIME_FAILURE, EXIT_USAGE_ERROR, OrchestratorError
from .output_lock import OutputLock
from .progress_display import ProgressDisplay
from .supervisor import describe_exit
from .untreated_reference import UNTREATED_DIR

DEFAULT_SCENARIO = os.path.join("scenarios", "stone_column_unit_cell.toml")
DEFAULT_IO_TIMEOUT_S = 30.0
RUN_RECORD = "run.json"
# A directory that cannot be written at all is a usage error (exit 2); running out of space is exit 1.
UNWRITABLE_ERRNOS = (errno.EROFS, errno.EACCES, errno.EPERM)

DESCRIPTION = """\
demfdm: runs a coupled DEM-FDM analysis of a stone column in soft clay. The DEM side (dem_server: the
particles of the column) and the FDM side (fdm_server: the clay) are two programs that talk over the
versioned protocol of protocol/SPEC.md; this script only launches them, shows progress and collects the
exit codes. It computes nothing itself."""

EPILOG = """\
subcommands:
  run [SCENARIO.toml] --out DIR   validate, then run both sides (default scenario:
                                  scenarios/stone_column_unit_cell.toml of this repository)
  resume DIR                      restart both sides from their last checkpoint in DIR (each gets --resume)
  validate SCENARIO.toml          only check the scenario (TOML syntax, [quick] keys, each server's checks)
  sweep SWEEP.toml --out DIR      variants of a scenario, several coupled runs at once over Open MPI
                                  (--np N here, or mpirun -np N scripts/demfdm sweep ...): DIR/sweep.csv
  ensemble [SCENARIO.toml] --out DIR
                                  the scenario over K packings (dem.seed, seed + 1, ...) run as sweep
                                  variants, K by a stopping rule ([ensemble] keys): mean and 95 % band of
                                  the curves, n and the improvement factor in DIR/summary.json, results.h5
  Each has its own --help.

what lands in DIR:
  scenario.toml   the scenario both sides ran (a copy, or with --quick the [quick] overrides applied)
  .lock           held (flock) by the run, resume or sweep using DIR, with its pid; free once it has ended
  session.token   random session token, mode 0600; both sides must present it in the handshake
  dem.log fdm.log each side's stderr (and stdout lines other than progress events)
  mpirun.log      (mpi transport) mpirun's own messages
  pids.json       pids of the orchestrator and of both sides while they run
  run.json        the launch settings, reused by `demfdm resume DIR`, and how the last launch ended
                  ("last_result": exit codes; a negative side code is the signal that ended it)
  untreated/      after a successful run: the untreated reference, the same cell's clay alone (no column,
                  same clay and loading, same time step per cycle), `fdm_server run DIR/scenario.toml --out
                  DIR/untreated --time-step DT`; skipped with --no-untreated or a swapped FDM side
  plots/          after a successful run: the figures of scripts/plot_results DIR (skipped with --no-plots)
  plus whatever the servers write there (--out DIR): histories, snapshots, checkpoints, plots.

exit codes (the root cause's: the side that failed first with its own fault, printed as "first failure:";
the other side is ended 2 s after it; a side ended by a signal counts as 1):
  0 ok (also a run interrupted with Ctrl-C in which both sides ended cleanly)
  1 numerical or runtime failure; also a file of DIR that cannot be written (disk full: "error:" names it)
  2 usage or scenario error (nothing was launched when the check before the launch failed); also: DIR in use
    by another run, resume, or sweep (its pid is named; nothing of it is touched); DIR not writable at all
    (read-only, permission); resume without a readable checkpoint pair, or with a scenario.toml other than
    the checkpoint's (DIR is left exactly as it was)
  3 protocol or peer error (e.g. the other side died or went silent for --io-timeout)

swapping a side:
  --dem-cmd 'COMMAND' / --fdm-cmd 'COMMAND' replace a side by any program with the fixed server command line
  of protocol/SPEC.md section 8 (split like a shell would; the orchestrator appends --listen/--connect ADDR
  --token-file F --io-timeout S --scene F --out DIR). Example: --dem-cmd 'build/bin/mock_dem' runs the
  FDM side against the mock DEM side. A swapped side is not asked to validate the scenario.

Ctrl-C: the FDM side is asked to stop (it ends the session with SHUTDOWN interrupted, both sides exit); after
io-timeout + 10 s both are terminated. Press Ctrl-C twice to terminate at once. A side that outlives its peer
by io-timeout + 10 s is terminated and counted as a failure.
"""


def _io_timeout(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not 0.05 <= value <= 86400:
        raise argparse.ArgumentTypeError(f"{text} is out of range; allowed 0.05 to 86400 seconds")
    return value


def _add_side_options(p, repo_root, defaults_from_run=False):
    suffix = " (default: as in DIR/run.json, else our own server)" if defaults_from_run else ""
    p.add_argument("--dem-cmd", metavar="COMMAND",
                   help="command for the DEM side instead of dem_server" + suffix)
    p.add_argument("--fdm-cmd", metavar="COMMAND",
                   help="command for the FDM side instead of fdm_server" + suffix)
    p.add_argument("--bin-dir", metavar="DIR",
                   help="where our own dem_server and fdm_server are (default: "
                        f"{os.path.join('build', 'bin')} of this repository)")


def _add_launch_options(p, defaults_from_run=False):
    suffix = " (default: as in DIR/run.json)" if defaults_from_run else ""
    p.add_argument("--transport", choices=coupled_run.TRANSPORTS, default=None,
                   help="how the sides talk: tcp on 127.0.0.1 (default), unix socket in DIR, or one mpirun "
                        "MPMD job" + suffix)
    p.add_argument("--io-timeout", type=_io_timeout, default=None, metavar="S",
                   help=f"seconds a silent peer is tolerated by each side (default {DEFAULT_IO_TIMEOUT_S:g})"
                        + suffix)
    p.add_argument("--no-plots", action="store_true", help="do not run scripts/plot_results after the run")
    p.add_argument("--no-untreated", action="store_true",
                   help="do not run the untreated reference (the clay alone, DIR/untreated) after the run")


def build_parser(repo_root):
    parser = argparse.ArgumentParser(prog="demfdm", description=DESCRIPTION, epilog=EPILOG,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", metavar="{run,resume,validate,sweep,ensemble}")

    run = sub.add_parser("run", help="validate a scenario and run both sides",
                         formatter_class=argparse.RawDescriptionHelpFormatter,
                         description="Validates SCENARIO.toml, writes DIR/scenario.toml and DIR/session.token,\n"
                                     "launches the DEM side (listening) and the FDM side (connecting), shows\n"
                                     "progress and returns the root cause's exit code.", epilog=EPILOG)
    run.add_argument("scenario", nargs="?", metavar="SCENARIO.toml",
                     help=f"scenario file (default: {DEFAULT_SCENARIO} of this repository)")
    run.add_argument("--out", required=True, metavar="DIR", help="output directory (created if needed)")
    run.add_argument("--quick", action="store_true",
                     help="apply the scenario's [quick] table: dotted keys overriding values of the same "
                          "scenario, e.g. \"dem.column.particle_count\" = 300")
    _add_launch_options(run)
    _add_side_options(run, repo_root)

    resume = sub.add_parser("resume", help="restart a run from its last checkpoint",
                            description="Relaunches the pair of DIR (DIR/scenario.toml, DIR/session.token, the "
                                        "settings in DIR/run.json) with --resume appended to both commands.")
    resume.add_argument("dir", metavar="DIR", help="output directory of an earlier `demfdm run`")
    _add_launch_options(resume, defaults_from_run=True)
    _add_side_options(resume, repo_root, defaults_from_run=True)

    validate = sub.add_parser("validate", help="only check a scenario",
                              description="Checks that SCENARIO.toml is TOML, that its [quick] keys exist (with "
                                          "--quick), and asks dem_server and fdm_server to validate it "
                                          "(`SERVER validate SCENE`). Exit 0 valid, 2 invalid.")
    validate.add_argument("scenario", metavar="SCENARIO.toml")
    validate.add_argument("--quick", action="store_true", help="also check the scenario with [quick] applied")
    _add_side_options(validate, repo_root)

    sweeping = sub.add_parser("sweep", help="run the variants of a sweep file, N/2 coupled runs at a time",
                              formatter_class=argparse.RawDescriptionHelpFormatter,
                              description=sweep.__doc__.partition("\n\n")[2])
    sweeping.add_argument("sweep", metavar="SWEEP.toml", help="sweep file (base scenario, variants)")
    sweeping.add_argument("--out", required=True, metavar="DIR", help="output directory (created if needed)")
    sweeping.add_argument("--np", type=int, default=2, metavar="N",
                          help="MPI ranks when this script starts mpirun itself (even; N/2 variants at a time; "
                               "default 2); ignored under mpirun, whose -np counts")
    sweeping.add_argument("--io-timeout", type=_io_timeout, default=None, metavar="S",
                          help="seconds a silent peer is tolerated by each side (default: the sweep file's "
                               f"io_timeout, else {DEFAULT_IO_TIMEOUT_S:g})")
    sweeping.add_argument("--bin-dir", metavar="DIR",
                          help="where dem_server, fdm_server and demfdm_sweep are (default: build/bin of this "
                               "repository)")
    sweeping.add_argument("--no-plots", action="store_true",
                          help="do not draw DIR/sweep_load_settlement.png (scripts/plot_sweep DIR)")
    _add_ensemble_parser(sub)
    return parser


def _add_ensemble_parser(sub):
    p = sub.add_parser("ensemble", help="the scenario over K packings: mean and 95 %% band, K by a stopping rule",
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       description=ensemble.__doc__.partition("\n\n")[2])
    p.add_argument("scenario", nargs="?", metavar="SCENARIO.toml",
                   help=f"scenario file (default: {DEFAULT_SCENARIO} of this repository)")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory (created if needed)")
    p.add_argument("--quick", action="store_true", help="apply the scenario's [quick] table first")
    p.add_argument("--np", type=int, default=None, metavar="N",
                   help="MPI ranks (even; N/2 packings at a time; default: two per core of this machine)")
    p.add_argument("--min-packings", type=int, default=None, metavar="K",
                   help="ensemble.min_packings (default: the scenario's, else 3)")
    p.add_argument("--max-packings", type=int, default=None, metavar="K",
                   help="ensemble.max_packings (default: the scenario's, else 32)")
    p.add_argument("--target-half-width", type=float, default=None, metavar="X",
                   help="ensemble.target_half_width (default: the scenario's, else 0.1)")
    p.add_argument("--io-timeout", type=_io_timeout, default=None, metavar="S",
                   help=f"seconds a silent peer is tolerated by each side (default {DEFAULT_IO_TIMEOUT_S:g})")
    p.add_argument("--bin-dir", metavar="DIR",
                   help="where dem_server, fdm_server and demfdm_sweep are (default: build/bin of this repository)")
    p.add_argument("--no-plots", action="store_true", help="do not draw DIR/plots (scripts/plot_ensemble DIR)")
    p.add_argument("--no-untreated", action="store_true",
                   help="do not run the untreated reference (no improvement factor)")


def side_command(label, override, bin_dir):
    """(argv, is_our_own_server) for one side."""
    option = f"--{label}-cmd"
    if override is not None:
        try:
            argv = shlex.split(override)
        except ValueError as e:
            raise OrchestratorError(f"{option}: cannot split {override!r}: {e}") from None
        if not argv:
            raise OrchestratorError(f"{option}: empty command")
        program = argv[0]
        if os.sep in program:
            if not (os.path.isfile(program) and os.access(program, os.X_OK)):
                raise OrchestratorError(f"{option}: {program}: no such executable file")
            argv[0] = os.path.abspath(program)  # so DIR/run.json still names it from another directory
        elif shutil.which(program) is None:
            raise OrchestratorError(f"{option}: {program}: command not found on PATH")
        return argv, False
    path = os.path.join(bin_dir, f"{label}_server")
    if not (os.path.isfile(path) and os.access(path, os.X_OK)):
        raise OrchestratorError(f"{path}: not built (cmake --build build --target {label}_server), "
                                f"or pass {option} 'COMMAND'")
    return [path], True


def _refuse_continuum_column(scene):
    """A scene whose column is in the FDM grid (column.model = "continuum") has nothing to couple: named, exit 2,
    before either side's validation asks it for a [dem] table it need not have."""
    column = scenario_file.load_scenario(scene).get("column", {})
    if isinstance(column, dict) and column.get("model") == "continuum":
        raise OrchestratorError(f"scenario error: {scene}: key 'column.model' = \"continuum\": the column is in the FDM "
                                f"grid, there is nothing to couple; run it with `fdm_server run {scene} --out DIR` "
                                f"(a coupled run needs column.model = \"dem\")")


def _validate_sides(commands, scene, console):
    _refuse_continuum_column(scene)
    for label, (argv, own) in commands.items():
        if own:
            server_validation.validate_with_server(f"{label}_server", argv, scene, console.note)
    # Who owns each table is known only when both sides are ours (a swapped side declares none).
    if all(own for _, own in commands.values()):
        server_validation.check_table_ownership_with_servers({label: argv for label, (argv, _) in commands.items()},
                                                              scene, console.note)


def _summary(run, code):
    text = (f"DEM side ({run.dem.name}): {describe_exit(run.dem)}; FDM side ({run.fdm.name}): "
            f"{describe_exit(run.fdm)} -> exit {code} ({EXIT_MEANINGS.get(code, '?')})")
    if run.interrupted:
        text += "; interrupted by the user"
    cause = run.root_cause()
    if cause is not None:
        text += f"\nfirst failure: the {cause.label.upper()} side ({cause.name}), {describe_exit(cause)}"
        line = run.last_error(cause)
        if line:
            text += f": {line}"
    return text


def _plot(repo_root, out_dir, console):
    plot_step.run_plot_script(repo_root, "plot_results", out_dir, console)


def _read_summary(path):
    try:
        with open(path, encoding="utf-8") as f:
            summary = json.load(f)
    except (OSError, ValueError):
        return None
    return summary if isinstance(summary, dict) else None


def _number(summary, key):
    value = summary.get(key) if summary else None
    return float(value) if isinstance(value, (int, float)) and math.isfinite(value) else None


def _untreated_summary_line(out_dir):
    """One line comparing the untreated reference's final state with the treated run's."""
    treated = _read_summary(os.path.join(out_dir, "summary.json"))
    untreated = _read_summary(os.path.join(out_dir, UNTREATED_DIR, "summary.json"))
    s_u, p_u = _number(untreated, "final_settlement_m"), _number(untreated, "stress_total_Pa")
    if s_u is None or p_u is None:
        return "untreated reference: no summary.json with final settlement and stress"
    text = f"untreated reference (clay alone): {p_u / 1e3:.1f} kPa at {s_u * 1e3:.2f} mm settlement"
    s_t, p_t = _number(treated, "final_settlement_m"), _number(treated, "stress_total_Pa")
    if s_t is not None and p_t is not None:
        text += f"; treated {p_t / 1e3:.1f} kPa at {s_t * 1e3:.2f} mm"
        if p_u > 0.0 and abs(s_t - s_u) <= 1e-3 * max(abs(s_t), 1e-9):
            text += f", improvement factor {p_t / p_u:.2f}"
    n = _number(treated, "stress_concentration_ratio")
    if n is not None:
        text += f", stress concentration ratio n = {n:.2f}"
    return text


def _loading_rate_line(out_dir):
    """The quasi-static verdicts the two sides wrote: the DEM column's largest inertial number
    (dem_summary.json) and the FDM's unbalanced force ratios while loading (summary.json); None if neither."""
    dem = _read_summary(os.path.join(out_dir, "dem_summary.json"))
    fdm = _read_summary(os.path.join(out_dir, "summary.json"))
    parts = []
    i_max, limit = _number(dem, "max_inertial_number"), _number(dem, "quasi_static_limit")
    if i_max is not None and limit is not None:
        verdict = ("quasi-static" if i_max <= limit
                   else "NOT quasi-static: lower loading.footing_velocity or dem.density_scaling")
        scaling = _number(dem, "density_scaling")
        scaled = f", density scaling {scaling:g}" if scaling is not None and scaling != 1.0 else ""
        parts.append(f"column inertial number up to {i_max:.2g}{scaled} (limit {limit:.0e}: {verdict})")
    mean_ratio = _number(fdm, "max_mean_unbalanced_force_ratio_loading")
    if mean_ratio is not None:
        parts.append(f"clay mean unbalanced force ratio up to {mean_ratio:.2g} while loading")
    return "loading rate: " + "; ".join(parts) if parts else None


def _run_untreated(fdm_server, out_dir, console):
    """The untreated reference of the finished coupled run in DIR (DIR/untreated), then the line comparing it
    with the run. Returns False when the user interrupted it."""
    outcome = untreated_reference.run_untreated(fdm_server, os.path.join(out_dir, "scenario.toml"), out_dir,
                                                os.path.join(out_dir, UNTREATED_DIR), console)
    if outcome is untreated_reference.Outcome.DONE:
        console.note(_untreated_summary_line(out_dir))
    return outcome is not untreated_reference.Outcome.INTERRUPTED


def _launch(repo_root, plan, no_plots, console, untreated_fdm=None):
    """Runs the pair; after a successful run, the untreated reference (with `untreated_fdm`, the path of our own
    fdm_server, or None to skip it) and the plots."""
    progress = ProgressDisplay(console)
    run = coupled_run.CoupledRun(plan, console, progress)
    code = run.run()
    console.note(_summary(run, code))
    _record_result(plan.out_dir, run, code, console)
    rate = _loading_rate_line(plan.out_dir)
    if rate:
        console.note(rate)
    if code != EXIT_OK or run.interrupted:
        return code
    if untreated_fdm is not None and not _run_untreated(untreated_fdm, plan.out_dir, console):
        return code
    if not no_plots:
        _plot(repo_root, plan.out_dir, console)
    return code


def _untreated_server(args, fdm_command):
    """Our own fdm_server for the untreated reference, or None (--no-untreated, or the FDM side swapped)."""
    argv, own = fdm_command
    return argv[0] if own and not args.no_untreated else None


def _record_result(out_dir, run, code, console):
    """Adds how the last run or resume ended to DIR/run.json, for scripts that look at DIR later."""
    path = os.path.join(out_dir, RUN_RECORD)
    try:
        with open(path, encoding="utf-8") as f:
            record = json.load(f)
    except (OSError, ValueError):
        record = {}
    if not isinstance(record, dict):
        record = {}
    record["last_result"] = {"exit_code": code, "dem_exit": run.dem.poll(), "fdm_exit": run.fdm.poll(),
                             "interrupted": run.interrupted, "resumed": run.plan.resume}
    try:
        _write_run_record(out_dir, record)
    except OSError as e:  # the run's own exit code stands
        console.note(f"warning: cannot record the result in {os.path.join(out_dir, RUN_RECORD)}: {e.strerror}")


def _write_run_record(out_dir, record):
    with open(os.path.join(out_dir, RUN_RECORD), "w", encoding="utf-8") as f:
        json.dump(record, f, indent=2)
        f.write("\n")


def _override_text(command):
    argv, own = command
    return None if own else shlex.join(argv)


def command_run(args, repo_root, console):
    source = args.scenario or os.path.join(repo_root, DEFAULT_SCENARIO)
    scenario = scenario_file.load_scenario(source)
    text, note = scenario_file.run_scenario_text(source, scenario, args.quick)
    bin_dir = args.bin_dir or os.path.join(repo_root, "build", "bin")
    commands = {"dem": side_command("dem", args.dem_cmd, bin_dir),
                "fdm": side_command("fdm", args.fdm_cmd, bin_dir)}
    transport = args.transport or "tcp"
    if transport == "mpi":
        coupled_run.find_mpirun()
    _validate_sides(commands, source, console)

    out_dir = os.path.abspath(args.out)
    with OutputLock(out_dir, "--out") as lock:
        lock.record_holder()
        return _run_locked(args, repo_root, console, source, text, note, commands, transport, out_dir)


def _run_locked(args, repo_root, console, source, text, note, commands, transport, out_dir):
    """command_run once DIR is ours."""
    if os.path.exists(os.path.join(out_dir, "session.token")):
        console.note(f"{out_dir} holds an earlier run: its files are overwritten")
    scene = os.path.join(out_dir, "scenario.toml")
    scenario_file.write_run_scenario(source, text, scene)
    if note:
        console.note(note)
    if text is not None:
        _validate_sides(commands, scene, console)
    token_file = os.path.join(out_dir, "session.token")
    coupled_run.write_session_token(token_file)
    io_timeout = args.io_timeout if args.io_timeout is not None else DEFAULT_IO_TIMEOUT_S
    _write_run_record(out_dir, {"scenario_source": os.path.abspath(source), "quick": args.quick,
                                "transport": transport, "io_timeout": io_timeout,
                                "dem_cmd": _override_text(commands["dem"]), "fdm_cmd": _override_text(commands["fdm"]),
                                "bin_dir": os.path.abspath(args.bin_dir) if args.bin_dir else None})
    plan = coupled_run.RunPlan(out_dir=out_dir, scene=scene, token_file=token_file, io_timeout=io_timeout,
                               transport=transport, dem_command=commands["dem"][0],
                               fdm_command=commands["fdm"][0])
    return _launch(repo_root, plan, args.no_plots, console, _untreated_server(args, commands["fdm"]))


def command_resume(args, repo_root, console):
    out_dir = os.path.abspath(args.dir)
    if not os.path.isdir(out_dir):
        raise OrchestratorError(f"resume: {args.dir}: no such directory")
    with OutputLock(out_dir, "resume") as lock:
        return _resume_locked(args, repo_root, console, out_dir, lock)


def _resume_locked(args, repo_root, console, out_dir, lock):
    """command_resume once DIR is ours: every check before anything in DIR is written."""
    scene = os.path.join(out_dir, "scenario.toml")
    token_file = os.path.join(out_dir, "session.token")
    missing = [os.path.basename(p) for p in (scene, token_file) if not os.path.isfile(p)]
    if missing:
        raise OrchestratorError(f"resume: {args.dir} has no {' and no '.join(missing)}: "
                                "it is not the output directory of a `demfdm run`")
    record = {}
    record_path = os.path.join(out_dir, RUN_RECORD)
    if os.path.isfile(record_path):
        try:
            with open(record_path, encoding="utf-8") as f:
                record = json.load(f)
        except (OSError, ValueError) as e:
            raise OrchestratorError(f"resume: {record_path}: unreadable: {e}") from None
        if not isinstance(record, dict):
            raise OrchestratorError(f"resume: {record_path}: not a JSON object")
    scenario_file.load_scenario(scene)
    bin_dir = args.bin_dir or record.get("bin_dir") or os.path.join(repo_root, "build", "bin")
    dem_cmd = args.dem_cmd if args.dem_cmd is not None else record.get("dem_cmd")
    fdm_cmd = args.fdm_cmd if args.fdm_cmd is not None else record.get("fdm_cmd")
    commands = {"dem": side_command("dem", dem_cmd, bin_dir), "fdm": side_command("fdm", fdm_cmd, bin_dir)}
    transport = args.transport or record.get("transport") or "tcp"
    if transport not in coupled_run.TRANSPORTS:
        raise OrchestratorError(f"resume: {record_path}: unknown transport {transport!r}")
    if transport == "mpi":
        coupled_run.find_mpirun()
    io_timeout = args.io_timeout
    if io_timeout is None:
        try:
            io_timeout = _io_timeout(str(record.get("io_timeout", DEFAULT_IO_TIMEOUT_S)))
        except argparse.ArgumentTypeError as e:
            raise OrchestratorError(f"resume: {record_path}: io_timeout: {e}") from None
    _validate_sides(commands, scene, console)
    resume_check.check_resumable(out_dir, scene)
    lock.record_holder()
    plan = coupled_run.RunPlan(out_dir=out_dir, scene=scene, token_file=token_file, io_timeout=io_timeout,
                               transport=transport, dem_command=commands["dem"][0],
                               fdm_command=commands["fdm"][0], resume=True)
    return _launch(repo_root, plan, args.no_plots, console, _untreated_server(args, commands["fdm"]))


def command_validate(args, repo_root, console):
    scenario = scenario_file.load_scenario(args.scenario)
    text, note = scenario_file.run_scenario_text(args.scenario, scenario, args.quick)
    bin_dir = args.bin_dir or os.path.join(repo_root, "build", "bin")
    commands = {"dem": side_command("dem", args.dem_cmd, bin_dir),
                "fdm": side_command("fdm", args.fdm_cmd, bin_dir)}
    _validate_sides(commands, args.scenario, console)
    if text is not None:
        with tempfile.TemporaryDirectory(prefix="demfdm-validate-") as tmp:
            quick_scene = os.path.join(tmp, "scenario.toml")
            scenario_file.write_run_scenario(args.scenario, text, quick_scene)
            _validate_sides(commands, quick_scene, console)
    elif note:
        console.note(note)
    console.note(f"{args.scenario}: valid" + (" (also with [quick] applied)" if text is not None else ""))
    return EXIT_OK


def main(argv, repo_root):
    parser = build_parser(repo_root)
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help(sys.stderr)
        return EXIT_USAGE_ERROR
    console = Console()
    handlers = {"run": command_run, "resume": command_resume, "validate": command_validate,
                "sweep": sweep.command_sweep, "ensemble": ensemble.command_ensemble}
    try:
        return handlers[args.command](args, repo_root, console)
    except OrchestratorError as e:
        message = str(e)
        first = message.partition("\n")[0]
        prefix = "" if first.startswith("scenario error:") or first.startswith("error:") else "error: "
        console.stderr_line(f"demfdm: {prefix}{message}")
        return e.code
    except KeyboardInterrupt:
        console.stderr_line("demfdm: interrupted before anything was launched")
        return EXIT_RUNTIME_FAILURE
    except OSError as e:
        # A file of DIR that could not be written (disk full, read-only, removed under us): one line naming it.
        code = EXIT_USAGE_ERROR if e.errno in UNWRITABLE_ERRNOS else EXIT_RUNTIME_FAILURE
        where = f"{e.filename}: " if e.filename else ""
        console.stderr_line(f"demfdm: error: {where}{e.strerror or e}")
        return code
    except Exception as e:  # noqa: BLE001 - the last resort: a message and exit 1, never a traceback
        if os.environ.get("DEMFDM_TRACEBACK"):
            raise
        console.stderr_line(f"demfdm: error: internal failure ({type(e).__name__}: {e}); "
                            "DEMFDM_TRACEBACK=1 shows where")
        return EXIT_RUNTIME_FAILURE
