"""The plane-wall model (issue 10): API, exact single-sphere limits, reciprocal-theorem identities.

References: the exact sphere–plane solutions of ``reference.bispherical`` (Brenner 1961;
Goldman, Cox & Brenner 1967), symmetry, and momentum balance.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import sd
from benchmarks.cases.plane import exact_sphere_plane, sd_sphere_plane


def test_plane_api_and_bad_input() -> None:
    w = sd.Walls(gap=20.0, speed=2.0, model="plane")
    assert w.cell is None and w.n_per_wall == 0 and w.planes == ((0.0, 1), (20.0, -1))
    assert sd.PlaneWall().planes == ((0.0, 1),)
    with pytest.raises(ValueError, match="model"):
        sd.Walls(model="smooth")
    with pytest.raises(ValueError, match="shear_rate"):
        sd.PlaneWall(shear_rate=float("nan"))
    with pytest.raises(ValueError, match="below"):
        sd.System(spheres=[sd.Sphere((0.0, -3.0))], walls=sd.PlaneWall())
    with pytest.raises(sd.OverlapError, match="wall plane"):
        sd.System(spheres=[sd.Sphere((0.0, 0.9))], walls=sd.PlaneWall())
    with pytest.raises(ValueError, match="flow"):
        sd.System(spheres=[sd.Sphere((0.0, 3.0))], walls=sd.PlaneWall(),
                  flow=sd.SimpleShear(1.0))


@pytest.mark.parametrize("h", [1.01, 1.5, 3.0])
def test_single_sphere_exact(h: float) -> None:
    """Inside PLANE_INNER a lone sphere feels the exact plane: sd against the independent
    bispherical solution. 1e-4: the table interpolation of sd.nearfield.sphere_plane (≤ 1e-5
    measured) and the bispherical truncation, far below the 1 % of the issue; a wrong sign
    in the frame map, a missing double-counting subtraction or a wrong taper fails it by
    ≥ 1e-2 (the RPB far field alone is off by 0.7–98 % at these heights)."""
    ex = exact_sphere_plane(h)
    got = sd_sphere_plane(h)
    for key in ("lambda", "U_F", "U_shear", "Omega_shear"):
        assert got[key] == pytest.approx(ex[key], rel=1e-4), key


def test_force_free_body_puts_no_net_force_on_one_plane() -> None:
    """Momentum balance in the half space: the net force of a force-free body's disturbance
    on an infinite plane is zero (the far field decays too fast to carry momentum).
    Checks sd.boundaries.planes's single-plane rule Σ F_i and the solver's force balance: 1e-9 of
    the
    sphere forces (round-off of the solve)."""
    st = sd.solve(sd.System(fibers=[sd.Fiber(4, (0.0, 4.5), 0.6)], walls=sd.PlaneWall(1.0)))
    assert np.all(np.abs(st.wall_force[0]) < 1e-8)
    assert np.all(np.isnan(st.wall_force[1])) and np.all(np.isnan(st.wall_torque))


def test_two_plane_viscosity_identity() -> None:
    """Between two planes the reciprocal theorem makes the wall-force η_r equal the bodies'
    stresslet η_r for force- and torque-free bodies (sd.boundaries.planes docstring): two different
    formulas (wall weights 1 − y/H, ±1/2H on F, T, S against S_i + sym(d F^h)); a sign
    error in either, or a missing fiber force dipole, breaks it. 1e-10: round-off."""
    w = sd.Walls(gap=30.0, speed=1.0, model="plane")
    system = sd.System(fibers=[sd.Fiber(4, (0.0, 6.0), 0.8), sd.Fiber(2, (9.0, 20.0), 2.0)],
                       spheres=[sd.Sphere((5.0, 12.0))], walls=w)
    st = sd.solve(system)
    assert st.viscosity > 1.0
    assert st.viscosity_stresslet == pytest.approx(st.viscosity, abs=1e-10)
    # momentum: the walls' excess forces sum to the net force on the fluid (zero)
    assert st.wall_force[0, 0] + st.wall_force[1, 0] == pytest.approx(0.0, abs=1e-8)


def test_mirror_symmetry_between_planes() -> None:
    """A sphere at y and its mirror at H − y (with the shear's point symmetry x → −x,
    y → H − y) move with opposite velocities relative to the walls: the upper plane's
    mirror map in sd.farfield.blake and sd.boundaries.planes against the lower's. 1e-9:
    round-off."""
    w = sd.Walls(gap=12.0, speed=1.0, model="plane")
    a = sd.solve(sd.System(spheres=[sd.Sphere((0.0, 2.5))], walls=w))
    b = sd.solve(sd.System(spheres=[sd.Sphere((0.0, 9.5))], walls=w))
    assert b.sphere_velocity[0, 0] == pytest.approx(-a.sphere_velocity[0, 0], abs=1e-9)
    assert b.sphere_omega[0] == pytest.approx(a.sphere_omega[0], abs=1e-9)
    fa = sd.solve(sd.System(fibers=[sd.Fiber(3, (0.0, 4.0), 0.5)], walls=w))
    fb = sd.solve(sd.System(fibers=[sd.Fiber(3, (0.0, 8.0), 0.5)], walls=w))
    assert fb.fiber_velocity[0, 1] == pytest.approx(-fa.fiber_velocity[0, 1], abs=1e-9)
    assert fb.fiber_omega[0] == pytest.approx(fa.fiber_omega[0], abs=1e-9)


def test_plane_simulation_runs_and_pole_vaults() -> None:
    """A short run of a fiber above one plane: finite, the centroid moves off its start
    height while turning (the normal velocity is non-zero near the wall)."""
    system = sd.System(fibers=[sd.Fiber(4, (0.0, 5.0), math.pi / 2)], walls=sd.PlaneWall(1.0))
    traj = sd.simulate(system, t_end=2.0, dt=0.2)
    assert np.all(np.isfinite(traj.fiber_center))
    assert abs(traj.fiber_center[-1, 0, 1] - 5.0) > 1e-4


def test_plane_resistance_spd_near_contact() -> None:
    """A resistance must be positive definite. Near contact the exact sphere–plane shear
    coupling grows like log(1/δ); with the far field's stresslet entry kept beside it R
    goes indefinite (measured: min eigenvalue −22 on these configurations), so this fails
    unless sd.boundaries.planes's strain entry keeps the free sphere's stresslet positive."""
    from benchmarks.cases.plane import _random_config, plane_grand_resistance

    rng = np.random.default_rng(11)
    for H in (None, 10.0):
        system = _random_config(rng, 2, 4, H)
        R = plane_grand_resistance(system)
        assert np.abs(R - R.T).max() <= 1e-10 * np.abs(R).max()
        assert np.linalg.eigvalsh(0.5 * (R + R.T)).min() > 0.0
    one = sd.System(spheres=[sd.Sphere((0.0, 1.0 + 1e-4))], walls=sd.PlaneWall())
    assert np.linalg.eigvalsh(plane_grand_resistance(one)).min() > 0.0


def test_two_planes_faxen_midplane() -> None:
    """Sphere at the midplane of two planes at rest, H = 10: drag against Faxén's series
    (reference.two_walls, published coefficients). 1 %: the issue's target; superposition
    alone is 3.3 % off here, so dropping the slab residual fails it."""
    from benchmarks.cases.plane import faxen_drag, sd_drag_between

    assert sd_drag_between(10.0, 5.0) == pytest.approx(faxen_drag(10.0, "mid"), rel=0.01)
