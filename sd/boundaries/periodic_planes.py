r"""Smooth no-slip planes, periodic along them: the cell of ``sd.Walls(..., model="plane",
length=Lx, depth=Lz)``.

Two planes y = 0 and y = H moving at ∓U, the cell periodic in x with L_x and in z with L_z
(the monolayer replicated in z as in the paper's cell).  Everything but the far field is the
plane model's (:mod:`sd.boundaries.planes`):

* ambient flow: the Couette flow, exact on the planes;
* near field: the exact sphere–plane resistance minus the far field's own one-sphere–one-plane
  share (the RPB self term, which is what the periodic far field holds of it too), and pair
  lubrication at the nearest periodic image;
* observables: the reciprocal-theorem wall shear force per cell (A_W = L_x L_z), η_r from it
  and from the bodies' stresslets — the two agree for force- and torque-free bodies.

The far field is :func:`sd.farfield.periodic_slab.periodic_plane_mobility`: RPB at the
nearest image plus the exact periodic two-wall point-force remainder (Ewald split, error
``tol``; for a monolayer of ≥ 40 spheres tabulated once per cell,
:mod:`sd.farfield.periodic_table`, ``method``).  Normal force and torque: a periodic cell
leaves the mean pressure free, so the normal force on one wall is not defined; the sum
over both walls per cell is exactly −Σ F_y of the bodies (a uniform auxiliary flow), zero
for force-free bodies, and is what a periodic cell reports
(``State.wall_normal_force_total``).  The per-wall normal force and the wall torque are NaN,
as for isolated planes.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from sd.boundaries.planes import Planes
from sd.farfield.periodic_slab import DEFAULT_TOL, SlabSplit, choose_split, periodic_plane_mobility

if TYPE_CHECKING:
    from sd.bodies.system import System
    from sd.boundaries.base import SolveContext
    from sd.dynamics.state import State

__all__ = ["PeriodicPlanes", "NAME", "applies", "build"]


@dataclass(frozen=True)
class PeriodicPlanes(Planes):
    """Two no-slip planes periodic along them (module docstring); ``split`` the far field's
    Ewald parameters (None: :func:`sd.farfield.periodic_slab.choose_split` at ``tol``)."""

    tol: float = DEFAULT_TOL
    split: SlabSplit | None = field(default=None)
    #: How Q is computed (:func:`sd.farfield.periodic_slab.remainder`): "auto", "ewald",
    #: "table".
    method: str = "auto"
    name = "periodic planes"

    @property
    def cell(self) -> np.ndarray:
        """(L_x, 1e9, L_z): periodic along the planes; the y "period" is far beyond the gap
        (the minimum-image and periodic-tree code then never wraps y)."""
        return np.array([self.walls.length, 1e9, self.walls.depth])

    def the_split(self) -> SlabSplit:
        """The Ewald split in use."""
        if self.split is not None:
            return self.split
        w = self.walls
        return choose_split(w.gap, w.length, w.depth, self.tol)

    def mobility(self, x: np.ndarray, components: np.ndarray, monolayer: bool,
                 t: float) -> np.ndarray:
        """RPB at the nearest image + the periodic two-wall remainder."""
        w = self.walls
        return periodic_plane_mobility(x, w.gap, w.length, w.depth, components,
                                       self.the_split(), self.method)

    def observe(self, ctx: SolveContext, state: State) -> None:
        """The planes' observables, and the normal force on both walls per cell: by the
        fluid's momentum balance, Σ F_y of what acts on it (module docstring)."""
        super().observe(ctx, state)
        state.wall_normal_force_total = float(self.fluid_loads(ctx)[1][:, 1].sum())

    def pair_rules(self, t: float) -> dict:
        """Periodic in x and z; each pair once at its nearest image."""
        return {"box": self.cell, "nearest_image_only": True, "shear": 0.0}


#: The model's name in :data:`sd.boundaries.MODELS`.
NAME = "periodic planes"


def applies(system: System) -> bool:
    """Planes given a ``length``: periodic."""
    w = system.walls
    return w is not None and w.model == "plane" and w.periodic


def build(system: System) -> PeriodicPlanes:
    """The model of ``system``."""
    return PeriodicPlanes(system.walls, type(system.flow)(system.walls.shear_rate))
