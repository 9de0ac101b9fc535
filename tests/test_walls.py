"""The paper's wall cell (issue 8): API, bad input, empty cell, symmetry, near-wall terms.

References: the Couette flow between two planes (exact: linear profile, zero velocity at
mid-gap by the cell's point symmetry), Goldman, Cox & Brenner (1967) / Brenner (1961)
near-contact asymptotes (published coefficients in the header of
reference/data/sphere_wall_resistance_GCB1967.csv), positive dissipation.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

import sd
from sd.solver import empty_cell_stress, far_field_mobility, lubrication_terms
from sd.walls import WALL_CUTOFF, wall_lubrication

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
        (lambda: sd.Walls(model="plane"), "model"),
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
    separate, dedicated solve (sd.solver._empty_cell); a bug in how the solver places the
    moving rows at time t, or in the wall-force extraction, makes it fail.  Round-off level
    (the dense solves of a 480-row SPD system, condition ~1e3): 1e-10.
    """
    st = sd.solve(sd.System(walls=W), lubrication=True) if t == 0.0 else None
    if st is None:
        from sd.solver import solve_configuration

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

    Exact (geometry of sd.walls.Walls.wall_positions); a wrong row speed or direction fails.
    Tolerance 1e-10 relative (round-off of two independent dense solves).
    """
    from sd.solver import solve_configuration

    T = W.spacing / (2 * W.speed)
    f = [solve_configuration(sd.System(walls=W), np.zeros((0, 2)), np.zeros(0), True,
                             t=t).wall_force for t in (0.13, 0.13 + T, 0.13 + 3 * T)]
    assert np.abs(f[1] - f[0]).max() < 1e-10 * np.abs(f[0]).max()
    assert np.abs(f[2] - f[0]).max() < 1e-10 * np.abs(f[0]).max()
    assert empty_cell_stress(W, 0.13) > 0.0


# -- sphere-plane lubrication --------------------------------------------------------------
def _gcb_asymptotes() -> dict[str, float]:
    """ln(δ) coefficients of Ft, Tt, Fr, Tr from the published table's header (GCB I)."""
    from reference.two_sphere import reference_data_dir

    head = (reference_data_dir() / "sphere_wall_resistance_GCB1967.csv").read_text()
    out = {}
    for name in ("Ft", "Tt", "Fr", "Tr"):
        m = re.search(rf"{name} ~ \(?(-?)\(?(\d+)/(\d+)\)? ln", head)
        out[name] = (-1.0 if m.group(1) else 1.0) * int(m.group(2)) / int(m.group(3))
    return out


def test_wall_lubrication_matches_the_published_asymptotes() -> None:
    """d(block)/d ln(1/δ) equals the GCB / Brenner near-contact coefficients.

    Independent reference: Goldman, Cox & Brenner (1967) eqs 2.65, 3.13 (Ft ~ (8/15) ln δ,
    Tt ~ -(1/10) ln δ, Fr ~ -(2/15) ln δ, Tr ~ (2/5) ln δ in their normalisation
    F = 6π(U Ft + Ω Fr), T = 8π(U Tt + Ω Tr), hydrodynamic force on the sphere, z normal)
    and Brenner's (1961) 1/δ + (1/5) ln(1/δ).  Mapping: their (x, y, z) = our (x, -z, y)
    and our blocks are minus the hydrodynamic force/torque, so F_x <- U_x = -6π Ft,
    F_x <- Ω_z = +6π Fr, T_z <- U_x = +8π Tt, T_z <- Ω_z = -8π Tr (sd/walls.py).  A wrong
    coefficient or coupling sign fails; tolerance 1e-12 (exact arithmetic).
    """
    g = _gcb_asymptotes()
    d1, d2 = 1e-3, 1e-4
    _, b1, _ = wall_lubrication(np.array([1 + d1, W.gap - 1 - d1]), W)
    _, b2, _ = wall_lubrication(np.array([1 + d2, W.gap - 1 - d2]), W)
    dl = math.log(d1 / d2)  # increase of ln(1/δ)
    slope = (b2 - b1) / dl
    lo, up = slope
    # lower wall: translation x, rotation z, coupling
    # slopes per ln(1/δ) = -ln δ, so each sign flips once more
    assert lo[0, 0] == pytest.approx(6 * math.pi * g["Ft"], rel=1e-12)
    assert lo[2, 2] == pytest.approx(8 * math.pi * g["Tr"], rel=1e-12)
    assert lo[2, 0] == pytest.approx(-8 * math.pi * g["Tt"], rel=1e-12)
    assert lo[0, 2] == pytest.approx(-6 * math.pi * g["Fr"], rel=1e-12)
    assert lo[1, 1] == pytest.approx(6 * math.pi * (1 / d2 - 1 / d1) / dl + 6 * math.pi / 5,
                                     rel=1e-12)
    # upper wall: mirror image y -> -y flips the coupling only
    # (δ = H - y - 1 loses ~1e-15/δ relative to round-off at the upper wall: rtol 1e-9)
    assert np.allclose(up * np.array([[1, 1, -1], [1, 1, 1], [-1, 1, 1]]), lo, rtol=1e-9)


def test_wall_lubrication_vanishes_at_the_cutoff_and_is_psd() -> None:
    """The correction is continuous (→ 0) at δ_c and positive semi-definite inside it.

    Can fail: a wrong subtraction constant leaves a jump at δ_c; a coupling larger than
    the geometric mean of the diagonal entries (e.g. a wrong prefactor) makes it indefinite.
    """
    y = np.array([1 + WALL_CUTOFF - 1e-9, 1 + 1e-3, 1 + 0.5, W.gap - 1.2])
    idx, blocks, _ = wall_lubrication(y, W)
    assert idx.tolist() == [0, 1, 2, 3]
    assert np.abs(blocks[0]).max() < 1e-6
    for b in blocks:
        assert np.allclose(b, b.T)
        assert np.linalg.eigvalsh(b).min() > -1e-12
    idx, _, _ = wall_lubrication(np.array([1 + WALL_CUTOFF + 1e-9]), W)
    assert idx.size == 0


def test_grand_resistance_with_walls_is_spd(rng: np.random.Generator) -> None:
    """R = M∞⁻¹ (general LU inverse) + pair and sphere–wall terms is SPD near the walls.

    Can fail: an indefinite near-wall block, or one added at the wrong rows, gives a
    negative eigenvalue or an asymmetric matrix (LU inverse: no mirroring).
    """
    import scipy.linalg as sla

    for _ in range(2):
        ys = rng.uniform(1.001, 3.0, 6)
        ys[3:] = W.gap - ys[3:]
        spheres = [sd.Sphere((6.5 * k + 3.0, y)) for k, y in enumerate(ys)]
        system = sd.System(spheres=spheres, walls=W)
        x = np.vstack([system.sphere_positions(), W.wall_positions(0.0)])
        R = sla.inv(far_field_mobility(system, x))
        loc, blocks, _ = lubrication_terms(system, x, len(spheres))
        assert len(loc) == 6  # every sphere is within the wall cut-off
        from sd.assembly import add_pair_blocks

        add_pair_blocks(R, loc, blocks)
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
