"""One value as one line of TOML text: for messages, sweep variant names and the cells of sweep.csv.

Whole documents are written with tomli_w (Debian's python3-tomli-w). It has no call for a single value, and
writes an array over several lines and a table as a [table] section; here arrays and tables stay inline, and
every scalar is tomli_w's own text of it.
"""
import tomli_w

_PROBE = 0  # the value written beside a key to learn tomli_w's text of the key


def inline_key(key):
    """A key as TOML writes it: bare when it can be, quoted otherwise."""
    return tomli_w.dumps({key: _PROBE})[:-len(f" = {_PROBE}\n")]


def inline_value(value):
    """TOML text of `value` on one line (tomllib reads `k = <text>` back to the same value)."""
    if isinstance(value, list):
        return "[" + ", ".join(inline_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{inline_key(k)} = {inline_value(v)}" for k, v in value.items()) + "}"
    return tomli_w.dumps({"v": value})[len("v = "):-1]
