"""The two-sided quantile of Student's t distribution, t_{1-alpha/2, nu}, for the confidence band of an ensemble
mean, with the standard library alone (the project's Python has no scipy).

For an integer number of degrees of freedom nu the probability A(t|nu) = P(|T| <= t) is a finite sum
(Abramowitz & Stegun 1964, Handbook of Mathematical Functions, 26.7.3 and 26.7.4), with theta = atan(t / sqrt(nu)):
  nu = 1:        A = 2 theta / pi
  nu odd  >= 3:  A = 2/pi [theta + sin(theta) (cos(theta) + 2/3 cos^3(theta) + ... + (2 4 ... (nu-3)) /
                                                (1 3 ... (nu-2)) cos^(nu-2)(theta))]
  nu even:       A = sin(theta) [1 + 1/2 cos^2(theta) + (1 3)/(2 4) cos^4(theta) + ... + (1 3 ... (nu-3)) /
                                                (2 4 ... (nu-2)) cos^(nu-2)(theta)]
A rises monotonically with t, so the quantile is found by bisection on theta in (0, pi/2).
"""
import math

BISECTION_STEPS = 200   # halves of (0, pi/2): far below double precision long before the last


def two_sided_probability(t, nu):
    """A(t|nu) = P(|T| <= t) for Student's t with `nu` (a positive integer) degrees of freedom, t >= 0."""
    if not (isinstance(nu, int) and nu >= 1):
        raise ValueError(f"degrees of freedom must be a positive integer, not {nu!r}")
    theta = math.atan(t / math.sqrt(nu))
    return _probability_of_angle(theta, nu)


def _probability_of_angle(theta, nu):
    s, c = math.sin(theta), math.cos(theta)
    if nu % 2 == 1:
        total, term = 0.0, c   # term: the series of A&S 26.7.3, first cos(theta)
        for k in range(1, (nu - 1) // 2 + 1):
            total += term
            term *= c * c * (2 * k) / (2 * k + 1)
        return 2.0 / math.pi * (theta + (s * total if nu > 1 else 0.0))
    total, term = 0.0, 1.0     # A&S 26.7.4, first 1
    for k in range(1, nu // 2 + 1):
        total += term
        term *= c * c * (2 * k - 1) / (2 * k)
    return s * total


def quantile_two_sided(confidence, nu):
    """t such that P(|T| <= t) = confidence (e.g. 0.95 gives t_{0.975, nu}), nu a positive integer."""
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must lie in (0, 1), not {confidence!r}")
    low, high = 0.0, math.pi / 2.0
    for _ in range(BISECTION_STEPS):
        mid = 0.5 * (low + high)
        if _probability_of_angle(mid, nu) < confidence:
            low = mid
        else:
            high = mid
        if high - low <= 1e-16:
            break
    return math.sqrt(nu) * math.tan(0.5 * (low + high))
