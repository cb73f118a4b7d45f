"""A small TOML 1.0 serializer for what tomllib reads from a scenario file: tables of scalars (string, integer,
float, boolean, date/time), arrays, nested tables and arrays of tables. tomllib.loads(dumps(d)) == d for every
such d (floats are written with repr, the shortest text that reads back to the same double).
"""
import datetime
import math
import re

_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")
_ESCAPES = {"\\": "\\\\", '"': '\\"', "\b": "\\b", "\t": "\\t", "\n": "\\n", "\f": "\\f", "\r": "\\r"}


def quote_string(text):
    out = []
    for ch in text:
        if ch in _ESCAPES:
            out.append(_ESCAPES[ch])
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append(f"\\u{ord(ch):04X}")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def format_key(key):
    return key if _BARE_KEY.match(key) else quote_string(key)


def _format_path(path):
    return ".".join(format_key(k) for k in path)


def format_value(value):
    # bool before int: bool is a subclass of int in Python.
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return quote_string(value)
    if isinstance(value, (datetime.datetime, datetime.date, datetime.time)):
        return value.isoformat()
    if isinstance(value, list):
        return "[" + ", ".join(format_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{format_key(k)} = {format_value(v)}" for k, v in value.items()) + "}"
    raise TypeError(f"cannot write a value of type {type(value).__name__} as TOML")


def _is_table_array(value):
    return isinstance(value, list) and len(value) > 0 and all(isinstance(v, dict) for v in value)


def _write_table(lines, path, table, header):
    # Scalars and inline arrays first: every key after a [header] belongs to that table until the next header.
    plain = [(k, v) for k, v in table.items() if not isinstance(v, dict) and not _is_table_array(v)]
    nested = [(k, v) for k, v in table.items() if isinstance(v, dict) or _is_table_array(v)]
    if header is not None and (plain or not nested):
        if lines:
            lines.append("")
        lines.append(header)
    for k, v in plain:
        lines.append(f"{format_key(k)} = {format_value(v)}")
    for k, v in nested:
        sub = path + [k]
        if isinstance(v, dict):
            _write_table(lines, sub, v, f"[{_format_path(sub)}]")
        else:
            for element in v:
                if lines:
                    lines.append("")
                lines.append(f"[[{_format_path(sub)}]]")
                _write_table(lines, sub, element, None)


def dumps(document):
    """TOML text for a dict as tomllib returns it."""
    lines = []
    _write_table(lines, [], document, None)
    return "\n".join(lines) + "\n"
