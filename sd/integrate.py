r"""Time integration of rigid-body positions and orientations.

The state is each body's centroid X_b (x, y) and angle θ_b; sphere positions
are rebuilt from it at every stage, so fibers stay exactly rigid and straight
(no correction scheme needed, unlike the paper's spring/torque method), and θ
is integrated directly (dθ_b/dt = Ω_b,z), which keeps θ(t) continuous.

Schemes: classical RK4 (default, order 4), AB2 (order 2, started with one RK4
step) and forward Euler (order 1).
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from sd.solver import solve_configuration
from sd.system import OverlapError, System, as_bool

__all__ = ["Trajectory", "SimulationError", "simulate", "step_sizes", "METHODS"]

METHODS = ("rk4", "ab2", "euler")


@dataclass
class Trajectory:
    """Saved states of a run: times, body centres, angles and angular velocities."""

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
    #: walls only: relative viscosity from the particle stresslets (nt,)
    viscosity_stresslet: np.ndarray | None = None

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

    def save_npz(self, path: str) -> None:
        """Write the trajectory to a NumPy ``.npz`` file (atomically: temp file + rename)."""
        import os

        tmp = f"{path}.tmp.npz"
        extra = {k: getattr(self, k) for k in self.WALL_FIELDS if getattr(self, k) is not None}
        np.savez(
            tmp,
            t=self.t,
            body_center=self.body_center,
            body_angle=self.body_angle,
            body_omega=self.body_omega,
            n_fibers=self.n_fibers,
            **extra,
        )
        os.replace(tmp, path)

    @classmethod
    def load_npz(cls, path: str) -> Trajectory:
        """Read a trajectory written by :meth:`save_npz`."""
        with np.load(path) as d:
            extra = {k: d[k] for k in cls.WALL_FIELDS if k in d}
            return cls(t=d["t"], body_center=d["body_center"], body_angle=d["body_angle"],
                       body_omega=d["body_omega"], n_fibers=int(d["n_fibers"]), **extra)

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
    checkpoint_every: int, progress: object,
) -> None:
    if not isinstance(system, System):
        raise ValueError(f"system must be an sd.System, got {type(system).__name__}")
    for name, v in (("t_end", t_end), ("dt", dt)):
        if (isinstance(v, bool) or not isinstance(v, (int, float, np.floating))
                or not math.isfinite(v) or v <= 0):
            raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
    if dt > t_end:
        raise ValueError(f"dt must be <= t_end, got dt={dt!r} > t_end={t_end!r}")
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
) -> Trajectory:
    """Integrate the bodies of ``system`` from t = 0 to ``t_end`` with step ``dt``.

    The run ends exactly at ``t_end``: when ``t_end`` is not a multiple of ``dt``
    the last step is shorter (AB2 uses its variable-step form there).
    ``lubrication`` as in :func:`sd.solve` (default on).

    Nothing is lost on interruption: Ctrl-C (KeyboardInterrupt) ends the run and
    returns the trajectory up to the last completed step (``meta["interrupted"]``),
    and with ``checkpoint="run.npz"`` the saved states are also written there every
    ``checkpoint_every`` steps and at the end (:meth:`Trajectory.load_npz` reads it).

    Faults never produce silent numbers: after each step the separations between
    different bodies are checked, and an overlap, a singular matrix or a non-finite
    velocity stops the run with :class:`SimulationError` naming the cause and the
    time; its ``trajectory`` (also written to the checkpoint) ends at the last good
    step.

    ``progress=True`` prints a progress line to stderr about every 5 s of wall
    time; a callable is called as ``progress(t, t_end)`` after each step.
    """
    _validate(system, t_end, dt, method, save_every, checkpoint_every, progress)
    lubrication = as_bool("lubrication", lubrication)
    steps = step_sizes(float(t_end), float(dt))
    n_steps = steps.size
    nb = system.n_bodies

    walls = system.walls is not None

    def rhs(c: np.ndarray, a: np.ndarray, t: float) -> tuple[np.ndarray, np.ndarray, dict]:
        st = solve_configuration(system, c, a, lubrication, t=t)
        obs = {"omega": st.body_omega}
        if walls:
            obs.update(wall_force=st.wall_force, wall_torque=st.wall_torque,
                       viscosity=st.viscosity, viscosity_stresslet=st.viscosity_stresslet)
        if not all(np.all(np.isfinite(v)) for v in (st.body_velocity, *obs.values())):
            raise FloatingPointError("the solve returned non-finite velocities or forces")
        return st.body_velocity, st.body_omega, obs

    c = system.body_centers().copy()
    a = system.body_angles().copy()
    # saved states; Ω (and the wall observables) at a saved state come from the next
    # step's first stage (ws lags ts by one)
    ts, cs, as_, ws = [0.0], [c.copy()], [a.copy()], []
    meta = {"dt": dt, "method": method, "lubrication": lubrication, "interrupted": False}

    def snapshot(final_omega: bool = True) -> Trajectory:
        om = list(ws)
        n = len(ts)
        if len(om) < n and final_omega:
            try:
                om.append(rhs(cs[-1], as_[-1], ts[-1])[2])
            except Exception:  # the last saved state itself cannot be solved
                n -= 1
        n = min(n, len(om))
        extra = {}
        if walls:
            shapes = {"wall_force": (2, 2), "wall_torque": (2,), "viscosity": (),
                      "viscosity_stresslet": ()}
            extra = {k: np.asarray([o[k] for o in om[:n]], dtype=float).reshape(-1, *shp)
                     for k, shp in shapes.items()}
        return Trajectory(t=np.asarray(ts[:n]), body_center=np.asarray(cs[:n]),
                          body_angle=np.asarray(as_[:n]),
                          body_omega=np.asarray([o["omega"] for o in om[:n]],
                                                dtype=float).reshape(-1, nb),
                          n_fibers=len(system.fibers), meta=dict(meta), **extra)

    prev: tuple[np.ndarray, np.ndarray] | None = None
    h_prev = float(dt)
    t = 0.0
    t0 = last = time.perf_counter()
    try:
        for step, h in enumerate(steps):
            try:
                k1 = rhs(c, a, t)
                if len(ws) < len(ts):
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
                system.check_overlaps(c_new, a_new)
            except (ValueError, FloatingPointError, np.linalg.LinAlgError) as exc:
                meta["error"] = f"{type(exc).__name__}: {exc}"
                traj = snapshot()
                if checkpoint:
                    traj.save_npz(checkpoint)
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
            c, a = c_new, a_new
            prev, h_prev = k1, h
            t = float(t_end) if step == n_steps - 1 else t + h
            if (step + 1) % save_every == 0 or step == n_steps - 1:
                ts.append(t)
                cs.append(c.copy())
                as_.append(a.copy())
            if checkpoint and (step + 1) % checkpoint_every == 0:
                snapshot().save_npz(checkpoint)
            if callable(progress):
                progress(t, t_end)
            elif progress and time.perf_counter() - last > 5.0:
                last = time.perf_counter()
                print(
                    f"  sd.simulate: t = {t:.4g} / {t_end:.4g} "
                    f"({time.perf_counter() - t0:.1f} s)",
                    file=sys.stderr,
                    flush=True,
                )
    except KeyboardInterrupt:
        meta["interrupted"] = True
        print(f"  sd.simulate: interrupted at t = {ts[-1]:.4g}; returning the run so far",
              file=sys.stderr, flush=True)
    traj = snapshot()
    if checkpoint:
        traj.save_npz(checkpoint)
    return traj
