"""The mixed-precision Schur route (sd.dynamics.solver._mixed_schur_route).

Linear-algebra checks, not validations: the route solves the same equations as the float64
routes (the physics is validated through them elsewhere), with float32 factors and float64
iterative refinement.  It must agree with the explicit-inverse route R = M∞⁻¹ + L of
Brady & Bossis (a different algorithm: no Schur complement, no refinement) to the
forward error of a backward-stable float64 solve, and fall back to the float64 route when
its refinement stalls.
"""

from __future__ import annotations

import numpy as np
import pytest

import sd
from sd.dynamics import solver
from sd.dynamics.solver import MIXED_MIN_ROWS, solve_configuration

NAMES = ("body_velocity", "body_omega", "stresslet", "body_stresslet")


def _close(st: sd.State, ref: sd.State, rel: float) -> None:
    for name in NAMES:
        x, y = getattr(st, name), getattr(ref, name)
        assert np.abs(x - y).max() <= rel * max(np.abs(y).max(), 1e-300), name
    if ref.wall_force is not None and np.all(np.isfinite(ref.wall_force)):
        assert np.abs(st.wall_force - ref.wall_force).max() <= rel * np.abs(
            ref.wall_force).max()


@pytest.fixture(scope="module")
def periodic_spheres() -> sd.System:
    """250 free spheres (1500 active rows) at φ ≈ 0.3 in a periodic plane cell."""
    w = sd.Walls(gap=20.0, model="plane", length=130.0, depth=8.0)
    return sd.random_suspension(walls=w, aspect_ratio=1, n_spheres=250, seed=11)


def test_auto_takes_the_mixed_route_and_agrees_with_the_inverse(periodic_spheres) -> None:
    """Free spheres (the body projection a permutation), lubricated, near both planes.
    The refinement stops at a normwise backward error ≤ √n u₆₄ ≈ 9e-15; the lubricated
    system's condition number (near contacts) may amplify that and the inverse route's own
    round-off to ~1e-11 in the velocities, so 1e-10 relative."""
    s = periodic_spheres
    c, a = s.body_centers(), s.body_angles()
    st = solve_configuration(s, c, a, True)
    assert st.solve_info["route"] == "mixed"
    assert "fallback" not in st.solve_info
    assert st.solve_info["backward_error"] <= np.finfo(float).eps * np.sqrt(6 * 250)
    assert 1 <= st.solve_info["steps"] <= 6  # contraction ~κ u₃₂ per step
    ref = solve_configuration(s, c, a, True, route="inverse")
    assert ref.solve_info == {"route": "inverse"}
    _close(st, ref, 1e-10)
    assert st.viscosity == pytest.approx(ref.viscosity, rel=1e-12)


def test_bodies_and_prescribed_rows_agree_with_the_factor_route() -> None:
    """Fibers with one-body corrections among free spheres (P not a permutation, ΔK in the
    body matrix) in the paper's row cell (prescribed wall rows eliminated first): the
    mixed route against the Cholesky route with k + 1 right-hand sides."""
    w = sd.Walls(gap=40.0, length=60.0)
    s = sd.random_suspension(walls=w, n_fibers=4, aspect_ratio=4, n_spheres=190, seed=5,
                             body_correction="exact")
    c, a = s.body_centers(), s.body_angles()
    n_rows = 6 * (s.n_spheres + s.boundary.n_prescribed_spheres)
    assert n_rows >= MIXED_MIN_ROWS
    st = solve_configuration(s, c, a, True, route="auto", t=0.2)
    assert st.solve_info["route"] == "mixed" and "fallback" not in st.solve_info
    ref = solve_configuration(s, c, a, True, route="factor", t=0.2)
    _close(st, ref, 1e-10)


def test_a_stalled_refinement_falls_back_to_float64(periodic_spheres, monkeypatch) -> None:
    """With no refinement step allowed the route gives up (its zero start is not a
    solution) and the float64 Schur route solves; State.solve_info says so."""
    real = solver._mixed_schur_route
    monkeypatch.setattr(solver, "_mixed_schur_route",
                        lambda *args: real(*args, max_steps=0))
    s = periodic_spheres
    c, a = s.body_centers(), s.body_angles()
    st = solve_configuration(s, c, a, False, route="mixed")
    assert st.solve_info["route"] == "schur" and "fallback" in st.solve_info
    ref = solve_configuration(s, c, a, False, route="schur")
    _close(st, ref, 0.0)


def test_mixed_route_on_a_small_system_and_route_names() -> None:
    """Asked for explicitly, the route also solves a small system (below MIXED_MIN_ROWS,
    where auto keeps float64); an unknown route names the valid ones."""
    w = sd.Walls(gap=20.0, model="plane", length=40.0, depth=8.0)
    s = sd.random_suspension(walls=w, aspect_ratio=1, n_spheres=30, seed=2)
    c, a = s.body_centers(), s.body_angles()
    st = solve_configuration(s, c, a, True, route="mixed")
    assert st.solve_info["route"] == "mixed"
    assert solve_configuration(s, c, a, True).solve_info["route"] == "schur"
    _close(st, solve_configuration(s, c, a, True, route="inverse"), 1e-10)
    with pytest.raises(ValueError, match="'mixed'"):
        solve_configuration(s, c, a, True, route="float32")
