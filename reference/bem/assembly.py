r"""Numba assembly of the collocated single-layer operator.

For collocation nodes **x**_i and the nodal traction values **f**_j (quadratic
interpolation on each element),

.. math::  A_{ij} = \sum_{e \ni j} \int_{e} G(\mathbf x_i, \mathbf y)\,
           \phi_j(\mathbf y)\, dS(\mathbf y)

(a 3×3 block), so that :math:`\int_S G\cdot\mathbf f\,dS\,(\mathbf x_i) = \sum_j A_{ij}\mathbf f_j`.
Each element integral uses the regular, adaptive near-singular or Duffy singular rule
of :mod:`reference.bem.quadrature`, chosen per (point, element) pair.  The z-mirror
symmetry is folded into the columns: a column of a mirrored node is added, with the
parity signs, to the column of its image (see :mod:`reference.bem.solve`).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from .greens import green_into
from .quadrature import map6

_MAXSTACK = 512
#: pieces of the edge opposite the singular node in the Duffy rule
_DUFFY_SPLIT = 2


@nb.njit(cache=True)
def _accumulate(x: np.ndarray, xe: np.ndarray, wall: bool, xi: float, eta: float, w: float,
                blk: np.ndarray, phi: np.ndarray, dxi: np.ndarray, deta: np.ndarray,
                y: np.ndarray, nrm: np.ndarray, G: np.ndarray) -> None:
    J = map6(xe, xi, eta, phi, dxi, deta, y, nrm)
    green_into(x, y, wall, G)
    ww = w * J
    for a in range(6):
        pa = phi[a] * ww
        for c in range(3):
            for d in range(3):
                blk[a, c, d] += pa * G[c, d]


@nb.njit(cache=True)
def _adaptive(x: np.ndarray, xim: np.ndarray, xe: np.ndarray, wall: bool, qp: np.ndarray,
              qw: np.ndarray, eta_far: float, maxdepth: int, blk: np.ndarray) -> int:
    """Adaptive subdivision of the element; returns the number of leaves."""
    phi = np.zeros(6)
    dxi = np.zeros(6)
    deta = np.zeros(6)
    y = np.zeros(3)
    nrm = np.zeros(3)
    G = np.zeros((3, 3))
    stack = np.zeros((_MAXSTACK, 6))
    depth = np.zeros(_MAXSTACK, dtype=np.int64)
    stack[0, :] = (0.0, 0.0, 1.0, 0.0, 0.0, 1.0)
    depth[0] = 0
    top = 1
    leaves = 0
    vtx = np.zeros((3, 3))
    while top > 0:
        top -= 1
        p = stack[top].copy()
        dep = depth[top]
        # physical vertices and centroid of the sub-triangle
        for k in range(3):
            map6(xe, p[2 * k], p[2 * k + 1], phi, dxi, deta, y, nrm)
            vtx[k, :] = y
        map6(xe, (p[0] + p[2] + p[4]) / 3.0, (p[1] + p[3] + p[5]) / 3.0, phi, dxi, deta, y,
             nrm)
        size = 0.0
        for k in range(3):
            dd = np.sqrt(((vtx[k] - y) ** 2).sum())
            if dd > size:
                size = dd
        size *= 2.0
        dist = np.sqrt(((x - y) ** 2).sum())
        if wall:
            di = np.sqrt(((xim - y) ** 2).sum())
            if di < dist:
                dist = di
        if dist > eta_far * size or dep >= maxdepth or top + 4 > _MAXSTACK:
            leaves += 1
            a0 = p[2] - p[0]
            a1 = p[3] - p[1]
            b0 = p[4] - p[0]
            b1 = p[5] - p[1]
            det = abs(a0 * b1 - a1 * b0)
            for q in range(qp.shape[0]):
                xi = p[0] + a0 * qp[q, 0] + b0 * qp[q, 1]
                et = p[1] + a1 * qp[q, 0] + b1 * qp[q, 1]
                _accumulate(x, xe, wall, xi, et, qw[q] * det, blk, phi, dxi, deta, y, nrm, G)
        else:
            m01 = (0.5 * (p[0] + p[2]), 0.5 * (p[1] + p[3]))
            m12 = (0.5 * (p[2] + p[4]), 0.5 * (p[3] + p[5]))
            m20 = (0.5 * (p[4] + p[0]), 0.5 * (p[5] + p[1]))
            children = (
                (p[0], p[1], m01[0], m01[1], m20[0], m20[1]),
                (m01[0], m01[1], p[2], p[3], m12[0], m12[1]),
                (m20[0], m20[1], m12[0], m12[1], p[4], p[5]),
                (m01[0], m01[1], m12[0], m12[1], m20[0], m20[1]),
            )
            for ch in children:
                for k in range(6):
                    stack[top, k] = ch[k]
                depth[top] = dep + 1
                top += 1
    return leaves


@nb.njit(cache=True)
def _duffy(x: np.ndarray, xe: np.ndarray, wall: bool, loc: int, gx: np.ndarray,
           gw: np.ndarray, blk: np.ndarray) -> None:
    """Singular element: Duffy rule on the sub-triangles with apex at local node ``loc``."""
    phi = np.zeros(6)
    dxi = np.zeros(6)
    deta = np.zeros(6)
    y = np.zeros(3)
    nrm = np.zeros(3)
    G = np.zeros((3, 3))
    uv = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.5, 0.0], [0.5, 0.5], [0.0, 0.5]])
    p0 = uv[loc, 0]
    p1 = uv[loc, 1]
    vt = uv[:3]
    for k in range(3):
        qa = vt[k]
        qb = vt[(k + 1) % 3]
        # skip the edges that contain the apex
        det = (qa[0] - p0) * (qb[1] - p1) - (qa[1] - p1) * (qb[0] - p0)
        if abs(det) < 1e-12:
            continue
        # the opposite edge is cut in _DUFFY_SPLIT pieces: narrower apex angles
        for piece in range(_DUFFY_SPLIT):
            t0 = piece / _DUFFY_SPLIT
            t1 = (piece + 1.0) / _DUFFY_SPLIT
            q = (qa[0] + t0 * (qb[0] - qa[0]), qa[1] + t0 * (qb[1] - qa[1]))
            r = (qa[0] + t1 * (qb[0] - qa[0]), qa[1] + t1 * (qb[1] - qa[1]))
            ad = abs(det) / _DUFFY_SPLIT
            for iu in range(gx.shape[0]):
                u = gx[iu]
                for iv in range(gx.shape[0]):
                    v = gx[iv]
                    xi = p0 + u * ((q[0] - p0) + v * (r[0] - q[0]))
                    et = p1 + u * ((q[1] - p1) + v * (r[1] - q[1]))
                    _accumulate(x, xe, wall, xi, et, gw[iu] * gw[iv] * u * ad, blk, phi,
                                dxi, deta, y, nrm, G)


@nb.njit(cache=True, parallel=True)
def assemble(X: np.ndarray, T: np.ndarray, rows: np.ndarray, colmap: np.ndarray,
             colsign: np.ndarray, wall: bool, qp: np.ndarray, qw: np.ndarray,
             gx: np.ndarray, gw: np.ndarray, eta_far: float, maxdepth: int,
             n_red: int) -> np.ndarray:
    """Reduced dense single-layer matrix (n_red × n_red), rows from collocation ``rows``.

    ``colmap[j, d]`` is the reduced unknown of component d of node j (−1 if it vanishes by
    symmetry) and ``colsign[j, d]`` its parity sign; rows use ``colmap`` of the row node.
    """
    m = T.shape[0]
    nq = qp.shape[0]
    cen = np.zeros((m, 3))
    size = np.zeros(m)
    FY = np.zeros((m, nq, 3))
    FW = np.zeros((m, nq))
    PH = np.zeros((nq, 6))
    phi = np.zeros(6)
    dxi = np.zeros(6)
    deta = np.zeros(6)
    y = np.zeros(3)
    nrm = np.zeros(3)
    for e in range(m):
        xe = X[T[e]]
        map6(xe, 1.0 / 3.0, 1.0 / 3.0, phi, dxi, deta, y, nrm)
        cen[e] = y
        s = 0.0
        for k in range(3):
            dd = np.sqrt(((xe[k] - y) ** 2).sum())
            if dd > s:
                s = dd
        size[e] = 2.0 * s
        for q in range(nq):
            J = map6(xe, qp[q, 0], qp[q, 1], phi, dxi, deta, y, nrm)
            FY[e, q] = y
            FW[e, q] = qw[q] * J
            PH[q] = phi
    A = np.zeros((n_red, n_red))
    for ii in nb.prange(rows.shape[0]):
        i = rows[ii]
        x = X[i].copy()
        xim = x.copy()
        xim[1] = -xim[1]
        blk = np.zeros((6, 3, 3))
        G = np.zeros((3, 3))
        for e in range(m):
            blk[:] = 0.0
            loc = -1
            for a in range(6):
                if T[e, a] == i:
                    loc = a
            if loc >= 0:
                _duffy(x, X[T[e]], wall, loc, gx, gw, blk)
            else:
                d = np.sqrt(((x - cen[e]) ** 2).sum())
                if wall:
                    di = np.sqrt(((xim - cen[e]) ** 2).sum())
                    if di < d:
                        d = di
                if d > eta_far * size[e]:
                    for q in range(nq):
                        green_into(x, FY[e, q], wall, G)
                        for a in range(6):
                            pa = PH[q, a] * FW[e, q]
                            for c in range(3):
                                for dd in range(3):
                                    blk[a, c, dd] += pa * G[c, dd]
                else:
                    _adaptive(x, xim, X[T[e]], wall, qp, qw, eta_far, maxdepth, blk)
            for a in range(6):
                j = T[e, a]
                for c in range(3):
                    r = colmap[i, c]
                    if r < 0:
                        continue
                    for dd in range(3):
                        col = colmap[j, dd]
                        if col < 0:
                            continue
                        A[r, col] += colsign[j, dd] * blk[a, c, dd]
    return A


@nb.njit(cache=True, parallel=True)
def potential(P: np.ndarray, X: np.ndarray, T: np.ndarray, f: np.ndarray, wall: bool,
              qp: np.ndarray, qw: np.ndarray, eta_far: float, maxdepth: int) -> np.ndarray:
    """∫ G(p, y)·f(y) dS(y) at points ``P`` off the surface (f: nodal traction (n, 3))."""
    out = np.zeros((P.shape[0], 3))
    for ip in nb.prange(P.shape[0]):
        x = P[ip].copy()
        xim = x.copy()
        xim[1] = -xim[1]
        blk = np.zeros((6, 3, 3))
        for e in range(T.shape[0]):
            blk[:] = 0.0
            _adaptive(x, xim, X[T[e]], wall, qp, qw, eta_far, maxdepth, blk)
            for a in range(6):
                j = T[e, a]
                for c in range(3):
                    for d in range(3):
                        out[ip, c] += blk[a, c, d] * f[j, d]
    return out


def element_integral(x: np.ndarray, xe: np.ndarray, method: str = "adaptive",
                     node: int = -1, wall: bool = False, n_regular: int = 3,
                     n_singular: int = 8, eta_far: float = 2.0,
                     max_depth: int = 10) -> np.ndarray:
    """∫_e G(x, y) φ_a(y) dS(y) over one element ``xe`` (6×3), as a (6, 3, 3) array.

    ``method``: ``"adaptive"`` (subdivision; any x off the element), ``"duffy"`` (x is the
    element's local node ``node``) or ``"regular"`` (the plain n×n rule, no subdivision).
    Exposed for the quadrature tests.
    """
    from .quadrature import gauss_legendre01, triangle_rule

    x = np.asarray(x, float)
    xe = np.ascontiguousarray(xe, float)
    blk = np.zeros((6, 3, 3))
    qp, qw = triangle_rule(n_regular)
    if method == "duffy":
        gx, gw = gauss_legendre01(n_singular)
        _duffy(x, xe, wall, int(node), gx, gw, blk)
    elif method in ("adaptive", "regular"):
        xim = x.copy()
        xim[1] = -xim[1]
        depth = max_depth if method == "adaptive" else 0
        _adaptive(x, xim, xe, wall, qp, qw, eta_far, depth, blk)
    else:
        raise ValueError(f"method must be 'adaptive', 'duffy' or 'regular', got {method!r}")
    return blk
