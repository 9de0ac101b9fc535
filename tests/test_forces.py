"""The paper's inter-particle repulsion (eq 7) wired into the body loads."""

from __future__ import annotations

import math

import numpy as np
import pytest

import sd
from reference.two_sphere import load_table


def test_repelled_pair_moves_as_the_exact_two_sphere_mobility() -> None:
    """Two free spheres at s = 2.05 pushed apart by eq 7 (no flow): each moves at
    F (x^a_11 − x^a_12)/(6π) along the line of centres, with F = 6π F0 τ e^{−τε}/(1 − e^{−τε})
    (F0 in units of 6πμa·U_ref, U_ref = 1 without flow).

    Reference: the exact two-sphere mobility functions (Wilson 2013 Lamb's-solution table,
    row s = 2.05).  SD reproduces the exact pair mobility to ~4e-6 (two_sphere_mobility
    case), so 1e-4 relative catches a wrong force law, direction, unit or torque arm.
    """
    F0, tau, s = 0.01, 100.0, 2.05
    system = sd.System(spheres=[sd.Sphere((0.0, 0.0)), sd.Sphere((s, 0.0))],
                       flow=sd.SimpleShear(0.0), repulsion=sd.Repulsion(F0, tau))
    st = sd.solve(system)
    eps = s - 2.0
    F = 6 * math.pi * F0 * tau * math.exp(-tau * eps) / (1 - math.exp(-tau * eps))
    tab = load_table("two_sphere_mobility_equal.csv")
    row = int(np.argmin(np.abs(tab["s"] - s)))
    U = F * (tab["xa11"][row] - tab["xa12"][row]) / (6 * math.pi)
    assert st.sphere_velocity[1, 0] == pytest.approx(U, rel=1e-4)
    assert st.sphere_velocity[0, 0] == pytest.approx(-U, rel=1e-4)
    assert np.abs(st.sphere_velocity[:, 1]).max() < 1e-12


def test_repulsion_exerts_no_torque_on_a_pair_and_none_within_a_body() -> None:
    """Central forces: a fiber pushed by a sphere gets the torque r × F about its centroid
    (its own spheres never repel each other).  Exact: the load is the sum of the forces."""
    rep = sd.Repulsion(0.01, 100.0)
    f = sd.Fiber(3, (0.0, 0.0), 0.0)
    system = sd.System(fibers=[f], spheres=[sd.Sphere((2.0, 2.03))], flow=sd.SimpleShear(0.0),
                       repulsion=rep)
    loads = system.loads(system.body_centers(), system.body_angles())
    eps = 0.03
    F = 6 * math.pi * 0.01 * 100 * math.exp(-100 * eps) / (1 - math.exp(-100 * eps))
    # the sphere sits above the fiber's end sphere (at x = 2): force along y
    assert loads[0, :2] == pytest.approx([0.0, -F], rel=1e-12, abs=1e-12)
    assert loads[1, :2] == pytest.approx([0.0, F], rel=1e-12, abs=1e-12)
    assert loads[0, 2] == pytest.approx(2.0 * -F, rel=1e-12)  # arm 2 along x


@pytest.mark.parametrize("kw, field", [({"F0": -1.0}, "F0"), ({"tau": 0.0}, "tau"),
                                       ({"walls": "yes"}, "walls")])
def test_bad_repulsion(kw, field: str) -> None:
    with pytest.raises(ValueError, match=field):
        sd.Repulsion(**kw)


def test_wall_repulsion_pushes_away_from_the_planes() -> None:
    """With walls=True a sphere at gap 0.02 above the lower plane is pushed up (+y) with
    6π U F0 τ e^{−τε}/(1 − e^{−τε}); one near the upper plane is pushed down."""
    w = sd.Walls()
    system = sd.System(spheres=[sd.Sphere((10.0, 1.02)), sd.Sphere((30.0, w.gap - 1.02))],
                       walls=w, repulsion=sd.Repulsion(0.01, 100.0, walls=True))
    loads = system.loads(system.body_centers(), system.body_angles())
    F = 6 * math.pi * w.speed * 0.01 * 100 * math.exp(-2.0) / (1 - math.exp(-2.0))
    assert loads[:, 1] == pytest.approx([F, -F], rel=1e-12)
