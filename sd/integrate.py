r"""Time integration of rigid-body positions and orientations.

The state is each body's centroid X_b (x, y) and angle θ_b; sphere positions
are rebuilt from it at every stage, so fibers stay exactly rigid and straight
(no correction scheme needed, unlike the paper's spring/torque method), and θ
is integrated directly (dθ_b/dt = Ω_b,z), which keeps θ(t) continuous.

Schemes: classical RK4 (default, order 4), AB2 (order 2, started with one RK4
step) and forward Euler (order 1).

Restart: every trajectory :func:`simulate` returns or checkpoints carries a
:class:`RunState` (``Trajectory.state``: step count, time, centres, angles and, for
AB2, the previous right-hand side), written to and read from ``.npz`` with the
trajectory.  ``simulate(..., resume=trajectory)`` continues that run with the same
step sequence, so the continued run is bit-identical to an uninterrupted one.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import sys
import time
import warnings
import zipfile
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from sd.solver import solve_configuration
from sd.system import OverlapError, System, as_bool

if TYPE_CHECKING:
    from sd.penalty import PaperRigidity

__all__ = ["Trajectory", "RunState", "SimulationError", "simulate", "step_sizes", "METHODS",
           "CheckpointError", "CheckpointWarning", "load_checkpoint", "previous_checkpoint"]

METHODS = ("rk4", "ab2", "euler")


class CheckpointError(ValueError):
    """A trajectory or checkpoint file that cannot be used: truncated, empty, not an
    ``.npz`` of :meth:`Trajectory.save_npz`, or with arrays that disagree."""


class CheckpointWarning(UserWarning):
    """A checkpoint could not be read and the previous generation was used instead."""


def previous_checkpoint(path: str) -> str:
    """The file :meth:`Trajectory.save_checkpoint` keeps the previous checkpoint in:
    ``run.npz`` → ``run.prev.npz`` (other names: ``NAME.prev``)."""
    p = str(path)
    return p[:-4] + ".prev.npz" if p.endswith(".npz") else p + ".prev"


def _fsync_dir(path: str) -> None:
    """Flush the renames in ``path``'s folder to disk (where the OS allows it)."""
    with contextlib.suppress(OSError, AttributeError):
        fd = os.open(os.path.dirname(os.path.abspath(path)), os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def load_checkpoint(path: str) -> tuple[Trajectory, str]:
    """The newest usable checkpoint of ``path`` and the file it came from.

    Tries ``path``, then its previous generation (:func:`previous_checkpoint`); a file
    is used when it loads completely (every array read, zip CRCs checked), holds a
    :class:`RunState` and its arrays agree (:meth:`Trajectory.check`).  Falling back to
    the previous one issues a :class:`CheckpointWarning` saying why.  When neither is
    usable, :class:`CheckpointError` names both files and what is wrong with each.
    """
    prev = previous_checkpoint(path)
    why: dict[str, str] = {}
    for i, p in enumerate((str(path), prev)):
        if not os.path.exists(p):
            why[p] = "missing"
            continue
        try:
            traj = Trajectory.load_npz(p)
            if traj.state is None:
                raise CheckpointError("no run state (a trajectory, not a checkpoint)")
            traj.check()
        except CheckpointError as exc:
            why[p] = str(exc).removeprefix(f"{p}: ")
            continue
        if i > 0:
            warnings.warn(f"checkpoint {path} is unusable ({why[str(path)]}); resuming "
                          f"from the previous checkpoint {p} (step {traj.state.step}, "
                          f"t = {traj.state.t:.6g})", CheckpointWarning, stacklevel=2)
        return traj, p
    raise CheckpointError(
        "no usable checkpoint: " + "; ".join(f"{p}: {w}" for p, w in why.items())
        + ". Start the run over (sdfiber simulate --force, or delete the files)")


@dataclass
class RunState:
    """The exact state of a run after ``step`` completed steps (what a restart needs).

    ``t_start``, ``t_end``, ``dt`` define the run's step sequence
    (:func:`step_sizes` of ``t_end - t_start``); ``t`` is the time reached (the
    float the run itself accumulated, so a resumed run continues with the same
    bits); ``centers`` (n_bodies, 2) and ``angles`` (n_bodies,) the configuration
    there.  For AB2, ``prev_velocity`` / ``prev_omega`` are the right-hand side of the
    last step's first stage and ``h_prev`` its length (None before the first step).
    ``method``, ``lubrication`` and ``save_every`` are those of the run: a resume
    must use the same ones.
    """

    step: int
    t: float
    centers: np.ndarray
    angles: np.ndarray
    t_start: float
    t_end: float
    dt: float
    method: str
    lubrication: bool
    save_every: int
    prev_velocity: np.ndarray | None = None
    prev_omega: np.ndarray | None = None
    h_prev: float | None = None
    #: the paper's rigidity scheme only (:mod:`sd.penalty`; None: the exact constraint):
    #: its parameters as text, and the lagged per-sphere state the next step needs
    rigidity: str | None = None
    sphere_velocity: np.ndarray | None = None
    sphere_spin: np.ndarray | None = None
    sphere_torque: np.ndarray | None = None

    _SCALARS = ("step", "t", "t_start", "t_end", "dt", "method", "lubrication", "save_every",
                "h_prev", "rigidity")
    _ARRAYS = ("centers", "angles", "prev_velocity", "prev_omega", "sphere_velocity",
               "sphere_spin", "sphere_torque")

    def to_arrays(self) -> dict[str, np.ndarray]:
        """The state as ``state_*`` arrays for an ``.npz`` file (None fields omitted)."""
        out = {}
        for k in self._SCALARS + self._ARRAYS:
            v = getattr(self, k)
            if v is not None:
                out[f"state_{k}"] = np.asarray(v)
        return out

    @classmethod
    def from_arrays(cls, d: object) -> RunState | None:
        """Inverse of :meth:`to_arrays` (``d``: an open ``.npz`` or a dict); None if absent."""
        if "state_step" not in d:
            return None
        kw: dict = {}
        for k in cls._SCALARS + cls._ARRAYS:
            key = f"state_{k}"
            if key not in d:
                kw[k] = None
                continue
            v = np.asarray(d[key])
            kw[k] = v.copy() if k in cls._ARRAYS else v.item()
        kw["step"] = int(kw["step"])
        kw["save_every"] = int(kw["save_every"])
        kw["lubrication"] = bool(kw["lubrication"])
        kw["method"] = str(kw["method"])
        if kw["rigidity"] is not None:
            kw["rigidity"] = str(kw["rigidity"])
        return cls(**kw)


@dataclass
class Trajectory:
    """Saved states of a run: times, body centres, angles and angular velocities.

    ``meta`` holds the run's parameters (written to ``.npz`` as JSON, key
    ``meta_json``); ``state`` the :class:`RunState` at the end of the run (or of the
    checkpoint), from which :func:`simulate` can continue it.
    """

    t: np.ndarray  # (nt,)
    body_center: np.ndarray  # (nt, n_bodies, 2)
    body_angle: np.ndarray  # (nt, n_bodies), continuous
    body_omega: np.ndarray  # (nt, n_bodies)
    n_fibers: int
    meta: dict = field(default_factory=dict)
    #: walls only (else None): hydrodynamic force on the lower/upper wall (nt, 2, 2)
    wall_force: np.ndarray | None = None
    #: walls only: torque Tz on each wall (nt, 2), see :class:`sd.State`
    wall_torque: np.ndarray | None = None
    #: walls only: relative viscosity from the wall shear force (nt,)
    viscosity: np.ndarray | None = None
    #: walls or a sheared box (Lees–Edwards): relative viscosity from the particle
    #: stresslets (nt,), see :class:`sd.State`
    viscosity_stresslet: np.ndarray | None = None
    #: where the run stands (restart), see :class:`RunState`
    state: RunState | None = None

    WALL_FIELDS = ("wall_force", "wall_torque", "viscosity", "viscosity_stresslet")

    @property
    def fiber_angle(self) -> np.ndarray:
        """θ of each fiber (nt, n_fib), continuous (unwrapped)."""
        return self.body_angle[:, : self.n_fibers]

    @property
    def fiber_center(self) -> np.ndarray:
        """Centroid of each fiber (nt, n_fib, 2)."""
        return self.body_center[:, : self.n_fibers]

    @property
    def fiber_omega(self) -> np.ndarray:
        """Angular velocity of each fiber (nt, n_fib)."""
        return self.body_omega[:, : self.n_fibers]

    @property
    def sphere_center(self) -> np.ndarray:
        """Centre of each free sphere (nt, n_free, 2)."""
        return self.body_center[:, self.n_fibers :]

    def _arrays(self) -> dict[str, np.ndarray]:
        """Everything :meth:`save_npz` writes, as named arrays."""
        out = {"t": self.t, "body_center": self.body_center, "body_angle": self.body_angle,
               "body_omega": self.body_omega, "n_fibers": self.n_fibers}
        out.update({k: getattr(self, k) for k in self.WALL_FIELDS
                    if getattr(self, k) is not None})
        if self.state is not None:
            out.update(self.state.to_arrays())
        out["meta_json"] = np.asarray(json.dumps(self.meta, default=str, sort_keys=True))
        return out

    def _write_tmp(self, path: str) -> str:
        """Write the ``.npz`` to a temporary file beside ``path``, flushed to disk
        (fsync); returns its name.  Nothing is left behind if writing fails."""
        tmp = f"{path}.{os.getpid()}.tmp.npz"
        try:
            with open(tmp, "wb") as fh:
                np.savez(fh, **self._arrays())
                fh.flush()
                os.fsync(fh.fileno())
        except BaseException:
            with contextlib.suppress(OSError):
                os.remove(tmp)
            raise
        return tmp

    def save_npz(self, path: str) -> None:
        """Write the trajectory to a NumPy ``.npz`` file (atomically: temp file + rename).

        Besides the arrays, ``meta`` goes in as JSON (``meta_json``; values JSON cannot
        hold are written as their ``str``) and the :class:`RunState` as ``state_*``.
        """
        os.replace(self._write_tmp(path), path)

    def save_checkpoint(self, path: str) -> None:
        """Write a checkpoint to ``path``, keeping the one before as the previous generation.

        The new file is written to a temporary file and flushed to disk; then the old
        ``path`` (if any) is renamed to :func:`previous_checkpoint` (``run.npz`` →
        ``run.prev.npz``) and the temporary file to ``path``, so that a crash at any
        point leaves at least one complete checkpoint, and a checkpoint damaged later
        (a truncated copy, a full disk) still has its predecessor to fall back on
        (:func:`load_checkpoint`).  The file format is that of :meth:`save_npz`.
        """
        tmp = self._write_tmp(path)
        if os.path.exists(path):
            os.replace(path, previous_checkpoint(path))
        os.replace(tmp, path)
        _fsync_dir(path)

    @classmethod
    def load_npz(cls, path: str) -> Trajectory:
        """Read a trajectory written by :meth:`save_npz`.

        A file that is not a complete one (truncated, empty, not an ``.npz``, arrays
        missing) raises :class:`CheckpointError` (a ``ValueError``) naming it; a missing
        file ``FileNotFoundError``.
        """
        try:
            with np.load(path) as d:
                extra = {k: d[k] for k in cls.WALL_FIELDS if k in d}
                meta = json.loads(str(d["meta_json"])) if "meta_json" in d else {}
                return cls(t=d["t"], body_center=d["body_center"], body_angle=d["body_angle"],
                           body_omega=d["body_omega"], n_fibers=int(d["n_fibers"]), meta=meta,
                           state=RunState.from_arrays(d), **extra)
        except FileNotFoundError:
            raise
        except (zipfile.BadZipFile, EOFError, OSError, KeyError, ValueError, TypeError) as exc:
            raise CheckpointError(f"{path}: not a complete sd trajectory file "
                                  f"({type(exc).__name__}: {exc})") from exc

    def check(self) -> None:
        """Raise :class:`CheckpointError` unless the arrays agree with each other: t
        (nt,), body_center (nt, nb, 2), body_angle and body_omega (nt, nb), wall fields
        with nt rows, 0 <= n_fibers <= nb, and a :class:`RunState` (if any) with nb bodies
        at a time not before the last saved one."""
        t = np.asarray(self.t)
        nt = t.shape[0] if t.ndim == 1 else -1
        c = np.asarray(self.body_center)
        nb = c.shape[1] if c.ndim == 3 else -1
        bad = []
        if nt < 0:
            bad.append(f"t has shape {t.shape}, not (nt,)")
        if c.shape != (nt, nb, 2):
            bad.append(f"body_center has shape {c.shape}, not (nt, n_bodies, 2)")
        for k in ("body_angle", "body_omega"):
            if np.shape(getattr(self, k)) != (nt, nb):
                bad.append(f"{k} has shape {np.shape(getattr(self, k))}, not ({nt}, {nb})")
        for k in self.WALL_FIELDS:
            v = getattr(self, k)
            if v is not None and (np.ndim(v) < 1 or np.shape(v)[0] != nt):
                bad.append(f"{k} has shape {np.shape(v)}, not {nt} rows")
        if not 0 <= self.n_fibers <= max(nb, 0):
            bad.append(f"n_fibers {self.n_fibers} is not in [0, {nb}]")
        st = self.state
        if st is not None:
            if np.shape(st.centers) != (nb, 2) or np.shape(st.angles) != (nb,):
                bad.append(f"the run state has {np.shape(st.centers)} centres and "
                           f"{np.shape(st.angles)} angles for {nb} bodies")
            if st.step < 0 or (nt > 0 and not st.t >= float(t[-1])):
                bad.append(f"the run state (step {st.step}, t = {st.t!r}) is before the "
                           f"last saved time {float(t[-1]) if nt > 0 else None!r}")
        if bad:
            raise CheckpointError("; ".join(bad))

    def save_csv(self, path: str) -> None:
        """Long-format CSV (t, body, kind, x, y, theta, omega) for pandas / spreadsheets.

        With walls, the wall observables go to a second file beside it,
        ``<path stem>_walls.csv`` (t, Fx/Fy on the lower and upper wall, their Tz,
        eta_r, eta_r_stresslet), one row per saved time.
        """
        if self.wall_force is not None:
            import os

            stem, _ = os.path.splitext(path)
            with open(f"{stem}_walls.csv", "w") as fh:
                fh.write("t,Fx_lower,Fy_lower,Fx_upper,Fy_upper,Tz_lower,Tz_upper,"
                         "eta_r,eta_r_stresslet\n")
                for i, t in enumerate(self.t):
                    f, tq = self.wall_force[i], self.wall_torque[i]
                    fh.write(f"{t:.10g},{f[0, 0]:.12g},{f[0, 1]:.12g},{f[1, 0]:.12g},"
                             f"{f[1, 1]:.12g},{tq[0]:.12g},{tq[1]:.12g},"
                             f"{self.viscosity[i]:.12g},{self.viscosity_stresslet[i]:.12g}\n")
        nb = self.body_center.shape[1]
        with open(path, "w") as fh:
            fh.write("t,body,kind,x,y,theta,omega\n")
            for i, t in enumerate(self.t):
                for b in range(nb):
                    kind = "fiber" if b < self.n_fibers else "sphere"
                    x, y = self.body_center[i, b]
                    fh.write(f"{t:.10g},{b},{kind},{x:.12g},{y:.12g},"
                             f"{self.body_angle[i, b]:.12g},{self.body_omega[i, b]:.12g}\n")

    def save_vtk(self, system: System, folder: str) -> list[str]:
        """One VTU file of sphere centres per saved time (ParaView: open the series).

        Point data: body index, body angle θ and Ω; radius 1 (use a Glyph filter).
        """
        import os

        import meshio

        os.makedirs(folder, exist_ok=True)
        body = system.body_of_sphere()
        paths = []
        for i in range(self.t.size):
            x = system.sphere_positions(self.body_center[i], self.body_angle[i])
            cells = [("vertex", np.arange(x.shape[0]).reshape(-1, 1))]
            mesh = meshio.Mesh(x, cells, point_data={
                "body": body.astype(float),
                "theta": self.body_angle[i][body],
                "omega": self.body_omega[i][body],
            })
            path = os.path.join(folder, f"spheres_{i:06d}.vtu")
            mesh.write(path)
            paths.append(path)
        return paths


class SimulationError(RuntimeError):
    """A run stopped by a fault inside a step (overlap, singular matrix, non-finite values).

    ``trajectory`` holds the saved states up to the last good step (also written to the
    checkpoint file when one was given), ``time`` the time of the last good step.
    """

    def __init__(self, message: str, trajectory: Trajectory, time: float) -> None:
        super().__init__(message)
        self.trajectory = trajectory
        self.time = time


def _validate(
    system: System, t_end: float, dt: float, method: str, save_every: int,
    checkpoint_every: int, progress: object, t_start: float = 0.0,
) -> None:
    if not isinstance(system, System):
        raise ValueError(f"system must be an sd.System, got {type(system).__name__}")
    for name, v in (("t_end", t_end), ("dt", dt)):
        if (isinstance(v, bool) or not isinstance(v, (int, float, np.floating))
                or not math.isfinite(v) or v <= 0):
            raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
    if (isinstance(t_start, bool) or not isinstance(t_start, (int, float, np.floating))
            or not math.isfinite(t_start)):
        raise ValueError(f"t_start must be a finite number, got {t_start!r}")
    if t_start >= t_end:
        raise ValueError(f"t_end must be > t_start, got t_end={t_end!r} <= t_start={t_start!r}")
    if dt > t_end - t_start:
        if t_start == 0:
            raise ValueError(f"dt must be <= t_end, got dt={dt!r} > t_end={t_end!r}")
        raise ValueError(f"dt must be <= t_end - t_start, got dt={dt!r} > "
                         f"{t_end - t_start!r}")
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    for name, v in (("save_every", save_every), ("checkpoint_every", checkpoint_every)):
        if isinstance(v, bool) or not isinstance(v, int) or v < 1:
            raise ValueError(f"{name} must be an integer >= 1, got {v!r}")
    if not (isinstance(progress, (bool, np.bool_)) or callable(progress)):
        raise ValueError(f"progress must be True, False or a callable, got {progress!r}")


def step_sizes(t_end: float, dt: float) -> np.ndarray:
    """The steps of a run to exactly ``t_end``: dt repeated, then one shorter last step.

    A remainder below 1e-9 dt counts as round-off (t_end a multiple of dt).
    """
    n_full = int(math.floor(t_end / dt * (1.0 + 1e-12) + 1e-9))
    rest = t_end - n_full * dt
    steps = np.full(n_full, float(dt))
    if rest > 1e-9 * dt:
        steps = np.append(steps, rest)
    return steps


def _check_resume(
    system: System, resume: object, t_end: float, dt: float, method: str, lubrication: bool,
    save_every: int, t_start: float, initial: object,
) -> RunState:
    """The :class:`RunState` of ``resume``, checked against this call's arguments."""
    if not isinstance(resume, Trajectory) or resume.state is None:
        raise ValueError("resume must be an sd.Trajectory with a .state (a checkpoint or a "
                         "trajectory returned by sd.simulate), got "
                         f"{type(resume).__name__}")
    if t_start != 0.0 or initial is not None:
        raise ValueError("resume excludes t_start and initial: the state comes from the "
                         "checkpoint")
    st = resume.state
    for name, mine, theirs in (("dt", float(dt), st.dt), ("method", method, st.method),
                               ("lubrication", lubrication, st.lubrication),
                               ("save_every", save_every, st.save_every)):
        if mine != theirs:
            raise ValueError(f"resume: {name} must be the resumed run's ({theirs!r}), "
                             f"got {mine!r}")
    if st.centers.shape != (system.n_bodies, 2):
        raise ValueError(f"resume: the checkpoint has {st.centers.shape[0]} bodies, the "
                         f"system {system.n_bodies}")
    old = step_sizes(st.t_end - st.t_start, st.dt)
    new = step_sizes(float(t_end) - st.t_start, float(dt))
    k = st.step
    if k > old.size or not (k <= new.size and np.array_equal(old[:k], new[:k])):
        raise ValueError(f"resume: t_end = {t_end!r} is not reached by continuing the run "
                         f"(t_end {st.t_end!r}, {k} steps done, at t = {st.t!r})")
    return st


def simulate(
    system: System,
    t_end: float,
    dt: float,
    method: str = "rk4",
    lubrication: bool = True,
    save_every: int = 1,
    progress: bool | Callable[[float, float], None] = False,
    checkpoint: str | None = None,
    checkpoint_every: int = 100,
    *,
    t_start: float = 0.0,
    initial: tuple[np.ndarray, np.ndarray] | None = None,
    resume: Trajectory | None = None,
    max_steps: int | None = None,
    meta: dict | None = None,
    rigidity: str | PaperRigidity = "exact",
) -> Trajectory:
    """Integrate the bodies of ``system`` from ``t_start`` (0) to ``t_end`` with step ``dt``.

    The run ends exactly at ``t_end``: when ``t_end - t_start`` is not a multiple of
    ``dt`` the last step is shorter (AB2 uses its variable-step form there).
    ``lubrication`` as in :func:`sd.solve` (default on).  ``initial`` = (centres
    (n_bodies, 2), angles (n_bodies,)) starts from another configuration than the
    system's own (the wall rows and the Couette flow follow the time, from
    ``t_start``).

    Restart: the returned trajectory (and every checkpoint) carries its
    :class:`RunState`; ``resume=traj`` (e.g. ``Trajectory.load_npz(checkpoint)``)
    continues that run where it stopped, with the same ``dt``, ``method``,
    ``lubrication`` and ``save_every`` (checked), and returns the whole trajectory
    (the resumed part included).  With the same ``t_end`` the step sequence, and so
    every number, is bit-identical to an uninterrupted run.  ``max_steps`` stops
    after that many steps of this call (``meta["complete"]`` is then False), e.g. to
    split a long run into jobs.  ``meta`` entries are added to the trajectory's
    ``meta`` (written into every checkpoint).

    Nothing is lost on interruption: Ctrl-C (KeyboardInterrupt) ends the run and
    returns the trajectory up to the last completed step (``meta["interrupted"]``),
    and with ``checkpoint="run.npz"`` the saved states are also written there every
    ``checkpoint_every`` steps (counted from the run's start) and at the end
    (:meth:`Trajectory.save_checkpoint`: atomically, the previous one kept as
    ``run.prev.npz``; :func:`load_checkpoint` reads the newest usable one,
    :meth:`Trajectory.load_npz` the file itself).

    In a sheared box (Lees–Edwards cell) the centres are wrapped back into the cell after
    every step, a centre leaving through y = Ly re-entering at (x − s(t), y − Ly); the
    saved centres are these wrapped ones (:func:`sd.lees_edwards.unwrap` gives the
    continuous path).

    Faults never produce silent numbers: after each step the separations between
    different bodies are checked, and an overlap, a singular matrix or a non-finite
    velocity stops the run with :class:`SimulationError` naming the cause and the
    time; its ``trajectory`` (also written to the checkpoint) ends at the last good
    step.

    ``progress=True`` prints a progress line to stderr about every 5 s of wall
    time; a callable is called as ``progress(t, t_end)`` after each step.

    ``rigidity``: how a fiber is kept rigid. ``"exact"`` (default): every fiber is a rigid
    body (the solver projects onto rigid-body motions). ``"paper"``, or an
    :class:`sd.PaperRigidity` with its parameters: the paper's scheme (:mod:`sd.penalty`),
    every sphere moving freely, held by inter-sphere forces and restoring torques and
    re-placed on a straight line after every step (methods "euler" and "rk4"; use "euler":
    RK4's stages see chains the correction has not closed, see :mod:`sd.penalty`).
    """
    _validate(system, t_end, dt, method, save_every, checkpoint_every, progress, t_start)
    from sd.penalty import resolve_rigidity

    paper = resolve_rigidity(rigidity)
    if paper is not None:
        from sd.penalty import simulate_paper

        return simulate_paper(system, t_end, dt, method, lubrication, save_every, progress,
                              checkpoint, checkpoint_every, t_start=t_start, initial=initial,
                              resume=resume, max_steps=max_steps, meta=meta, params=paper)
    if resume is not None and getattr(resume.state, "rigidity", None) is not None:
        raise ValueError(f"resume: the checkpoint is a run of the paper's rigidity scheme "
                         f"({resume.state.rigidity}); resume it with that rigidity")
    lubrication = as_bool("lubrication", lubrication)
    if max_steps is not None and (isinstance(max_steps, bool) or not isinstance(max_steps, int)
                                  or max_steps < 0):
        raise ValueError(f"max_steps must be None or an integer >= 0, got {max_steps!r}")
    if meta is not None and not isinstance(meta, dict):
        raise ValueError(f"meta must be a dict or None, got {type(meta).__name__}")
    nb = system.n_bodies
    walls = system.walls is not None
    plane = walls and system.walls.model == "plane"
    # Lees–Edwards cell: centres are re-wrapped after each step (sd.lees_edwards)
    lees = system.lees_edwards
    state0 = None
    if resume is not None:
        state0 = _check_resume(system, resume, t_end, dt, method, lubrication, save_every,
                               t_start, initial)
        t_start = state0.t_start
    t_start = float(t_start)
    steps = step_sizes(float(t_end) - t_start, float(dt))
    n_steps = steps.size

    def rhs(c: np.ndarray, a: np.ndarray, t: float) -> tuple[np.ndarray, np.ndarray, dict]:
        st = solve_configuration(system, c, a, lubrication, t=t)
        obs = {"omega": st.body_omega}
        if walls:
            obs.update(wall_force=st.wall_force, wall_torque=st.wall_torque,
                       viscosity=st.viscosity, viscosity_stresslet=st.viscosity_stresslet)
        elif lees:
            obs.update(viscosity_stresslet=st.viscosity_stresslet)
        checked = (st.body_velocity, *obs.values()) if not plane else (
            st.body_velocity, st.body_omega)  # the plane model reports undefined ones as NaN
        if not all(np.all(np.isfinite(v)) for v in checked):
            raise FloatingPointError("the solve returned non-finite velocities or forces")
        return st.body_velocity, st.body_omega, obs

    # the current state as ONE object (steps done, t, centres, angles, previous rhs,
    # previous step), replaced by a single assignment so that an interrupt never sees
    # half of it
    prev: tuple[np.ndarray, np.ndarray] | None
    if state0 is None:
        if initial is None:
            c, a = system.body_centers().copy(), system.body_angles().copy()
        else:
            try:
                c = np.array(initial[0], dtype=float).reshape(nb, 2)
                a = np.array(initial[1], dtype=float).reshape(nb)
            except (TypeError, ValueError, IndexError):
                raise ValueError(f"initial must be (centers (n_bodies, 2), angles (n_bodies,)) "
                                 f"with n_bodies = {nb}") from None
            system.check_overlaps(c, a, t_start)
        cur = (0, t_start, c, a, None, float(dt))
        # saved states (t, centres, angles); Ω (and the wall observables) at a saved
        # state come from the next step's first stage (ws lags saved by one)
        saved = [(t_start, c.copy(), a.copy())]
        ws: list[dict] = []
    else:
        prev = None
        if state0.prev_velocity is not None:
            prev = (state0.prev_velocity.copy(), state0.prev_omega.copy())
        cur = (state0.step, float(state0.t), state0.centers.copy(), state0.angles.copy(), prev,
               float(dt if state0.h_prev is None else state0.h_prev))
        r = resume
        saved = [(float(r.t[i]), r.body_center[i].copy(), r.body_angle[i].copy())
                 for i in range(r.t.size)]
        ws = []
        for i in range(r.t.size):
            o = {"omega": r.body_omega[i].copy()}
            if walls and r.wall_force is not None:
                o.update(wall_force=r.wall_force[i], wall_torque=r.wall_torque[i],
                         viscosity=r.viscosity[i], viscosity_stresslet=r.viscosity_stresslet[i])
            elif lees and r.viscosity_stresslet is not None:
                o.update(viscosity_stresslet=r.viscosity_stresslet[i])
            ws.append(o)
    run_meta = dict(resume.meta) if resume is not None else {}
    run_meta.update(meta or {})
    run_meta.update({"dt": dt, "method": method, "lubrication": lubrication,
                     "interrupted": False, "t_start": t_start, "t_end": float(t_end),
                     "save_every": save_every, "n_steps": int(n_steps)})
    run_meta.pop("error", None)

    def is_save(k: int) -> bool:
        """Is the state after k completed steps a saved one?"""
        return k == 0 or k % save_every == 0 or k == n_steps

    def snapshot() -> Trajectory:
        done, t_cur, c_cur, a_cur, prv, hp = cur
        if is_save(done) and saved[-1][0] != t_cur:
            saved.append((t_cur, c_cur.copy(), a_cur.copy()))  # interrupted before the save
        om = list(ws)
        n = len(saved)
        if len(om) < n:
            try:
                om.append(rhs(saved[-1][1], saved[-1][2], saved[-1][0])[2])
            except Exception:  # the last saved state itself cannot be solved
                n -= 1
        n = min(n, len(om))
        extra = {}
        if walls:
            shapes = {"wall_force": (2, 2), "wall_torque": (2,), "viscosity": (),
                      "viscosity_stresslet": ()}
            extra = {k: np.asarray([o[k] for o in om[:n]], dtype=float).reshape(-1, *shp)
                     for k, shp in shapes.items()}
        elif lees:
            extra = {"viscosity_stresslet": np.asarray(
                [o["viscosity_stresslet"] for o in om[:n]], dtype=float).reshape(-1)}
        state = RunState(step=done, t=t_cur, centers=c_cur.copy(), angles=a_cur.copy(),
                         t_start=t_start, t_end=float(t_end), dt=float(dt), method=method,
                         lubrication=lubrication, save_every=save_every,
                         prev_velocity=None if prv is None else prv[0].copy(),
                         prev_omega=None if prv is None else prv[1].copy(),
                         h_prev=None if prv is None else hp)
        m = dict(run_meta, steps_done=done, complete=done == n_steps)
        return Trajectory(t=np.asarray([s[0] for s in saved[:n]], dtype=float),
                          body_center=np.asarray([s[1] for s in saved[:n]],
                                                 dtype=float).reshape(-1, nb, 2),
                          body_angle=np.asarray([s[2] for s in saved[:n]],
                                                dtype=float).reshape(-1, nb),
                          body_omega=np.asarray([o["omega"] for o in om[:n]],
                                                dtype=float).reshape(-1, nb),
                          n_fibers=len(system.fibers), meta=m, state=state, **extra)

    step0 = cur[0]
    last_step = n_steps if max_steps is None else min(n_steps, step0 + max_steps)
    t0 = last = time.perf_counter()
    try:
        for step in range(step0, last_step):
            _, t, c, a, prev, h_prev = cur
            h = float(steps[step])
            try:
                k1 = rhs(c, a, t)
                if len(ws) < len(saved):
                    ws.append(k1[2])
                if method == "euler":
                    c_new, a_new = c + h * k1[0], a + h * k1[1]
                elif method == "ab2" and prev is not None:
                    # variable-step Adams-Bashforth 2 (h = h_prev except a short last step)
                    b0, b1 = 1.0 + 0.5 * h / h_prev, -0.5 * h / h_prev
                    c_new = c + h * (b0 * k1[0] + b1 * prev[0])
                    a_new = a + h * (b0 * k1[1] + b1 * prev[1])
                else:  # rk4, and the first step of ab2
                    k2 = rhs(c + 0.5 * h * k1[0], a + 0.5 * h * k1[1], t + 0.5 * h)
                    k3 = rhs(c + 0.5 * h * k2[0], a + 0.5 * h * k2[1], t + 0.5 * h)
                    k4 = rhs(c + h * k3[0], a + h * k3[1], t + h)
                    c_new = c + h / 6.0 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
                    a_new = a + h / 6.0 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
                system.check_overlaps(c_new, a_new, t + h)
            except (ValueError, FloatingPointError, np.linalg.LinAlgError) as exc:
                run_meta["error"] = f"{type(exc).__name__}: {exc}"
                traj = snapshot()
                if checkpoint:
                    traj.save_checkpoint(checkpoint)
                what = "an overlap" if isinstance(exc, OverlapError) else type(exc).__name__
                t_good = float(traj.t[-1]) if traj.t.size else math.nan
                kept = (f"The trajectory up to t = {t_good:.6g} is on this exception "
                        "(.trajectory)" + (f" and in {checkpoint}" if checkpoint else "")
                        if traj.t.size else "Not even the initial state could be solved")
                raise SimulationError(
                    f"sd.simulate stopped by {what} in the step from t = {t:.6g} to "
                    f"{t + h:.6g}: {exc}. {kept}; a smaller dt (or a min_gap > 0) may avoid it",
                    traj,
                    t_good,
                ) from exc
            t_new = float(t_end) if step == n_steps - 1 else t + h
            prev_v = k1[0]
            if lees:
                # a centre that left through y = Ly re-enters at (x − s, y − Ly) (or through
                # y = 0 at (x + s, y + Ly)) with s = s(t_new).  The solve sees only the
                # disturbance U − u∞, which is the same at either image (sd.solver), so the
                # motion is continuous; the lab velocity of the re-entered body is lower by
                # n2 γ̇ Ly e_x (u∞ one row down), so AB2's stored rhs is shifted alike
                c_new, n2 = system.wrap_centers(c_new, t_new)
                if np.any(n2):
                    prev_v = k1[0].copy()
                    prev_v[:, 0] -= n2 * system.flow.rate * system.box.ly
            cur = (step + 1, t_new, c_new, a_new, (prev_v, k1[1]), h)
            if is_save(step + 1):
                saved.append((t_new, c_new.copy(), a_new.copy()))
            if checkpoint and (step + 1) % checkpoint_every == 0:
                snapshot().save_checkpoint(checkpoint)
            if callable(progress):
                progress(t_new, t_end)
            elif progress and time.perf_counter() - last > 5.0:
                last = time.perf_counter()
                print(
                    f"  sd.simulate: t = {t_new:.4g} / {t_end:.4g} "
                    f"({time.perf_counter() - t0:.1f} s)",
                    file=sys.stderr,
                    flush=True,
                )
    except KeyboardInterrupt:
        run_meta["interrupted"] = True
        print(f"  sd.simulate: interrupted at t = {cur[1]:.4g}; returning the run so far",
              file=sys.stderr, flush=True)
    traj = snapshot()
    if checkpoint:
        traj.save_checkpoint(checkpoint)
    return traj
