r"""Independent 3D boundary-integral (BEM) reference for rigid bodies in Stokes flow.

A first-kind single-layer formulation (Pozrikidis 1992) with the free-space Stokeslet or
Blake's (1971) tensor for the no-slip plane y = 0, curved quadratic gmsh meshes graded
towards near contacts, Duffy singular and subdivision near-singular quadrature, dense LU.
Never imports :mod:`sd`.  Modules:

* :mod:`reference.bem.greens` — Stokeslet, Blake tensor;
* :mod:`reference.bem.mesh` — gmsh meshes of spheres/spheroids (z-mirror symmetric);
* :mod:`reference.bem.quadrature`, :mod:`reference.bem.assembly` — element rules and the
  collocation matrix;
* :mod:`reference.bem.solve` — the formulation, resistance and mobility problems;
* :mod:`reference.bem.problems` — spheres, spheroids, chains, pairs, sphere–wall,
  Richardson extrapolation.

Units and conventions as in CONVENTIONS.md (a = μ = 1, u∞ = γ̇ y e_x, θ from +x
counter-clockwise, Ω < 0 for tumbling).  Forces, torques and stresslets returned by the
solvers are those the fluid exerts *on* the bodies.
"""

from __future__ import annotations

from .problems import LEVELS, Extrapolated, chain_level, richardson
from .solve import BemSolver, Quadrature

__all__ = ["BemSolver", "Quadrature", "Extrapolated", "richardson", "chain_in_shear",
           "chain_in_shear_extrapolated"]


def chain_in_shear_extrapolated(
    n_spheres: int,
    spacing: float,
    angle: float,
    height: float | None = None,
    shear_rate: float = 1.0,
    levels: tuple[int, int, int] = LEVELS,
) -> tuple[Extrapolated, Extrapolated, Extrapolated]:
    """Like :func:`chain_in_shear` with ``mesh_level=None``, returning the Richardson
    records (value, observed order, level values) of U, V and Ω."""
    vals = [chain_level(n_spheres, spacing, angle, height, shear_rate, lv) for lv in levels]
    return tuple(richardson([v[k] for v in vals]) for k in range(3))  # type: ignore[return-value]


def chain_in_shear(
    n_spheres: int,
    spacing: float,
    angle: float,
    height: float | None = None,
    shear_rate: float = 1.0,
    mesh_level: int | None = None,
) -> tuple[float, float, float]:
    """Centroid velocity (U, V) and angular velocity Ω (about z) of a free rigid chain.

    A force- and torque-free straight chain of ``n_spheres`` unit spheres at centre
    spacing ``spacing`` (≥ 2.05 intended; > 2 required), axis at ``angle`` from +x in the
    x-y plane, in simple shear u∞ = γ̇ y e_x (γ̇ = ``shear_rate``): unbounded
    (``height=None``, centroid at the origin) or with its centroid at ``height`` above
    the no-slip plane y = 0 at rest (every sphere must clear the wall).
    ``mesh_level=None`` returns the value extrapolated in the mesh size from levels
    0, 1, 2 (Richardson with the observed order); an integer returns that level.
    """
    if n_spheres < 1:
        raise ValueError(f"n_spheres must be >= 1, got {n_spheres}")
    if n_spheres > 1 and not spacing > 2.0:
        raise ValueError(f"spacing must be > 2 (touching at 2), got {spacing}")
    if mesh_level is not None:
        return chain_level(n_spheres, spacing, angle, height, shear_rate, int(mesh_level))
    U, V, W = chain_in_shear_extrapolated(n_spheres, spacing, angle, height, shear_rate)
    return U.value, V.value, W.value
