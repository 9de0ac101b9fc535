r"""Statistics of a stationary time series: start-up transient, block-averaged error bars.

Used for the suspension viscosity η_r(t) (the ``suspension_*`` cases), whose samples are
correlated over a strain or so, so the naive standard error σ/√n is too small.

* :func:`mser_truncation` — where the start-up transient ends: the MSER rule (White 1997;
  White, Cobb & Spratt 2000).  For each candidate cut d the remaining series x[d:] gives
  the statistic Σ (x_i − x̄_d)² / (n − d)², an estimate of the squared standard error of
  the mean that grows when a transient is kept (large deviations) and when too much is
  thrown away (fewer samples); the cut is its minimiser over d ≤ n/2, taken on batch
  means of ``batch`` samples (MSER-5) so that single fluctuations do not decide it.
* :func:`block_average` — the standard error of the mean of correlated samples by
  blocking (Flyvbjerg & Petersen 1989): the series is averaged over blocks of 1, 2, 4, …
  samples; the naive standard error of the block means grows with the block length until
  the blocks are longer than the correlation time, then stays (a plateau).  The level is
  the first at which the block means test as uncorrelated (Jonsson 2018), and the
  residual correlation of neighbouring blocks is removed with the next level (one
  Richardson step in 1/b).
* :func:`combine` — mean and error bar over independent runs (seeds), the larger of the
  scatter between runs and the runs' own block errors.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["BlockAverage", "block_average", "mser_truncation", "combine"]


@dataclass
class BlockAverage:
    """Result of :func:`block_average`.

    ``mean`` of the series, ``sem`` its standard error (at the plateau), ``block`` the
    block length (samples) there, ``n_blocks`` how many blocks it had, ``plateau``
    whether a plateau was found (False: ``sem`` is the last level's, a lower bound),
    ``sems`` the standard error at every level (block lengths 1, 2, 4, …),
    ``tau`` the integrated correlation time in samples, ½ (sem/sem_naive)².
    """

    mean: float
    sem: float
    block: int
    n_blocks: int
    plateau: bool
    sems: list[float] = field(default_factory=list)
    tau: float = 0.5


def block_average(x: np.ndarray, min_blocks: int = 8, alpha: float = 0.01) -> BlockAverage:
    """Block-averaged standard error of the mean of ``x`` (Flyvbjerg & Petersen 1989).

    Level k holds the means of blocks of 2^k samples (a trailing odd sample is dropped at
    each halving).  The level is chosen by Jonsson's (2018) test: the first k at which the
    block means of all levels ≥ k look uncorrelated, M_k = Σ_{i≥k} n_i (γ_i/s_i²)² below
    the χ² quantile 1 − ``alpha`` with as many degrees of freedom as terms (γ_i the lag-1
    autocovariance, s_i² the variance of the n_i block means).  Levels with fewer than
    ``min_blocks`` blocks are not used; when no level passes, the last one is returned
    with ``plateau=False`` (the series is too short for its correlation time, and the
    error is then a lower bound).  The variance of the mean at the chosen level is
    corrected with the next one (see the comment in the code).
    """
    from scipy.stats import chi2

    x = np.asarray(x, dtype=float).ravel()
    n = x.size
    if min_blocks < 2:
        raise ValueError(f"block_average: min_blocks must be >= 2, got {min_blocks}")
    if n < 2 * min_blocks:
        raise ValueError(f"block_average: need at least {2 * min_blocks} samples, got {n}")
    mean = float(x.mean())
    var: list[float] = []
    gam: list[float] = []
    counts: list[int] = []
    y = x.copy()
    while y.size >= min_blocks:
        m = y.size
        mu = float(y.mean())
        var.append(float(np.mean((y - mu) ** 2)))
        gam.append(float(np.sum((y[:-1] - mu) * (y[1:] - mu)) / m))
        counts.append(m)
        y = 0.5 * (y[: 2 * (m // 2)][0::2] + y[: 2 * (m // 2)][1::2])
    v = np.asarray(var)
    g = np.asarray(gam)
    c = np.asarray(counts, dtype=float)
    terms = np.where(v > 0, c * (g / np.where(v > 0, v, 1.0)) ** 2, 0.0)
    M = np.cumsum(terms[::-1])[::-1]
    levels = len(counts)
    k_best, plateau = levels - 1, False
    for k in range(levels):
        if M[k] < chi2.ppf(1.0 - alpha, levels - k):
            k_best, plateau = k, True
            break
    sem2 = [vi / (ci - 1) if ci > 1 else 0.0 for vi, ci in zip(v, c, strict=True)]
    var_mean = sem2[k_best]
    if plateau and k_best + 1 < levels:
        # blocks of b samples still correlate a little: for an exponentially decaying
        # autocorrelation b·var_b = A − B/b (+ O(ρ^b)), so the levels b and 2b eliminate
        # B/b (first-order Richardson step); measured on AR(1) series, this removes the
        # 15–50 % low bias of the plain level down to a few % once n ≥ 20 correlation times
        var_mean = max(var_mean, 2.0 * sem2[k_best + 1] - sem2[k_best])
    sem = math.sqrt(var_mean)
    sems = [math.sqrt(q) for q in sem2]
    tau = 0.5 * var_mean / sem2[0] if sem2[0] > 0 else 0.5
    return BlockAverage(mean=mean, sem=sem, block=2**k_best, n_blocks=counts[k_best],
                        plateau=plateau, sems=sems, tau=tau)


def mser_truncation(x: np.ndarray, batch: int = 5, max_fraction: float = 0.5) -> int:
    """Index of the first sample after the start-up transient (MSER-``batch``).

    The cut is searched over the first ``max_fraction`` of the series (at batch
    boundaries); see the module docstring.  Returns a sample index (a multiple of
    ``batch``).
    """
    x = np.asarray(x, dtype=float).ravel()
    nb = x.size // batch
    if nb < 4:
        raise ValueError(f"mser_truncation: need at least {4 * batch} samples, got {x.size}")
    y = x[: nb * batch].reshape(nb, batch).mean(axis=1)
    d_max = max(1, int(max_fraction * nb))
    # suffix sums give every cut's statistic in one pass
    s1 = np.cumsum(y[::-1])[::-1]
    s2 = np.cumsum((y**2)[::-1])[::-1]
    d = np.arange(d_max)
    m = nb - d
    ssd = s2[d] - s1[d] ** 2 / m
    stat = ssd / m**2
    return int(np.argmin(stat)) * batch


def combine(means: list[float], sems: list[float]) -> tuple[float, float]:
    """Mean over independent runs and its standard error.

    With one run, its own error; with several, the larger of the scatter between runs
    (sample standard deviation / √n, which holds every source of run-to-run variation,
    the configuration included) and the runs' combined block errors (√Σσ_i² / n, which
    guards against a scatter that happens to be small with few runs).
    """
    m = np.asarray(means, dtype=float)
    s = np.asarray(sems, dtype=float)
    if m.size == 0 or m.size != s.size:
        raise ValueError("combine: give as many errors as means (at least one)")
    if m.size == 1:
        return float(m[0]), float(s[0])
    within = math.sqrt(float(np.sum(s**2))) / m.size
    between = float(np.std(m, ddof=1)) / math.sqrt(m.size)
    return float(m.mean()), max(within, between)
