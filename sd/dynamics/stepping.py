r"""The one stepping core of :func:`sd.simulate`: the loop over steps, saved states,
checkpoints, faults, interrupts and progress, shared by every rigidity scheme.

A scheme is a :class:`Stepper`: it advances (centroids, angles, its own lagged state) by
one step and says what it observes at a state; everything else is here, once:

* the step sequence (:func:`sd.dynamics.trajectory.step_sizes`): the run ends exactly at
  t_end;
* after each step the bodies are checked for overlaps (at the new time) and moved back
  into a periodic cell by the boundary model (:meth:`sd.boundaries.base.Boundary.rewrap`,
  the velocity jump handed to the scheme's lagged state);
* saved states every ``save_every`` steps; a state's observables (Ω and the boundary
  model's series: wall force, η_r, …) come from the next step's first stage;
* checkpoints every ``checkpoint_every`` steps and at the end (atomic, the previous
  generation kept), each carrying the :class:`sd.dynamics.trajectory.RunState` a resume
  continues bit-identically;
* a fault (overlap, singular matrix, non-finite values) raises
  :class:`sd.dynamics.trajectory.SimulationError` with the trajectory up to the last good
  step; Ctrl-C returns the run so far.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from sd.bodies.system import OverlapError
from sd.dynamics.trajectory import RunState, SimulationError, Trajectory, step_sizes

if TYPE_CHECKING:
    from sd.bodies.system import System

__all__ = ["Cursor", "Stepper", "check_resume", "run_steps"]


@dataclass(frozen=True)
class Cursor:
    """Where a run stands: ``step`` steps done, time ``t``, the bodies' ``centers``
    (n_bodies, 2) and ``angles`` (n_bodies,), and the scheme's lagged state ``lag`` (what
    its next step takes from the previous one).  Replaced as a whole after each step, so an
    interrupt never sees half of it."""

    step: int
    t: float
    centers: np.ndarray
    angles: np.ndarray
    lag: Any = None


class Stepper:
    """One scheme of keeping bodies rigid and advancing them (see the module docstring).

    ``label`` names the run in messages, ``hint`` says what may avoid a fault.
    """

    label = "sd.simulate"
    progress_label = "sd.simulate"
    hint = "a smaller dt may avoid it"

    def initial_lag(self, dt: float) -> Any:
        """The lagged state of a fresh run."""
        return None

    def resume_lag(self, state: RunState, dt: float) -> Any:
        """The lagged state a checkpoint's :class:`RunState` carries."""
        return None

    def step(self, cur: Cursor, h: float, record: Callable[[dict], None]
             ) -> tuple[np.ndarray, np.ndarray, Any]:
        """Advance ``cur`` by ``h``: the new (centres, angles, lag).  ``record(obs)`` is
        called with the observables of the step's first stage (the state ``cur``) as soon as
        they are known."""
        raise NotImplementedError

    def observe(self, centers: np.ndarray, angles: np.ndarray, t: float, lag: Any) -> dict:
        """The observables at a state (what a step from there would record)."""
        raise NotImplementedError

    def shift(self, lag: Any, jump: np.ndarray) -> Any:
        """The lagged state after the bodies' lab velocities jumped by ``jump`` (n_bodies,
        2) because a periodic cell moved them to another image."""
        return lag

    def state_fields(self, lag: Any) -> dict:
        """The scheme's own :class:`RunState` fields for a checkpoint."""
        return {}

    def meta(self) -> dict:
        """The scheme's own entries of the trajectory's ``meta``."""
        return {}


def check_resume(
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


def run_steps(
    system: System,
    stepper: Stepper,
    t_end: float,
    dt: float,
    method: str,
    lubrication: bool,
    save_every: int,
    progress: bool | Callable[[float, float], None],
    checkpoint: str | None,
    checkpoint_every: int,
    *,
    t_start: float,
    initial: tuple[np.ndarray, np.ndarray] | None,
    resume: Trajectory | None,
    state0: RunState | None,
    max_steps: int | None,
    meta: dict | None,
) -> Trajectory:
    """Run ``stepper`` from ``t_start`` (or the checkpoint ``resume``, whose checked
    :class:`RunState` is ``state0``) to ``t_end`` (module docstring; the arguments are
    those of :func:`sd.simulate`, validated there)."""
    nb = system.n_bodies
    series = system.boundary.series
    if state0 is not None:
        t_start = state0.t_start
    t_start = float(t_start)
    steps = step_sizes(float(t_end) - t_start, float(dt))
    n_steps = steps.size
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
        cur = Cursor(0, t_start, c, a, stepper.initial_lag(float(dt)))
        # saved states (t, centres, angles); the observables at a saved state come from
        # the next step's first stage (ws lags saved by one)
        saved = [(t_start, c.copy(), a.copy())]
        ws: list[dict] = []
    else:
        cur = Cursor(state0.step, float(state0.t), state0.centers.copy(),
                     state0.angles.copy(), stepper.resume_lag(state0, float(dt)))
        r = resume
        saved = [(float(r.t[i]), r.body_center[i].copy(), r.body_angle[i].copy())
                 for i in range(r.t.size)]
        ws = []
        for i in range(r.t.size):
            o = {"omega": r.body_omega[i].copy()}
            o.update({k: getattr(r, k)[i] for k in series if getattr(r, k) is not None})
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
        done, t_cur = cur.step, cur.t
        if is_save(done) and saved[-1][0] != t_cur:
            saved.append((t_cur, cur.centers.copy(), cur.angles.copy()))  # interrupted
        om = list(ws)
        n = len(saved)
        if len(om) < n:
            try:
                om.append(stepper.observe(saved[-1][1], saved[-1][2], saved[-1][0], cur.lag))
            except Exception:  # the last saved state itself cannot be solved
                n -= 1
        n = min(n, len(om))
        extra = {k: np.asarray([o[k] for o in om[:n]], dtype=float).reshape(-1, *shp)
                 for k, shp in series.items()}
        state = RunState(step=done, t=t_cur, centers=cur.centers.copy(),
                         angles=cur.angles.copy(), t_start=t_start, t_end=float(t_end),
                         dt=float(dt), method=method, lubrication=lubrication,
                         save_every=save_every, **stepper.state_fields(cur.lag))
        m = dict(run_meta, steps_done=done, complete=done == n_steps, **stepper.meta())
        return Trajectory(t=np.asarray([s[0] for s in saved[:n]], dtype=float),
                          body_center=np.asarray([s[1] for s in saved[:n]],
                                                 dtype=float).reshape(-1, nb, 2),
                          body_angle=np.asarray([s[2] for s in saved[:n]],
                                                dtype=float).reshape(-1, nb),
                          body_omega=np.asarray([o["omega"] for o in om[:n]],
                                                dtype=float).reshape(-1, nb),
                          n_fibers=len(system.fibers), meta=m, state=state, **extra)

    def record(obs: dict) -> None:
        if len(ws) < len(saved):
            ws.append(obs)

    step0 = cur.step
    last_step = n_steps if max_steps is None else min(n_steps, step0 + max_steps)
    t0 = last = time.perf_counter()
    try:
        for step in range(step0, last_step):
            t = cur.t
            h = float(steps[step])
            try:
                c_new, a_new, lag = stepper.step(cur, h, record)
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
                    f"{stepper.label} stopped by {what} in the step from t = {t:.6g} to "
                    f"{t + h:.6g}: {exc}. {kept}; {stepper.hint}", traj, t_good) from exc
            t_new = float(t_end) if step == n_steps - 1 else t + h
            # a periodic cell may move centres back into it; the lab velocities jump alike
            c_new, jump = system.boundary.rewrap(c_new, t_new)
            if jump is not None:
                lag = stepper.shift(lag, jump)
            cur = Cursor(step + 1, t_new, c_new, a_new, lag)
            if is_save(step + 1):
                saved.append((t_new, c_new.copy(), a_new.copy()))
            if checkpoint and (step + 1) % checkpoint_every == 0:
                snapshot().save_checkpoint(checkpoint)
            if callable(progress):
                progress(t_new, t_end)
            elif progress and time.perf_counter() - last > 5.0:
                last = time.perf_counter()
                print(f"  {stepper.progress_label}: t = {t_new:.4g} / {t_end:.4g} "
                      f"({time.perf_counter() - t0:.1f} s)", file=sys.stderr, flush=True)
    except KeyboardInterrupt:
        run_meta["interrupted"] = True
        print(f"  sd.simulate: interrupted at t = {cur.t:.4g}; returning the run so far",
              file=sys.stderr, flush=True)
    traj = snapshot()
    if checkpoint:
        traj.save_checkpoint(checkpoint)
    return traj
