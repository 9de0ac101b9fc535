r"""What a run leaves behind: :class:`Trajectory` (saved states, ``.npz`` / CSV / VTU
output), its :class:`RunState` (what a restart needs), checkpoints written atomically with
the previous generation kept, and :class:`SimulationError` (a run stopped by a fault, with
the trajectory up to its last good step).
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import warnings
import zipfile
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from sd.bodies.system import System

__all__ = ["Trajectory", "RunState", "SimulationError", "step_sizes", "CheckpointError",
           "CheckpointWarning", "load_checkpoint", "previous_checkpoint"]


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
    #: the paper's rigidity scheme only (:mod:`sd.dynamics.penalty`; None: the exact constraint):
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
