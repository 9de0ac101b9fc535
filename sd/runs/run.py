r"""Long runs and sweeps: checkpoints, resume, outputs with provenance, Dask sweeps.

One run (:func:`run_simulation`, ``sdfiber simulate CONFIG.toml``) writes into its folder:

* ``checkpoint.npz`` — the trajectory so far with its :class:`sd.dynamics.integrate.RunState`,
  every ``output.checkpoint_every`` steps, atomically (temporary file, fsync, rename),
  the one before kept as ``checkpoint.prev.npz``; ``--resume`` continues from the newest
  that loads completely and consistently (:func:`sd.dynamics.integrate.load_checkpoint`; falling
  back to the previous one is a warning, and the unusable file is kept as
  ``checkpoint.npz.corrupt``; neither usable is a ``ValueError`` naming both),
  bit-identically to an uninterrupted run;
* ``trajectory.npz`` (:meth:`sd.Trajectory.save_npz`: wall observables when there are
  walls, ``meta_json`` with the config, seed and sdfiber version), and as
  ``output.formats`` asks: ``spheres.pvd`` + ``vtu/spheres_NNNNNN.vtu`` (a VTU time
  series, meshio; ParaView opens the ``.pvd``), ``spheres.xdmf`` (XDMF 3 temporal
  collection, data inline), ``trajectory.csv`` (+ ``trajectory_walls.csv``).  Point
  data: ``body`` (body index; wall spheres −1 lower, −2 upper when
  ``output.wall_spheres``), ``theta``, ``omega``, ``radius``;
* ``run.json`` — the provenance sidecar: sdfiber version, seed, the normalised and the
  raw config, its hash, ``boundary`` (what bounds and drives the flow, defaults named:
  :attr:`sd.runs.config.RunConfig.boundary`), status, progress, timings;
* ``complete.json`` — the completion marker, written last and atomically, naming the
  config hash.  A folder with it holds a finished run that is never recomputed.

A sweep of such runs on Dask is :mod:`sd.runs.sweep`.
"""

from __future__ import annotations

import hashlib
import json
import os
import platform
import sys
import time
import uuid
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from sd.dynamics.integrate import (
    CheckpointWarning,
    SimulationError,
    Trajectory,
    load_checkpoint,
    previous_checkpoint,
    simulate,
    step_sizes,
)
from sd.runs.config import RunConfig

__all__ = [
    "RunResult",
    "run_simulation",
    "config_hash",
    "is_complete",
    "CHECKPOINT",
    "CHECKPOINT_PREV",
    "SCHEDULER_TIMEOUT",
    "MARKER",
    "SIDECAR",
    "WORKER_ENV",
]

CHECKPOINT = "checkpoint.npz"
#: The checkpoint generation before :data:`CHECKPOINT` (see Trajectory.save_checkpoint).
CHECKPOINT_PREV = previous_checkpoint(CHECKPOINT)
#: An unusable checkpoint that a resume fell back from is kept under this name.
CHECKPOINT_BAD = CHECKPOINT + ".corrupt"
#: Seconds :func:`run_sweep` waits to connect to a given Dask scheduler address.
SCHEDULER_TIMEOUT = 5.0
MARKER = "complete.json"
SIDECAR = "run.json"
#: Environment of sweep worker processes: one thread each (numba, OpenMP, BLAS).
WORKER_ENV = {"NUMBA_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
              "MKL_NUM_THREADS": "1"}
_OUTPUTS = ("trajectory.npz", "trajectory.csv", "trajectory_walls.csv", "spheres.pvd",
            "spheres.xdmf", SIDECAR, CHECKPOINT, CHECKPOINT_PREV, CHECKPOINT_BAD, MARKER)


def _version() -> str:
    import sd

    return str(sd.__version__)


def _numba_threads() -> int | None:
    try:
        import numba

        return int(numba.get_num_threads())
    except Exception:  # pragma: no cover
        return None


def _now() -> str:
    return time.strftime("%Y-%m-%dT%H:%M:%S%z")


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` atomically (temporary file in the same folder + rename)."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(tmp, "w") as fh:
        fh.write(text)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


def config_hash(config: RunConfig) -> str:
    """SHA-256 of the config's physics and time stepping (``[output]`` excluded): two
    configs with the same hash describe the same run."""
    d = config.to_dict()
    d.pop("output", None)
    # the rigidity option came later: left at its default it is not hashed, so the hashes
    # (and resumable checkpoints) of earlier configs stay what they were
    if d.get("rigidity") is None:
        d.pop("rigidity", None)
    if d.get("time", {}).get("rigidity") == "exact":
        d["time"].pop("rigidity")
    return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()


def is_complete(folder: str | Path, config: RunConfig | None = None) -> bool:
    """Does ``folder`` hold a finished run (the marker), of ``config`` if given?

    A marker of a different config raises ``ValueError``: the folder belongs to
    another run and is not silently reused or overwritten.
    """
    marker = Path(folder) / MARKER
    if not marker.is_file():
        return False
    if config is not None:
        try:
            got = json.loads(marker.read_text()).get("config_hash")
        except (OSError, json.JSONDecodeError):
            got = None
        if got != config_hash(config):
            raise ValueError(f"{folder} holds a finished run of a different config (hash "
                             f"{got}); remove the folder or choose another output.folder")
    return True


@dataclass
class RunResult:
    """What :func:`run_simulation` did.

    ``status``: "complete" (ran to t_end now), "already-complete" (the folder held the
    finished run), "stopped" (``max_steps`` reached; resume later), "interrupted"
    (Ctrl-C; the checkpoint holds the run), "failed" (:class:`sd.SimulationError`;
    ``message`` says why).
    """

    folder: Path
    status: str
    message: str = ""
    trajectory: Trajectory | None = None
    steps_done: int = 0
    n_steps: int = 0
    wall_time: float = 0.0
    files: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """True when the run is finished."""
        return self.status in ("complete", "already-complete")


# ----------------------------------------------------------------------------------------
# Outputs
# ----------------------------------------------------------------------------------------


def _frames(system: Any, traj: Trajectory, wall_spheres: bool
            ) -> list[tuple[float, np.ndarray, dict[str, np.ndarray]]]:
    """(t, points (n, 3), point data) for each saved time."""
    body = system.body_of_sphere()
    out = []
    for i, t in enumerate(traj.t):
        x = system.sphere_positions(traj.body_center[i], traj.body_angle[i])
        data = {"body": body.astype(np.int32), "theta": traj.body_angle[i][body],
                "omega": traj.body_omega[i][body]}
        if wall_spheres and system.walls is not None:
            w = system.walls.wall_positions(float(t))
            n = system.walls.n_per_wall
            x = np.concatenate([x, w])
            data = {"body": np.concatenate([data["body"], np.full(n, -1, np.int32),
                                            np.full(n, -2, np.int32)]),
                    "theta": np.concatenate([data["theta"], np.zeros(2 * n)]),
                    "omega": np.concatenate([data["omega"], np.zeros(2 * n)])}
        data["radius"] = np.ones(x.shape[0])
        out.append((float(t), x, data))
    return out


def _write_vtu_series(folder: Path, frames: list, info: dict) -> list[str]:
    """VTU per saved time (meshio) and the ``spheres.pvd`` collection with the times."""
    import meshio

    (folder / "vtu").mkdir(exist_ok=True)
    rows = []
    for i, (t, x, data) in enumerate(frames):
        rel = f"vtu/spheres_{i:06d}.vtu"
        cells = [("vertex", np.arange(x.shape[0]).reshape(-1, 1))]
        meshio.Mesh(x, cells, point_data=data).write(folder / rel)
        rows.append(f'    <DataSet timestep="{t!r}" group="" part="0" file="{rel}"/>')
    comment = json.dumps(info, sort_keys=True).replace("--", "- -")
    text = ('<?xml version="1.0"?>\n'
            f"<!-- sdfiber {comment} -->\n"
            '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n'
            "  <Collection>\n" + "\n".join(rows) + "\n  </Collection>\n</VTKFile>\n")
    atomic_write_text(folder / "spheres.pvd", text)
    return ["spheres.pvd", "vtu/"]


def _xml_array(a: np.ndarray) -> str:
    a = np.asarray(a)
    if a.dtype.kind in "iu":
        return " ".join(str(int(v)) for v in a.ravel())
    return " ".join(repr(float(v)) for v in a.ravel())


def _write_xdmf(folder: Path, frames: list, info: dict) -> list[str]:
    """``spheres.xdmf``: an XDMF 3 temporal collection of polyvertex grids, data inline."""
    from xml.sax.saxutils import quoteattr

    lines = ['<?xml version="1.0"?>', '<Xdmf Version="3.0">', "  <Domain>",
             f'    <Information Name="sdfiber" Value={quoteattr(json.dumps(info))}/>',
             '    <Grid Name="spheres" GridType="Collection" CollectionType="Temporal">']
    for i, (t, x, data) in enumerate(frames):
        n = x.shape[0]
        lines += [f'      <Grid Name="t{i}" GridType="Uniform">',
                  f'        <Time Value="{t!r}"/>',
                  f'        <Topology TopologyType="Polyvertex" NumberOfElements="{n}" '
                  'NodesPerElement="1">',
                  f'          <DataItem Dimensions="{n} 1" NumberType="Int" Format="XML">'
                  f"{_xml_array(np.arange(n))}</DataItem>",
                  "        </Topology>",
                  '        <Geometry GeometryType="XYZ">',
                  f'          <DataItem Dimensions="{n} 3" NumberType="Float" Precision="8" '
                  f'Format="XML">{_xml_array(x)}</DataItem>',
                  "        </Geometry>"]
        for name, v in data.items():
            kind = 'NumberType="Int"' if v.dtype.kind in "iu" else (
                'NumberType="Float" Precision="8"')
            lines += [f'        <Attribute Name="{name}" AttributeType="Scalar" Center="Node">',
                      f'          <DataItem Dimensions="{n}" {kind} Format="XML">'
                      f"{_xml_array(v)}</DataItem>",
                      "        </Attribute>"]
        lines.append("      </Grid>")
    lines += ["    </Grid>", "  </Domain>", "</Xdmf>", ""]
    atomic_write_text(folder / "spheres.xdmf", "\n".join(lines))
    return ["spheres.xdmf"]


def write_outputs(folder: Path, config: RunConfig, system: Any, traj: Trajectory,
                  info: dict) -> list[str]:
    """Write the formats ``config.output.formats`` asks for; returns the files written."""
    files = []
    fmts = config.output.formats
    if "npz" in fmts:
        traj.save_npz(str(folder / "trajectory.npz"))
        files.append("trajectory.npz")
    if "csv" in fmts:
        traj.save_csv(str(folder / "trajectory.csv"))
        files += ["trajectory.csv"] + (["trajectory_walls.csv"] if traj.wall_force is not None
                                       else [])
    if "vtu" in fmts or "xdmf" in fmts:
        frames = _frames(system, traj, config.output.wall_spheres)
        if "vtu" in fmts:
            files += _write_vtu_series(folder, frames, info)
        if "xdmf" in fmts:
            files += _write_xdmf(folder, frames, info)
    return files


# ----------------------------------------------------------------------------------------
# One run
# ----------------------------------------------------------------------------------------


def _sidecar(folder: Path, base: dict, **updates: Any) -> None:
    doc = dict(base, **updates, updated_at=_now())
    atomic_write_text(folder / SIDECAR, json.dumps(doc, indent=2, sort_keys=True, default=str))


def _clear(folder: Path) -> None:
    """Remove the outputs of an earlier run from ``folder`` (only sdfiber's own files)."""
    import shutil

    for name in _OUTPUTS:
        p = folder / name
        if p.is_file():
            p.unlink()
    if (folder / "vtu").is_dir():
        shutil.rmtree(folder / "vtu")


def run_simulation(
    config: RunConfig,
    folder: str | Path | None = None,
    *,
    resume: bool = False,
    force: bool = False,
    progress: bool = True,
    max_steps: int | None = None,
    callback: Callable[[int, float], None] | None = None,
) -> RunResult:
    """Run the simulation ``config`` describes into ``folder`` (default ``config.folder``).

    ``resume=True`` continues from the folder's checkpoint (or starts when there is
    none; returns at once when the folder already holds the finished run): the newest
    usable one of ``checkpoint.npz`` and ``checkpoint.prev.npz`` (a fallback is a
    :class:`sd.dynamics.integrate.CheckpointWarning`; neither usable a
    :class:`sd.dynamics.integrate.CheckpointError`, a ``ValueError``); without it
    a folder holding a run is refused unless ``force=True`` (which deletes its outputs).
    The continued run is bit-identical to an uninterrupted one: same step sequence,
    same state bits (:class:`sd.dynamics.integrate.RunState`), and the rebuilt initial system is
    checked against the checkpoint's.  ``progress`` shows a tqdm bar with ETA on
    stderr; ``max_steps`` stops after that many steps (checkpoint written, status
    "stopped": split a long run over jobs); ``callback(steps_done, t)`` is called after
    every step.  A config whose system cannot be built (overlap, unreachable areal
    fraction) raises ``ValueError``; a run stopped by :class:`sd.SimulationError` returns
    status "failed" (the checkpoint keeps the run up to the last good step).
    """
    folder = Path(folder) if folder is not None else config.folder
    if folder.exists() and not folder.is_dir():
        raise ValueError(f"output.folder {folder} exists and is not a folder")
    chash = config_hash(config)
    ckpt = folder / CHECKPOINT
    has_ckpt = ckpt.exists() or (folder / CHECKPOINT_PREV).exists()
    n_steps = step_sizes(config.time.t_end, config.time.dt).size
    if is_complete(folder, config) and not force:
        if resume:
            return RunResult(folder, "already-complete", "the folder holds the finished run",
                             steps_done=n_steps, n_steps=n_steps)
        raise ValueError(f"{folder} already holds the finished run; use --force to run it "
                         "again (deletes its outputs)")
    if has_ckpt and not (resume or force):
        raise ValueError(f"{folder} holds a checkpoint of an unfinished run; use --resume to "
                         "continue it or --force to start over")
    if force:
        _clear(folder)
    system = config.build_system()  # ValueError: overlap, phi out of reach, ...
    folder.mkdir(parents=True, exist_ok=True)

    info = {"sdfiber_version": _version(), "seed": config.seed, "config": config.to_dict(),
            "config_hash": chash, "config_source": config.source}
    previous = None
    used: str | None = None
    if resume and has_ckpt:
        with warnings.catch_warnings(record=True) as fallback:  # said once, below
            warnings.simplefilter("always", CheckpointWarning)
            previous, used = load_checkpoint(str(ckpt))  # CheckpointError: neither usable
        if previous.meta.get("config_hash") != chash:
            raise ValueError(f"{used} was written by a different config (hash "
                             f"{previous.meta.get('config_hash')}, now {chash}); resume needs "
                             "the same config, or use --force to start over")
        if previous.t.size == 0 or not (
                np.array_equal(previous.body_center[0], system.body_centers())
                and np.array_equal(previous.body_angle[0], system.body_angles())):
            raise ValueError(f"{used}: the rebuilt initial configuration differs from the "
                             "checkpointed run's; cannot resume bit-identically")
        if used != str(ckpt):
            note = "; ".join(str(w.message) for w in fallback) or f"resuming from {used}"
            if ckpt.exists():
                # keep the unusable file for inspection, and out of the rotation: the next
                # checkpoint must not push the good previous generation out
                os.replace(ckpt, folder / CHECKPOINT_BAD)
                note += f"; the unusable file is kept as {folder / CHECKPOINT_BAD}"
            warnings.warn(note, CheckpointWarning, stacklevel=2)
    done0 = previous.state.step if previous is not None else 0
    base = dict(info, config_raw=config.raw, python=platform.python_version(),
                numpy=np.__version__, n_bodies=system.n_bodies, n_spheres=system.n_spheres,
                n_steps=n_steps, started_at=_now(), output_folder=str(folder),
                resumed_from_step=done0, numba_threads=_numba_threads(),
                boundary=config.boundary)
    if used is not None:
        base["resumed_from_file"] = Path(used).name
    if system.walls is not None or system.box is not None:
        from sd.bodies.suspension import areal_fraction

        base["areal_fraction"] = areal_fraction(system)
    _sidecar(folder, base, status="running", steps_done=done0)

    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=n_steps, initial=done0, unit="step", desc=config.name,
                   file=sys.stderr, dynamic_ncols=True)
    count = [done0]

    def on_step(t: float, t_end: float) -> None:
        count[0] += 1
        if bar is not None:
            bar.update(1)
            bar.set_postfix_str(f"t={t:.4g}/{t_end:.4g}", refresh=False)
        if callback is not None:
            callback(count[0], t)

    tc = config.time
    w0 = time.perf_counter()
    try:
        traj = simulate(system, tc.t_end, tc.dt, method=tc.method,
                        lubrication=config.solver.lubrication, save_every=tc.save_every,
                        progress=on_step, checkpoint=str(ckpt),
                        checkpoint_every=config.output.checkpoint_every, resume=previous,
                        max_steps=max_steps, meta=info, rigidity=config.rigidity_scheme)
    except SimulationError as exc:
        wall = time.perf_counter() - w0
        _sidecar(folder, base, status="failed", error=str(exc), t_reached=exc.time,
                 wall_time_s=wall)
        return RunResult(folder, "failed", str(exc), exc.trajectory,
                         n_steps=n_steps, wall_time=wall)
    finally:
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - w0
    done = traj.state.step
    t_reached = traj.state.t
    if not traj.meta.get("complete"):
        status = "interrupted" if traj.meta.get("interrupted") else "stopped"
        _sidecar(folder, base, status=status, steps_done=done, t_reached=t_reached,
                 wall_time_s=wall)
        return RunResult(folder, status, f"{status} at t = {t_reached:.6g} after {done} of "
                         f"{n_steps} steps; continue with --resume", traj, done, n_steps, wall)
    files = write_outputs(folder, config, system, traj, info)
    _sidecar(folder, base, status="complete", steps_done=done, t_reached=t_reached,
             wall_time_s=wall, files=files)
    atomic_write_text(folder / MARKER, json.dumps(
        {"config_hash": chash, "finished_at": _now(), "run_id": uuid.uuid4().hex,
         "sdfiber_version": _version(), "t_end": t_reached, "steps": done}, indent=2))
    return RunResult(folder, "complete", f"finished t = {t_reached:.6g} ({done} steps)", traj,
                     done, n_steps, wall, files)
