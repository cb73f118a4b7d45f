"""Asking our own servers whether they accept a scenario, before anything is launched.

Contract: `dem_server validate SCENE` / `fdm_server validate SCENE` exit 0 when the scene is valid, and exit 2
with a message on stderr whose first line starts with "scenario error:" (naming file, key, value and what is
allowed) when it is not. A server built before it had the subcommand answers with a command-line error (exit 2
without such a line): then the scene is checked when the server starts, and this step says so.

Table ownership: `SERVER validate --print-owned-tables` prints, one per line, the dotted names of the tables
that server owns: it checks every key there and refuses unknown ones (a name owns the table and everything
below it). A table both sides checked only in part would go in SHARED_TABLES (each side checking the keys it
reads there and leaving the rest, so a typo there would go unnamed): today there is none, since [cell],
[loading] and [coupling] are read by the FDM side alone, which owns them. The orchestrator's own tables and keys
are ORCHESTRATOR_TABLES.
check_table_ownership() then requires every top-level key of a scenario (and every table below one a side
owns only in part) to have exactly one owner, so a table nobody reads, or two sides refusing each other's
keys, stops before the launch (exit 2). A server built before the flag (exit 2) is noted and not checked.
"""
import re
import subprocess
import tomllib

from .errors import EXIT_RUNTIME_FAILURE, EXIT_USAGE_ERROR, OrchestratorError

VALIDATE_TIMEOUT_S = 120.0
SCENARIO_ERROR_PREFIX = "scenario error:"
PRINT_OWNED_TABLES = "--print-owned-tables"
# Read by the orchestrator itself (scenario_file.py, sweep.py, ensemble.py) or documentation only.
ORCHESTRATOR_TABLES = ("title", "description", "quick", "sweep", "ensemble")
# Read by both sides, each checking only the keys it reads there: owned by this list. None today (module doc).
SHARED_TABLES = ()
_DOTTED_NAME = re.compile(r"[A-Za-z0-9_-]+(\.[A-Za-z0-9_-]+)*")


def validate_with_server(label, command, scene, note):
    """Runs `command validate scene`. Returns normally when the server accepts the scene (or cannot check it,
    after calling note() with a message); raises OrchestratorError carrying the server's message otherwise."""
    try:
        done = subprocess.run(command + ["validate", scene], stdin=subprocess.DEVNULL, capture_output=True,
                              text=True, errors="replace", timeout=VALIDATE_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        raise OrchestratorError(f"{label}: 'validate {scene}' did not answer within {VALIDATE_TIMEOUT_S:g} s",
                                EXIT_RUNTIME_FAILURE) from None
    except OSError as e:
        raise OrchestratorError(f"{label}: cannot run {command[0]}: {e.strerror}") from None
    if done.returncode == 0:
        return
    lines = [line for line in done.stderr.splitlines() if line.strip()]
    if done.returncode == EXIT_USAGE_ERROR:
        if any(line.startswith(SCENARIO_ERROR_PREFIX) for line in lines):
            raise OrchestratorError("\n".join(lines))
        note(f"{label} cannot validate scenarios (no 'validate' subcommand); it checks {scene} when it starts")
        return
    detail = "\n".join(lines) if lines else "(no message)"
    code = done.returncode if done.returncode in (1, 3) else EXIT_RUNTIME_FAILURE
    raise OrchestratorError(f"{label}: 'validate {scene}' failed with exit code {done.returncode}:\n{detail}", code)


def owned_tables(label, command, note):
    """The table names `command validate --print-owned-tables` prints; None (after note()) when the server
    predates the flag (exit 2); OrchestratorError for any other failure or a line that is not a dotted name."""
    try:
        done = subprocess.run(command + ["validate", PRINT_OWNED_TABLES], stdin=subprocess.DEVNULL,
                              capture_output=True, text=True, errors="replace", timeout=VALIDATE_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        raise OrchestratorError(f"{label}: 'validate {PRINT_OWNED_TABLES}' did not answer within "
                                f"{VALIDATE_TIMEOUT_S:g} s", EXIT_RUNTIME_FAILURE) from None
    except OSError as e:
        raise OrchestratorError(f"{label}: cannot run {command[0]}: {e.strerror}") from None
    if done.returncode == EXIT_USAGE_ERROR:
        note(f"{label} does not declare its tables (no 'validate {PRINT_OWNED_TABLES}'); table ownership "
             "is not checked")
        return None
    if done.returncode != 0:
        detail = done.stderr.strip() or "(no message)"
        raise OrchestratorError(f"{label}: 'validate {PRINT_OWNED_TABLES}' failed with exit code "
                                f"{done.returncode}:\n{detail}", EXIT_RUNTIME_FAILURE)
    names = [line.strip() for line in done.stdout.splitlines() if line.strip()]
    for name in names:
        if not _DOTTED_NAME.fullmatch(name):
            raise OrchestratorError(f"{label}: 'validate {PRINT_OWNED_TABLES}' printed {name!r}, not a dotted "
                                    "table name", EXIT_RUNTIME_FAILURE)
    return names


def _owners_text(owners):
    sides = "; ".join(f"{label} owns {', '.join(names) or 'nothing'}" for label, names in owners.items())
    return (f"{sides}; the orchestrator owns {', '.join(ORCHESTRATOR_TABLES)}; shared by both sides: "
            f"{', '.join(SHARED_TABLES)}")


def check_table_ownership(scenario, source, owners):
    """Raises OrchestratorError (exit 2) naming the first table of `scenario` (a parsed TOML document) that
    no side owns or that two owners claim. `owners` maps a side's label to the table names it printed."""
    def claims(path):
        found = [label for label, names in owners.items()
                 if any(path == n or path.startswith(n + ".") for n in names)]
        top = path.split(".", 1)[0]
        if top in ORCHESTRATOR_TABLES:
            found.append("the orchestrator")
        if top in SHARED_TABLES:
            found.append("the orchestrator's shared list")
        return found

    def visit(path, value):
        found = claims(path)
        if len(found) > 1:
            raise OrchestratorError(f"scenario error: {source}: table '{path}' is owned by both {found[0]} and "
                                    f"{found[1]}; a table has one owner ({_owners_text(owners)})")
        owned_below = any(n.startswith(path + ".") for names in owners.values() for n in names)
        if not found and not owned_below:
            raise OrchestratorError(f"scenario error: {source}: table '{path}' is owned by no side: neither "
                                    f"server reads it ({_owners_text(owners)})")
        if isinstance(value, dict) and owned_below:
            for key, sub in value.items():
                visit(f"{path}.{key}", sub)

    for key, value in scenario.items():
        visit(key, value)


def check_table_ownership_with_servers(commands, scene, note):
    """Asks each of our own servers (`commands`: label -> argv) for its tables and checks `scene` against
    them; does nothing (after note()) when a server predates --print-owned-tables."""
    owners = {}
    for label, argv in commands.items():
        names = owned_tables(f"{label}_server", argv, note)
        if names is None:
            return
        owners[f"{label}_server"] = names
    with open(scene, "rb") as f:
        scenario = tomllib.load(f)
    check_table_ownership(scenario, scene, owners)
