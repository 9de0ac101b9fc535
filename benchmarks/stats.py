"""Checks on statistical quantities (means with error bars) that can fail.

The rule (issue 16): a check on a mean fails when its error bar is zero, NaN or rests on
fewer than :data:`MIN_INDEPENDENT` independent samples (blocks of a block average, or
seeds); a tolerance is fixed in advance — a relative tolerance with its reason, or the
error bar with a floor fixed in advance — never "2σ of the measured value" alone, which
passes anything when σ is large and is undefined when σ = 0.

* :func:`difference_check` — a difference expected to be positive (η_r rising with φ,
  fibers above spheres): passes when d ≥ ``z`` · max(σ, ``floor``).
* :func:`mean_check` — a mean against a reference value within a fixed relative
  tolerance, valid only with a usable error bar.
"""

from __future__ import annotations

import math

from benchmarks.registry import Metric

#: fewest independent samples (blocks or seeds) an error bar may rest on
MIN_INDEPENDENT = 5


def error_bar_problem(sigma: float, n_independent: int) -> str:
    """Why an error bar is unusable ("" when it is usable)."""
    if not math.isfinite(sigma):
        return f"error bar is {sigma}"
    if sigma <= 0.0:
        return "error bar is zero"
    if n_independent < MIN_INDEPENDENT:
        return f"error bar rests on {n_independent} < {MIN_INDEPENDENT} independent samples"
    return ""


def z_score(diff: float, sigma: float, n_independent: int, floor: float) -> float:
    """diff / max(σ, floor), or NaN when the error bar is unusable (:func:`error_bar_problem`)."""
    if error_bar_problem(sigma, n_independent):
        return math.nan
    return diff / max(sigma, floor)


def difference_check(name: str, diff: float, sigma: float, n_independent: int, *,
                     floor: float, reason: str, z: float = 2.0,
                     check: bool = True) -> Metric:
    """``diff`` > 0 with significance: value = diff / max(σ, floor), passes when ≥ ``z``.

    Stored negated as an upper bound (−value ≤ −z) so that NaN — an unusable error bar —
    fails.  ``floor`` is the smallest credible σ in the units of ``diff``, fixed in
    advance with its reason in ``reason``; ``check=False`` makes it information.
    """
    problem = error_bar_problem(sigma, n_independent)
    zval = z_score(diff, sigma, n_independent, floor)
    txt = (f"d = {diff:.4g} ± {sigma:.2g} ({n_independent} independent samples, σ floor "
           f"{floor:.2g})" + (f"; UNUSABLE: {problem}" if problem else f"; z = {zval:.2f}"))
    return Metric(f"{name}: −z", -zval, -z, 0.0 if check else None, bound=True,
                  reason=f"{reason} Passes when d ≥ {z:g}·max(σ, floor). {txt}")


def mean_check(name: str, value: float, sigma: float, n_independent: int, reference: float,
               rel_tol: float, *, reason: str, check: bool = True) -> Metric:
    """``value`` within ``rel_tol`` of ``reference``; NaN (fails) without a usable error bar."""
    problem = error_bar_problem(sigma, n_independent)
    v = math.nan if problem else value
    return Metric(name, v, reference, rel_tol if check else None,
                  reason=f"{reason} ({value:.5g} ± {sigma:.2g}, {n_independent} independent "
                  f"samples{'; UNUSABLE: ' + problem if problem else ''})")
