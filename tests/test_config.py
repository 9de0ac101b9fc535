"""TOML run configs (sd.runs.config): schema validation with named keys, examples, CLI errors."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import sd
from sd.runs.config import apply_overrides, config_from_dict, load_config, tomllib
from sd.runs.run import run_simulation
from sdfiber_cli import main

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
RUN_EXAMPLES = ["single_fiber_wall.toml", "dilute_fibers.toml", "sphere_suspension.toml"]


def _minimal() -> dict:
    return {"walls": {"gap": 10.0, "length": 16.0},
            "spheres": [{"center": [4.0, 3.0]}, {"center": [13.0, 8.0]}],
            "time": {"t_end": 1.0, "dt": 0.5}}


@pytest.mark.parametrize("name", RUN_EXAMPLES)
def test_examples_load_and_run_a_few_steps(name: str, tmp_path: Path) -> None:
    """Every example config is valid and runs: loaded as shipped, then run for two steps
    (t_end = 2 dt) to the end, writing its outputs and the completion marker."""
    cfg = load_config(EXAMPLES / name)
    dt = cfg.time.dt
    short = config_from_dict(apply_overrides(cfg.raw, {"time.t_end": 2 * dt}),
                             source=cfg.source)
    res = run_simulation(short, tmp_path / "out", progress=False)
    assert res.status == "complete", res.message
    assert res.steps_done == 2
    assert (tmp_path / "out" / "complete.json").is_file()
    traj = sd.Trajectory.load_npz(str(tmp_path / "out" / "trajectory.npz"))
    assert traj.t[-1] == 2 * dt
    assert np.all(np.isfinite(traj.body_center))


def test_sweep_example_is_valid() -> None:
    """The example sweep expands to its 2 x 2 x 2 grid and every run config validates."""
    from sd.runs.sweep import load_sweep

    sw = load_sweep(EXAMPLES / "sweep_phi.toml")
    assert len(sw.runs) == 8
    assert all(r.config().time.t_end == 100.0 for r in sw.runs)


def test_explicit_bodies_build_the_described_system() -> None:
    """Explicit fibers/spheres, walls, repulsion and solver settings reach sd.System."""
    d = _minimal()
    d["fibers"] = [{"n_spheres": 3, "center": [8.0, 5.0], "angle": 0.5}]
    d["repulsion"] = {"F0": 0.02, "tau": 80.0, "walls": True}
    d["solver"] = {"lubrication": False, "min_gap": 0.01}
    cfg = config_from_dict(d)
    s = cfg.build_system()
    assert s.walls == sd.Walls(gap=10.0, length=16.0)
    assert s.fibers[0] == sd.Fiber(n_spheres=3, center=(8.0, 5.0), angle=0.5)
    assert len(s.spheres) == 2 and s.min_gap == 0.01
    assert s.repulsion == sd.Repulsion(F0=0.02, tau=80.0, walls=True)
    assert cfg.solver.lubrication is False


def test_suspension_table_uses_the_seed() -> None:
    """[suspension] builds sd.random_suspension with the top-level seed (same seed, same
    system; the fraction within half a fiber of the request)."""
    d = {"seed": 4, "walls": {"gap": 20.0, "length": 40.0},
         "suspension": {"areal_fraction": 0.1, "aspect_ratio": 4},
         "time": {"t_end": 1.0, "dt": 0.5}}
    a, b = config_from_dict(d).build_system(), config_from_dict(d).build_system()
    assert np.array_equal(a.body_centers(), b.body_centers())
    assert abs(sd.bodies.suspension.areal_fraction(a) - 0.1) <= 2 * math.pi / 800


@pytest.mark.parametrize(
    "edit, match",
    [
        (lambda d: d["walls"].update(gapp=3), r"walls\.gapp: unknown key.*gap, speed"),
        (lambda d: d.update(colour="red"), r"colour: unknown key"),
        (lambda d: d["walls"].update(gap="40"), r"walls\.gap must be a number"),
        (lambda d: d["walls"].update(gap=2.0), r"walls\.gap must be >= 4"),
        (lambda d: d["walls"].update(length=15.0), r"walls: Walls\.length must be a multiple"),
        (lambda d: d["time"].update(dt=2.0), r"time\.dt must be <= time\.t_end"),
        (lambda d: d["time"].update(dt=-0.1), r"time\.dt must be > 0"),
        (lambda d: d["time"].update(method="rk45"), r"time\.method must be one of \['rk4'"),
        (lambda d: d["time"].update(save_every=1.5), r"time\.save_every must be an integer"),
        (lambda d: d.pop("time"), r"\[time\] table is required"),
        (lambda d: d.update(repulsion={"F0": -0.01}), r"repulsion\.F0 must be > 0"),
        (lambda d: d.update(repulsion={"tau": 0}), r"repulsion\.tau must be > 0"),
        (lambda d: d.update(repulsion={"walls": "yes"}), r"repulsion\.walls must be true or"),
        (lambda d: d.update(output={"formats": ["png"]}), r"output\.formats\[0\] must be one of"),
        (lambda d: d.update(solver={"lubrication": 1}), r"solver\.lubrication must be true"),
        (lambda d: d["spheres"][1].update(center=[1.0]), r"spheres\[1\]\.center must be a list"),
        (lambda d: d.update(fibers=[{"center": [1.0, 2.0]}]),
         r"fibers\[0\]\.n_spheres is required"),
        (lambda d: d.update(box={"lx": 30, "ly": 30, "lz": 12}), r"exclude each other"),
        (lambda d: d.update(walls={"model": "smooth"}), r"walls\.model must be one of"),
        (lambda d: d.update(plane_wall={"shear_rate": -1.0}),
         r"plane_wall\.shear_rate must be >= 0"),
        (lambda d: d.update(suspension={"areal_fraction": 0.1}), r"excludes explicit"),
        (lambda d: d.update(seed=-3), r"seed must be >= 0"),
    ],
)
def test_invalid_configs_name_the_key(edit, match: str) -> None:
    """Unknown keys, wrong types and impossible values are ValueErrors naming the key
    with its table path and what is allowed, at load time (before any run)."""
    d = _minimal()
    edit(d)
    with pytest.raises(ValueError, match=match):
        config_from_dict(d)


def test_overlap_is_reported_by_build_system() -> None:
    """Overlapping explicit bodies are an sd.OverlapError (a ValueError) naming them."""
    d = _minimal()
    d["spheres"][1]["center"] = [5.0, 3.5]
    with pytest.raises(sd.OverlapError, match="overlap"):
        config_from_dict(d).build_system()


def test_load_config_file_errors(tmp_path: Path) -> None:
    """A missing file and invalid TOML are ValueErrors naming the file."""
    with pytest.raises(ValueError, match="no such config file"):
        load_config(tmp_path / "nope.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[walls\ngap = 1\n")
    with pytest.raises(ValueError, match="bad.toml: not valid TOML"):
        load_config(bad)


def test_overrides_set_dotted_keys() -> None:
    """apply_overrides sets nested keys (creating tables) without touching the input."""
    d = _minimal()
    out = apply_overrides(d, {"time.dt": 0.25, "repulsion.F0": 0.5, "seed": 2})
    assert out["time"]["dt"] == 0.25 and out["repulsion"] == {"F0": 0.5} and out["seed"] == 2
    assert d["time"]["dt"] == 0.5 and "repulsion" not in d


def _write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "c.toml"
    p.write_text(text)
    tomllib.loads(text)  # the test's own TOML is valid
    return p


BASE = """
[walls]
gap = 10.0
length = 16.0
[time]
t_end = 1.0
dt = 0.5
"""


@pytest.mark.parametrize(
    "body, match",
    [
        ("[[spheres]]\ncenter = [4.0, 3.0]\n[[spheres]]\ncenter = [5.0, 3.5]\n", "overlap"),
        ("[suspension]\nareal_fraction = 0.7\naspect_ratio = 1\nmax_attempts = 500\n",
         "out of reach"),
        ("[[spheres]]\ncenter = [4.0, 3.0]\n[solver]\nlubrikation = true\n", "unknown key"),
        ("[[spheres]]\ncenter = [4.0, 3.0]\n[repulsion]\nF0 = -1.0\n", r"repulsion\.F0"),
        ("[[spheres]]\ncenter = [4.0, 3.0]\n[repulsion]\ntau = -5.0\n", r"repulsion\.tau"),
    ],
)
def test_cli_bad_config_exit_2(tmp_path: Path, capsys, body: str, match: str) -> None:
    """`sdfiber simulate` on a bad config (overlap, phi out of reach, unknown key,
    negative F0 or tau) exits with status 2 and a clear message, writing no results."""
    p = _write(tmp_path, BASE + body)
    code = main(["simulate", str(p), "--out", str(tmp_path / "out"), "--no-progress"])
    err = capsys.readouterr().err
    assert code == 2
    assert "sdfiber: error:" in err
    import re

    assert re.search(match, err), err
    assert not (tmp_path / "out" / "complete.json").exists()


def test_plane_and_sheared_box_tables() -> None:
    """[walls] model = "plane", [plane_wall] and [box] + [flow] (Lees–Edwards) build the
    systems they name; [plane_wall] with [walls] is refused."""
    base = {"time": {"t_end": 1.0, "dt": 0.5}, "spheres": [{"center": [2.0, 5.0]}]}
    s = config_from_dict({**base, "walls": {"gap": 20.0, "model": "plane"}}).build_system()
    assert s.walls == sd.Walls(gap=20.0, model="plane")
    s = config_from_dict({**base, "plane_wall": {"shear_rate": 2.0}}).build_system()
    assert s.walls == sd.PlaneWall(2.0)
    s = config_from_dict({**base, "box": {"lx": 20, "ly": 20, "lz": 20},
                          "flow": {"rate": 1.0}}).build_system()
    assert s.lees_edwards and s.flow.rate == 1.0
    with pytest.raises(ValueError, match="exclude each other"):
        config_from_dict({**base, "walls": {}, "plane_wall": {}})
