"""Tests of the 2D finite-element reference ``reference.fem`` against independent results.

References: exact body areas; the free disc spins at -γ̇/2 in unbounded 2D shear; the
2D Jeffery law for the ellipse (``reference.jeffery``); exact Stokes symmetries; the
momentum balance; Galilean invariance (which wall moves).  Lengths in body units.
"""

from __future__ import annotations

import math

import meshio
import numpy as np
import pytest

from reference import jeffery
from reference.fem import (
    build_mesh,
    make_body,
    motion_table,
    period_from_table,
    rigid_body_velocity,
    rotation_period,
    solve_motion,
    trig_interp,
    write_solution,
)
from reference.fem.stokes import StokesChannel, _have_pardiso


@pytest.mark.parametrize("shape,ar", [("ellipse", 4), ("stadium", 3), ("disc_chain", 3)])
def test_mesh_area_matches_exact_body_area(shape, ar):
    from skfem import Basis, ElementTriP2, Functional

    body = make_body(shape, ar)
    H = 8.0 * body.half_length
    cm = build_mesh(body, (0.0, H / 2), 0.4, H, level=2)
    area = Functional(lambda w: 1.0 + 0.0 * w.x[0]).assemble(
        Basis(cm.mesh, ElementTriP2(), intorder=4))
    exact = cm.length * H - body.area()
    # isoparametric P2 boundary: geometric area error O(h^4) per unit length; at level 2
    # it is ~1e-6 (smooth) and ~1e-5 at the chain's concave corners
    assert abs(area - exact) < 1e-4 * body.area()


def test_input_validation_names_the_field():
    with pytest.raises(ValueError, match="shape"):
        rigid_body_velocity("cube", 2, (0, 5), 0.0, 10)
    with pytest.raises(ValueError, match="aspect_ratio"):
        rigid_body_velocity("disc_chain", 2.5, (0, 5), 0.0, 10)
    with pytest.raises(ValueError, match="gap"):
        rigid_body_velocity("ellipse", 2, (0, 5), 0.0, -1)
    with pytest.raises(ValueError, match="center y"):
        rigid_body_velocity("ellipse", 2, (0, 0.5), 0.5 * math.pi, 10)
    with pytest.raises(ValueError, match="channel"):
        rigid_body_velocity("ellipse", 2, (0, 5), 0.0, 10, channel="open")
    with pytest.raises(ValueError, match="n_angles"):
        rotation_period("ellipse", 2, (0, 5), 10, n_angles=3)
    with pytest.raises(ValueError, match="center y"):
        rotation_period("ellipse", 2, (0, 0.9), 10)


def test_free_disc_spins_at_half_the_shear_rate():
    # Richardson in (a/H)^2 from H = 20, 40; the (a/H)^4 remainder is ~1e-5 (the
    # fem_disc_confinement table), mesh error at level 3 ~1e-5: tolerance 1e-4
    w = [rigid_body_velocity("ellipse", 1.0, (0.0, H / 2), 0.0, H, mesh_level=3)[2]
         for H in (20.0, 40.0)]
    w_inf = (4.0 * w[1] - w[0]) / 3.0
    assert abs(w_inf - (-0.5)) < 1e-4
    # confinement slows the disc (known sign: the walls resist the rotation)
    assert w[0] > w[1] > -0.5


@pytest.mark.parametrize("theta", [0.0, 0.5 * math.pi])
def test_ellipse_matches_2d_jeffery(theta):
    r = 2.0
    w = [rigid_body_velocity("ellipse", r, (0.0, H / 2), theta, H, mesh_level=3)[2]
         for H in (20.0, 40.0)]
    w_inf = (4.0 * w[1] - w[0]) / 3.0
    J = float(jeffery.angular_velocity(theta, r))
    # level-3 mesh error <= 7e-5 relative; the (b/H)^4 remainder of the two-point
    # Richardson step is ~1e-4 at H/b = 20..40 (fem_jeffery_ellipse fit): tolerance 3e-4
    assert abs(w_inf / J - 1.0) < 3e-4


def test_mirror_configurations_are_exact_mirrors():
    # mirror-image meshes: the symmetry holds to round-off (issue bound 1e-6)
    a = rigid_body_velocity("stadium", 4, (0.0, 1.4), 0.5, 8.0, mesh_level=1)
    b = rigid_body_velocity("stadium", 4, (0.0, 1.4), math.pi - 0.5, 8.0, mesh_level=1)
    assert abs(a[2] - b[2]) < 1e-9
    assert abs(a[1] + b[1]) < 1e-9
    assert abs(a[0] - b[0]) < 1e-9
    # central symmetry of the body: θ and θ + π are the same configuration
    c = rigid_body_velocity("stadium", 4, (0.0, 1.4), 0.5 + math.pi, 8.0, mesh_level=1)
    assert np.allclose(a, c, rtol=0, atol=1e-12)


def test_point_symmetry_about_channel_centre():
    # (x, y) -> (-x, H - y) maps the Couette flow onto itself: Ω(H-y) = Ω(y), V, U flip.
    # Independent meshes, so the residual is the discretisation error (~1e-5 at level 2)
    H, y = 6.0, 1.5
    a = rigid_body_velocity("ellipse", 3, (0.0, y), 0.7, H, mesh_level=2)
    b = rigid_body_velocity("ellipse", 3, (0.0, H - y), 0.7, H, mesh_level=2)
    assert abs(a[2] - b[2]) < 5e-5
    assert abs(a[1] + b[1]) < 5e-5
    assert abs(a[0] + b[0]) < 5e-5


def test_which_wall_moves_changes_only_U():
    # Galilean invariance: lower wall at rest, upper at 2U_w (ends: shifted Couette)
    body = make_body("ellipse", 3)
    H, yc, th, g = 6.0, 2.0, 0.6, 1.0
    mo = solve_motion(body, (0.0, yc), th, H, g, mesh_level=1)
    cm = build_mesh(body, (0.0, yc), th, H, level=1)
    st = StokesChannel(cm, solver="superlu")
    X, Y = st.xy
    bc = np.zeros((st.n, 4))
    bc[:, 0] = st.velocity_field(lambda x, y: (g * y, 0.0 * y))
    bs, (bx, by) = st.sdofs["body"], st.vdofs["body"]
    bc[bx, 0] = bc[by, 0] = 0.0
    bc[bx, 1] = 1.0
    bc[by, 2] = 1.0
    bc[bx, 3] = -(Y[bs] - yc)
    bc[by, 3] = X[bs]
    sol = st.solve(bc)
    F = st.boundary_force(sol.r, "body", (0.0, yc))
    U, V, W = np.linalg.solve(F[:, 1:], -F[:, 0])
    # same mesh and operator, so the agreement is to round-off of the 3x3 solve
    assert abs(W - mo.Omega) < 1e-10
    assert abs(V - mo.V) < 1e-10
    assert abs(U - (mo.U + 0.5 * g * H)) < 1e-10


def test_force_balance_long_and_periodic():
    body = make_body("ellipse", 4)
    lo = solve_motion(body, (0.0, 1.3), 0.3, 10.0, mesh_level=1)
    pe = solve_motion(body, (0.0, 1.3), 0.3, 10.0, channel="periodic", mesh_level=1)
    # long channel: the body-induced wall shear balances the end pressure drop·H
    # (end viscous stress ~exp(-12.6)): 1e-6 relative
    fx = lo.bottom_dist[0] + lo.top_dist[0]
    assert abs(fx - lo.pressure_drop * 10.0) < 1e-6 * abs(fx)
    # (the line above can fail: wall reactions against the facet-mean end pressures)
    # information, not checks: identities of the discrete weak form.  Periodic: Σ of all
    # reactions = 0 (constant test function), the tied ends cancel and the body's reaction
    # is zero, so the walls balance to round-off whatever the solution; the free body's
    # reaction is zeroed by the 3×3 superposition solve itself.
    assert abs(pe.bottom[0] + pe.top[0]) < 1e-10 * abs(pe.bottom[0])
    assert abs(pe.bottom[1] + pe.top[1]) < 1e-10
    assert lo.body_force_residual < 1e-12 and pe.body_force_residual < 1e-12


def test_reaction_force_agrees_with_traction_integral():
    # the facet-integrated traction is an independent but slowly converging estimate of
    # the same load (gradients of P2 on facets: O(h^2), non-monotone on unstructured
    # meshes, 0.2-2% at levels 1-4 here) while the reaction converges as O(h^4): 1%
    body = make_body("ellipse", 2)
    mo, st, x = solve_motion(body, (0.0, 2.0), 0.4, 6.0, mesh_level=3, keep=True)
    x_c = st.velocity_field(lambda X, Y: (Y - 3.0, 0.0 * Y))
    for part in ("bottom", "top"):
        fr = st.wall_force(x - x_c, part, (0.0, 2.0))[:2]
        ft = st.traction_integral(x - x_c, part, (0.0, 2.0))[:2]
        assert np.allclose(fr, ft, rtol=0, atol=1e-2 * np.max(np.abs(fr)))


def test_period_integration_is_exact_for_jeffery_samples():
    # independent closed form: T = 2π(r + 1/r)/γ̇; the trapezoid rule on the periodic
    # analytic 1/|Ω| is spectrally accurate
    r = 3.0
    th = np.arange(36) * np.pi / 36
    om = jeffery.angular_velocity(th, r)
    assert abs(period_from_table(om) / jeffery.period(r) - 1.0) < 1e-10
    x = np.linspace(0, np.pi, 17)
    assert np.allclose(trig_interp(om, np.pi, x), jeffery.angular_velocity(x, r), atol=1e-13)


def test_rotation_period_near_jeffery_at_mid_channel():
    # ellipse r = 2, H/b = 80: confinement lowers Ω(0) by 7.7/80^2 = 1.2e-3, and T is
    # dominated by θ ≈ 0, so T/T_J - 1 ≈ +0.6e-3 ... 1.2e-3; level-1 mesh error ~1e-3
    T = rotation_period("ellipse", 2, (0.0, 40.0), 80.0, n_angles=8, mesh_level=1,
                        workers=1)
    assert abs(T / jeffery.period(2.0) - 1.0) < 3e-3


def test_motion_table_mirrors_match_solved_values():
    body = make_body("ellipse", 3)
    ang = np.array([0.4, math.pi - 0.4])
    t1 = motion_table(body, (0.0, 1.5), ang, 6.0, mesh_level=1, workers=1,
                      use_symmetry=True)
    t2 = motion_table(body, (0.0, 1.5), ang, 6.0, mesh_level=1, workers=1,
                      use_symmetry=False)
    for a, b in zip(t1, t2, strict=True):
        assert abs(a["Omega"] - b["Omega"]) < 1e-10
        assert abs(a["V"] - b["V"]) < 1e-10
        assert np.allclose(a["bottom_dist"], b["bottom_dist"], atol=1e-8)


def test_write_solution_vtu(tmp_path):
    p = write_solution(tmp_path / "sol.vtu", "disc_chain", 3, (0.0, 4.0), 0.3, 10.0,
                       mesh_level=0)
    m = meshio.read(p)
    u = m.point_data["velocity"]
    y = m.points[:, 1]
    # wall velocities are the Dirichlet data ∓γ̇H/2 exactly
    assert np.allclose(u[np.abs(y) < 1e-12, 0], -5.0)
    assert np.allclose(u[np.abs(y - 10.0) < 1e-12, 0], 5.0)
    assert "triangle6" in m.cells_dict


@pytest.mark.skipif(not _have_pardiso(), reason="pypardiso not installed")
def test_pardiso_and_superlu_agree():
    a = rigid_body_velocity("ellipse", 2, (0.0, 2.0), 0.3, 6.0, mesh_level=1,
                            solver="superlu")
    b = rigid_body_velocity("ellipse", 2, (0.0, 2.0), 0.3, 6.0, mesh_level=1,
                            solver="pardiso")
    # both direct; PARDISO with iterative refinement: agreement to ~1e-10
    assert np.allclose(a, b, rtol=0, atol=1e-9)


@pytest.mark.slow
@pytest.mark.parametrize("r", [2.0, 4.0])
def test_jeffery_extrapolated_to_1e4(r):
    # issue 4 bound: extrapolated H → ∞ error ≤ 1e-4 at θ = 0, π/2 (level 5 mesh error
    # ≤ 2e-5; three-term fit in (b/H)^2, (b/H)^4 over H/b = 10..160)
    Hs = np.array([10.0, 20.0, 40.0, 80.0, 160.0])
    for th in (0.0, 0.5 * math.pi):
        w = [rigid_body_velocity("ellipse", r, (0.0, H / 2), th, H, mesh_level=5)[2]
             for H in Hs]
        h = 1.0 / Hs
        A = np.stack([np.ones_like(h), h**2, h**4], axis=1)
        w_inf = np.linalg.lstsq(A, np.array(w), rcond=None)[0][0]
        J = float(jeffery.angular_velocity(th, r))
        assert abs(w_inf / J - 1.0) < 1e-4


@pytest.mark.slow
def test_observed_order_near_four():
    # superconvergent reaction torque: O(h^4) (energy error squared); levels are √2 apart
    om = [rigid_body_velocity("ellipse", 2, (0.0, 10.0), 0.0, 20.0, mesh_level=lv)[2]
          for lv in range(1, 6)]
    d = np.abs(np.diff(om))
    p = 2.0 * np.log2(d[:-1] / d[1:])
    assert 3.0 < np.mean(p[-2:]) < 5.0


def test_trajectory_follows_jeffery_at_mid_channel():
    # drifting-centroid integrator (RK4, re-solving along the path) at mid-channel of a
    # wide channel: by the point symmetry V = 0 there, so y stays put (up to the
    # discretisation asymmetry ~1e-5·t), and θ(t) follows 2D Jeffery up to the
    # confinement slow-down 7.7 (b/H)^2 ≈ 1.2e-3 relative at H/b = 80 and the level-0
    # mesh error ~3e-3: |Δθ| ≤ 5e-3·|θ(t) − θ0|
    from reference.fem import trajectory

    r, H, t_end = 2.0, 80.0, 1.0
    tr = trajectory("ellipse", r, (0.0, H / 2), H, theta0=0.5, t_end=t_end, n_steps=2,
                    mesh_level=0)
    th_j = float(jeffery.angle(t_end, r, 1.0, 0.5))
    assert abs(tr["theta"][-1] - th_j) < 5e-3 * abs(th_j - 0.5)
    assert abs(tr["y"][-1] - H / 2) < 1e-4
