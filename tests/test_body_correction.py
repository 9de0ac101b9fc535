"""The one-body correction (sd.bodies.body_correction) against independent references.

References: the shipped 3-D BEM table of free chains (``reference.bem.tables``), Bretherton's
theorem for a body of revolution (Ω(θ) = −γ̇/2 (1 − B cos 2θ), V = 0 for a free chain
centred in the shear), the exact doublet of ``reference.two_sphere``.  Tolerances: the BEM's
stated allowance (2 × its mesh estimate + its 5e-5 quadrature floor) or the exact body's
accuracy (~1e-8), never the size of the difference measured.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import sd
from reference.bem import tables as bt
from sd.bodies.body_correction import BODY_CORRECTIONS, body_correction, rotation_11

PI = math.pi
BEM_FLOOR = 5e-5


@pytest.fixture(scope="module")
def table() -> bt.Tables:
    return bt.load()


def _omega(n: int, s: float, theta: float, mode: str = "exact", **kw) -> sd.State:
    system = sd.System(fibers=[sd.Fiber(n, angle=theta, spacing=s)], body_correction=mode,
                       **kw)
    return sd.solve(system)


@pytest.mark.parametrize(("n", "s"), [(3, 2.05), (4, 2.05), (8, 2.05), (6, 2.5)])
def test_corrected_chain_is_the_bem_chain(table: bt.Tables, n: int, s: float) -> None:
    """Without the correction these chains are 0.9–3.2 % off in period (pairwise
    lubrication over-counts); with it Ω(0), Ω(π/2) are the BEM's within its allowance."""
    row = table.free_row(n, s)
    for key, theta in (("omega_0", 0.0), ("omega_90", 0.5 * PI)):
        ref = row[key]
        tol = 2 * ref["error_estimate"] + BEM_FLOOR * abs(ref["value"]) + 1e-7
        assert abs(_omega(n, s, theta).fiber_omega[0] - ref["value"]) <= tol


@pytest.mark.parametrize("theta", [0.3, 1.1, 2.0, -0.7])
def test_rotated_correction_follows_bretherton(table: bt.Tables, theta: float) -> None:
    """The correction is rotated to the body's angle: Ω(θ) of the corrected chain is
    Bretherton's −½(1 − B cos 2θ) with B from the BEM's Ω(0) (B = 1 + 2Ω(0)), and the
    centroid of the free chain does not move.  A wrong rotation of ΔR (its strain block,
    or θ of the wrong sign) breaks this at θ ≠ 0, π/2 where the BEM table checks nothing."""
    row = table.free_row(4, 2.05)
    B = 1.0 + 2.0 * row["omega_0"]["value"]
    st = _omega(4, 2.05, theta)
    tol = 2 * row["omega_0"]["error_estimate"] + BEM_FLOOR * 0.5 + 1e-7
    assert abs(st.fiber_omega[0] - (-0.5 * (1.0 - B * math.cos(2 * theta)))) <= tol
    assert np.abs(st.fiber_velocity[0]).max() <= 1e-10  # exact by symmetry: round-off


def test_correction_vanishes_for_two_spheres() -> None:
    """SD is exact for two spheres: ΔR(N = 2) is at the two-sphere functions' accuracy,
    and the corrected doublet moves as the uncorrected one (1e-6 relative)."""
    bc = body_correction(2, 2.05)
    assert np.abs(bc.delta).max() <= 1e-6 * np.abs(bc.R_exact).max()
    a = _omega(2, 2.05, 0.4).fiber_omega[0]
    b = _omega(2, 2.05, 0.4, "none").fiber_omega[0]
    assert abs(a - b) <= 1e-6 * abs(b)


def test_correction_is_symmetric_and_rotation_orthogonal() -> None:
    """ΔR is a difference of two symmetric resistances; T(θ) is orthogonal (Q and its
    representation on the orthonormal strain basis)."""
    bc = body_correction(4, 2.05)
    assert np.abs(bc.delta - bc.delta.T).max() <= 1e-12 * np.abs(bc.delta).max()
    T = rotation_11(0.83)
    np.testing.assert_allclose(T @ T.T, np.eye(11), atol=1e-14)


def test_full_3d_equals_monolayer() -> None:
    """The correction acts on the same components in the full 3-D set (z-odd ones decouple
    for a planar chain): the 3-D solve gives the monolayer's Ω to round-off."""
    a = _omega(4, 2.05, 0.6).fiber_omega[0]
    b = _omega(4, 2.05, 0.6, monolayer=False).fiber_omega[0]
    assert abs(a - b) <= 1e-10


def test_forced_chain_sees_the_exact_drag() -> None:
    """A chain pulled along its axis in quiescent fluid (a box-free system with zero shear
    is not allowed, so a force far larger than the shear drag): the corrected velocity is
    the exact body's F / R_FU,xx plus the shear-driven part (zero by symmetry at θ = 0)."""
    from sd.bodies.exact_body import isolated_body_resistance

    ex = isolated_body_resistance(4, 2.05)
    system = sd.System(fibers=[sd.Fiber(4, angle=0.0, spacing=2.05, force=(1.0, 0.0))],
                       flow=sd.SimpleShear(0.0))
    u = sd.solve(system).fiber_velocity[0, 0]
    assert abs(u - 1.0 / ex.R[0, 0]) <= 1e-8 / ex.R[0, 0]


def test_modes_and_bad_input() -> None:
    """Every mode solves; an unknown mode is a ValueError naming the choices."""
    for mode in BODY_CORRECTIONS:
        assert np.isfinite(_omega(3, 2.05, 0.2, mode).fiber_omega[0])
    with pytest.raises(ValueError, match="body_correction must be one of"):
        sd.System(fibers=[sd.Fiber(3)], body_correction="pairwise")
    st = sd.solve(sd.System(fibers=[sd.Fiber(3, angle=0.2)]), body_correction="none")
    assert st.fiber_omega[0] == _omega(3, 2.0, 0.2, "none").fiber_omega[0]


def test_toml_key_reaches_the_system() -> None:
    """``[solver] body_correction`` selects the mode; a bad value names the choices."""
    from sd.runs.config import config_from_dict

    base = {"fibers": [{"n_spheres": 3, "center": [0.0, 0.0]}],
            "time": {"t_end": 1.0, "dt": 0.5}}
    assert config_from_dict(base).build_system().body_correction == "exact"
    doc = dict(base, solver={"body_correction": "nearest"})
    assert config_from_dict(doc).build_system().body_correction == "nearest"
    with pytest.raises(ValueError, match="body_correction"):
        config_from_dict(dict(base, solver={"body_correction": "pairs"}))


def test_wall_force_viscosity_counts_the_correction() -> None:
    """Between smooth planes the wall-force η_r and the particle-stress η_r are the same
    momentum (the reciprocal identity of sd.boundaries.planes): with the correction's
    stresslet in η_S, its multipoles must be in the wall force too (1e-10: round-off)."""
    walls = sd.Walls(gap=40.0, speed=1.0, model="plane")
    for theta in (0.0, 0.7):
        st = sd.solve(sd.System(fibers=[sd.Fiber(4, center=(0.0, 12.0), angle=theta)],
                                walls=walls))
        assert abs((st.viscosity - 1.0) - (st.viscosity_stresslet - 1.0)) <= 1e-10 * abs(
            st.viscosity_stresslet - 1.0) + 1e-14


@pytest.mark.slow
@pytest.mark.parametrize(("n", "s"), [(3, 2.05), (4, 2.5)])
def test_corrected_stresslet_vs_direct_bem(n: int, s: float) -> None:
    """The corrected free chain's body stresslet S_xy at θ = 0 against a direct BEM solve
    (levels 1–3, Richardson): within the BEM's Richardson step plus its accuracy floor,
    far inside the issue's 0.5 %.  Measured: +1.3e-5 (N = 3, s = 2.05) and +6.3e-6 (N = 4,
    s = 2.5); pairwise SD misses by +1.3 % and +0.78 %."""
    from reference.bem.problems import chain_centers, richardson, rigid_in_shear, sphere_meshes

    vals = []
    for lv in (1, 2, 3):
        cen = chain_centers(n, s, 0.0, (0.0, 0.0))
        res = rigid_in_shear(sphere_meshes(cen, lv, False), cen.mean(axis=0), False, 1.0)
        vals.append(float(res["S"][0, 1]))  # the fluid's stresslet on the body (State's sign)
    ref = richardson(vals)
    got = float(_omega(n, s, 0.0).body_stresslet[0][0, 1])
    assert abs(got - ref.value) <= ref.error_estimate + BEM_FLOOR * abs(ref.value) + 1e-6
