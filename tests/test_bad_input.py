"""Bad input and run-time faults (issue 7, part 4): a clear error naming the field, nothing lost.

Each test is a check that fails if the guard is missing: without it the call either
succeeds silently (accepting the bad input) or fails later with another exception type.
"""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

import sd
from sd.dynamics.solver import solve_configuration


def test_negative_min_gap_is_refused() -> None:
    with pytest.raises(ValueError, match="min_gap"):
        sd.System(spheres=[sd.Sphere((0.0, 0.0))], min_gap=-10)


def test_fiber_longer_than_the_box_is_refused() -> None:
    # length (8 - 1) * 2 + 2 = 16 > lx = 14: would meet its own image when aligned with x
    with pytest.raises(ValueError, match=r"fibers\[0\]"):
        sd.System(fibers=[sd.Fiber(n_spheres=8, center=(7.0, 7.0))], box=sd.Box(14.0, 20.0, 12.0))


def test_cutoff_of_half_a_box_is_caught_by_system() -> None:
    with pytest.raises(ValueError, match="lubrication_cutoff"):
        sd.System(spheres=[sd.Sphere((1.0, 1.0))], box=sd.Box(8.0, 20.0, 20.0))


def test_box_default_is_no_flow_and_wraps_centres() -> None:
    # a sheared box is a Lees-Edwards cell (tests/test_lees_edwards.py); the default stays
    # no flow
    s = sd.System(spheres=[sd.Sphere((405.0, -195.0))], box=sd.Box(30.0, 30.0, 12.0))
    assert s.flow.rate == 0.0
    assert s.spheres[0].center == pytest.approx((15.0, 15.0))
    # the unbounded default is still unit shear
    assert sd.System(spheres=[sd.Sphere((0.0, 0.0))]).flow.rate == 1.0
    # a free sphere in the periodic cell without flow or force stays at rest (at y = -195 it
    # used to move at u = -195)
    st = sd.solve(s)
    assert np.abs(st.sphere_velocity).max() < 1e-12


def test_simulate_ends_exactly_at_t_end() -> None:
    """t_end = 1 with dt = 0.4 ends at 1.0 through a last step of 0.2.

    Reference: the same run with dt = 0.05 (20 equal steps to 1.0).  RK4's error at
    dt = 0.4 on θ of a doublet (|θ̇| <= 0.5) is ~1e-5; stopping at 0.8 instead would
    leave |Δθ| ≈ 0.2 · 0.4 = 0.08, so 1e-3 separates the two.
    """
    s = sd.System(fibers=[sd.Fiber(n_spheres=2, angle=1.0)])
    coarse = sd.simulate(s, t_end=1.0, dt=0.4, lubrication=False)
    fine = sd.simulate(s, t_end=1.0, dt=0.05, lubrication=False)
    assert coarse.t.tolist() == pytest.approx([0.0, 0.4, 0.8, 1.0])
    assert abs(coarse.fiber_angle[-1, 0] - fine.fiber_angle[-1, 0]) < 1e-3
    ab2 = sd.simulate(s, t_end=1.0, dt=0.4, method="ab2", lubrication=False)
    assert ab2.t[-1] == 1.0 and abs(ab2.fiber_angle[-1, 0] - fine.fiber_angle[-1, 0]) < 1e-2
    assert sd.simulate(s, t_end=0.3, dt=0.1, lubrication=False).t.size == 4  # no 1e-17 step


@pytest.mark.parametrize(
    "call, field",
    [
        (lambda s: sd.simulate(s, 1.0, 0.5, lubrication="no"), "lubrication"),
        (lambda s: sd.solve(s, lubrication=1), "lubrication"),
        (lambda s: sd.simulate(None, 1.0, 0.5), "system"),
        (lambda s: sd.solve(None), "system"),
        (lambda s: sd.simulate(s, 1.0, 0.5, save_every=True), "save_every"),
        (lambda s: sd.simulate(s, 1.0, 0.5, progress="yes"), "progress"),
        (lambda s: sd.System(fibers=[sd.Fiber()], monolayer="no"), "monolayer"),
        (lambda s: sd.System(fibers=sd.Fiber()), "fibers"),
    ],
)
def test_switches_and_arguments_are_validated(call, field: str) -> None:
    s = sd.System(fibers=[sd.Fiber(n_spheres=2)])
    with pytest.raises(ValueError, match=field):
        call(s)


def _approaching_pair() -> sd.System:
    # sphere 1 at y = 1 overtakes sphere 0 at y = 0 at relative speed ~1: one Euler step
    # of 2 carries it to x ~ -0.5, centre distance ~1.1 < 2
    return sd.System(spheres=[sd.Sphere((0.0, 0.0)), sd.Sphere((-2.5, 1.0))])


def test_overlap_during_simulate_stops_with_the_run_so_far(tmp_path) -> None:
    ckpt = str(tmp_path / "run.npz")
    with pytest.raises(sd.SimulationError, match=r"overlap.*bod(y|ies)") as info:
        sd.simulate(_approaching_pair(), t_end=10.0, dt=2.0, method="euler", checkpoint=ckpt)
    err = info.value
    assert isinstance(err.__cause__, sd.OverlapError)
    assert err.__cause__.bodies == (0, 1) and err.__cause__.distance < 2.0
    assert "t = 0" in str(err)
    traj = err.trajectory
    assert traj.t.tolist() == [0.0] and np.all(np.isfinite(traj.body_center))
    assert sd.Trajectory.load_npz(ckpt).t.tolist() == [0.0]
    # the same pair with a small step passes by without overlapping (no false alarm)
    ok = sd.simulate(_approaching_pair(), t_end=4.0, dt=0.1)
    d = np.linalg.norm(ok.body_center[:, 1] - ok.body_center[:, 0], axis=1)
    assert d.min() > 2.0


def test_non_finite_velocities_stop_the_run(monkeypatch: pytest.MonkeyPatch) -> None:
    """A solve that returns NaN (simulated here) stops the run; no NaN reaches the output."""
    import sd.dynamics.integrate as integ

    calls = {"n": 0}

    def faulty(system, c, a, lubrication, t=0.0):
        calls["n"] += 1
        st = solve_configuration(system, c, a, lubrication)
        if calls["n"] > 5:  # RK4: a good first step (4 calls), then the 2nd step fails
            st.body_velocity[:] = math.nan
        return st

    monkeypatch.setattr(integ, "solve_configuration", faulty)
    s = sd.System(fibers=[sd.Fiber(n_spheres=2)])
    with pytest.raises(sd.SimulationError, match="non-finite") as info:
        sd.simulate(s, t_end=1.0, dt=0.25, lubrication=False)
    traj = info.value.trajectory
    assert traj.t.tolist() == [0.0, 0.25]
    assert np.all(np.isfinite(traj.body_center)) and np.all(np.isfinite(traj.body_omega))


def test_linalg_failure_stops_the_run(monkeypatch: pytest.MonkeyPatch) -> None:
    import sd.dynamics.integrate as integ

    def singular(system, c, a, lubrication, t=0.0):
        raise np.linalg.LinAlgError("matrix is not positive definite")

    monkeypatch.setattr(integ, "solve_configuration", singular)
    with pytest.raises(sd.SimulationError, match="LinAlgError"):
        sd.simulate(sd.System(fibers=[sd.Fiber(n_spheres=2)]), t_end=1.0, dt=0.5)


def test_system_is_immutable() -> None:
    s = sd.System(fibers=[sd.Fiber(n_spheres=2)])
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.min_gap = -1.0  # type: ignore[misc]
    with pytest.raises(AttributeError):
        s.fibers.append(sd.Fiber(center=(0.0, 0.0)))  # type: ignore[attr-defined]
    # a changed copy is validated again
    with pytest.raises(ValueError, match="min_gap"):
        dataclasses.replace(s, min_gap=-1.0)


def test_overlapping_bodies_are_not_solved() -> None:
    """Overlapping configurations (e.g. from a user's own integrator) raise, not floor-solve."""
    s = _approaching_pair()
    with pytest.raises(sd.OverlapError, match="overlap"):
        solve_configuration(s, np.array([[0.0, 0.0], [1.0, 0.5]]), np.zeros(2), True)


# -- the last bad inputs: walls at rest, field names, paths, checkpoints, scheduler, defaults --


def test_walls_at_rest_need_the_plane_model() -> None:
    """Bug: ``sd.Walls(speed=0)`` was accepted and ``sd.solve`` then died of a bare
    ZeroDivisionError (η_r divided by the empty cell's stress, 0 at rest).  The sphere-row
    cell is now refused at construction naming Walls.speed and the range; the plane model
    at rest stays a valid no-shear cell: wall forces computed, η_r NaN, no exception."""
    with pytest.raises(ValueError, match=r"Walls\.speed must be > 0 with model='spheres'"):
        sd.Walls(speed=0)
    with pytest.raises(ValueError, match=r"Walls\.speed must be >= 0"):
        sd.Walls(speed=-1.0, model="plane")
    w = sd.Walls(gap=10.0, speed=0.0, model="plane")
    st = sd.solve(sd.System(spheres=[sd.Sphere((0.0, 3.0), force=(1.0, 0.0))], walls=w))
    assert math.isnan(st.viscosity) and math.isnan(st.viscosity_stresslet)
    assert np.all(np.isfinite(st.wall_force[:, 0])) and abs(st.wall_force[:, 0].sum()) > 0.1
    assert np.isfinite(st.sphere_velocity).all() and st.sphere_velocity[0, 0] > 0.0
    # the TOML path accepts the plane cell at rest, and says so in run.json's boundary
    from sd.runs.config import config_from_dict

    cfg = config_from_dict({"walls": {"gap": 10.0, "length": 16.0, "speed": 0.0,
                                      "model": "plane"}, "spheres": [{"center": [4.0, 3.0]}],
                            "time": {"t_end": 0.2, "dt": 0.1}})
    assert cfg.build_system().walls.speed == 0.0 and cfg.boundary_note is None
    assert cfg.boundary.startswith("two walls at rest") and "η_r is NaN" in cfg.boundary


def test_walls_at_rest_in_toml_exit_2_before_run_json(tmp_path, capsys) -> None:
    """Bug: ``[walls] speed = 0`` wrote run.json and then crashed (ZeroDivisionError)
    inside the run; now it is a config error (exit 2) naming walls / Walls.speed, and
    nothing is written."""
    from sdfiber_cli import main

    p = tmp_path / "c.toml"
    p.write_text('[walls]\ngap = 10.0\nlength = 16.0\nspeed = 0.0\n[[spheres]]\n'
                 'center = [4.0, 3.0]\n[time]\nt_end = 0.2\ndt = 0.1\n')
    out = tmp_path / "out"
    assert main(["simulate", str(p), "--out", str(out), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "walls: Walls.speed must be > 0" in err and "model='plane'" in err
    assert err.count("\n") == 1 and not out.exists()  # run.json never written


def test_plane_wall_names_its_own_field() -> None:
    """Bug: ``sd.PlaneWall(shear_rate=inf)`` said ``Walls.shear_rate`` (a field the user
    never wrote); the message names PlaneWall.shear_rate."""
    for bad in (math.inf, math.nan, "1"):
        with pytest.raises(ValueError, match=r"^PlaneWall\.shear_rate must be"):
            sd.PlaneWall(shear_rate=bad)


@pytest.mark.parametrize("command", ["simulate", "sweep"])
def test_cli_folder_or_missing_file_is_a_one_line_error(tmp_path, capsys, command: str) -> None:
    """Bug: ``sdfiber simulate DIR`` (and ``sweep DIR``) raised a raw IsADirectoryError
    traceback; a folder, a missing file and an unreadable (non-UTF-8) one are now one
    ``sdfiber: error:`` line naming the path, exit 2."""
    from sdfiber_cli import main

    what = "config" if command == "simulate" else "sweep"
    assert main([command, str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{tmp_path}: is a folder, not a {what} file" in err
    assert main([command, str(tmp_path / "nope.toml")]) == 2
    assert f"nope.toml: no such {what} file" in capsys.readouterr().err
    binary = tmp_path / "bin.toml"
    binary.write_bytes(b"\xff\xfe\x00seed = 1\n")
    assert main([command, str(binary)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "bin.toml" in err


def _small_run(tmp_path) -> tuple:
    """A 50-step AB2 run of two spheres (checkpoints every 10), stopped after 25 steps:
    checkpoint.npz at step 25, checkpoint.prev.npz at step 20."""
    from sd.runs.config import config_from_dict
    from sd.runs.run import run_simulation

    d = {"spheres": [{"center": [-3.0, 0.6]}, {"center": [3.0, -0.6]}],
         "time": {"t_end": 0.5, "dt": 0.01, "method": "ab2", "save_every": 3},
         "output": {"formats": ["npz"], "checkpoint_every": 10}}
    cfg = config_from_dict(d)
    assert run_simulation(cfg, tmp_path / "b", progress=False, max_steps=25).status == "stopped"
    return cfg, tmp_path / "b"


@pytest.mark.parametrize("damage", ["truncated", "empty", "bad-shapes", "no-state", "missing"])
def test_resume_falls_back_to_the_previous_checkpoint(tmp_path, damage: str) -> None:
    """Bug: a truncated or empty checkpoint made ``--resume`` die of a raw
    BadZipFile/EOFError, and with one checkpoint kept the whole run was lost.  Now the
    previous generation is used (a CheckpointWarning naming both files), the bad file is
    kept aside as checkpoint.npz.corrupt, run.json says which file was resumed, and the
    finished run is bit-identical to an uninterrupted one.  A file that loads but whose
    arrays disagree, or that holds no run state, is unusable too; a missing newest file (a
    crash between the two renames) resumes from the previous one as well."""
    from sd.dynamics.integrate import CheckpointWarning, Trajectory
    from sd.runs.run import run_simulation

    cfg, folder = _small_run(tmp_path)
    ck = folder / "checkpoint.npz"
    assert Trajectory.load_npz(str(folder / "checkpoint.prev.npz")).state.step == 20
    if damage == "truncated":
        ck.write_bytes(ck.read_bytes()[: ck.stat().st_size // 2])
    elif damage == "empty":
        ck.write_bytes(b"")
    elif damage == "missing":  # a crash between save_checkpoint's two renames
        ck.unlink()
    else:
        t = Trajectory.load_npz(str(ck))
        if damage == "bad-shapes":
            t.body_angle = t.body_angle[:-1]
        else:
            t.state = None
        t.save_npz(str(ck))
    with pytest.warns(CheckpointWarning, match=r"checkpoint\.npz is unusable.*"
                                               r"checkpoint\.prev\.npz \(step 20") as rec:
        res = run_simulation(cfg, folder, progress=False, resume=True)
    kept = damage != "missing"
    assert len(rec) == 1 and ("kept as" in str(rec[0].message)) == kept
    assert res.status == "complete"
    assert (folder / "checkpoint.npz.corrupt").is_file() == kept
    side = json.loads((folder / "run.json").read_text())
    assert side["resumed_from_file"] == "checkpoint.prev.npz" and side["resumed_from_step"] == 20
    straight = run_simulation(cfg, tmp_path / "a", progress=False)
    for f in ("t", "body_center", "body_angle", "body_omega"):
        assert np.array_equal(getattr(straight.trajectory, f), getattr(res.trajectory, f)), f


def test_no_usable_checkpoint_is_a_clear_error(tmp_path, capsys) -> None:
    """Bug: a corrupt checkpoint was a raw traceback.  Both generations unusable: exit 2,
    one error naming both files and how to start over; one unusable: the CLI prints a
    ``sdfiber: warning:`` line and finishes the run.  ``Trajectory.load_npz`` of a
    truncated file is a ValueError (CheckpointError) naming it."""
    from sd.dynamics.integrate import CheckpointError, Trajectory
    from sdfiber_cli import main

    p = tmp_path / "c.toml"
    p.write_text('[[spheres]]\ncenter = [-3.0, 0.6]\n[[spheres]]\ncenter = [3.0, -0.6]\n'
                 '[time]\nt_end = 0.5\ndt = 0.01\n[output]\nformats = ["npz"]\n'
                 'checkpoint_every = 10\n')
    out = tmp_path / "out"
    args = ["simulate", str(p), "--out", str(out), "--no-progress"]
    assert main(args + ["--max-steps", "25"]) == 1
    ck, prev = out / "checkpoint.npz", out / "checkpoint.prev.npz"
    ck.write_bytes(ck.read_bytes()[:200])
    with pytest.raises(CheckpointError, match=r"checkpoint\.npz: not a complete sd trajectory"):
        Trajectory.load_npz(str(ck))
    saved = prev.read_bytes()
    prev.write_bytes(b"")
    capsys.readouterr()
    assert main(args + ["--resume"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("sdfiber: error: no usable checkpoint:") and err.count("\n") == 1
    assert "checkpoint.npz: " in err and "checkpoint.prev.npz: " in err and "--force" in err
    prev.write_bytes(saved)
    assert main(args + ["--resume"]) == 0
    err = capsys.readouterr().err
    assert err.startswith("sdfiber: warning: checkpoint ") and "checkpoint.prev.npz" in err


def test_sweep_resumes_from_the_previous_checkpoint(tmp_path) -> None:
    """Bug: a sweep run whose checkpoint was truncated failed (BadZipFile) and lost its
    progress; it now resumes from the previous one, and the result says so."""
    from sd.runs.sweep import run_sweep, sweep_from_dict

    base = {"spheres": [{"center": [-3.0, 0.6]}, {"center": [3.0, -0.6]}],
            "time": {"t_end": 0.3, "dt": 0.01, "method": "euler"},
            "output": {"formats": ["npz"], "checkpoint_every": 5}}
    sweep = sweep_from_dict({"base": base, "folder": str(tmp_path / "sw")})
    from sd.runs.run import run_simulation

    run = sweep.runs[0]
    assert run_simulation(run.config(), progress=False, max_steps=12).status == "stopped"
    (run.folder / "checkpoint.npz").write_bytes(b"PK\x03\x04")
    (res,) = run_sweep(sweep, scheduler="sync", echo=None)
    assert res["status"] == "complete", res["message"]
    (warning,) = res["warnings"]
    assert "checkpoint.prev.npz" in warning and "checkpoint.npz.corrupt" in warning


def test_unreachable_scheduler_is_a_clear_error_within_the_timeout(tmp_path, capsys) -> None:
    """Bug: ``sdfiber sweep --scheduler tcp://127.0.0.1:1`` waited 30 s and died of a raw
    OSError.  Now: exit 2 within the connect timeout (--connect-timeout, default 5 s), one
    error naming the address and the timeout; a malformed address is named too.  Only
    loopback: port 1 and a port nothing listens on (bound, read, closed)."""
    import socket
    import time

    import sd.runs.run
    import sdfiber_cli
    from sdfiber_cli import main

    assert sdfiber_cli.SCHEDULER_TIMEOUT == sd.runs.run.SCHEDULER_TIMEOUT == 5.0
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    (tmp_path / "base.toml").write_text(
        '[[spheres]]\ncenter = [-3.0, 0.6]\n[time]\nt_end = 0.1\ndt = 0.05\n')
    sw = tmp_path / "sw.toml"
    sw.write_text(f'base = "base.toml"\nfolder = "{tmp_path / "runs"}"\n')
    # the issue's own command, default timeout: exit 2 within the stated 5 s (+ slack)
    t0 = time.perf_counter()
    assert main(["sweep", str(sw), "--scheduler", "tcp://127.0.0.1:1"]) == 2
    assert time.perf_counter() - t0 <= 10.0
    err = capsys.readouterr().err
    assert err.startswith("sdfiber: error: --scheduler tcp://127.0.0.1:1: no Dask scheduler "
                          "answered there within 5 s") and err.count("\n") == 1
    addr = f"tcp://127.0.0.1:{port}"
    t0 = time.perf_counter()
    assert main(["sweep", str(sw), "--scheduler", addr, "--connect-timeout", "1"]) == 2
    assert time.perf_counter() - t0 < 6.0
    err = capsys.readouterr().err
    assert err.startswith(f"sdfiber: error: --scheduler {addr}: no Dask scheduler answered "
                          "there within 1 s")
    assert main(["sweep", str(sw), "--scheduler", "nowhere"]) == 2
    assert "--scheduler nowhere: not a Dask scheduler address" in capsys.readouterr().err
    assert main(["sweep", str(sw), "--scheduler", addr, "--connect-timeout", "0"]) == 2
    assert "--connect-timeout must be > 0" in capsys.readouterr().err
    assert not (tmp_path / "runs" / "base").exists()  # no run started


def test_defaulted_flow_is_said_first_and_recorded(tmp_path, capsys) -> None:
    """Bug: a TOML file with neither [walls] nor [flow] ran in unbounded simple shear
    (System's default, rate 1) without a word.  The run's first printed line says so, and
    run.json records the boundary; a [box] without [flow] (at rest) is said likewise, and
    an explicit cell prints nothing extra."""
    from sd.runs.config import config_from_dict
    from sdfiber_cli import main

    p = tmp_path / "c.toml"
    p.write_text('[[spheres]]\ncenter = [-3.0, 0.6]\n[time]\nt_end = 0.1\ndt = 0.05\n'
                 '[output]\nformats = ["npz"]\n')
    assert main(["simulate", str(p), "--out", str(tmp_path / "out"), "--no-progress"]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert first == (f"{p}: no [walls] and no [flow]: unbounded simple shear, rate 1 "
                     "(CONVENTIONS.md)")
    side = json.loads((tmp_path / "out" / "run.json").read_text())
    assert side["boundary"].startswith("unbounded simple shear, rate 1 (default: no [walls]")
    assert sd.System(spheres=[sd.Sphere((0.0, 0.0))]).flow.rate == 1.0  # what it says
    t = {"t_end": 0.1, "dt": 0.05}
    box = config_from_dict({"box": {"lx": 20.0, "ly": 20.0, "lz": 20.0},
                            "spheres": [{"center": [5.0, 5.0]}], "time": t})
    assert box.boundary_note.startswith("[box] without [flow]: a periodic box at rest")
    assert box.build_system().flow.rate == 0.0
    walls = config_from_dict({"walls": {"gap": 10.0, "length": 16.0}, "time": t})
    assert walls.boundary_note is None and walls.boundary.startswith("two walls")
    flow = config_from_dict({"flow": {"rate": 2.0}, "spheres": [{"center": [0.0, 0.0]}],
                             "time": t})
    assert flow.boundary_note is None and "rate 2" in flow.boundary
