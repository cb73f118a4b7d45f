"""The mean of K curves (one per packing, on a common settlement axis) and the confidence band of that mean.

The band is Student's t interval of the mean of K independent samples (e.g. Montgomery & Runger, Applied
Statistics and Probability for Engineers, section 8.2): mean +- t_{(1+c)/2, K-1} s / sqrt(K), with s the sample
standard deviation (divisor K-1) and c the confidence (0.95). It says where the mean over all packings of the cell
lies, not where one packing's curve lies (that spread is s itself).
"""
import math
from dataclasses import dataclass

import numpy as np

from .student_t import quantile_two_sided

CONFIDENCE = 0.95


@dataclass
class Band:
    """Per point of the axis: mean, sample standard deviation, half width of the band, and its two edges."""
    mean: np.ndarray
    std: np.ndarray
    half_width: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    samples: int          # K
    t_quantile: float     # t_{(1+c)/2, K-1}
    confidence: float


def mean_and_band(samples, confidence=CONFIDENCE):
    """`samples`: K x P (K packings, P points of the axis; NaN where a packing has no value, which makes that
    point's mean and band NaN). K >= 2: one packing has no spread to estimate."""
    samples = np.atleast_2d(np.asarray(samples, dtype=float))
    k = samples.shape[0]
    if k < 2:
        raise ValueError(f"a confidence band needs at least 2 samples, not {k}")
    mean = samples.mean(axis=0)
    std = samples.std(axis=0, ddof=1)
    t = quantile_two_sided(confidence, k - 1)
    half = t * std / math.sqrt(k)
    return Band(mean=mean, std=std, half_width=half, lower=mean - half, upper=mean + half, samples=k,
                t_quantile=t, confidence=confidence)
