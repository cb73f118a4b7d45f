"""Reading a scenario file and making the one both sides run: a copy, or with --quick the scenario with its
[quick] overrides applied.

A [quick] table holds dotted keys naming values of the same scenario, e.g.
    [quick]
    "dem.column.particle_count" = 300
    "fdm.loading.target_settlement" = 0.005
(nested tables such as `[quick.dem.column]` name the same keys). Each key must exist in the base scenario, so a
typo cannot silently leave the full-size value in place.
"""
import os
import shutil
import tomllib

import tomli_w

from .errors import OrchestratorError
from .toml_inline import inline_value

QUICK_TABLE = "quick"


def load_scenario(path):
    """The parsed scenario; OrchestratorError (exit 2) naming the file when it is missing or not TOML."""
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise OrchestratorError(f"scenario error: {path}: no such file") from None
    except IsADirectoryError:
        raise OrchestratorError(f"scenario error: {path}: is a directory, not a scenario file") from None
    except OSError as e:
        raise OrchestratorError(f"scenario error: {path}: cannot read: {e.strerror}") from None
    except tomllib.TOMLDecodeError as e:
        # tomllib's message ends with "(at line L, column C)".
        raise OrchestratorError(f"scenario error: {path}: invalid TOML: {e}") from None
    except UnicodeDecodeError as e:
        raise OrchestratorError(f"scenario error: {path}: not UTF-8 text: {e}") from None
    except RecursionError:
        raise OrchestratorError(f"scenario error: {path}: invalid TOML: arrays or tables nested too deeply "
                                "for a scenario") from None


def _flatten(table, prefix=()):
    """(key path, value) for every leaf of the [quick] table; quoted dotted keys are split at the dots."""
    for key, value in table.items():
        path = prefix + tuple(key.split("."))
        if isinstance(value, dict):
            yield from _flatten(value, path)
        else:
            yield path, value


def dotted_overrides(table):
    """A table of overrides (quoted dotted keys, or nested tables naming the same keys) as a list of
    (key path, value)."""
    return list(_flatten(table))


def quick_overrides(scenario, source):
    """The [quick] overrides as a list of (key path, value); empty when the scenario has none."""
    table = scenario.get(QUICK_TABLE)
    if table is None:
        return []
    if not isinstance(table, dict):
        raise OrchestratorError(f"scenario error: {source}: 'quick' must be a table of dotted keys")
    return list(_flatten(table))


def apply_overrides(scenario, overrides, source, what="[quick]"):
    """A copy of the scenario without its [quick] table and with every override applied. Keys that are not in the
    scenario, or that name a table, are an OrchestratorError (exit 2) listing all of them; `what` says whose
    keys they are in the message."""
    result = _deep_copy({k: v for k, v in scenario.items() if k != QUICK_TABLE})
    unknown, tables = [], []
    for path, value in overrides:
        dotted = ".".join(path)
        node = result
        for part in path[:-1]:
            node = node.get(part) if isinstance(node, dict) else None
            if node is None:
                break
        if not isinstance(node, dict) or path[-1] not in node:
            unknown.append(dotted)
        elif isinstance(node[path[-1]], dict):
            tables.append(dotted)
        else:
            node[path[-1]] = value
    problems = []
    if unknown:
        problems.append(f"{what} key(s) not in the scenario: " + ", ".join(f"'{k}'" for k in unknown))
    if tables:
        problems.append(f"{what} key(s) naming a whole table (name its values instead): " +
                        ", ".join(f"'{k}'" for k in tables))
    if problems:
        raise OrchestratorError(f"scenario error: {source}: " + "; ".join(problems))
    return result


def _deep_copy(value):
    if isinstance(value, dict):
        return {k: _deep_copy(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_deep_copy(v) for v in value]
    return value


def run_scenario_text(source, scenario, quick):
    """What both sides run: (None, note) for a byte copy of `source`, or with `quick` (TOML text, note) for the
    overridden scenario. Checks the overrides, so call it before anything is written."""
    overrides = quick_overrides(scenario, source) if quick else []
    if not overrides:
        return None, (f"{source} has no [quick] table: running it at full size" if quick else None)
    effective = apply_overrides(scenario, overrides, source)
    listed = ", ".join(f"{'.'.join(p)} = {inline_value(v)}" for p, v in overrides)
    header = (f"# Written by demfdm run --quick from {source}\n"
              f"# with its [quick] overrides applied: {listed}\n\n")
    return header + tomli_w.dumps(effective), f"quick run: {listed}"


def write_run_scenario(source, text, destination):
    """Writes DIR/scenario.toml: `text` from run_scenario_text, or a byte copy of `source` when it is None."""
    if text is None:
        if not (os.path.exists(destination) and os.path.samefile(source, destination)):  # a rerun of DIR's own copy
            shutil.copyfile(source, destination)
    else:
        with open(destination, "w", encoding="utf-8") as f:
            f.write(text)
