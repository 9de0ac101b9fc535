r"""Quadrature on curved quadratic triangles: regular, near-singular and singular rules.

Element map (isoparametric ``triangle6``, parametric triangle ξ, η ≥ 0, ξ + η ≤ 1,
λ = 1 − ξ − η, gmsh node order):

.. math::  \mathbf y(\xi,\eta) = \sum_{a=0}^{5} \phi_a(\xi,\eta)\,\mathbf y_a,\quad
   \phi = \big(\lambda(2\lambda-1),\ \xi(2\xi-1),\ \eta(2\eta-1),\ 4\lambda\xi,\ 4\xi\eta,\
   4\eta\lambda\big),\quad dS = |\partial_\xi\mathbf y \times \partial_\eta\mathbf y|\,d\xi d\eta.

Rules, all conical (collapsed) Gauss–Legendre products (Stroud 1971): an n×n rule on the
square mapped by ξ = u, η = v(1 − u) with weight (1 − u), exact for polynomials of degree
2n − 1 in (ξ, η).

* **Regular** (collocation point far from the element, distance > η_far × element size):
  the n×n rule.
* **Near-singular** (a collocation point on another element close by: across a gap or a
  neighbouring element): adaptive subdivision — the parametric triangle is split into
  four by its mid-edges, recursively, until every leaf sub-triangle is farther than
  η_far × its size from the point (Lachat & Watson 1976 style element subdivision); each
  leaf gets the regular rule.  The kernel is then smooth on every leaf, so the rule
  converges at its polynomial rate.
* **Singular** (the collocation point is a node **p** of the element): the parametric
  triangle is split into sub-triangles with apex **p** and each is mapped from the unit
  square by the Duffy (1982) transformation ξ = p + u[(q₁ − p) + v(q₂ − q₁)], whose
  Jacobian u cancels the 1/r singularity of the Stokeslet, leaving a bounded integrand
  integrated by an n_s × n_s Gauss–Legendre product (each sub-triangle is first cut
  in two through the midpoint of the edge opposite p, so that no apex angle exceeds
  ≈ 90°: at n_s = 8 the flat-triangle integrals are then exact to ≈ 1e-6).
"""

from __future__ import annotations

from functools import cache

import numba as nb
import numpy as np

#: parametric coordinates of the six nodes of a ``triangle6``
NODE_UV = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.5, 0.0], [0.5, 0.5], [0.0, 0.5]])


@cache
def gauss_legendre01(n: int) -> tuple[np.ndarray, np.ndarray]:
    """n-point Gauss–Legendre rule on [0, 1]."""
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (x + 1.0), 0.5 * w


@cache
def triangle_rule(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Conical n×n rule on the unit triangle: points (n², 2), weights summing to 1/2."""
    x, w = gauss_legendre01(n)
    u, v = np.meshgrid(x, x, indexing="ij")
    wu, wv = np.meshgrid(w, w, indexing="ij")
    pts = np.stack([u.ravel(), (v * (1.0 - u)).ravel()], axis=1)
    return pts, (wu * wv * (1.0 - u)).ravel()


@nb.njit(cache=True, inline="always")
def shape6(xi: float, eta: float, phi: np.ndarray, dxi: np.ndarray, deta: np.ndarray) -> None:
    """Quadratic shape functions and their parametric derivatives (gmsh order)."""
    lam = 1.0 - xi - eta
    phi[0] = lam * (2.0 * lam - 1.0)
    phi[1] = xi * (2.0 * xi - 1.0)
    phi[2] = eta * (2.0 * eta - 1.0)
    phi[3] = 4.0 * lam * xi
    phi[4] = 4.0 * xi * eta
    phi[5] = 4.0 * eta * lam
    dxi[0] = 1.0 - 4.0 * lam
    dxi[1] = 4.0 * xi - 1.0
    dxi[2] = 0.0
    dxi[3] = 4.0 * (lam - xi)
    dxi[4] = 4.0 * eta
    dxi[5] = -4.0 * eta
    deta[0] = 1.0 - 4.0 * lam
    deta[1] = 0.0
    deta[2] = 4.0 * eta - 1.0
    deta[3] = -4.0 * xi
    deta[4] = 4.0 * xi
    deta[5] = 4.0 * (lam - eta)


@nb.njit(cache=True)
def map6(xe: np.ndarray, xi: float, eta: float, phi: np.ndarray, dxi: np.ndarray,
         deta: np.ndarray, y: np.ndarray, nrm: np.ndarray) -> float:
    """Point ``y`` and unit normal ``nrm`` at (ξ, η) of element ``xe`` (6×3); returns dS/dξdη."""
    shape6(xi, eta, phi, dxi, deta)
    t1 = np.zeros(3)
    t2 = np.zeros(3)
    for c in range(3):
        s = 0.0
        a = 0.0
        b = 0.0
        for k in range(6):
            s += phi[k] * xe[k, c]
            a += dxi[k] * xe[k, c]
            b += deta[k] * xe[k, c]
        y[c] = s
        t1[c] = a
        t2[c] = b
    nrm[0] = t1[1] * t2[2] - t1[2] * t2[1]
    nrm[1] = t1[2] * t2[0] - t1[0] * t2[2]
    nrm[2] = t1[0] * t2[1] - t1[1] * t2[0]
    J = np.sqrt(nrm[0] ** 2 + nrm[1] ** 2 + nrm[2] ** 2)
    for c in range(3):
        nrm[c] /= J
    return J


def element_moments(nodes: np.ndarray, tri: np.ndarray, n: int = 5
                    ) -> tuple[np.ndarray, np.ndarray, float, np.ndarray]:
    """Nodal integration weights of a mesh.

    Returns ``w0`` (n_nodes,) = ∫φ_j dS, ``w1`` (n_nodes, 3) = ∫φ_j **y** dS, the area,
    and ``w2`` (n_nodes, 3) = ∫φ_j **n** dS (the last sums to zero on a closed surface).
    """
    pts, wts = triangle_rule(n)
    w0 = np.zeros(len(nodes))
    w1 = np.zeros((len(nodes), 3))
    w2 = np.zeros((len(nodes), 3))
    phi = np.zeros(6)
    dxi = np.zeros(6)
    deta = np.zeros(6)
    y = np.zeros(3)
    nrm = np.zeros(3)
    area = 0.0
    for e in range(len(tri)):
        xe = nodes[tri[e]]
        for (u, v), w in zip(pts, wts, strict=True):
            J = map6(xe, u, v, phi, dxi, deta, y, nrm)
            ww = w * J
            area += ww
            w0[tri[e]] += ww * phi
            w1[tri[e]] += ww * phi[:, None] * y[None, :]
            w2[tri[e]] += ww * phi[:, None] * nrm[None, :]
    return w0, w1, area, w2
