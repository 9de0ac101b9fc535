"""The paper's rigidity scheme (sd.dynamics.penalty): input checks, the free-sphere path, the loads
as read from the paper, chain spacing/straightness, and how it compares with the exact
rigid constraint as Δt → 0.

All runs: one fiber in unbounded unit shear (γ̇ = 1) with lubrication, as in the paper.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import sd
from sd.dynamics import penalty
from sd.dynamics.integrate import Trajectory
from sd.dynamics.penalty import Lagged, PaperRigidity, PaperScheme
from sd.runs import config as sdconfig
from sd.runs.config import config_from_dict
from sd.runs.run import config_hash, run_simulation


def _fiber(n: int, angle: float = math.pi / 2) -> sd.System:
    return sd.System(fibers=[sd.Fiber(n_spheres=n, angle=angle)])


def _steps(system: sd.System, params: PaperRigidity, h: float, n: int,
           method: str = "euler") -> list[penalty.StepResult]:
    """``n`` steps of the scheme from the system's configuration."""
    sc = PaperScheme(system, params, lubrication=True)
    c, a, lag = system.body_centers(), system.body_angles(), None
    out = []
    for k in range(n):
        r = sc.step(c, a, k * h, h, method, lag)
        c, a, lag = r.centers, r.angles, r.lagged
        out.append(r)
    return out


# -- input ------------------------------------------------------------------------------
@pytest.mark.parametrize("kw,match", [
    (dict(F0=-0.1), "F0"), (dict(F0=True), "F0"), (dict(tau=0.0), "tau"),
    (dict(tau=math.nan), "tau"), (dict(gap_floor=0.0), "gap_floor"),
    (dict(gap_floor="1e-3"), "gap_floor"), (dict(torque="spin"), "torque"),
])
def test_bad_parameters(kw: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        PaperRigidity(**kw)


def test_bad_rigidity_and_method() -> None:
    s = _fiber(2)
    for bad in ("Paper", "rigid", 1, None):
        with pytest.raises(ValueError, match="rigidity must be one of"):
            sd.simulate(s, 0.2, 0.1, rigidity=bad)
    with pytest.raises(ValueError, match="method must be one of"):
        sd.simulate(s, 0.2, 0.1, method="ab2", rigidity="paper")
    with pytest.raises(ValueError, match="dt must be"):  # the common checks still run first
        sd.simulate(s, 0.2, -0.1, rigidity="paper")


def test_resume_refuses_the_other_scheme() -> None:
    s = _fiber(3)
    paper = sd.simulate(s, 0.3, 0.1, method="euler", rigidity="paper", max_steps=1)
    with pytest.raises(ValueError, match="paper's rigidity scheme"):
        sd.simulate(s, 0.3, 0.1, method="euler", resume=paper)
    with pytest.raises(ValueError, match="rigidity must be the resumed run's"):
        sd.simulate(s, 0.3, 0.1, method="euler", resume=paper,
                    rigidity=PaperRigidity(torque="none"))
    exact = sd.simulate(s, 0.3, 0.1, method="euler", max_steps=1)
    with pytest.raises(ValueError, match="rigidity must be the resumed run's"):
        sd.simulate(s, 0.3, 0.1, method="euler", resume=exact, rigidity="paper")


def test_toml_keys() -> None:
    """time.rigidity and [rigidity] are validated on load; the schema's literal lists are
    sd.dynamics.penalty's; a config that leaves rigidity at its default hashes as before."""
    assert sdconfig._RIGIDITY == penalty.RIGIDITY
    assert sdconfig._TORQUES == penalty.TORQUES
    assert sdconfig._PAPER_METHODS == penalty.PAPER_METHODS
    base = {"fibers": [{"n_spheres": 3, "center": [0.0, 0.0]}],
            "time": {"t_end": 1.0, "dt": 0.1, "method": "euler"}}
    cases = [
        ({"time": {"t_end": 1.0, "dt": 0.1, "rigidity": "soft"}}, r"time\.rigidity must be one"),
        ({"time": {"t_end": 1.0, "dt": 0.1, "rigidity": "paper", "method": "ab2"}},
         r"time\.method must be one of \['euler', 'rk4'\]"),
        ({"rigidity": {"torque": "hold"}}, r"needs time\.rigidity = \"paper\""),
        ({"time": {"t_end": 1.0, "dt": 0.1, "rigidity": "paper"}, "rigidity": {"tau": -1.0}},
         r"rigidity\.tau must be > 0"),
        ({"time": {"t_end": 1.0, "dt": 0.1, "rigidity": "paper"}, "rigidity": {"F": 1.0}},
         r"rigidity\.F: unknown key"),
    ]
    for change, match in cases:
        with pytest.raises(ValueError, match=match):
            config_from_dict({**base, **change})
    plain = config_from_dict(base)
    explicit = config_from_dict({**base, "time": {**base["time"], "rigidity": "exact"}})
    paper = config_from_dict({**base, "time": {**base["time"], "rigidity": "paper"},
                              "rigidity": {"torque": "none", "gap_floor": 1e-2}})
    assert plain.rigidity_scheme == "exact"
    assert paper.rigidity_scheme == PaperRigidity(torque="none", gap_floor=1e-2)
    assert config_hash(plain) == config_hash(explicit)
    assert config_hash(plain) != config_hash(paper)
    # the hash of this config before the rigidity option existed (sd.runs.run of main)
    d = plain.to_dict()
    d.pop("output")
    d.pop("rigidity")
    d["time"].pop("rigidity")
    import hashlib
    import json
    assert config_hash(plain) == hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()


# -- the free-sphere path and the loads -------------------------------------------------------
def test_exact_is_the_default() -> None:
    s = _fiber(3, 0.4)
    a = sd.simulate(s, 0.3, 0.1)
    b = sd.simulate(s, 0.3, 0.1, rigidity="exact")
    assert np.array_equal(a.body_angle, b.body_angle)
    assert np.array_equal(a.body_omega, b.body_omega)


def test_free_spheres_with_the_constraint_loads_move_rigidly() -> None:
    """The scheme's free-sphere solve, loaded with the forces and torques the rigid
    constraint puts on each sphere (minus the hydrodynamic ones of the exact solve), must
    move the spheres as that rigid body and give the same stresslets.

    Checks the free-sphere path (System copy, solve_at with every sphere a body) against
    the rigid solve.  Tolerance 1e-8: touching spheres sit at the lubrication floor 1e-6,
    so the resistance has entries ~1e6 and the two solves differ at ~ε_mach·1e6 ≈ 1e-10 of
    the solution (as in test_monolayer_equals_full_3d)."""
    s = _fiber(4, 0.7)
    ex = sd.solve(s)
    d = ex.positions[:, :2] - s.body_centers()[0]
    u_rigid = ex.fiber_velocity[0] + ex.fiber_omega[0] * np.column_stack([-d[:, 1], d[:, 0]])
    sc = PaperScheme(s, PaperRigidity(), lubrication=True)
    loads = np.column_stack([-ex.sphere_force, -ex.sphere_torque])
    free = sc._solve(ex.positions, loads, 0.0)
    scale = np.abs(u_rigid).max()
    assert np.abs(free.sphere_velocity - u_rigid).max() <= 1e-8 * scale
    assert np.abs(free.sphere_omega - ex.fiber_omega[0]).max() <= 1e-8 * scale
    body = s.body_of_sphere()
    s_ex = sd.body_stresslet(ex, body, s.body_centers())
    s_free = sd.body_stresslet(free, body, s.body_centers())
    assert np.abs(s_free - s_ex).max() <= 1e-8 * np.abs(s_ex).max()
    # the fiber's stresslet is traceless and symmetric, and the force dipole matters: the
    # sphere stresslets alone miss a large part of it
    assert abs(np.trace(s_ex[0])) <= 1e-10 * np.abs(s_ex).max()
    assert np.allclose(s_ex[0], s_ex[0].T, rtol=0, atol=1e-12 * np.abs(s_ex).max())
    assert abs(s_ex[0, 0, 1] - ex.stresslet[:, 0, 1].sum()) > 0.1 * abs(s_ex[0, 0, 1])


def test_body_stresslet_of_a_lone_sphere() -> None:
    """A free sphere in shear: S = (20/3)π E∞ exactly (no force, so no dipole)."""
    s = sd.System(spheres=[sd.Sphere(center=(0.5, 2.0))])
    st = sd.solve(s)
    S = sd.body_stresslet(st, s.body_of_sphere(), s.body_centers())
    E = np.zeros((3, 3))
    E[0, 1] = E[1, 0] = 0.5
    np.testing.assert_allclose(S[0], 20 / 3 * math.pi * E, atol=1e-12)


def test_intra_fiber_force_sign_and_magnitude() -> None:
    """Eq 7 between adjoining spheres, attractive for a pair that separated in the previous
    step, repulsive for one that approached, none in the first step; evaluated at the gap
    floor for touching spheres; non-adjoining pairs get none (exact: their law is ~e^{-200})."""
    s = _fiber(3, 0.0)  # spheres at x = -2, 0, 2
    p = PaperRigidity(torque="none")
    sc = PaperScheme(s, p, lubrication=True)
    x = s.sphere_positions()
    c = s.body_centers()
    first, _ = sc.frozen_loads(x, c, None)
    assert np.all(first == 0.0)
    # pair (0, 1) separates, pair (1, 2) approaches
    v = np.array([[-1.0, 0.0], [0.0, 0.0], [-0.5, 0.0]])
    loads, _ = sc.frozen_loads(x, c, Lagged(v, np.zeros(3), np.zeros(3)))
    e = math.exp(-p.tau * p.gap_floor)
    mag = 6 * math.pi * p.F0 * p.tau * e / (1 - e)  # force unit 6πμaγ̇ at γ̇ = 1
    # sphere 0 is pulled toward 1 (+x); sphere 2 pushed away from 1 (+x); sphere 1 feels
    # the reactions (-x from both)
    np.testing.assert_allclose(loads[:, 0], [mag, -2 * mag, mag], rtol=1e-14)
    np.testing.assert_allclose(loads[:, 1:], 0.0, atol=1e-12 * mag)


def test_restoring_torque_readings() -> None:
    """hold: previous torque − 8π ω; drag: −8π ω; internal: hold minus its fiber mean;
    none: 0.  Free spheres never get one."""
    s = sd.System(fibers=[sd.Fiber(n_spheres=3)], spheres=[sd.Sphere(center=(0.0, 6.0))])
    x, c = s.sphere_positions(), s.body_centers()
    w = np.array([0.1, -0.2, 0.4, 0.3])
    t_prev = np.array([1.0, 2.0, 3.0, 0.0])
    lag = Lagged(np.zeros((4, 2)), w, t_prev)
    hold = t_prev - 8 * math.pi * w
    hold[3] = 0.0
    want = {"hold": hold, "drag": np.append(-8 * math.pi * w[:3], 0.0),
            "internal": np.append(hold[:3] - hold[:3].mean(), 0.0), "none": np.zeros(4)}
    for mode, ref in want.items():
        sc = PaperScheme(s, PaperRigidity(torque=mode), lubrication=False)
        loads, torque = sc.frozen_loads(x, c, lag)
        np.testing.assert_allclose(torque, ref, atol=1e-13)
        np.testing.assert_allclose(loads[:, 2], ref, atol=1e-13)


# -- the chain during a run ---------------------------------------------------------------
def test_chain_spacing_and_straightness() -> None:
    """a_r = 4 fiber started upright, Euler, over γ̇t = 2 (its fastest rotation).

    * After the correction the chain is straight at spacing 2a from the first sphere, which
      stays where the step put it (1e-12: round-off of positions O(1)).
    * Before it, the stretch of adjoining spheres is the chord error of the pair's rotation,
      (h δu_t)²/(2·2a), with δu_t ≤ 2γ̇a (the shear's velocity difference across a pair),
      so ≤ γ̇²a h²; the squeeze resistance at contact leaves the normal motion from eq 7
      ~F·4ε_lub ≈ 1e-4 (allowance 1e-3 h).  It must scale as h² (ratio 4 ± 0.5).
    * The bend (angle between successive pair directions) is h times the difference of the
      pairs' rotation rates, which lie in [−γ̇, 0]: ≤ γ̇h, first order (ratio 2 ± 0.3).
    """
    s = _fiber(4)
    stretch, bend = [], []
    for h in (0.05, 0.025):
        res = _steps(s, PaperRigidity(torque="hold"), h, round(2.0 / h))
        stretch.append(max(r.stretch for r in res))
        bend.append(max(r.bend for r in res))
        assert stretch[-1] <= h**2 + 1e-3 * h
        assert bend[-1] <= h
        r = res[-1]
        x_after = s.sphere_positions(r.centers, r.angles)
        seg = np.diff(x_after[:, :2], axis=0)
        np.testing.assert_allclose(np.hypot(seg[:, 0], seg[:, 1]), 2.0, rtol=0, atol=1e-12)
        cross = seg[:-1, 0] * seg[1:, 1] - seg[:-1, 1] * seg[1:, 0]
        assert np.abs(cross).max() <= 1e-12
    # the anchor: re-placed from the first sphere, along first → last of the Euler step
    sc = PaperScheme(s, PaperRigidity(), lubrication=True)
    x0 = s.sphere_positions()
    r = sc.step(s.body_centers(), s.body_angles(), 0.0, 0.05, "euler", None)
    y = x0[:, :2] + 0.05 * r.state.sphere_velocity
    x1 = s.sphere_positions(r.centers, r.angles)
    np.testing.assert_allclose(x1[0, :2], y[0], atol=1e-12)
    e = (y[-1] - y[0]) / np.linalg.norm(y[-1] - y[0])
    np.testing.assert_allclose((x1[-1, :2] - x1[0, :2]) / 6.0, e, atol=1e-12)
    assert 3.5 <= stretch[0] / stretch[1] <= 4.5
    assert 1.7 <= bend[0] / bend[1] <= 2.3


def test_hold_torque_stops_the_spin_at_first_order() -> None:
    """With the "hold" torques the spheres of a fiber stop spinning up to the
    change of their free spin over one step: after the controller's transient (γ̇t ≥ 1),
    max |ω_i| ≤ 1.5 γ̇h (measured 0.63–0.72 h) and halves with h (ratio 0.5 ± 0.1).
    The "drag" reading does not: its spins stay ~0.18 γ̇ whatever h."""
    s = _fiber(4)
    spins = []
    for h in (0.05, 0.025):
        res = _steps(s, PaperRigidity(torque="hold"), h, round(2.0 / h))
        spins.append(max(r.spin for r in res[round(1.0 / h):]))
        assert spins[-1] <= 1.5 * h
    assert 0.4 <= spins[1] / spins[0] <= 0.6
    drag = _steps(s, PaperRigidity(torque="drag"), 0.025, 80)
    assert min(r.spin for r in drag[40:]) > 0.1


def test_resume_is_bit_identical(tmp_path: Path) -> None:
    """A paper-scheme run stopped after 7 steps, written, read back and resumed equals the
    uninterrupted run bit for bit (the checkpoint carries the lagged per-sphere state)."""
    s = _fiber(3, 1.0)
    kw = dict(method="rk4", rigidity=PaperRigidity(torque="internal"), save_every=2)
    full = sd.simulate(s, 1.2, 0.1, **kw)
    part = sd.simulate(s, 1.2, 0.1, checkpoint=str(tmp_path / "c.npz"), max_steps=7, **kw)
    assert not part.meta["complete"]
    back = Trajectory.load_npz(str(tmp_path / "c.npz"))
    assert back.state.rigidity == kw["rigidity"].tag
    rest = sd.simulate(s, 1.2, 0.1, resume=back, **kw)
    for f in ("t", "body_center", "body_angle", "body_omega"):
        assert np.array_equal(getattr(full, f), getattr(rest, f)), f
    assert full.meta["rigidity"]["torque"] == "internal"


def test_run_simulation_with_the_paper_scheme(tmp_path: Path) -> None:
    """A TOML-style config with time.rigidity = "paper" runs to completion (sd.runs.run)."""
    cfg = config_from_dict({
        "fibers": [{"n_spheres": 3, "center": [0.0, 0.0], "angle": 1.0}],
        "time": {"t_end": 0.5, "dt": 0.1, "method": "euler", "rigidity": "paper"},
        "rigidity": {"torque": "internal"},
        "output": {"formats": ["npz"]}})
    res = run_simulation(cfg, tmp_path / "run", progress=False)
    assert res.status == "complete"
    assert res.trajectory.meta["rigidity"]["scheme"] == "paper"


def test_wall_cell_observables() -> None:
    """In the wall cell the scheme reports the wall forces and η_r at every saved time, as
    the exact scheme does (same shapes); η_r must be finite and, for a fiber far from the
    walls, not below the empty cell's 1 (the particles add dissipation; 1e-3 allows for
    the cell's wall-slip noise)."""
    walls = sd.Walls(gap=12.0, speed=1.0, length=16.0)
    s = sd.System(fibers=[sd.Fiber(n_spheres=3, center=(8.0, 6.0), angle=math.pi / 2)],
                  walls=walls)
    paper = sd.simulate(s, 0.2, 0.1, method="euler", rigidity="paper")
    exact = sd.simulate(s, 0.2, 0.1, method="euler")
    assert paper.viscosity.shape == exact.viscosity.shape == (3,)
    assert np.all(np.isfinite(paper.viscosity)) and np.all(paper.viscosity > 1 - 1e-3)
    assert paper.wall_force.shape == exact.wall_force.shape == (3, 2, 2)


# -- against the exact constraint ----------------------------------------------------------------
def test_converges_in_dt_but_not_to_the_exact_constraint() -> None:
    """Measured (information): the rotation period of an a_r = 2 fiber, Euler, torque
    "internal" (= "none" for two spheres: equal spins, so no torque), against the exact
    constraint's (RK4, dt 0.05).  The scheme converges in Δt — successive differences
    shrink — but to its own limit, about 7 % above the rigid fiber's period: the free
    spheres carry no transverse constraint force, and the straight-line correction does not
    supply one.  That limit approaches the exact period only as the lubrication floor of
    the touching spheres ε → 0, as ~0.9/ln(1/ε).

    Checked, so that it can fail: the scheme's own Δt-convergence (successive differences
    shrink by > 1.5); that its limit is not the exact period (deviation at the finest Δt >
    10 × the last successive difference); the 1/ln(1/ε) law (below).  The "hold"
    torques stop the fiber instead: it never turns through θ = 0, and by γ̇t = 22 it turns
    at < 5 % of the slowest rate of the rigid fiber (checked)."""
    s = _fiber(2)
    exact = sd.simulate(s, 22.0, 0.05, method="rk4")
    T_ex = sd.rotation_period(exact)
    T = []
    for h in (0.1, 0.05, 0.025):
        tr = sd.simulate(s, 22.0, h, method="euler", rigidity=PaperRigidity(torque="internal"))
        T.append(sd.rotation_period(tr))
    d1, d2 = abs(T[0] - T[1]), abs(T[1] - T[2])
    dev = (T[2] - T_ex) / T_ex
    print(f"T_exact = {T_ex:.5f}; paper(internal) T = {T}; deviation {dev:+.4f}")
    assert d2 < d1 / 1.5
    assert abs(T[2] - T_ex) > 10 * d2
    # the limit depends on the touching spheres' lubrication floor ε (default 1e-6) as
    # ~c/ln(1/ε): only the tangential lubrication (∝ ln(1/ε)) holds the free spheres against
    # sliding.  Checked: the deviation falls with ε and dev·ln(1/ε) stays within ±10 % (it
    # is 0.95, 0.92, 0.91 at 1e-4, 1e-6, 1e-8; the exact period moves < 1e-7 meanwhile)
    devlog = []
    for fl in (1e-4, 1e-6, 1e-8):
        sf = sd.System(fibers=[sd.Fiber(n_spheres=2, angle=math.pi / 2)], lubrication_floor=fl)
        tr = sd.simulate(sf, 22.0, 0.05, method="euler", rigidity=PaperRigidity(torque="internal"))
        devlog.append((sd.rotation_period(tr) - T_ex) / T_ex * math.log(1.0 / fl))
    dev_fl = [v / math.log(1.0 / fl) for v, fl in zip(devlog, (1e-4, 1e-6, 1e-8), strict=True)]
    print(f"dev*ln(1/eps) = {devlog}")
    assert dev_fl[0] > dev_fl[1] > dev_fl[2] > 0.0
    assert max(devlog) <= 1.1 * min(devlog)
    hold = sd.simulate(s, 22.0, 0.05, method="euler", rigidity=PaperRigidity(torque="hold"))
    th = hold.fiber_angle[:, 0]
    assert th.min() > 0.0
    assert abs(hold.fiber_omega[-1, 0]) < 0.05 * np.abs(exact.fiber_omega[:, 0]).min()
