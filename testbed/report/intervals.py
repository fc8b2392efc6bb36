"""95 % intervals for a rate and for a mean.

A rate's is Wilson's score interval for a binomial proportion (Wilson 1927; Agresti & Coull
1998 compare it with the others): with k successes of n and z = 1.96,

    (k + z^2/2) / (n + z^2)  +-  z / (n + z^2) * sqrt(k (n - k) / n + z^2 / 4),

which stays inside [0, 1] and is not empty at 0 or n (20 of 20 gives [0.839, 1]), where the
normal approximation says [1, 1]. A mean's is the normal one, mean +- z s / sqrt(n), from the
sum and the sum of squares of its n values.
"""

from __future__ import annotations

import math

Z95 = 1.959963984540054


def wilson(passed: int, runs: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of passed / runs (0, 1 when there are no runs)."""
    if runs == 0:
        return 0.0, 1.0
    centre = (passed + z * z / 2) / (runs + z * z)
    half = z / (runs + z * z) * math.sqrt(passed * (runs - passed) / runs + z * z / 4)
    return max(0.0, centre - half), min(1.0, centre + half)


def mean_interval(total: float, total_sq: float, n: int, z: float = Z95) -> tuple[float | None, float, float]:
    """The mean of n values (given their sum and sum of squares) and its normal interval."""
    if n == 0:
        return None, math.nan, math.nan
    mean = total / n
    var = max(0.0, total_sq / n - mean * mean) * (n / (n - 1) if n > 1 else 0.0)
    half = z * math.sqrt(var / n)
    return mean, mean - half, mean + half
