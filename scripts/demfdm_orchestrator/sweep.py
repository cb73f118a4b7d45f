"""`demfdm sweep SWEEP.toml --out DIR`: many variants of one scenario, each a coupled run, N/2 at a time over
Open MPI (build/bin/demfdm_sweep: one FDM rank and one DEM rank per variant running, in one mpirun job).

A sweep file:
    base = "stone_column_unit_cell.toml"      # the scenario, relative to the sweep file
    quick = true                              # apply the base's [quick] table first (default false)
    io_timeout = 30.0                         # s, optional: each side's tolerance of a silent peer
    [[variant]]
    name = "L100"                             # the variant's folder DIR/L100
    overrides = { "cell.column_length" = 0.1 }
    [grid]                                    # and/or: every combination of these values, one variant each,
    "clay.mohr_coulomb.cohesion" = [10e3, 20e3]   # named after them (cohesion-10000.0)
Each override key must exist in the base scenario (as with [quick]).

Before anything runs, every variant's scenario is made (base, [quick] when asked, its overrides) and checked by
`dem_server validate` and `fdm_server validate`; the first bad one stops the sweep with exit 2 naming the variant
and the key. Then DIR/<variant>/scenario.toml and session.token are written for each, DIR/sweep_plan.toml lists
them, and demfdm_sweep runs them: `mpirun -np N` started here (--np), or, when this script is itself one rank
of an mpirun job (`mpirun -np N scripts/demfdm sweep ...`), each rank runs demfdm_sweep as its child (rank 0
alone writes the files; every rank makes the same checks, so all stop alike). Afterwards rank 0 (or this
script) draws DIR/sweep_load_settlement.png with scripts/plot_sweep.
"""
import itertools
import os
import re
import signal
import subprocess
import tempfile
import tomllib

import tomli_w

from . import coupled_run, plot_step, scenario_file, server_validation
from .toml_inline import inline_value
from .errors import EXIT_OK, EXIT_PEER_ERROR, EXIT_RUNTIME_FAILURE, EXIT_USAGE_ERROR, OrchestratorError
from .output_lock import OutputLock

PLAN_FILE = "sweep_plan.toml"
TABLE_FILE = "sweep.csv"
PLOT_FILE = "sweep_load_settlement.png"
SWEEP_KEYS = ("base", "quick", "io_timeout", "variant", "grid")
VARIANT_KEYS = ("name", "overrides")
_FOLDER_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._+=-]*$")


class Variant:
    def __init__(self, name, overrides):
        self.name = name
        self.overrides = overrides   # [(key path tuple, value)]
        self.text = None             # the scenario.toml it runs

    def dotted(self):
        return {".".join(p): v for p, v in self.overrides}


def _error(source, message):
    return OrchestratorError(f"scenario error: {source}: {message}")


def _grid_name(combination):
    parts = []
    for path, value in combination:
        text = inline_value(value).strip('"')
        parts.append(f"{path[-1]}-{text}")
    return re.sub(r"[^A-Za-z0-9._+=-]+", "_", "_".join(parts)).strip("_") or "base"


def read_sweep(path):
    """(base scenario path, quick, io_timeout or None, [Variant]) of a sweep file; OrchestratorError (exit 2)
    naming the file and the key when it is not a sweep file."""
    sweep = scenario_file.load_scenario(path)
    unknown = [k for k in sweep if k not in SWEEP_KEYS]
    if unknown:
        raise _error(path, f"unknown key(s) {', '.join(repr(k) for k in unknown)}; allowed: {', '.join(SWEEP_KEYS)}")
    base = sweep.get("base")
    if not isinstance(base, str) or not base:
        raise _error(path, "'base' must name the base scenario file (relative to the sweep file)")
    base = os.path.join(os.path.dirname(os.path.abspath(path)), base)
    quick = sweep.get("quick", False)
    if not isinstance(quick, bool):
        raise _error(path, "'quick' must be true or false")
    io_timeout = sweep.get("io_timeout")
    if io_timeout is not None and (isinstance(io_timeout, bool) or not isinstance(io_timeout, (int, float))
                                   or not 0.05 <= io_timeout <= 86400):
        raise _error(path, f"'io_timeout' = {io_timeout!r}; allowed: seconds from 0.05 to 86400")
    variants = []
    listed = sweep.get("variant", [])
    if not isinstance(listed, list) or not all(isinstance(v, dict) for v in listed):
        raise _error(path, "'variant' must be an array of tables ([[variant]])")
    for i, table in enumerate(listed):
        where = f"variant[{i}]"
        extra = [k for k in table if k not in VARIANT_KEYS]
        if extra:
            raise _error(path, f"{where}: unknown key(s) {', '.join(repr(k) for k in extra)}; allowed: name, overrides")
        name = table.get("name")
        if not isinstance(name, str) or not _FOLDER_NAME.match(name):
            raise _error(path, f"{where}.name = {name!r}: must be a folder name (letters, digits, . _ + = -, "
                               "not starting with . or -)")
        overrides = table.get("overrides", {})
        if not isinstance(overrides, dict):
            raise _error(path, f"variant '{name}': 'overrides' must be a table of dotted keys")
        variants.append(Variant(name, scenario_file.dotted_overrides(overrides)))
    grid = sweep.get("grid")
    if grid is not None:
        if not isinstance(grid, dict) or not grid:
            raise _error(path, "'grid' must be a table of dotted keys, each with an array of values")
        axes = []
        for key_path, values in scenario_file.dotted_overrides(grid):
            if not isinstance(values, list) or not values:
                dotted = ".".join(key_path)
                raise _error(path, f"grid key '{dotted}' must have a non-empty array of values")
            axes.append([(key_path, v) for v in values])
        for combination in itertools.product(*axes):
            variants.append(Variant(_grid_name(combination), list(combination)))
    if not variants:
        raise _error(path, "no variants: give [[variant]] tables or a [grid]")
    seen = set()
    for v in variants:
        if v.name in seen:
            raise _error(path, f"variant name '{v.name}' is used twice")
        seen.add(v.name)
    return base, quick, io_timeout, variants


def make_variant_texts(sweep_path, base, quick, variants):
    """Fills each variant's scenario text: the base, its [quick] overrides when asked, then the variant's."""
    scenario = scenario_file.load_scenario(base)
    quick_list = scenario_file.quick_overrides(scenario, base) if quick else []
    effective_base = scenario_file.apply_overrides(scenario, quick_list, base)
    listed_quick = ", ".join(f"{'.'.join(p)} = {inline_value(v)}" for p, v in quick_list)
    for v in variants:
        effective = scenario_file.apply_overrides(effective_base, v.overrides, sweep_path,
                                                  what=f"variant '{v.name}' (base {os.path.basename(base)}):")
        listed = ", ".join(f"{'.'.join(p)} = {inline_value(x)}" for p, x in v.overrides) or "none"
        header = f"# Written by demfdm sweep from {sweep_path}: variant '{v.name}' of {base}\n"
        if quick_list:
            header += f"# with its [quick] overrides applied: {listed_quick}\n"
        header += f"# and the variant's overrides: {listed}\n\n"
        v.text = header + tomli_w.dumps(effective)


def validate_variants(variants, commands, note, out_dir):
    """Each variant's scenario checked by both servers; the first refusal is an OrchestratorError naming it
    (and the file as it will be written, out_dir/<variant>/scenario.toml)."""
    with tempfile.TemporaryDirectory(prefix="demfdm-sweep-") as tmp:
        for v in variants:
            scene = os.path.join(tmp, v.name, "scenario.toml")
            os.makedirs(os.path.dirname(scene))
            with open(scene, "w", encoding="utf-8") as f:
                f.write(v.text)
            try:
                for label, argv in commands.items():
                    server_validation.validate_with_server(f"{label}_server", argv, scene, note)
                server_validation.check_table_ownership_with_servers(commands, scene, note)
            except OrchestratorError as e:
                message = str(e).replace(scene, os.path.join(out_dir, v.name, "scenario.toml"))
                raise OrchestratorError(f"variant '{v.name}': {message}", e.code) from None


def override_keys(variants):
    keys = []
    for v in variants:
        for k in v.dotted():
            if k not in keys:
                keys.append(k)
    return keys


def write_sweep_files(out_dir, variants, io_timeout, sweep_path):
    """DIR/<variant>/scenario.toml and session.token for each variant, and DIR/sweep_plan.toml."""
    keys = override_keys(variants)
    plan = {"sweep_file": os.path.abspath(sweep_path), "out_dir": out_dir, "io_timeout": float(io_timeout),
            "keys": keys, "variant": []}
    for v in variants:
        folder = os.path.join(out_dir, v.name)
        os.makedirs(folder, exist_ok=True)
        with open(os.path.join(folder, "scenario.toml"), "w", encoding="utf-8") as f:
            f.write(v.text)
        coupled_run.write_session_token(os.path.join(folder, "session.token"))
        dotted = v.dotted()
        plan["variant"].append({"name": v.name,
                                "values": [inline_value(dotted[k]) if k in dotted else "" for k in keys]})
    stale = os.path.join(out_dir, TABLE_FILE)
    if os.path.exists(stale):
        os.unlink(stale)  # an earlier sweep's table must not pass for this one's
    path = os.path.join(out_dir, PLAN_FILE)
    with open(path + ".tmp", "w", encoding="utf-8") as f:
        f.write("# Written by demfdm sweep: what build/bin/demfdm_sweep runs (one row of sweep.csv per variant)\n")
        f.write(tomli_w.dumps(plan))
    os.replace(path + ".tmp", path)
    return path


def mpi_world():
    """(rank, size) when this process is one rank of an Open MPI job, else None."""
    size = os.environ.get("OMPI_COMM_WORLD_SIZE")
    rank = os.environ.get("OMPI_COMM_WORLD_RANK")
    if size is None or rank is None:
        return None
    try:
        return int(rank), int(size)
    except ValueError:
        return None


def _wait_passing_signals(child, on_interrupt=None):
    """Waits for `child`, passing SIGTERM and SIGHUP on (mpirun ends a job with SIGTERM); Ctrl-C reaches the
    child from the terminal itself, so here it only means waiting on (after calling `on_interrupt`)."""
    def pass_on(signum, _frame):
        try:
            child.send_signal(signum)
        except ProcessLookupError:
            pass
    previous = {s: signal.signal(s, pass_on) for s in (signal.SIGTERM, signal.SIGHUP)}
    try:
        while True:
            try:
                return child.wait()
            except KeyboardInterrupt:
                if on_interrupt is not None:
                    on_interrupt()
                continue
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)


def sweep_programs(bin_dir):
    """({"dem": [dem_server], "fdm": [fdm_server]}, demfdm_sweep) of our own build in `bin_dir`;
    OrchestratorError when one is not built."""
    commands = {label: [os.path.join(bin_dir, f"{label}_server")] for label in ("dem", "fdm")}
    program = os.path.join(bin_dir, "demfdm_sweep")
    for path in [c[0] for c in commands.values()] + [program]:
        if not (os.path.isfile(path) and os.access(path, os.X_OK)):
            raise OrchestratorError(f"{path}: not built (cmake --build build --target dem_server fdm_server "
                                    "demfdm_sweep)")
    return commands, program


def run_plan(mpirun, ranks, program, plan, on_interrupt=None):
    """`mpirun -np RANKS demfdm_sweep PLAN`, started here; its raw exit status. Every rank exits with the
    sweep's code (the worst variant's), which mpirun passes on. `on_interrupt` is called on Ctrl-C."""
    env = dict(os.environ)
    for k, v in coupled_run.MPI_ENVIRONMENT.items():
        env.setdefault(k, v)
    if os.geteuid() == 0:
        for k, v in coupled_run.MPI_ROOT_ENVIRONMENT.items():
            env.setdefault(k, v)
    child = subprocess.Popen([mpirun, "-np", str(ranks), program, plan], stdin=subprocess.DEVNULL, env=env)
    return _wait_passing_signals(child, on_interrupt)


def _plot(repo_root, out_dir, console):
    plot_step.run_plot_script(repo_root, "plot_sweep", out_dir, console, "the sweep's")


def _exit_code(code):
    return code if code >= 0 else EXIT_RUNTIME_FAILURE


class _SilentConsole:
    """Ranks other than 0 of the user's mpirun job: rank 0 alone speaks (all reach the same verdicts)."""

    def note(self, _text):
        pass


def command_sweep(args, repo_root, console):
    world = mpi_world()
    if world is None or world[0] == 0:
        return _sweep(args, repo_root, console, world)
    # Rank 0 carries the verdict, which every rank reaches alike (the same checks, the same code from
    # demfdm_sweep). Another rank exiting non-zero first would make mpirun end the job, and with it rank 0
    # before it has reported or drawn the plot.
    try:
        code = _sweep(args, repo_root, _SilentConsole(), world)
    except OrchestratorError:
        return EXIT_OK
    return EXIT_OK if code in (EXIT_OK, EXIT_RUNTIME_FAILURE, EXIT_USAGE_ERROR, EXIT_PEER_ERROR) else code


def _sweep(args, repo_root, console, world):
    rank = world[0] if world else 0
    base, quick, io_timeout, variants = read_sweep(args.sweep)
    if args.io_timeout is not None:
        io_timeout = args.io_timeout
    if io_timeout is None:
        io_timeout = 30.0
    commands, program = sweep_programs(args.bin_dir or os.path.join(repo_root, "build", "bin"))
    if world is None:
        mpirun = coupled_run.find_mpirun()
        if args.np < 2 or args.np % 2:
            raise OrchestratorError(f"--np {args.np}: a sweep needs an even number of ranks (two per variant running)")
    elif world[1] % 2:
        raise OrchestratorError(f"this MPI job has {world[1]} ranks: a sweep needs an even number (two per variant)")
    make_variant_texts(args.sweep, base, quick, variants)
    out_dir = os.path.abspath(args.out)
    validate_variants(variants, commands, console.note, out_dir)
    pairs = (world[1] if world else args.np) // 2
    if rank == 0:
        # Held until this process exits: nothing of a sweep running in DIR is touched by another.
        lock = OutputLock(out_dir, "--out")
        lock.record_holder()
        try:
            plan = write_sweep_files(out_dir, variants, io_timeout, args.sweep)
        except OSError as e:
            raise OrchestratorError(f"--out {args.out}: cannot write the sweep's files: {e}") from None
        console.note(f"{len(variants)} variant(s) checked; running them on {pairs} pair(s) of ranks, "
                     f"output in {out_dir}")
    else:
        plan = os.path.join(out_dir, PLAN_FILE)
    if world is not None:
        # One rank of the user's mpirun job: demfdm_sweep, our child, is the MPI process of this rank (it waits
        # for rank 0, which starts it only after writing the plan, before reading anything).
        child = subprocess.Popen([program, plan], stdin=subprocess.DEVNULL)
        raw = _wait_passing_signals(child)
    else:
        raw = run_plan(mpirun, args.np, program, plan)
    code = _exit_code(raw)
    if rank != 0:
        return code if raw >= 0 else 128 - raw  # a child ended by a signal: not the sweep's verdict
    console.note(f"sweep ended with exit code {code} (the worst variant's); table: "
                 f"{os.path.join(out_dir, TABLE_FILE)}")
    if not args.no_plots and os.path.exists(os.path.join(out_dir, TABLE_FILE)):
        _plot(repo_root, out_dir, console)
    return code
