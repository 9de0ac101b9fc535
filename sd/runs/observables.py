"""Observables computed from trajectories (rotation period) and from solves (a body's
stresslet)."""

from __future__ import annotations

import math

import numpy as np
from scipy.interpolate import CubicHermiteSpline

from sd.bodies.stresslet import body_moment
from sd.dynamics.integrate import Trajectory
from sd.dynamics.solver import State

__all__ = ["rotation_period", "half_turn_times", "body_stresslet"]


def half_turn_times(traj: Trajectory, fiber: int = 0) -> np.ndarray:
    """Times at which θ of ``fiber`` crosses π/2 (mod π): the fiber stands upright.

    θ(t) is interpolated by the cubic Hermite spline through the saved (θ, Ω)
    pairs, so the crossing times are accurate to O(Δt⁴) between saves.
    """
    if not 0 <= fiber < traj.n_fibers:
        raise ValueError(f"fiber must be in [0, {traj.n_fibers - 1}], got {fiber!r}")
    th = traj.fiber_angle[:, fiber]
    w = traj.fiber_omega[:, fiber]
    spline = CubicHermiteSpline(traj.t, th, w)
    lo, hi = float(th.min()), float(th.max())
    k_lo = math.ceil((lo - math.pi / 2) / math.pi)
    k_hi = math.floor((hi - math.pi / 2) / math.pi)
    times: list[float] = []
    for k in range(k_lo, k_hi + 1):
        roots = spline.solve(math.pi / 2 + k * math.pi, extrapolate=False)
        times.extend(float(r) for r in roots)
    return np.sort(np.asarray(times))


def rotation_period(traj: Trajectory, fiber: int = 0) -> float:
    """Period of a full rotation of ``fiber`` (θ → θ − 2π) from θ(t).

    A fore–aft symmetric fiber returns to the same configuration after a half
    turn, so T = 2 × the mean spacing of successive upright crossings
    (:func:`half_turn_times`); at least two crossings are needed.
    """
    tc = half_turn_times(traj, fiber)
    if tc.size < 2:
        raise ValueError(
            f"trajectory too short for a period: {tc.size} upright crossing(s) of fiber "
            f"{fiber}; need >= 2, increase t_end"
        )
    return 2.0 * (tc[-1] - tc[0]) / (tc.size - 1)


def body_stresslet(state: State, body: np.ndarray, centers: np.ndarray) -> np.ndarray:
    """Particle stresslet of each body (n_bodies, 3, 3) from a solve's sphere quantities.

    :func:`sd.bodies.stresslet.body_moment` (Batchelor's stresslet over the spheres k of a body),
    with S_k the sphere's stresslet about its own centre (``state.stresslet``) and F_k the
    hydrodynamic force on it (``state.sphere_force``).  In a rigid fiber the F_k are
    balanced by the constraint forces; in the paper's scheme (:mod:`sd.dynamics.penalty`) by the
    inter-sphere forces, whose dipole so enters the fiber's stress.  ``body`` (N,) owner
    of each sphere (``System.body_of_sphere()``), ``centers`` (n_bodies, 2) the points the
    moments are taken about (any point gives the same S_b for a force-free body).
    """
    if state.sphere_force is None:
        raise ValueError("state carries no sphere forces (State.sphere_force is None)")
    body = np.asarray(body, dtype=np.int64)
    c = np.asarray(centers, dtype=float)[:, :2]
    nb = c.shape[0]
    d = np.zeros((body.size, 3))
    d[:, :2] = state.positions[:, :2] - c[body]
    f = np.zeros((body.size, 3))
    f[:, :2] = state.sphere_force
    return body_moment(state.stresslet, d, f, body, nb)
