"""Statistics of an ensemble's outcomes: pure functions of arrays (no I/O).

- :func:`wilson_interval`: the Wilson score interval of a binomial proportion (Wilson 1927,
  *J. Amer. Statist. Assoc.* 22, 209–212; Agresti & Coull 1998, eq. (2)): it keeps its coverage
  near the nominal level for small counts and for proportions near 0 or 1, where the normal
  approximation p ± z sqrt(p(1 − p)/n) collapses to a zero-width interval.
- :func:`spearman_rho`: Spearman's rank correlation (Pearson correlation of the ranks, ties
  given their mean rank).
- :func:`quartile_rates`: the rate of a 0/1 outcome in each quartile of a parameter;
- :func:`value_rates`: the same per distinct value (a parameter drawn from a list).
- :func:`running_proportion`: the proportion and its Wilson band after each sample.
"""

from __future__ import annotations

import math

import numpy as np

#: z of a two-sided 95 % interval, Φ⁻¹(0.975).
Z95 = 1.959963984540054


def wilson_interval(successes, n, z: float = Z95):
    """Wilson score interval of a binomial proportion.

    Parameters
    ----------
    successes : int or array_like
        Number of successes k [-].
    n : int or array_like
        Number of trials [-]; where n = 0 the interval is [0, 1].
    z : float
        Standard-normal quantile of the two-sided level (1.96 for 95 %).

    Returns
    -------
    (lo, hi) : floats or numpy.ndarray
        ``(p̂ + z²/2n ∓ z sqrt(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n)``, p̂ = k/n, clipped to [0, 1].
    """
    k = np.asarray(successes, dtype=float)
    m = np.asarray(n, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        p = np.where(m > 0, k / m, 0.0)
        z2n = np.where(m > 0, z * z / m, 0.0)
        centre = (p + 0.5 * z2n) / (1.0 + z2n)
        half = z / (1.0 + z2n) * np.sqrt(np.where(m > 0, p * (1.0 - p) / m + z2n / (4.0 * m), 0.0))
    lo = np.where(m > 0, np.clip(centre - half, 0.0, 1.0), 0.0)
    hi = np.where(m > 0, np.clip(centre + half, 0.0, 1.0), 1.0)
    # exact ends: no success -> lo = 0, all successes -> hi = 1 (rounding can leave 1e-17)
    lo = np.where(k <= 0, 0.0, lo)
    hi = np.where((m > 0) & (k >= m), 1.0, hi)
    if lo.ndim == 0:
        return float(lo), float(hi)
    return lo, hi


def ranks(x) -> np.ndarray:
    """Ranks 1…n of ``x``, ties given their mean rank [-]."""
    x = np.asarray(x, dtype=float).ravel()
    n = x.size
    if n == 0:
        return np.empty(0)
    order = np.argsort(x, kind="mergesort")
    xs = x[order]
    # groups of equal values in sorted order, positions first…last: each gets 0.5 (first + last) + 1 (NaNs
    # compare unequal, so each is a group of its own)
    new = np.ones(n, dtype=bool)
    new[1:] = xs[1:] != xs[:-1]
    first = np.flatnonzero(new)
    last = np.append(first[1:], n) - 1
    r = np.empty(n)
    r[order] = np.repeat(0.5 * (first + last) + 1.0, last - first + 1)
    return r


def spearman_rho(x, y, *, y_ranks=None) -> float:
    """Spearman's rank correlation of two samples [-]; NaN when either is constant or n < 3.

    Parameters
    ----------
    x, y : array_like, shape (n,)
        Paired values (NaNs must be removed by the caller).
    y_ranks : array_like, shape (n,), optional
        ``ranks(y)``, when the caller correlates several ``x`` with one ``y`` (not ranked again).
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.size != y.size:
        raise ValueError("x and y need the same length")
    if x.size < 3:
        return float("nan")
    rx, ry = ranks(x), (ranks(y) if y_ranks is None else np.array(y_ranks, dtype=float))
    rx -= rx.mean()
    ry -= ry.mean()
    den = math.sqrt(float(np.dot(rx, rx)) * float(np.dot(ry, ry)))
    return float(np.dot(rx, ry) / den) if den > 0 else float("nan")


def quartile_rates(x, outcome) -> list[dict]:
    """Rate of a 0/1 outcome per quartile of a parameter.

    Parameters
    ----------
    x : array_like, shape (n,)
        Parameter values (any unit).
    outcome : array_like of bool, shape (n,)
        The outcome per sample.

    Returns
    -------
    list of dict
        Four bins ``{lo, hi, n, rate}`` between the 0, 25, 50, 75 and 100 % quantiles of ``x``
        (each bin holds lo < x <= hi, the first also x = lo; ``rate`` None for an empty bin, as
        happens for a parameter with few distinct values).
    """
    x = np.asarray(x, dtype=float)
    v = np.asarray(outcome, dtype=bool)
    if x.size == 0:
        return []
    edges = np.quantile(x, [0.0, 0.25, 0.5, 0.75, 1.0])
    out = []
    for q in range(4):
        lo, hi = float(edges[q]), float(edges[q + 1])
        m = (x > lo) & (x <= hi) if q > 0 else (x >= lo) & (x <= hi)
        n = int(np.count_nonzero(m))
        out.append(dict(lo=lo, hi=hi, n=n, rate=(float(np.count_nonzero(v[m])) / n if n else None)))
    return out


def value_rates(x, outcome) -> list[dict]:
    """Rate of a 0/1 outcome per distinct value of a parameter (for a parameter drawn from a list of values,
    whose quartiles would merge or leave empty bins).

    Returns
    -------
    list of dict
        ``{lo, hi, n, rate}`` per distinct value in increasing order, ``lo = hi`` = the value (the bins of
        :func:`quartile_rates`, one per value).
    """
    x = np.asarray(x, dtype=float)
    v = np.asarray(outcome, dtype=bool)
    out = []
    for value in np.unique(x):
        m = x == value
        n = int(np.count_nonzero(m))
        out.append(dict(lo=float(value), hi=float(value), n=n, rate=float(np.count_nonzero(v[m])) / n))
    return out


def running_proportion(outcome, z: float = Z95):
    """Proportion of a 0/1 outcome after each of the first 1…n samples, with its Wilson interval.

    Returns
    -------
    (n, p, lo, hi) : numpy.ndarray, shape (n,) each
    """
    v = np.asarray(outcome, dtype=bool)
    n = np.arange(1, v.size + 1)
    k = np.cumsum(v)
    lo, hi = wilson_interval(k, n, z)
    return n, k / np.maximum(n, 1), np.atleast_1d(lo), np.atleast_1d(hi)
