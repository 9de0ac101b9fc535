r"""Time integration of rigid-body positions and orientations: :func:`sd.simulate`.

The state is each body's centroid X_b (x, y) and angle θ_b; sphere positions
are rebuilt from it at every stage, so fibers stay exactly rigid and straight
(no correction scheme needed, unlike the paper's spring/torque method), and θ
is integrated directly (dθ_b/dt = Ω_b,z), which keeps θ(t) continuous.

Schemes (:class:`ExactRigid`): classical RK4 (default, order 4), AB2 (order 2, started
with one RK4 step) and forward Euler (order 1).  The paper's penalty scheme is the other
:class:`sd.dynamics.stepping.Stepper` (:mod:`sd.dynamics.penalty`); both run in the one
stepping core :func:`sd.dynamics.stepping.run_steps`.

Restart: every trajectory :func:`simulate` returns or checkpoints carries a
:class:`RunState` (``Trajectory.state``: step count, time, centres, angles and, for
AB2, the previous right-hand side), written to and read from ``.npz`` with the
trajectory.  ``simulate(..., resume=trajectory)`` continues that run with the same
step sequence, so the continued run is bit-identical to an uninterrupted one.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from sd.bodies.system import System, as_bool
from sd.dynamics.solver import solve_configuration
from sd.dynamics.stepping import Cursor, Stepper, check_resume, run_steps
from sd.dynamics.trajectory import (  # noqa: F401  (the historical sd.integrate names)
    CheckpointError,
    CheckpointWarning,
    RunState,
    SimulationError,
    Trajectory,
    load_checkpoint,
    previous_checkpoint,
    step_sizes,
)

if TYPE_CHECKING:
    from sd.dynamics.penalty import PaperRigidity

__all__ = ["Trajectory", "RunState", "SimulationError", "simulate", "step_sizes", "METHODS",
           "CheckpointError", "CheckpointWarning", "load_checkpoint", "previous_checkpoint",
           "ExactRigid"]

METHODS = ("rk4", "ab2", "euler")


class ExactRigid(Stepper):
    """Every fiber a rigid body (the solver projects onto rigid-body motions), stepped by
    ``method`` (RK4, AB2, Euler).  The lagged state is AB2's: (previous right-hand side
    (velocities, Ω) or None, previous step length)."""

    hint = "a smaller dt (or a min_gap > 0) may avoid it"

    def __init__(self, system: System, method: str, lubrication: bool) -> None:
        self.system = system
        self.method = method
        self.lubrication = lubrication
        # what the boundary model adds to each saved state (wall force, η_r, …), and which
        # of it must be finite
        self.series = tuple(system.boundary.series)
        self.checked = system.boundary.finite_series

    def rhs(self, c: np.ndarray, a: np.ndarray, t: float) -> tuple[np.ndarray, np.ndarray, dict]:
        """(body velocities, Ω, observables) at a configuration."""
        st = solve_configuration(self.system, c, a, self.lubrication, t=t)
        obs = {"omega": st.body_omega}
        obs.update({k: getattr(st, k) for k in self.series})
        checked = (st.body_velocity, st.body_omega, *(obs[k] for k in self.checked))
        if not all(np.all(np.isfinite(v)) for v in checked):
            raise FloatingPointError("the solve returned non-finite velocities or forces")
        return st.body_velocity, st.body_omega, obs

    def initial_lag(self, dt: float) -> Any:
        """No previous right-hand side yet."""
        return (None, dt)

    def resume_lag(self, state: RunState, dt: float) -> Any:
        """AB2's stored right-hand side and step."""
        prev = None
        if state.prev_velocity is not None:
            prev = (state.prev_velocity.copy(), state.prev_omega.copy())
        return (prev, float(dt if state.h_prev is None else state.h_prev))

    def step(self, cur: Cursor, h: float, record: Callable[[dict], None]
             ) -> tuple[np.ndarray, np.ndarray, Any]:
        """One step of the method."""
        c, a, t = cur.centers, cur.angles, cur.t
        prev, h_prev = cur.lag
        k1 = self.rhs(c, a, t)
        record(k1[2])
        if self.method == "euler":
            c_new, a_new = c + h * k1[0], a + h * k1[1]
        elif self.method == "ab2" and prev is not None:
            # variable-step Adams-Bashforth 2 (h = h_prev except a short last step)
            b0, b1 = 1.0 + 0.5 * h / h_prev, -0.5 * h / h_prev
            c_new = c + h * (b0 * k1[0] + b1 * prev[0])
            a_new = a + h * (b0 * k1[1] + b1 * prev[1])
        else:  # rk4, and the first step of ab2
            k2 = self.rhs(c + 0.5 * h * k1[0], a + 0.5 * h * k1[1], t + 0.5 * h)
            k3 = self.rhs(c + 0.5 * h * k2[0], a + 0.5 * h * k2[1], t + 0.5 * h)
            k4 = self.rhs(c + h * k3[0], a + h * k3[1], t + h)
            c_new = c + h / 6.0 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            a_new = a + h / 6.0 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        return c_new, a_new, ((k1[0], k1[1]), h)

    def observe(self, centers: np.ndarray, angles: np.ndarray, t: float, lag: Any) -> dict:
        """The observables of the right-hand side there."""
        return self.rhs(centers, angles, t)[2]

    def shift(self, lag: Any, jump: np.ndarray) -> Any:
        """AB2's stored velocities jump with the bodies' (a re-entered body in a
        Lees–Edwards cell moves at the lab velocity of its new image)."""
        prev, h = lag
        return ((prev[0] + jump, prev[1]), h)

    def state_fields(self, lag: Any) -> dict:
        """AB2's previous right-hand side (None before the first step)."""
        prv, hp = lag
        return {"prev_velocity": None if prv is None else prv[0].copy(),
                "prev_omega": None if prv is None else prv[1].copy(),
                "h_prev": None if prv is None else hp}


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
    saved centres are these wrapped ones (:func:`sd.boundaries.lees_edwards.unwrap` gives the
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
    :class:`sd.PaperRigidity` with its parameters: the paper's scheme (:mod:`sd.dynamics.penalty`),
    every sphere moving freely, held by inter-sphere forces and restoring torques and
    re-placed on a straight line after every step (methods "euler" and "rk4"; use "euler":
    RK4's stages see chains the correction has not closed, see :mod:`sd.dynamics.penalty`).
    """
    _validate(system, t_end, dt, method, save_every, checkpoint_every, progress, t_start)
    from sd.dynamics.penalty import resolve_rigidity

    paper = resolve_rigidity(rigidity)
    lubrication = as_bool("lubrication", lubrication)
    if max_steps is not None and (isinstance(max_steps, bool) or not isinstance(max_steps, int)
                                  or max_steps < 0):
        raise ValueError(f"max_steps must be None or an integer >= 0, got {max_steps!r}")
    if meta is not None and not isinstance(meta, dict):
        raise ValueError(f"meta must be a dict or None, got {type(meta).__name__}")
    if paper is not None:
        from sd.dynamics.penalty import PAPER_METHODS, PaperStepper

        if method not in PAPER_METHODS:
            raise ValueError(f"method must be one of {PAPER_METHODS} with rigidity='paper' "
                             f"(the lagged loads leave AB2 no consistent history), got "
                             f"{method!r}")
        stepper: Stepper = PaperStepper(system, paper, lubrication, method)
    else:
        stepper = ExactRigid(system, method, lubrication)
    state0 = None
    if resume is not None:
        state0 = check_resume(system, resume, t_end, dt, method, lubrication, save_every,
                              t_start, initial)
        theirs = getattr(state0, "rigidity", None)
        mine = None if paper is None else paper.tag
        if theirs != mine and mine is None:
            raise ValueError(f"resume: the checkpoint is a run of the paper's rigidity scheme "
                             f"({theirs}); resume it with that rigidity")
        if theirs != mine:
            raise ValueError(f"resume: rigidity must be the resumed run's "
                             f"({theirs or 'exact'}), got {mine}")
    return run_steps(system, stepper, t_end, dt, method, lubrication, save_every, progress,
                     checkpoint, checkpoint_every, t_start=t_start, initial=initial,
                     resume=resume, state0=state0, max_steps=max_steps, meta=meta)
