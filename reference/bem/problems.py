r"""Ready-made BEM problems: spheres, spheroids, straight chains, sphere pairs, sphere–wall.

Every function takes a ``level`` (mesh level ℓ, sizes ∝ 2^(−ℓ/2), see
:mod:`reference.bem.mesh`); :func:`richardson` extrapolates three consecutive levels
with the observed order,

.. math::  p = \frac{\ln(|q_1 - q_0| / |q_2 - q_1|)}{\ln\sqrt2},\qquad
           q_\infty = q_2 + \frac{q_2 - q_1}{2^{p/2} - 1}.

Geometry (CONVENTIONS.md): a = μ = 1, shear u∞ = γ̇ y e_x, bodies in the plane z = 0,
θ from +x counter-clockwise; a chain of N spheres at centre spacing s along
(cos θ, sin θ) has its centroid at (0, height) (height 0 without a wall).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .mesh import SurfaceMesh, body_mesh, contact_size
from .solve import BemSolver, Quadrature, shear_field

#: largest element size at level 0 (sphere radii)
H0 = 0.8
#: the three levels extrapolated by default
LEVELS = (0, 1, 2)


@dataclass
class Extrapolated:
    """A Richardson-extrapolated value with the observed order and the level values."""

    value: float
    order: float
    values: tuple[float, ...]
    error_estimate: float = float("nan")
    """|extrapolation step|, or |q₂ − q₁| when not extrapolated."""

    @property
    def extrapolated(self) -> bool:
        """Whether a Richardson step was taken."""
        return self.value != self.values[-1]


def richardson(q: list[float] | tuple[float, ...], ratio: float = math.sqrt(2.0),
               order_bounds: tuple[float, float] = (2.0, 8.0)) -> Extrapolated:
    """Extrapolate the last three of ``q`` (h shrinking by ``ratio`` per step).

    The scheme converges as O(h⁴) here (observed 3–6).  An observed order outside
    ``order_bounds`` means the level-to-level changes are dominated by the irregular part
    of the error of non-nested unstructured meshes, not by its smooth leading term: then
    no extrapolation is attempted and the finest value is returned (the order is still
    reported, and :attr:`Extrapolated.error_estimate` becomes |q₂ − q₁|).
    """
    q0, q1, q2 = (float(v) for v in q[-3:])
    d0, d1 = q1 - q0, q2 - q1
    vals = tuple(float(v) for v in q)
    if d1 == 0.0 or d0 == 0.0:
        return Extrapolated(q2, float("nan"), vals, abs(d1))
    p = math.log(abs(d0) / abs(d1)) / math.log(ratio)
    if not (order_bounds[0] <= p <= order_bounds[1]) or d0 * d1 < 0.0:
        return Extrapolated(q2, p, vals, abs(d1))
    step = d1 / (ratio**p - 1.0)
    return Extrapolated(q2 + step, p, vals, abs(step))


def chain_centers(n_spheres: int, spacing: float, angle: float,
                  centroid: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """Centres (N, 3) of a straight chain with its centroid at ``centroid``."""
    k = np.arange(n_spheres) - 0.5 * (n_spheres - 1)
    c = np.zeros((n_spheres, 3))
    c[:, 0] = centroid[0] + k * spacing * math.cos(angle)
    c[:, 1] = centroid[1] + k * spacing * math.sin(angle)
    return c


def sphere_meshes(centers: np.ndarray, level: int, wall: bool = False,
                  h0: float = H0) -> list[SurfaceMesh]:
    """Meshes of unit spheres at ``centers``, graded towards near neighbours and the wall."""
    out = []
    for i, c in enumerate(centers):
        near = []
        for j, d in enumerate(centers):
            if j == i:
                continue
            v = d - c
            r = float(np.linalg.norm(v))
            if r - 2.0 < 1.5:
                near.append(((round(v[0] / r, 12), round(v[1] / r, 12)), contact_size(r - 2.0)))
        if wall and c[1] - 1.0 < 1.5:
            near.append(((0.0, -1.0), contact_size(c[1] - 1.0)))
        m = body_mesh(1.0, h0, level, near=tuple(near))
        out.append(m.transformed(tuple(c), 0.0))
    return out


def rigid_in_shear(meshes: list[SurfaceMesh], center: np.ndarray, wall: bool,
                   rate: float = 1.0, quad: Quadrature | None = None) -> dict[str, np.ndarray]:
    """Force- and torque-free rigid body made of ``meshes`` in u∞ = γ̇ y e_x.

    Returns ``U`` (3,) = (U_x, U_y, Ω_z) and the stresslet ``S`` (3, 3) about ``center``.
    """
    solver = BemSolver(meshes, [0] * len(meshes), np.asarray(center, float)[None],
                       wall=wall, parity="even", quad=quad or Quadrature())
    mob = solver.mobility(shear_field(solver.X, rate))
    return {"U": mob["V"], "S": mob["S"][0], "n_unknowns": solver.n_red}


def chain_level(n_spheres: int, spacing: float, angle: float, height: float | None,
                shear_rate: float, level: int) -> tuple[float, float, float]:
    """(U, V, Ω) of the free chain at one mesh level (see :func:`reference.bem.chain_in_shear`)."""
    wall = height is not None
    cen = chain_centers(n_spheres, spacing, angle, (0.0, height if wall else 0.0))
    if wall and cen[:, 1].min() <= 1.0:
        raise ValueError("height: every sphere must clear the wall (centre height > 1)")
    meshes = sphere_meshes(cen, level, wall)
    res = rigid_in_shear(meshes, cen.mean(axis=0), wall, shear_rate)
    U, V, W = res["U"]
    return float(U), float(V), float(W)


def spheroid_in_shear(aspect_ratio: float, angle: float, level: int, rate: float = 1.0,
                      h0: float = H0) -> dict[str, np.ndarray]:
    """Force- and torque-free prolate spheroid (semi-axes r, 1, 1) in unbounded shear."""
    m = body_mesh(float(aspect_ratio), h0, level).transformed((0.0, 0.0, 0.0), angle)
    return rigid_in_shear([m], np.zeros(3), False, rate)


def sphere_resistance(level: int, height: float | None = None,
                      h0: float = H0) -> dict[str, np.ndarray]:
    """Unit sphere, free or with its centre at ``height`` above the wall y = 0.

    Returns the in-plane resistance ``R`` (modes U_x, U_y, Ω_z), the force/torque with the
    sphere held fixed in u∞ = y e_x (``G``), and the stresslets.
    """
    wall = height is not None
    c = np.array([[0.0, height if wall else 0.0, 0.0]])
    meshes = sphere_meshes(c, level, wall, h0)
    s = BemSolver(meshes, [0], c, wall=wall, parity="even")
    res = s.resistance()
    amb = s.ambient(shear_field(s.X))
    return {"R": res["R"], "G": amb["G"], "S_mode": res["S"][0], "S_fixed": amb["S"][0],
            "n_unknowns": s.n_red}


def pair_resistance(spacing: float, level: int, parity: str = "even",
                    h0: float = H0) -> np.ndarray:
    """Resistance matrix of two unit spheres at (∓s/2, 0, 0), each its own body.

    ``parity`` "even": modes (U_x, U_y, Ω_z) of sphere 1, then of sphere 2; "odd":
    (U_z, Ω_x, Ω_y).  Hydrodynamic forces/torques on the spheres (R is negative definite).
    """
    c = chain_centers(2, spacing, 0.0)
    meshes = sphere_meshes(c, level, False, h0)
    return BemSolver(meshes, [0, 1], c, parity=parity).resistance()["R"]
