"""SD solver in unbounded shear: exact single-sphere results, monolayer = 3D, API checks."""

from __future__ import annotations

import math

import numpy as np
import pytest

import sd
from reference import jeffery


@pytest.mark.parametrize("monolayer", [True, False])
def test_single_sphere_in_shear(monolayer: bool) -> None:
    """A free sphere spins at exactly −γ̇/2 and moves with the local flow (Faxén, exact)."""
    g = 2.5
    s = sd.System(spheres=[sd.Sphere(center=(1.5, -3.0))], flow=sd.SimpleShear(g),
                  monolayer=monolayer)
    st = sd.solve(s)
    assert st.sphere_omega[0] == pytest.approx(-g / 2, rel=1e-13)
    np.testing.assert_allclose(st.sphere_velocity[0], [g * -3.0, 0.0], atol=1e-12)
    # its stresslet is that of a rigid sphere in the strain: S = (20/3)π E∞ (exact)
    E = np.zeros((3, 3))
    E[0, 1] = E[1, 0] = g / 2
    np.testing.assert_allclose(st.stresslet[0], 20 / 3 * math.pi * E, atol=1e-12)


def test_forced_sphere_stokes_drag() -> None:
    """Stokes' law U = F/(6πμa), Ω = T/(8πμa³) for an isolated sphere in quiescent fluid."""
    s = sd.System(spheres=[sd.Sphere(force=(2.0, -1.0), torque=0.7)], flow=sd.SimpleShear(0.0))
    st = sd.solve(s)
    np.testing.assert_allclose(st.sphere_velocity[0], np.array([2.0, -1.0]) / (6 * math.pi),
                               rtol=1e-13)
    assert st.sphere_omega[0] == pytest.approx(0.7 / (8 * math.pi), rel=1e-13)


@pytest.mark.parametrize("lubrication", [False, True])
def test_monolayer_equals_full_3d(lubrication: bool) -> None:
    """z-reflection symmetry: the in-plane reduction equals the full 3D solve to round-off.

    Far field: round-off of an O(1)-conditioned solve (1e-12 of the largest velocity).
    With lubrication, touching spheres of a fiber sit at the gap floor ε = 1e-6, so R
    has entries ~1/ε and the two dense solves differ by ~ε_mach/ε ≈ 2e-10 of the
    solution; 1e-8 leaves a factor ~50 for the growth of that estimate.
    """
    fibers = [
        sd.Fiber(n_spheres=3, center=(0.0, 0.0), angle=0.3),
        sd.Fiber(n_spheres=4, center=(3.0, 7.5), angle=-1.1, force=(0.2, 0.1)),
    ]
    spheres = [sd.Sphere(center=(-6.0, 3.0)), sd.Sphere(center=(6.5, -4.0), torque=0.3)]
    st2 = sd.solve(sd.System(fibers=fibers, spheres=spheres, monolayer=True), lubrication)
    st3 = sd.solve(sd.System(fibers=fibers, spheres=spheres, monolayer=False), lubrication)
    tol = 1e-8 if lubrication else 1e-12
    vmax = np.abs(st3.body_velocity).max()
    assert np.abs(st2.body_velocity - st3.body_velocity).max() <= tol * vmax
    assert np.abs(st2.body_omega - st3.body_omega).max() <= tol * np.abs(st3.body_omega).max()
    # out-of-plane motion vanishes by symmetry
    assert np.abs(st3.body_velocity_3d[:, [2, 3, 4]]).max() <= tol * vmax
    smax = np.abs(st3.stresslet).max()
    assert np.abs(st2.stresslet - st3.stresslet).max() <= tol * smax


@pytest.mark.parametrize("n", [2, 3, 5])
@pytest.mark.parametrize("lubrication", [False, True])
def test_fiber_translates_with_flow_at_centroid(n: int, lubrication: bool) -> None:
    """Point symmetry of a straight chain about its centroid (exact): U = u∞(centroid).

    Far field: round-off only (1e-13). With lubrication the intra-fiber pairs at the
    gap floor ε = 1e-6 give round-off ~ε_mach/ε·|U| ≈ 1e-9 (see the monolayer test).
    This test caught a cut-off placed exactly at the chain's second-neighbour
    distance 4a, where round-off kept some pairs and dropped others.
    """
    f = sd.Fiber(n_spheres=n, center=(2.0, 4.0), angle=0.7)
    st = sd.solve(sd.System(fibers=[f], flow=sd.SimpleShear(1.0)), lubrication=lubrication)
    np.testing.assert_allclose(st.fiber_velocity[0], [4.0, 0.0],
                               atol=1e-9 if lubrication else 1e-13)
    assert st.fiber_omega[0] < 0.0


def test_chain_period_near_jeffery_harris_pitman() -> None:
    """a_r = 2 chain: far-field FTS period within 2% of Jeffery + HP (15.93/γ̇).

    The 2% is the issue's bound for this level of the model (no lubrication;
    Harris–Pitman is a fit for blunt cylinders, our chain has rounded ends).
    """
    f = sd.Fiber(n_spheres=2, angle=math.pi / 2)
    traj = sd.simulate(sd.System(fibers=[f]), t_end=18.0, dt=0.1, lubrication=False)
    T = sd.rotation_period(traj)
    assert T == pytest.approx(jeffery.period(jeffery.harris_pitman(2)), rel=0.02)
    # θ(t) is continuous and decreasing
    assert np.all(np.diff(traj.fiber_angle[:, 0]) < 0)
    assert traj.fiber_center.shape == (traj.t.size, 1, 2)


@pytest.mark.parametrize(
    "make, field",
    [
        (lambda: sd.Fiber(n_spheres=0), "n_spheres"),
        (lambda: sd.Fiber(n_spheres=2.5), "n_spheres"),
        (lambda: sd.Fiber(center=(0.0, float("inf"))), "center"),
        (lambda: sd.Fiber(angle=float("nan")), "angle"),
        (lambda: sd.Fiber(spacing=1.5), "spacing"),
        (lambda: sd.SimpleShear(rate=-1.0), "rate"),
        (lambda: sd.Box(1.0, 10.0, 10.0), "lx"),
        (lambda: sd.System(fibers=[sd.Fiber(n_spheres=3), sd.Fiber(n_spheres=3, angle=1.0)]),
         "overlap"),
        (lambda: sd.System(), "at least one"),
    ],
)
def test_bad_input_names_the_field(make, field: str) -> None:
    with pytest.raises(ValueError, match=field):
        make()


def test_simulate_bad_arguments() -> None:
    s = sd.System(fibers=[sd.Fiber(n_spheres=2)])
    with pytest.raises(ValueError, match="dt"):
        sd.simulate(s, t_end=1.0, dt=-0.1)
    with pytest.raises(ValueError, match="method"):
        sd.simulate(s, t_end=1.0, dt=0.1, method="rk45")
    with pytest.raises(ValueError, match="increase t_end"):
        sd.rotation_period(sd.simulate(s, t_end=1.0, dt=0.1))


@pytest.mark.parametrize("lubrication", [False, True])
def test_dense_routes_agree(lubrication: bool) -> None:
    """Linear-algebra check (not a validation): the three dense routes to R[P | w] agree.

    Same tolerance reasoning as the monolayer test (floor-conditioned round-off).
    """
    from sd.dynamics.solver import solve_configuration

    system = sd.System(
        fibers=[sd.Fiber(n_spheres=4, center=(0.0, 0.0), angle=0.3),
                sd.Fiber(n_spheres=3, center=(1.0, 6.0), angle=2.0)],
        spheres=[sd.Sphere(center=(-5.0, 4.0), force=(0.3, 0.0))],
    )
    c, a = system.body_centers(), system.body_angles()
    s2 = solve_configuration(system, c, a, lubrication, route="inverse")
    tol = 1e-8 if lubrication else 1e-12
    for route in ("factor", "schur"):
        s1 = solve_configuration(system, c, a, lubrication, route=route)
        assert np.abs(s1.body_velocity - s2.body_velocity).max() <= tol
        assert np.abs(s1.body_omega - s2.body_omega).max() <= tol
        assert np.abs(s1.stresslet - s2.stresslet).max() <= tol * np.abs(s2.stresslet).max()


def test_trajectory_outputs_and_interruption(tmp_path) -> None:
    """I/O plumbing: npz round trip, CSV for pandas, VTU for ParaView, Ctrl-C keeps the run."""
    import meshio

    system = sd.System(fibers=[sd.Fiber(n_spheres=3, angle=0.5)])
    ck = str(tmp_path / "run.npz")
    traj = sd.simulate(system, t_end=1.0, dt=0.25, checkpoint=ck, checkpoint_every=2)
    back = sd.Trajectory.load_npz(ck)
    np.testing.assert_array_equal(back.fiber_angle, traj.fiber_angle)
    np.testing.assert_array_equal(back.body_omega, traj.body_omega)
    traj.save_csv(str(tmp_path / "run.csv"))
    lines = (tmp_path / "run.csv").read_text().splitlines()
    assert lines[0] == "t,body,kind,x,y,theta,omega" and len(lines) == 1 + traj.t.size
    files = traj.save_vtk(system, str(tmp_path / "vtk"))
    assert meshio.read(files[-1]).points.shape == (3, 3)

    calls = {"n": 0}

    def stop(t: float, t_end: float) -> None:
        calls["n"] += 1
        if calls["n"] == 3:
            raise KeyboardInterrupt

    part = sd.simulate(system, t_end=2.0, dt=0.25, progress=stop)
    assert part.meta["interrupted"] and part.t[-1] == pytest.approx(0.75)
    assert part.body_omega.shape == (part.t.size, 1)
