"""Tools of the suspension studies: time-series statistics and the particle-stress estimate.

The viscosity error bars of the ``suspension_*`` cases come from :mod:`sd.runs.timeseries`;
here they are checked against series whose answer is known in closed form, and the
stresslet estimate of η_r (``State.viscosity_stresslet``) is checked against the
independent wall-force estimate for fibers and for bodies pushed by the repulsion.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import sd
from sd.runs.timeseries import block_average, combine, mser_truncation


def ar1(n: int, rho: float, rng: np.random.Generator) -> np.ndarray:
    """Stationary AR(1) series x_t = ρ x_{t−1} + e_t, e ~ N(0, 1), started in equilibrium."""
    from scipy.signal import lfilter

    e = rng.standard_normal(n)
    e[0] /= math.sqrt(1.0 - rho**2)
    return lfilter([1.0], [1.0, -rho], e)


def ar1_var_of_mean(n: int, rho: float) -> float:
    """Exact variance of the mean of n samples of the AR(1) series:
    σ_x²/n [1 + 2 Σ_{k<n} (1 − k/n) ρ^k], σ_x² = 1/(1 − ρ²)."""
    k = np.arange(1, n)
    return (1.0 / (1.0 - rho**2)) / n * (1.0 + 2.0 * np.sum((1.0 - k / n) * rho**k))


@pytest.mark.parametrize("rho", [0.0, 0.9, 0.98])
def test_block_average_matches_the_exact_ar1_error(rho: float) -> None:
    """Over 100 independent AR(1) series (n = 2^13, 83 to 8192 correlation times) the
    blocked variance of the mean agrees with the exact one: the mean of sem² within 15 %
    (the estimate of one series scatters by ≈ 40 % with its few blocks, so ≈ 4 % over
    100; without the Richardson step it is 25–35 % low at ρ = 0.9–0.98), and the true
    mean 0 lies within 2 sem in at least 85 % of the series (95 % for a Gaussian, less
    with an estimated error)."""
    rng = np.random.default_rng(3)
    n = 2**13
    exact = ar1_var_of_mean(n, rho)
    ests, inside = [], 0
    for _ in range(100):
        b = block_average(ar1(n, rho, rng))
        ests.append(b.sem**2)
        inside += abs(b.mean) <= 2.0 * b.sem
    assert np.mean(ests) == pytest.approx(exact, rel=0.15)
    assert inside >= 85


def test_block_average_correlation_time() -> None:
    """τ = ½ (sem/sem_naive)² is the integrated correlation time ½ (1 + ρ)/(1 − ρ) of AR(1)."""
    rng = np.random.default_rng(5)
    rho = 0.8
    taus = [block_average(ar1(2**14, rho, rng)).tau for _ in range(20)]
    assert np.mean(taus) == pytest.approx(0.5 * (1 + rho) / (1 - rho), rel=0.15)


def test_block_average_refuses_short_series() -> None:
    with pytest.raises(ValueError, match="at least"):
        block_average(np.zeros(10))


def test_mser_cuts_a_transient_and_keeps_a_stationary_series() -> None:
    """An exponential start-up (10 σ, decay 50 samples) on AR(1) noise is cut after ≈ 2–8
    decay times; a stationary series loses little (< 10 %) on average."""
    rng = np.random.default_rng(11)
    n = 4000
    t = np.arange(n)
    cuts = [mser_truncation(ar1(n, 0.5, rng) + 10.0 * np.exp(-t / 50.0)) for _ in range(10)]
    assert 100 <= min(cuts) and max(cuts) <= 400
    stationary = [mser_truncation(ar1(n, 0.5, rng)) for _ in range(10)]
    assert np.mean(stationary) < 0.1 * n


def test_combine() -> None:
    """One run keeps its own error; runs that agree better than their errors keep the
    combined block error; runs that scatter take the scatter."""
    assert combine([1.0], [0.1]) == (1.0, 0.1)
    m, s = combine([1.0, 1.0, 1.0, 1.0], [0.1, 0.1, 0.1, 0.1])
    assert m == 1.0 and s == pytest.approx(0.05)
    m, s = combine([0.0, 2.0], [0.01, 0.01])
    assert m == 1.0 and s == pytest.approx(1.0)


# ---------------------------------------------------------------------------------------
# η_r from the particle stress against η_r from the wall force
#
# At mid-gap the two differ by one cell factor, the same for every body: the wall force of
# this cell also carries the drag of the pure-fluid layer below the lower wall, which the
# particles do not change, so η_r − 1 from the wall force is (η_r − 1 from the particle
# stress) × fluid_layer / (H + fluid_layer) ≈ 1/2 at the default cell (measured for one
# sphere: 2.000).  A body whose stresslet misses a part — the first moment of a fiber's
# constraint forces, or the virial of the repulsion — breaks the ratio.

WALLS = sd.Walls()


def _ratio(system: sd.System) -> float:
    st = sd.solve(system)
    return (st.viscosity_stresslet - 1.0) / (st.viscosity - 1.0)


def test_cell_factor_of_one_sphere() -> None:
    """The reference: one free sphere at mid-gap, ratio 2 (1 %: the walls are rows of
    spheres, not planes)."""
    assert _ratio(sd.System(spheres=[sd.Sphere((40.0, 20.0))], walls=WALLS)) == pytest.approx(
        2.0, rel=0.01)


@pytest.mark.parametrize("a_r", [2, 4])
def test_fiber_stresslet_includes_the_constraint_force_moment(a_r: int) -> None:
    """A lone fiber at mid-gap has the sphere's ratio (2 %: its spheres reach farther from
    mid-gap); the spheres' stresslets alone give 0.5 for a_r = 4."""
    fib = sd.System(fibers=[sd.Fiber(a_r, (40.0, 20.0), 0.7)], walls=WALLS)
    assert _ratio(fib) == pytest.approx(2.0, rel=0.02)


def test_fiber_stresslet_converges_with_the_lubrication_floor() -> None:
    """The touching spheres of a fiber sit at the lubrication floor; the fiber's stresslet
    is a rigid-body quantity and must not depend on it (1e-4 vs 1e-8: < 1e-6 of η_r − 1)."""
    vals = [sd.solve(sd.System(fibers=[sd.Fiber(4, (40.0, 20.0), 0.7)], walls=WALLS,
                               lubrication_floor=fl)).viscosity_stresslet for fl in (1e-4, 1e-8)]
    assert abs(vals[0] - vals[1]) < 1e-6 * (vals[1] - 1.0)


@pytest.mark.parametrize("kind", ["spheres", "fibers", "spheres across x = Lx"])
def test_repulsion_virial_enters_the_particle_stress(kind: str) -> None:
    """Two bodies 0.003a apart, pushed apart by eq 7 (F0 = 0.01, τ = 100: a force ≈ 50,
    100× the shear forces): the wall force sees nearly no change, and so must the particle
    stress — the spheres' lubrication stresslets alone grow to 100× the wall value, the
    pair virial cancels that.  Ratio within 5 % of 2 (the pair's own wall effect at
    a 1e-3 level of η_r − 1 moves it by a few %)."""
    rep = sd.Repulsion(0.01, 100.0)
    h = math.sqrt(2.003**2 - 1.0)
    if kind == "fibers":
        system = sd.System(fibers=[sd.Fiber(4, (40.0, 20.0), 0.0),
                                   sd.Fiber(4, (41.0, 20.0 + h), 0.0)],
                           walls=WALLS, repulsion=rep)
    elif kind == "spheres":
        system = sd.System(spheres=[sd.Sphere((40.0, 20.0)), sd.Sphere((41.0, 20.0 + h))],
                           walls=WALLS, repulsion=rep)
    else:  # the pair straddles the periodic boundary: the minimum image decides
        system = sd.System(spheres=[sd.Sphere((79.5, 20.0)), sd.Sphere((0.5, 20.0 + h))],
                           walls=WALLS, repulsion=rep)
    assert _ratio(system) == pytest.approx(2.0, rel=0.05)
