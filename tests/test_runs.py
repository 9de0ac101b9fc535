"""Long runs (sd.runs.run, sd.dynamics.integrate restart): bit-identical resume, outputs, sweeps."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import sd
from sd.dynamics.integrate import Trajectory
from sd.runs.config import config_from_dict
from sd.runs.run import run_simulation
from sd.runs.sweep import load_sweep, run_sweep, sweep_from_dict
from sdfiber_cli import main

FIELDS = ("t", "body_center", "body_angle", "body_omega")
WALL_FIELDS = ("wall_force", "wall_torque", "viscosity", "viscosity_stresslet")


def _pair_unbounded(method: str, n_steps: int, dt: float = 0.01, **time: object) -> dict:
    """Two lubricated spheres passing each other in unbounded shear (tiny, ~1 ms a solve)."""
    return {"spheres": [{"center": [-3.0, 0.6]}, {"center": [3.0, -0.6]}],
            "time": {"t_end": n_steps * dt, "dt": dt, "method": method, **time},
            "output": {"formats": ["npz"], "checkpoint_every": 100}}


def _pair_walls(n_steps: float, dt: float = 0.1) -> dict:
    """Two spheres in a small wall cell (rows and Couette flow move with t)."""
    return {"walls": {"gap": 10.0, "length": 16.0},
            "spheres": [{"center": [4.0, 3.0]}, {"center": [9.0, 6.0]}],
            "repulsion": {"F0": 0.01, "tau": 100.0, "walls": True},
            "time": {"t_end": n_steps * dt, "dt": dt, "method": "rk4", "save_every": 3},
            "output": {"formats": ["npz"], "checkpoint_every": 15}}


def _same(a: Path, b: Path, walls: bool = False) -> None:
    ta, tb = Trajectory.load_npz(str(a)), Trajectory.load_npz(str(b))
    for f in FIELDS + (WALL_FIELDS if walls else ()):
        assert np.array_equal(getattr(ta, f), getattr(tb, f)), f
    assert np.array_equal(ta.state.centers, tb.state.centers)


def test_resume_ab2_is_bit_identical(tmp_path: Path) -> None:
    """2000 AB2 steps straight vs 1000 steps, stop, resume to 2000: every saved number
    identical (np.array_equal, no tolerance) — the restart carries AB2's previous
    right-hand side, the exact time float and the global step count."""
    cfg = config_from_dict(_pair_unbounded("ab2", 2000, save_every=7))
    straight = run_simulation(cfg, tmp_path / "a", progress=False)
    assert straight.status == "complete"
    part = run_simulation(cfg, tmp_path / "b", progress=False, max_steps=1000)
    assert part.status == "stopped" and part.steps_done == 1000
    assert not (tmp_path / "b" / "complete.json").exists()
    with pytest.raises(ValueError, match="--resume"):
        run_simulation(cfg, tmp_path / "b", progress=False)  # refuses to clobber it
    rest = run_simulation(cfg, tmp_path / "b", progress=False, resume=True)
    assert rest.status == "complete" and rest.steps_done == 2000
    _same(tmp_path / "a" / "trajectory.npz", tmp_path / "b" / "trajectory.npz")


class _Kill(RuntimeError):
    """Stands in for a hard kill: propagates out of sd.simulate with no final checkpoint."""


@pytest.mark.parametrize("how", ["kill", "ctrl-c"])
def test_resume_after_kill_or_ctrl_c_with_walls(tmp_path: Path, how: str) -> None:
    """A wall cell (t-dependent wall rows) with RK4, save_every 3 and a short last step
    (t_end = 40.33 dt): stopped at step 25 by a kill (only the step-15 checkpoint is
    left) or by Ctrl-C (checkpoint at step 25), then resumed — identical to the
    uninterrupted run bit for bit, wall forces and viscosities included."""
    cfg = config_from_dict(_pair_walls(40 + 1 / 3))
    run_simulation(cfg, tmp_path / "a", progress=False)

    def stop(step: int, t: float) -> None:
        if step == 25:
            raise _Kill("killed") if how == "kill" else KeyboardInterrupt

    if how == "kill":
        with pytest.raises(_Kill):
            run_simulation(cfg, tmp_path / "b", progress=False, callback=stop)
        assert Trajectory.load_npz(str(tmp_path / "b" / "checkpoint.npz")).state.step == 15
    else:
        res = run_simulation(cfg, tmp_path / "b", progress=False, callback=stop)
        assert res.status == "interrupted" and res.steps_done == 25
    rest = run_simulation(cfg, tmp_path / "b", progress=False, resume=True)
    assert rest.status == "complete" and rest.steps_done == 41
    _same(tmp_path / "a" / "trajectory.npz", tmp_path / "b" / "trajectory.npz", walls=True)


def test_simulate_from_a_state_and_time() -> None:
    """sd.simulate(t_start=, initial=) continues a wall-cell run from a given state: 0 -> 1
    then 1 -> 2 equals 0 -> 2 (Euler, binary-exact times; rtol 1e-12 allows for the
    different summation of t only)."""
    s = sd.System(spheres=[sd.Sphere(center=(4.0, 3.0)), sd.Sphere(center=(9.0, 6.0))],
                  walls=sd.Walls(gap=10.0, length=16.0))
    full = sd.simulate(s, 2.0, 0.25, method="euler")
    half = sd.simulate(s, 1.0, 0.25, method="euler")
    rest = sd.simulate(s, 2.0, 0.25, method="euler", t_start=1.0,
                       initial=(half.body_center[-1], half.body_angle[-1]))
    assert rest.t[0] == 1.0 and rest.t[-1] == 2.0
    np.testing.assert_allclose(rest.body_center, full.body_center[4:], rtol=1e-12)


def test_resume_checks_the_run_parameters() -> None:
    """Resuming with another dt or method is refused (the step sequence would differ)."""
    s = sd.System(spheres=[sd.Sphere(center=(0.0, 0.0)), sd.Sphere(center=(3.0, 0.5))])
    part = sd.simulate(s, 1.0, 0.1, method="ab2", max_steps=3)
    assert part.state.step == 3 and not part.meta["complete"]
    with pytest.raises(ValueError, match="dt must be the resumed run's"):
        sd.simulate(s, 1.0, 0.05, method="ab2", resume=part)
    with pytest.raises(ValueError, match="method must be the resumed run's"):
        sd.simulate(s, 1.0, 0.1, method="rk4", resume=part)


def test_resume_refuses_a_changed_config(tmp_path: Path) -> None:
    """A checkpoint belongs to its config (hash of everything but [output])."""
    d = _pair_unbounded("euler", 20)
    run_simulation(config_from_dict(d), tmp_path, progress=False, max_steps=5)
    d["time"]["dt"] = 0.02
    d["time"]["t_end"] = 0.2
    with pytest.raises(ValueError, match="different config"):
        run_simulation(config_from_dict(d), tmp_path, progress=False, resume=True)


def test_outputs_record_config_seed_version(tmp_path: Path) -> None:
    """npz (meta_json, wall observables), run.json, the VTU series (.pvd) and the XDMF
    all exist, hold the sphere centres with body/theta/omega and name the config, seed
    and sdfiber version."""
    import meshio

    d = _pair_walls(4)
    d["fibers"] = [{"n_spheres": 2, "center": [12.0, 4.0], "angle": 0.3}]
    d["seed"] = 9
    d["output"] = {"formats": ["npz", "vtu", "xdmf", "csv"], "wall_spheres": True}
    res = run_simulation(config_from_dict(d), tmp_path, progress=False)
    assert res.status == "complete"
    traj = Trajectory.load_npz(str(tmp_path / "trajectory.npz"))
    assert traj.meta["seed"] == 9 and traj.meta["sdfiber_version"] == sd.__version__
    assert traj.meta["config"]["walls"]["gap"] == 10.0
    assert traj.wall_force.shape == (traj.t.size, 2, 2)
    side = json.loads((tmp_path / "run.json").read_text())
    assert side["status"] == "complete" and side["seed"] == 9
    assert side["config_raw"]["seed"] == 9 and side["sdfiber_version"] == sd.__version__
    n_mobile, n_wall = 4, 16
    # VTU series: one file per saved time, listed with its time in the .pvd
    pvd = ET.parse(tmp_path / "spheres.pvd").getroot()
    sets = pvd.findall("./Collection/DataSet")
    assert [float(e.get("timestep")) for e in sets] == list(traj.t)
    m = meshio.read(tmp_path / sets[-1].get("file"))
    assert m.points.shape == (n_mobile + n_wall, 3)
    np.testing.assert_array_equal(m.point_data["body"][:n_mobile], [0, 0, 1, 2])
    assert set(m.point_data["body"][n_mobile:]) == {-1, -2}
    x_last = res.trajectory.body_center[-1]
    np.testing.assert_array_equal(m.points[2, :2], x_last[1])  # sphere body 1, exact copy
    assert "sdfiber_version" in (tmp_path / "spheres.pvd").read_text()
    # XDMF: a temporal collection whose last grid has the same points; meshio reads it
    root = ET.parse(tmp_path / "spheres.xdmf").getroot()
    info = json.loads(root.find("./Domain/Information").get("Value"))
    assert info["seed"] == 9
    grids = root.findall("./Domain/Grid/Grid")
    assert len(grids) == traj.t.size
    xyz = np.array(grids[-1].find("./Geometry/DataItem").text.split(), float).reshape(-1, 3)
    np.testing.assert_array_equal(xyz, m.points)
    reader = meshio.xdmf.TimeSeriesReader(str(tmp_path / "spheres.xdmf"))
    reader.read_points_cells()
    t_last, pdata, _ = reader.read_data(reader.num_steps - 1)
    assert t_last == traj.t[-1] and set(pdata) == {"body", "theta", "omega", "radius"}
    assert (tmp_path / "trajectory_walls.csv").is_file()


def test_cli_simulate_and_resume(tmp_path: Path, capsys) -> None:
    """`sdfiber simulate`: --max-steps stops (exit 1, resumable), --resume finishes (0),
    a second --resume finds it complete (0) and recomputes nothing."""
    p = tmp_path / "c.toml"
    p.write_text('[[spheres]]\ncenter = [-3.0, 0.6]\n[[spheres]]\ncenter = [3.0, -0.6]\n'
                 '[time]\nt_end = 0.2\ndt = 0.02\n[output]\nformats = ["npz"]\n')
    out = str(tmp_path / "out")
    assert main(["simulate", str(p), "--out", out, "--no-progress", "--max-steps", "4"]) == 1
    assert main(["simulate", str(p), "--out", out, "--no-progress", "--resume"]) == 0
    marker = (tmp_path / "out" / "complete.json").read_text()
    assert main(["simulate", str(p), "--out", out, "--no-progress", "--resume"]) == 0
    assert (tmp_path / "out" / "complete.json").read_text() == marker
    assert "already-complete" in capsys.readouterr().out
    assert main(["simulate", str(p), "--out", out, "--no-progress"]) == 2  # would clobber


def _sweep_doc(tmp_path: Path) -> dict:
    base = _pair_unbounded("euler", 10)
    return {"base": base, "folder": str(tmp_path / "sweep"),
            "grid": {"time.dt": [0.01, 0.02], "spheres": [
                [{"center": [-3.0, 0.6]}, {"center": [3.0, -0.6]}],
                [{"center": [-3.0, 1.0]}, {"center": [3.0, -1.0]}]]}}


def test_sweep_restart_redoes_nothing(tmp_path: Path) -> None:
    """A 4-run sweep; then one run folder deleted (never ran) and one replaced by a
    half-done run (checkpoint, no marker), as a kill leaves them.  The restart runs only
    those two — the others' markers (unique run ids) are untouched — and the half-done one
    resumes (the sweep's Dask path, in-process cluster, for the restart)."""
    import shutil

    sweep = sweep_from_dict(_sweep_doc(tmp_path))
    assert len(sweep.runs) == 4
    first = run_sweep(sweep, scheduler="sync", echo=None)
    assert [r["status"] for r in first] == ["complete"] * 4
    marker = {r.name: (r.folder / "complete.json").read_text() for r in sweep.runs}
    gone, half = sweep.runs[1], sweep.runs[2]
    shutil.rmtree(gone.folder)
    shutil.rmtree(half.folder)
    assert run_simulation(half.config(), progress=False, max_steps=3).status == "stopped"
    again = run_sweep(sweep, scheduler="threads", echo=None)
    status = {r["name"]: r["status"] for r in again}
    assert status == {sweep.runs[0].name: "skipped", gone.name: "complete",
                      half.name: "complete", sweep.runs[3].name: "skipped"}
    for r in (sweep.runs[0], sweep.runs[3]):
        assert (r.folder / "complete.json").read_text() == marker[r.name]
    side = json.loads((half.folder / "run.json").read_text())
    assert side["resumed_from_step"] == 3 and side["steps_done"] == side["n_steps"] == 5
    third = run_sweep(sweep, scheduler="sync", echo=None)
    assert all(r["status"] == "skipped" for r in third)


def test_sweep_file_and_cli(tmp_path: Path, capsys) -> None:
    """A sweep file with a base config path, [overrides] and [[runs]]; --dry-run lists the
    runs; bad sweep files exit 2 naming the problem."""
    (tmp_path / "base.toml").write_text(
        '[[spheres]]\ncenter = [-3.0, 0.6]\n[[spheres]]\ncenter = [3.0, -0.6]\n'
        '[time]\nt_end = 0.1\ndt = 0.02\n')
    sw = tmp_path / "sw.toml"
    sw.write_text(f'base = "base.toml"\nfolder = "{tmp_path / "runs"}"\n'
                  '[overrides]\n"time.method" = "euler"\n'
                  '[[runs]]\nname = "slow"\n"time.dt" = 0.01\n[[runs]]\n"time.dt" = 0.05\n')
    s = load_sweep(sw)
    assert [r.name for r in s.runs] == ["slow", "run-001"]
    assert s.runs[0].config().time.method == "euler"
    assert main(["sweep", str(sw), "--dry-run"]) == 0
    assert main(["sweep", str(sw), "--scheduler", "sync"]) == 0
    assert all((r.folder / "complete.json").is_file() for r in s.runs)
    capsys.readouterr()
    bad = tmp_path / "bad.toml"
    bad.write_text('base = "base.toml"\n[grid]\n"time.dt" = 0.1\n')
    assert main(["sweep", str(bad)]) == 2
    assert "grid.time.dt must be a non-empty list" in capsys.readouterr().err
    bad.write_text('base = "base.toml"\n[grid]\n"time.dtt" = [0.1]\n')
    assert main(["sweep", str(bad)]) == 2
    assert "time.dtt: unknown key" in capsys.readouterr().err
