"""Measured load-settlement data for the overlay: a CSV with a header line naming the columns settlement_mm and
stress_kPa (in any order, other columns ignored), then one row of numbers per point. Blank lines and lines
starting with '#' are skipped."""
import csv
import math

from .errors import BadInput

REQUIRED_COLUMNS = ("settlement_mm", "stress_kPa")


def read_measured_curve(path):
    """Returns (settlement_mm, stress_kPa) as two lists of floats. Raises BadInput naming the file and line."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            lines = f.read().splitlines()
    except OSError as e:
        raise BadInput(f"{path}: cannot read the measured data: {e.strerror}") from None
    except UnicodeDecodeError:
        raise BadInput(f"{path}: not a text file (UTF-8 CSV expected)") from None
    rows = [(number, line) for number, line in enumerate(lines, start=1)
            if line.strip() and not line.lstrip().startswith("#")]
    if not rows:
        raise BadInput(f"{path}: empty; expected a header line with {', '.join(REQUIRED_COLUMNS)}")
    header_line, header_text = rows[0]
    header = [h.strip() for h in next(csv.reader([header_text]))]
    missing = [c for c in REQUIRED_COLUMNS if c not in header]
    if missing:
        raise BadInput(f"{path}: line {header_line}: header {header_text.strip()!r} lacks the column(s) "
                       f"{', '.join(missing)} (expected {', '.join(REQUIRED_COLUMNS)})")
    index = [header.index(c) for c in REQUIRED_COLUMNS]
    settlement, stress = [], []
    for number, text in rows[1:]:
        fields = [v.strip() for v in next(csv.reader([text]))]
        if len(fields) != len(header):
            raise BadInput(f"{path}: line {number}: {len(fields)} fields, the header has {len(header)}: "
                           f"{text.strip()!r}")
        values = []
        for column, i in zip(REQUIRED_COLUMNS, index):
            try:
                value = float(fields[i])
            except ValueError:
                value = math.nan
            if not math.isfinite(value):
                raise BadInput(f"{path}: line {number}: {column} = {fields[i]!r} is not a finite number")
            values.append(value)
        settlement.append(values[0])
        stress.append(values[1])
    if not settlement:
        raise BadInput(f"{path}: line {header_line}: a header but no data rows")
    return settlement, stress
