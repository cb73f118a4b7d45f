"""Whether K packings are enough: the ensemble goes on until the confidence band's half width on the stress
concentration ratio n at the final settlement is at most `target_half_width` times n (and at least
`min_packings` packings completed), or until `max_packings` packings have been run. A column-only footing has no
n (its plate covers no clay): the rule is then on the column's stress (the caller passes that band; the messages
say "n" for either)."""
import math
from dataclasses import dataclass

# The defaults and allowed ranges of the [ensemble] keys (scripts/demfdm ensemble checks them with
# settings_problems before anything runs; scripts/ensemble_results again).
DEFAULTS = {"min_packings": 3, "max_packings": 32, "target_half_width": 0.1}
MOST_PACKINGS = 1000


@dataclass
class Verdict:
    stop: bool
    met: bool            # the target was reached (with at least min_packings complete)
    half_width_ratio: float   # half width of n's band / |mean n| at the final settlement (NaN below 2 packings)
    reason: str


def settings_problems(min_packings, max_packings, target_half_width, prefix="ensemble."):
    """One message per setting out of its range, naming the key (`prefix` + name), its value and what is
    allowed; empty when all are fine."""
    problems = []

    def integer(value):
        return isinstance(value, int) and not isinstance(value, bool)

    if not (integer(min_packings) and 2 <= min_packings <= MOST_PACKINGS):
        problems.append(f"{prefix}min_packings = {min_packings!r}: allowed an integer from 2 (one packing has "
                        f"no spread) to {MOST_PACKINGS}")
    low = min_packings if integer(min_packings) and min_packings >= 2 else 2
    if not (integer(max_packings) and low <= max_packings <= MOST_PACKINGS):
        problems.append(f"{prefix}max_packings = {max_packings!r}: allowed an integer from {prefix}min_packings "
                        f"({low}) to {MOST_PACKINGS}")
    number = isinstance(target_half_width, (int, float)) and not isinstance(target_half_width, bool)
    if not (number and 0.0 < target_half_width <= 1.0):
        problems.append(f"{prefix}target_half_width = {target_half_width!r}: allowed a number above 0 up to 1 "
                        "(the band's half width on n as a fraction of n; 0.1 is 10 %)")
    return problems


def relative_half_width(mean, half_width):
    return abs(half_width / mean) if mean != 0.0 and math.isfinite(mean) and math.isfinite(half_width) else math.nan


def verdict(n_mean, n_half_width, complete, run, min_packings, max_packings, target_half_width):
    """`complete`: packings that completed (K, the ensemble); `run`: packings run so far (failed ones included:
    they count against max_packings, so an ensemble of failing runs ends)."""
    ratio = relative_half_width(n_mean, n_half_width) if complete >= 2 else math.nan
    met = complete >= min_packings and ratio <= target_half_width
    if met:
        return Verdict(True, True, ratio, f"half width {100 * ratio:.1f} % of n <= {100 * target_half_width:g} % "
                                          f"with K = {complete} (at least {min_packings})")
    if run >= max_packings:
        what = f"{100 * ratio:.1f} % of n" if math.isfinite(ratio) else "undefined"
        return Verdict(True, False, ratio, f"maximum of {max_packings} packings reached: half width {what}, "
                                           f"target {100 * target_half_width:g} %, K = {complete} complete")
    return Verdict(False, False, ratio, "more packings needed")
