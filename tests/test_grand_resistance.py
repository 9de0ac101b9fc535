"""Grand resistance R = M∞⁻¹ + Σ(R2B − R2B∞): symmetry, positivity, dissipation.

Exact properties of Stokes flow (reciprocal theorem: R symmetric; the
dissipation vᵀRv of any rigid-particle motion is positive) that SD must keep
for random non-overlapping configurations, unbounded and periodic.

Symmetry here is information, not a check: ``spd_inverse`` mirrors one triangle and the
pair blocks are mirrored in ``sd.nearfield.lubrication``, so R = Rᵀ by construction.  Reciprocity
is checked where it can fail in tests/test_reciprocity.py (unmirrored pair blocks, LU
inverse); positive definiteness, checked below, can fail.
"""

from __future__ import annotations

import numpy as np
import pytest

import sd
from sd.dynamics.solver import grand_resistance


def _random_spheres(rng: np.random.Generator, n: int, L: float, gap: float) -> list[sd.Sphere]:
    pts: list[np.ndarray] = []
    while len(pts) < n:
        p = rng.uniform(0.0, L, 2)
        d = [np.linalg.norm(((p - q) + L / 2) % L - L / 2) for q in pts]
        if all(v >= 2.0 + gap for v in d):
            pts.append(p)
    return [sd.Sphere(center=tuple(p)) for p in pts]


@pytest.mark.parametrize("monolayer", [True, False])
@pytest.mark.parametrize("periodic", [False, True])
def test_resistance_spd_with_lubrication(rng: np.random.Generator, monolayer: bool,
                                         periodic: bool) -> None:
    L = 16.0
    for _ in range(3):
        # gaps down to 1e-3: the near-contact regime where lubrication dominates
        spheres = _random_spheres(rng, 24, L, 1e-3)
        box = sd.Box(L, L, 12.0) if periodic else None
        system = sd.System(spheres=spheres, box=box, monolayer=monolayer)
        x = system.sphere_positions()
        R = grand_resistance(system, x, lubrication=True)
        # information, not a check: symmetric by construction (mirrored blocks and
        # inverse; see the module docstring); kept as a consistency line
        assert np.abs(R - R.T).max() <= 1e-12 * np.abs(R).max()
        ev = np.linalg.eigvalsh(0.5 * (R + R.T))
        assert ev.min() > 0.0
        # dissipation of random generalised velocities is positive
        v = rng.normal(size=(5, R.shape[0]))
        assert np.all(np.einsum("ki,ij,kj->k", v, R, v) > 0.0)


def test_dissipation_of_solved_shear_state_nonnegative() -> None:
    """For the solved force-free state the work done by the flow is ≥ 0: −Σ S:E∞ ≥ 0.

    With F = T = 0 the rate of energy dissipated by the particles equals
    S_hyd : E∞ summed over the spheres (Batchelor 1970), which must be ≥ 0.
    """
    fibers = [sd.Fiber(n_spheres=4, center=(0.0, 0.0), angle=0.4),
              sd.Fiber(n_spheres=3, center=(2.0, 5.2), angle=-0.3)]
    system = sd.System(fibers=fibers, spheres=[sd.Sphere(center=(-6.0, -3.0))])
    st = sd.solve(system, lubrication=True)
    E = system.flow.strain
    assert float(np.einsum("nij,ij->", st.stresslet, E)) > 0.0
