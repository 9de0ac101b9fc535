r"""A triply periodic box without shear: the Ewald-summed far field (Beenakker 1986;
:func:`sd.farfield.ewald.ewald_mobility`), the minimum image in the pair search.

Body centres are wrapped into the primary cell [0, L_x) × [0, L_y) when the system is
built (a fiber as a whole, by its centroid).  A body must be shorter than L_x and L_y (it
would overlap its own image when it turns) and the lubrication cut-off below L/2 (the
pair search takes the nearest image only).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from sd.boundaries.base import Boundary

if TYPE_CHECKING:
    from sd.bodies.system import Box, Fiber, SimpleShear, Sphere, System

__all__ = ["PeriodicBox", "ewald_far_field"]


def ewald_far_field(x: np.ndarray, cell: np.ndarray, tolerance: float, components: np.ndarray,
                    monolayer: bool, strain_offset: float = 0.0) -> np.ndarray:
    """The Ewald-summed M∞ of the spheres ``x`` in the active ``components`` (the monolayer
    set is built directly; the full set is taken from the 11 n grand matrix)."""
    from sd.farfield.ewald import ewald_mobility

    M = ewald_mobility(x, cell, tol=tolerance, components="monolayer" if monolayer else None,
                       strain_offset=strain_offset)
    return M if monolayer else M[np.ix_(components, components)]


@dataclass(frozen=True)
class PeriodicBox(Boundary):
    """The periodic cell ``box`` with the system's (zero) flow; Ewald sums to ``tolerance``."""

    box: Box
    shear: SimpleShear
    tolerance: float
    name = "periodic box"

    @property
    def flow(self) -> SimpleShear:
        """The imposed shear (rate 0 in an orthorhombic box)."""
        return self.shear

    @property
    def cell(self) -> np.ndarray:
        """(L_x, L_y, L_z)."""
        return self.box.lengths

    def validate(self, fibers: tuple[Fiber, ...], spheres: tuple[Sphere, ...], system: System
                 ) -> tuple[tuple[Fiber, ...], tuple[Sphere, ...]]:
        """Bodies fit the periodic cell; the cut-off sees one image; centres wrapped."""
        L = self.box.lengths
        for i, f in enumerate(fibers):
            length = f.length
            if length > min(L[0], L[1]):
                raise ValueError(
                    f"System.fibers[{i}]: a fiber of length {length:g} does not fit the periodic "
                    f"box (lx, ly) = ({L[0]:g}, {L[1]:g}): it would overlap its own image "
                    "when it turns; use a box with lx, ly >= the fiber length"
                )
        if system.lubrication_cutoff >= 0.5 * L.min():
            raise ValueError(
                f"System.lubrication_cutoff = {system.lubrication_cutoff:g} must be < half the "
                f"smallest box length ({0.5 * L.min():g}): pairs would need more than the "
                "nearest image; enlarge the box or lower the cut-off"
            )
        Lxy = L[:2]
        fibers = tuple(replace(f, center=tuple(np.mod(f.center, Lxy).tolist())) for f in fibers)
        spheres = tuple(replace(s, center=tuple(np.mod(s.center, Lxy).tolist()))
                        for s in spheres)
        return fibers, spheres

    def mobility(self, x: np.ndarray, components: np.ndarray, monolayer: bool,
                 t: float) -> np.ndarray:
        """The Ewald sum on the cell's lattice at time ``t`` (sheared: its offset s(t))."""
        return ewald_far_field(x, self.cell, self.tolerance, components, monolayer,
                               self.strain_offset(t))


#: The model's name in :data:`sd.boundaries.MODELS`.
NAME = "periodic box"


def applies(system: System) -> bool:
    """Whether ``system``'s fields describe this model."""
    return system.box is not None and system.flow.rate == 0.0


def build(system: System) -> PeriodicBox:
    """The model of ``system``."""
    return PeriodicBox(system.box, system.flow, system.ewald_tolerance)
