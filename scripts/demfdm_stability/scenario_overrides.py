"""A scenario with some dotted keys set: the base scenario (parsed with tomllib) plus overrides, written back as
TOML with tomli_w. Unlike a [quick] table, an override may add a key the base leaves at
its default (e.g. coupling.time_step_safety); the servers' validation still rejects a key they do not know."""
import copy
import tomllib

import tomli_w


def load(path):
    with open(path, "rb") as f:
        return tomllib.load(f)


def with_overrides(scenario, overrides):
    """A deep copy of `scenario` with each {"a.b.c": value} set, creating tables on the way."""
    result = copy.deepcopy({k: v for k, v in scenario.items() if k != "quick"})
    for dotted, value in overrides.items():
        node = result
        parts = dotted.split(".")
        for part in parts[:-1]:
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise ValueError(f"override {dotted!r}: {part!r} is not a table in the base scenario")
        node[parts[-1]] = value
    return result


def get(scenario, dotted, default=None):
    node = scenario
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            return default
        node = node[part]
    return node


def write(scenario, path, header):
    with open(path, "w", encoding="utf-8") as f:
        f.write(header)
        f.write(tomli_w.dumps(scenario))
