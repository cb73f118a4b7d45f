"""The loading branch of a run's history: a quantity read at given settlements, and the part of the run past
the seating, where the clay carries load and ratios of stresses mean something."""
import numpy as np

# The clay (or the untreated cell) counts as "carrying load" above this share of its largest value in the run.
SEATING_SHARE = 0.05


def values_at_settlements(settlement, values, targets):
    """`values` of a history interpolated linearly at each of `targets` (m) on the loading branch: between the
    first row whose settlement reaches the target and the row before it (the settlement rises monotonically
    while loading; the seating part, settlement ~ 0, comes first). NaN where the run never got there."""
    settlement = np.asarray(settlement, dtype=float)
    values = np.asarray(values, dtype=float)
    targets = np.atleast_1d(np.asarray(targets, dtype=float))
    out = np.full(targets.shape, np.nan)
    if len(settlement) == 0:
        return out
    reached = np.maximum.accumulate(settlement)   # first index with reached >= x is the first with settlement >= x
    inside = targets <= reached[-1] + 1e-12
    i = np.minimum(np.searchsorted(reached, targets[inside], side="left"), len(settlement) - 1)
    before = np.maximum(i - 1, 0)
    rise = settlement[i] - settlement[before]
    with np.errstate(divide="ignore", invalid="ignore"):
        w = np.where((i > 0) & (rise != 0.0), (targets[inside] - settlement[before]) / rise, 1.0)
    out[inside] = values[before] + w * (values[i] - values[before])
    return out


def loaded_mask(settlement, carrying):
    """Mask of the rows past the seating part: settlement > 0 and `carrying` (the stress that must carry load,
    e.g. the clay's) above SEATING_SHARE of its largest magnitude."""
    carrying = np.asarray(carrying, dtype=float)
    peak = np.nanmax(np.abs(carrying)) if len(carrying) else 0.0
    if not peak > 0.0:
        return np.zeros(len(carrying), dtype=bool)
    return (np.asarray(settlement) > 0.0) & (carrying > SEATING_SHARE * peak)


def loaded_part(history):
    """Mask of the history rows past the seating part (the clay stress carrying load)."""
    return loaded_mask(history["settlement"], history["stress_clay"])


def ratio_where_loaded(settlement, numerator, denominator):
    """numerator / denominator where the denominator carries load (loaded_mask), NaN elsewhere."""
    numerator = np.asarray(numerator, dtype=float)
    denominator = np.asarray(denominator, dtype=float)
    mask = loaded_mask(settlement, denominator)
    out = np.full(numerator.shape, np.nan)
    out[mask] = numerator[mask] / denominator[mask]
    return out
