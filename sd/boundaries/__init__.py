"""Boundary models: how the fluid around the bodies is bounded.

Each model is one module implementing :class:`sd.boundaries.base.Boundary` and registering
itself here with :func:`register`; :func:`resolve` turns a validated :class:`sd.System`'s
public fields (``walls``, ``box``, ``flow``) into exactly one of them (``System.boundary``).
The solver and the integrators only ever talk to that object.

=====================  =======================================  ===========================
model                  System                                   module
=====================  =======================================  ===========================
the paper's row cell   ``walls=sd.Walls(...)``                  :mod:`sd.boundaries.rows`
periodic planes        ``walls=sd.Walls(..., model="plane",     :mod:`sd.boundaries.periodic_planes`
                       length=Lx, depth=Lz)``
smooth planes          ``walls=sd.Walls(..., model="plane")``,  :mod:`sd.boundaries.planes`
                       ``walls=sd.PlaneWall(...)``
Lees–Edwards cell      ``box=sd.Box(...)``, ``flow`` shear > 0  :mod:`sd.boundaries.lees_edwards`
periodic box (Ewald)   ``box=sd.Box(...)``, no shear            :mod:`sd.boundaries.box`
unbounded fluid        neither                                  :mod:`sd.boundaries.unbounded`
=====================  =======================================  ===========================

A new model is a new module with a :func:`register` call, imported at the end of this file;
nothing in the solver changes.
"""

from __future__ import annotations

from collections.abc import Callable
from types import ModuleType
from typing import TYPE_CHECKING

from sd.boundaries import box, lees_edwards, periodic_planes, planes, rows, unbounded
from sd.boundaries.base import Boundary

if TYPE_CHECKING:
    from sd.bodies.system import System

__all__ = ["Boundary", "MODELS", "register", "resolve"]

#: The models in the order they are tried: (name, applies to a system, build).  Each model
#: module exports ``NAME``, ``applies(system)`` and ``build(system)``.
MODELS: list[tuple[str, Callable[[System], bool], Callable[[System], Boundary]]] = []


def register(module: ModuleType, first: bool = False) -> None:
    """Add the boundary model of ``module`` (its ``NAME``, ``applies`` and ``build``); tried
    after the ones registered before it (``first=True``: before them)."""
    if any(m[0] == module.NAME for m in MODELS):
        raise ValueError(f"a boundary model named {module.NAME!r} is already registered")
    entry = (module.NAME, module.applies, module.build)
    if first:
        MODELS.insert(0, entry)
    else:
        MODELS.append(entry)


def resolve(system: System) -> Boundary:
    """The one boundary model the fields of ``system`` describe."""
    for _, applies, build in MODELS:
        if applies(system):
            return build(system)
    raise ValueError("no boundary model applies to this System (walls, box, flow)")


# the models, most specific first
for _module in (rows, periodic_planes, planes, lees_edwards, box, unbounded):
    register(_module)
