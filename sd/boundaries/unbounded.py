"""Unbounded fluid: the imposed simple shear at infinity and the Rotne–Prager FTS far field
(Durlofsky, Brady & Bossis 1987; :func:`sd.farfield.mobility.grand_mobility`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from sd.boundaries.base import Boundary
from sd.farfield.mobility import grand_mobility

if TYPE_CHECKING:
    from sd.bodies.system import SimpleShear, System

__all__ = ["Unbounded"]


@dataclass(frozen=True)
class Unbounded(Boundary):
    """Unbounded fluid in the imposed shear ``shear`` (u∞ = γ̇ y e_x)."""

    shear: SimpleShear
    name = "unbounded"

    @property
    def flow(self) -> SimpleShear:
        """The imposed shear."""
        return self.shear

    def mobility(self, x: np.ndarray, components: np.ndarray, monolayer: bool,
                 t: float) -> np.ndarray:
        """M∞ of unbounded fluid (no time dependence)."""
        return grand_mobility(x, components=components)


#: The model's name in :data:`sd.boundaries.MODELS`.
NAME = "unbounded"


def applies(system: System) -> bool:
    """Whether ``system``'s fields describe this model."""
    return system.walls is None and system.box is None


def build(system: System) -> Unbounded:
    """The model of ``system``."""
    return Unbounded(system.flow)
