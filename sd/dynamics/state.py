"""The solution of one configuration: :class:`State` (what :func:`sd.solve` returns)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["State"]


@dataclass
class State:
    """Instantaneous solution for one configuration.

    Body quantities are in-plane: velocities (x, y) and angular velocity about z.
    ``stresslet`` is the particle stresslet S of each sphere (N, 3, 3) in Batchelor's
    (1970) sense — the symmetric first moment of the traction the fluid exerts on it, so a
    free sphere in shear has S = +(20/3)π E∞ and the particles add (1/V) Σ S to the bulk
    stress (zero components outside the active set stay zero).
    """

    fiber_velocity: np.ndarray  # (n_fib, 2)
    fiber_omega: np.ndarray  # (n_fib,)
    sphere_velocity: np.ndarray  # (n_free, 2)
    sphere_omega: np.ndarray  # (n_free,)
    body_velocity: np.ndarray  # (n_bodies, 2), fibers then free spheres
    body_omega: np.ndarray  # (n_bodies,)
    positions: np.ndarray  # (N, 3) sphere centres
    stresslet: np.ndarray  # (N, 3, 3)
    body_velocity_3d: np.ndarray | None = None  # (n_bodies, 6) when monolayer=False
    #: walls only: hydrodynamic force (Fx, Fy) the fluid exerts on the lower / upper wall
    wall_force: np.ndarray | None = None  # (2, 2)
    #: walls only: hydrodynamic torque Tz on each wall about the point of its row's centre
    #: line (y = −1, y = H + 1) below/above the mean centroid x of the mobile bodies
    #: (CONVENTIONS.md); it includes the particle-free cell's background (wall spheres
    #: held against rotation), :func:`sd.boundaries.rows.empty_cell_torque`
    wall_torque: np.ndarray | None = None  # (2,)
    #: periodic plane cell only: the normal force F_y the fluid exerts on both walls
    #: together, per cell (the per-wall value is NaN there: a periodic cell leaves the mean
    #: pressure free); by momentum balance it is Σ F_y of the bodies on the fluid, zero for
    #: force-free bodies (CONVENTIONS.md: y up from the lower wall)
    wall_normal_force_total: float | None = None
    #: walls only: eta_r = sigma_xy / sigma_xy(particle-free cell), sigma_xy = F_x^W / A_W
    viscosity: float | None = None
    #: walls: eta_r from the sphere stresslets (volume-average stress theorem), V = H Lx Lz;
    #: sheared box (Lees–Edwards): eta_r = 1 + Σ_b S_b,xy / (V γ̇) with the body stresslets
    #: ``body_stresslet`` and V = Lx Ly Lz
    viscosity_stresslet: float | None = None
    #: particle stresslet of each body (n_bodies, 3, 3), Batchelor's sign as ``stresslet``:
    #: Σ over its spheres of S_i + sym((x_i − X_b) F_i), F_i the hydrodynamic force on
    #: sphere i and X_b the body centroid (for a rigid fiber the force dipole of the
    #: internal constraint forces is most of it; a free force-free sphere has S_b = S_i)
    body_stresslet: np.ndarray | None = None
    #: walls only: the wall-sphere centres used (2 n_per_wall, 3)
    wall_positions: np.ndarray | None = None
    #: hydrodynamic force (x, y) the fluid exerts on each mobile sphere (N, 2); with the
    #: stresslets it gives a body's stresslet (:func:`sd.runs.observables.body_stresslet`)
    sphere_force: np.ndarray | None = None
    #: hydrodynamic torque T_z the fluid exerts on each mobile sphere (N,)
    sphere_torque: np.ndarray | None = None
    #: how the dense system was solved: {"route": "factor" | "schur" | "mixed" | "inverse"},
    #: for the mixed-precision route also its refinement "steps" and final
    #: "backward_error", and "fallback" when it stalled and the float64 route solved
    solve_info: dict | None = None
