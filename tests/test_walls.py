"""The paper's wall cell (issue 8): API, bad input, empty cell, symmetry, near-wall terms.

References: the Couette flow between two planes (exact: linear profile, zero velocity at
mid-gap by the cell's point symmetry), Goldman, Cox & Brenner (1967) / Brenner (1961)
near-contact asymptotes (published coefficients in the header of
reference/data/sphere_wall_resistance_GCB1967.csv), positive dissipation.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import sd
from sd.boundaries.rows import empty_cell_stress
from sd.boundaries.walls import WALL_CUTOFF, WALL_INNER, plane_resistance, taper
from sd.dynamics.solver import far_field_mobility, lubrication_terms

W = sd.Walls()  # the paper's cell: H = 40, U = 1, Lx = 80, touching wall spheres


# -- bad input (issue 8, point 6): ValueError naming the field, before any computation ----
@pytest.mark.parametrize(
    "make, field",
    [
        (lambda: sd.System(spheres=[sd.Sphere((10.0, 0.5))], walls=W), "wall plane"),
        (lambda: sd.System(spheres=[sd.Sphere((10.0, 39.6))], walls=W), "wall plane"),
        (lambda: sd.System(fibers=[sd.Fiber(4, (10.0, 3.0), math.pi / 2)], walls=W),
         "wall plane"),
        (lambda: sd.System(spheres=[sd.Sphere((10.0, 45.0))], walls=W), "outside the gap"),
        (lambda: sd.System(fibers=[sd.Fiber(5, (10.0, 20.0))],
                           walls=sd.Walls(length=8.0)), "longer than the cell"),
        (lambda: sd.System(spheres=[sd.Sphere((3.0, 3.0)), sd.Sphere((4.0, 3.0))], walls=W),
         "overlap"),
        (lambda: sd.Walls(gap=3.0), "gap"),
        (lambda: sd.Walls(length=3.0), "length"),
        (lambda: sd.Walls(length=81.0), "length"),
        (lambda: sd.Walls(spacing=1.5), "spacing"),
        (lambda: sd.Walls(depth=2.0), "depth"),
        (lambda: sd.Walls(fluid_layer=-1.0), "fluid_layer"),
        (lambda: sd.Walls(speed=-1.0), "speed"),
        (lambda: sd.Walls(model="smooth"), "model"),
        (lambda: sd.System(spheres=[sd.Sphere((3.0, 3.0))], walls=W,
                           box=sd.Box(80.0, 80.0, 12.0)), "exclude"),
        (lambda: sd.System(spheres=[sd.Sphere((3.0, 3.0))], walls=W,
                           flow=sd.SimpleShear(1.0)), "flow"),
        (lambda: sd.System(spheres=[sd.Sphere((3.0, 3.0))], walls=W, monolayer=False),
         "monolayer"),
    ],
)
def test_bad_wall_input(make, field: str) -> None:
    with pytest.raises(ValueError, match=field):
        make()


def test_fiber_that_cannot_turn_is_reported() -> None:
    """A fiber longer than the gap is accepted (it may pole-vault) with a warning (info)."""
    with pytest.warns(UserWarning, match="cannot turn"):
        sd.System(fibers=[sd.Fiber(6, (20.0, 4.0))], walls=sd.Walls(gap=10.0))


# -- the particle-free cell --------------------------------------------------------------
@pytest.mark.parametrize("t", [0.0, 0.3, 1.7])
def test_empty_cell_viscosity_is_one(t: float) -> None:
    """η_r of the empty cell through the general solver path = 1.

    Consistency, not physics: η_r is normalised by the particle-free stress computed by a
    separate, dedicated solve (sd.boundaries.rows._empty_cell); a bug in how the solver places the
    moving rows at time t, or in the wall-force extraction, makes it fail.  Round-off level
    (the dense solves of a 480-row SPD system, condition ~1e3): 1e-10.
    """
    st = sd.solve(sd.System(walls=W), lubrication=True) if t == 0.0 else None
    if st is None:
        from sd.dynamics.solver import solve_configuration

        st = solve_configuration(sd.System(walls=W), np.zeros((0, 2)), np.zeros(0), True, t=t)
    assert abs(st.viscosity - 1.0) < 1e-10
    # the cell is invariant under rotation by pi about a mid-gap point for any row offset,
    # so the walls carry opposite forces; a lift appears only through the offset (it is odd
    # in it, by reversibility + mirror x -> -x), so it vanishes when the rows are aligned
    scale = abs(st.wall_force[0, 0])
    assert np.abs(st.wall_force[0] + st.wall_force[1]).max() < 1e-10 * scale
    if t == 0.0:
        assert np.abs(st.wall_force[:, 1]).max() < 1e-10 * scale
    # the lower wall (moving -x) is pulled +x by the fluid, the upper one -x
    assert st.wall_force[0, 0] > 0 > st.wall_force[1, 0]


def test_probe_profile_is_couette_like() -> None:
    """Probe spheres (force- and torque-free) between the walls of the empty cell.

    References (exact for any cell with the model's point symmetry and walls periodic in x):
    (i) at mid-gap the probe is at rest — the cell is invariant under rotation by pi about
    (x_k, H/2) with the rows aligned (t = 0), which reverses the probe's velocity; a wrong
    wall speed sign, y period or row placement breaks it (tolerance 1e-12, round-off);
    (ii) away from the rows the Stokes flow between periodically rough walls is linear in y
    up to terms decaying like exp(-2 pi d / spacing) (< 1e-5 at d = 10, spacing 2):
    residual of a straight-line fit < 1e-4 U; (iii) the velocity increases with y.
    The effective shear rate itself is a model property (wall slip), reported by the
    ``wall_cell_z`` case, not checked here.
    """
    ys = np.array([10.0, 15.0, 20.0, 25.0, 30.0])
    u = []
    for y in ys:
        st = sd.solve(sd.System(spheres=[sd.Sphere((41.0, y))], walls=W))
        u.append(st.sphere_velocity[0, 0])
        assert abs(st.sphere_velocity[0, 1]) < 1e-9
    u = np.array(u)
    assert abs(u[2]) < 1e-12
    fit = np.polyval(np.polyfit(ys, u, 1), ys)
    assert np.abs(u - fit).max() < 1e-4
    assert np.all(np.diff(u) > 0)


def test_rows_move_at_the_wall_speed() -> None:
    """The rows slide past each other at 2U: the solver's cell at t and t + spacing/(2U) is
    the same configuration (shifted), so the wall forces agree.

    Exact (geometry of sd.boundaries.walls.Walls.wall_positions); a wrong row speed or direction
    fails.
    Tolerance 1e-10 relative (round-off of two independent dense solves).
    """
    from sd.dynamics.solver import solve_configuration

    T = W.spacing / (2 * W.speed)
    f = [solve_configuration(sd.System(walls=W), np.zeros((0, 2)), np.zeros(0), True,
                             t=t).wall_force for t in (0.13, 0.13 + T, 0.13 + 3 * T)]
    assert np.abs(f[1] - f[0]).max() < 1e-10 * np.abs(f[0]).max()
    assert np.abs(f[2] - f[0]).max() < 1e-10 * np.abs(f[0]).max()
    assert empty_cell_stress(W, 0.13) > 0.0


# -- exact sphere-plane correction -----------------------------------------------------------
def test_taper_is_continuous() -> None:
    """The correction's weight is 1 inside WALL_INNER and reaches 0 at WALL_CUTOFF."""
    d = np.array([0.0, WALL_INNER, 0.5 * (WALL_INNER + WALL_CUTOFF), WALL_CUTOFF, 10.0])
    assert taper(d).tolist() == pytest.approx([1.0, 1.0, 0.5, 0.0, 0.0], abs=1e-15)


def test_plane_resistance_far_from_the_plane_is_the_lone_sphere() -> None:
    """Far from the plane the exact blocks tend to the isolated sphere's: 6π, 6π, 8π on the
    diagonal, no coupling, no force from the strain (the wall-effect terms decay as
    (a/h), (a/h)^3 ... (Faxén; Brenner): 5 % at h = 21 for the parallel drag).  The
    mirror image (upper plane) flips only the couplings.  Fails on a sign or normalisation
    error in the map from Goldman-Cox-Brenner's functions to the cell's coordinates."""
    kk, ke = plane_resistance(np.array([20.0, 20.0]), np.array([False, True]))
    iso = np.diag([6 * math.pi, 6 * math.pi, 8 * math.pi])
    for k in range(2):
        assert np.abs(kk[k] - iso).max() < 0.1 * 6 * math.pi
        assert np.allclose(kk[k], kk[k].T)
        assert np.abs(ke[k]).max() < 0.05 * 6 * math.pi
    D = np.diag([1.0, -1.0, -1.0])
    kk, ke = plane_resistance(np.array([0.3, 0.3]), np.array([False, True]))
    assert np.allclose(D @ kk[0] @ D, kk[1]) and np.allclose(-D @ ke[0], ke[1])
    assert np.linalg.eigvalsh(kk[0]).min() > 0.0


def test_lone_sphere_near_the_wall_is_the_plane_wall_result() -> None:
    """A force- and torque-free sphere within δ <= WALL_INNER of the lower wall moves as
    next to a plane wall in shear: Goldman, Cox & Brenner (1967), the shared table.

    The bumpy far field is removed for a lone sphere by construction of the correction, so
    this checks its plumbing — R_ss and u_bg from M∞, the Couette terms, the strain column,
    the map of GCB's functions — and sd.nearfield.sphere_plane against the published table.  Any
    sign or term wrong moves U/(γh) by O(1) %; tolerance 2e-3: the table's 4-5 digits,
    propagated through the 2 × 2 solve for (U, Ω).
    """
    from benchmarks.cases.walls import gcb_free_sphere

    ref = gcb_free_sphere()
    g = W.shear_rate
    for h, U, Om in zip(ref["h"], ref["U"], ref["Omega"], strict=True):
        if h - 1.0 > WALL_INNER:
            continue
        st = sd.solve(sd.System(spheres=[sd.Sphere((41.0, float(h)))], walls=W))
        assert (st.sphere_velocity[0, 0] + W.speed) / (g * h) == pytest.approx(U, abs=2e-3)
        assert st.sphere_omega[0] / g == pytest.approx(Om, abs=2e-3)


def test_grand_resistance_with_walls_is_spd(rng: np.random.Generator) -> None:
    """R = M∞⁻¹ (general LU inverse) + pair and sphere–wall terms is SPD near the walls.

    Can fail: an indefinite wall correction (R_ex − R_ss with the bumpy far field larger
    than the exact resistance), or one added at the wrong rows, gives a negative
    eigenvalue or an asymmetric matrix (LU inverse: no mirroring).
    """
    import scipy.linalg as sla

    from sd.boundaries.rows import wall_background, wall_terms
    from sd.dynamics.assembly import add_pair_blocks

    for _ in range(2):
        ys = rng.uniform(1.001, 1.0 + WALL_CUTOFF, 6)
        ys[3:] = W.gap - ys[3:]
        spheres = [sd.Sphere((6.5 * k + 3.0, y)) for k, y in enumerate(ys)]
        system = sd.System(spheres=spheres, walls=W)
        x = np.vstack([system.sphere_positions(), W.wall_positions(0.0)])
        M = far_field_mobility(system, x)
        R = sla.inv(M)
        loc, blocks = lubrication_terms(system, x, len(spheres))
        if len(loc):
            add_pair_blocks(R, loc, blocks)
        w = np.zeros(M.shape[0])  # the correction's matrix part does not depend on w
        bg = wall_background(M, w, x.shape[0], len(spheres))
        terms = wall_terms(system, x, len(spheres), M, bg)
        assert len(terms.loc) == 6  # every sphere is within the wall cut-off
        add_pair_blocks(R, terms.loc, terms.blocks)
        assert np.abs(R - R.T).max() < 1e-9 * np.abs(R).max()
        assert np.linalg.eigvalsh(0.5 * (R + R.T)).min() > 0.0


# -- trajectories ------------------------------------------------------------------------
def test_trajectory_records_walls_and_stays_continuous(tmp_path) -> None:
    """A sphere near the lower wall drifts -x through x = 0: its x stays continuous and the
    wall observables are recorded in the trajectory and its npz / CSV files."""
    s = sd.System(spheres=[sd.Sphere((1.5, 2.0))], walls=sd.Walls(length=16.0))
    tr = sd.simulate(s, t_end=4.0, dt=0.5)
    x = tr.sphere_center[:, 0, 0]
    assert x[-1] < 0.0 and np.all(np.diff(x) < 0) and np.abs(np.diff(x)).max() < 1.0
    assert tr.wall_force.shape == (tr.t.size, 2, 2)
    assert tr.wall_torque.shape == (tr.t.size, 2) and tr.viscosity.shape == (tr.t.size,)
    p = str(tmp_path / "run.npz")
    tr.save_npz(p)
    back = sd.Trajectory.load_npz(p)
    assert np.array_equal(back.viscosity, tr.viscosity)
    tr.save_csv(str(tmp_path / "run.csv"))
    rows = (tmp_path / "run_walls.csv").read_text().strip().splitlines()
    assert rows[0].startswith("t,Fx_lower") and len(rows) == tr.t.size + 1


def test_small_cells_are_accepted() -> None:
    """Lx and Lz below two lubrication cut-offs (9a): the cell is solved, each pair taken
    once at its nearest image (documented rule), not refused.  Fails if System refuses the
    cell or the pair search raises.  Physical check: a pair of free spheres across the
    periodic boundary (x = 0.9 and x = 7.1 in Lx = 8: 1.8 apart through the boundary would
    overlap, so 2.6 apart) feels lubrication, i.e. its relative motion differs from the
    far-field-only solve (by much more than round-off)."""
    w = sd.Walls(length=8.0, depth=4.0)
    s = sd.System(spheres=[sd.Sphere((1.3, 20.0)), sd.Sphere((6.7, 20.5))], walls=w)
    lub, far = sd.solve(s), sd.solve(s, lubrication=False)
    assert np.all(np.isfinite(lub.sphere_velocity))
    rel_lub = lub.sphere_velocity[1] - lub.sphere_velocity[0]
    rel_far = far.sphere_velocity[1] - far.sphere_velocity[0]
    assert np.abs(rel_lub - rel_far).max() > 1e-6


def test_force_on_a_sphere_at_the_wall_reaches_the_wall() -> None:
    """A sphere pushed toward the lower wall at gap 0.01 squeezes the film between them:
    the push is carried to that wall (lubrication), ΔF_y(lower) → F as δ → 0 (the far
    field's share is small; 0.99 measured).  This fails if the sphere–plane terms'
    momentum is not passed to the wall (the wall spheres alone then feel 0.015 of it):
    tolerance 3 % for the finite-gap far-field share."""
    d = 0.01
    free = sd.solve(sd.System(spheres=[sd.Sphere((41.0, 1 + d))], walls=W))
    push = sd.solve(sd.System(spheres=[sd.Sphere((41.0, 1 + d), force=(0.0, -10.0))], walls=W))
    assert (push.wall_force[0, 1] - free.wall_force[0, 1]) / -10.0 == pytest.approx(1.0, abs=0.03)
    assert abs(push.wall_force[1, 1] - free.wall_force[1, 1]) < 1e-3


def test_dense_routes_agree_in_the_wall_cell(rng: np.random.Generator) -> None:
    """Linear-algebra consistency (not a validation): the factor, Schur (with the walls'
    prescribed rows eliminated) and inverse routes give the same velocities, wall forces
    and stresslets for spheres and a fiber near both walls.  Round-off of the near-contact
    entries (~1e6 at the gap floor of the fiber) sets 1e-9 relative."""
    from sd.dynamics.solver import solve_configuration

    w = sd.Walls(length=24.0)
    pts = [np.array([3.0, 1.3]), np.array([15.0, 38.5])]
    while len(pts) < 10:
        p = rng.uniform([0.0, 1.05], [24.0, 38.95])
        if all(math.hypot(d[0] - 24.0 * round(d[0] / 24.0), d[1]) > 2.05
               for d in (p - q for q in pts)) and abs(p[1] - 20.0) > 4.0:
            pts.append(p)
    s = sd.System(spheres=[sd.Sphere(tuple(p)) for p in pts],
                  fibers=[sd.Fiber(3, (12.0, 20.0), 0.4)], walls=w)
    c, a = s.body_centers(), s.body_angles()
    ref = solve_configuration(s, c, a, True, route="factor", t=0.3)
    for route in ("schur", "inverse"):
        st = solve_configuration(s, c, a, True, route=route, t=0.3)
        for name in ("body_velocity", "body_omega", "wall_force", "stresslet"):
            x, y = getattr(st, name), getattr(ref, name)
            assert np.abs(x - y).max() <= 1e-9 * max(np.abs(y).max(), 1.0), (route, name)


def test_stresslet_viscosity_of_a_free_sphere_at_mid_gap() -> None:
    """η_r from the stresslets for one free sphere at mid-gap: 1 + S_xy/(V γ̇) with the
    exact single-sphere stresslet S_xy = (20/3)π E_xy (Batchelor 1970) at the cell's local
    shear rate (probe spheres), V = H Lx Lz.  Walls and images change the stresslet by
    O((a/20)^3) ~ 1e-4 relative, so 1e-2 of (η_r − 1) catches a sign or volume error.
    (The wall-force η_r of the same cell is about half of it: the leaky rows pass part of
    the particle's stress to the fluid layer; information, see the wall_cell_z case.)"""
    from benchmarks.cases.walls import local_shear

    g_loc = local_shear(W, 20.0)
    st = sd.solve(sd.System(spheres=[sd.Sphere((41.0, 20.0))], walls=W))
    ref = (20 * math.pi / 3) * (0.5 * g_loc) / (W.gap * W.area * W.shear_rate)
    assert st.viscosity_stresslet - 1.0 == pytest.approx(ref, rel=1e-2)
