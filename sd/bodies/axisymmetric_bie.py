r"""The axisymmetric single-layer boundary-integral solve behind :mod:`sd.bodies.exact_body`:
the chain's generating contour and its graded panels, the mode-by-mode kernels (regular,
near and self panels by Duffy transforms), the collocation matrices and the grand
resistance from the densities.  The equations and the method are in
:mod:`sd.bodies.exact_body`'s docstring (Pozrikidis 1992, §§ 4.2, 7).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numba
import numpy as np
import scipy.linalg as sla

from sd.farfield.mobility import BASIS

__all__ = ["Contour", "chain_contour", "mode_matrices", "resistance_from_modes",
           "resistance_at_level", "P_NODES", "NEAR_ETA", "N_PHI", "N_DUFFY"]

PI = math.pi
#: Gauss nodes per panel (density interpolation order p − 1)
P_NODES = 8
#: a source panel is "near" a target closer than NEAR_ETA × its length
NEAR_ETA = 2.0
#: Gauss points per sub-interval / Duffy triangle direction
N_PHI = 8
N_DUFFY = 10


# ----------------------------------------------------------------------------------------
# geometry
# ----------------------------------------------------------------------------------------


def _gauss01(n: int) -> tuple[np.ndarray, np.ndarray]:
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (x + 1.0), 0.5 * w


def _graded_breaks(n_uniform: int, grade_low: int, grade_high: int) -> np.ndarray:
    """Panel break points on [0, π]: ``n_uniform`` equal panels, the first refined
    geometrically (ratio 1/2) ``grade_low`` times towards α = 0 and the last ``grade_high``
    times towards α = π."""
    h = PI / n_uniform
    inner = np.linspace(0.0, PI, n_uniform + 1)
    low = [h * 0.5 ** k for k in range(grade_low, 0, -1)]
    high = [PI - h * 0.5 ** k for k in range(1, grade_high + 1)]
    return np.unique(np.array([0.0, *low, *inner[1:-1], *high, PI]))


def _grade_levels(n_uniform: int, spacing: float) -> int:
    """Geometric refinement levels towards a neighbour's pole: down to a quarter of the
    gap scale √(s − 2) for separated spheres; for touching ones (and gaps below the mesh
    can resolve) a depth that grows with the resolution."""
    h = PI / n_uniform
    gap = spacing - 2.0
    deep = int(math.ceil(math.log2(n_uniform))) + 2
    if gap <= 0.0:
        return deep
    target = 0.25 * math.sqrt(gap)
    return max(0, min(deep, int(math.ceil(math.log2(h / target)))))


@dataclass(frozen=True)
class Contour:
    """Discretised generating contour of the chain (Gauss nodes of all panels)."""

    sphere: np.ndarray  # (M,) sphere index of each node
    alpha: np.ndarray  # (M,) polar angle on its sphere
    x: np.ndarray  # (M,) axial coordinate
    rho: np.ndarray  # (M,) distance from the axis
    weight: np.ndarray  # (M,) Gauss weight in α
    panel: np.ndarray  # (M,) panel index
    panel_sphere: np.ndarray  # (P,) sphere of each panel
    panel_a: np.ndarray  # (P,) α_a
    panel_b: np.ndarray  # (P,) α_b
    panel_start: np.ndarray  # (P,) first node of the panel
    centres: np.ndarray  # (N,) sphere centres on the axis


def chain_contour(n_spheres: int, spacing: float, n_uniform: int,
                  p: int | None = None) -> Contour:
    """Panels and nodes of the chain's generating contour at resolution ``n_uniform``."""
    p = P_NODES if p is None else p
    centres = (np.arange(n_spheres) - (n_spheres - 1) / 2.0) * spacing
    g = _grade_levels(n_uniform, spacing)
    t, w = _gauss01(p)
    sph, al, wt, pan, ps, pa, pb, pst = [], [], [], [], [], [], [], []
    for k in range(n_spheres):
        # α = 0 points along +x (towards sphere k+1), α = π towards sphere k−1
        br = _graded_breaks(n_uniform, g if k < n_spheres - 1 else 0, g if k > 0 else 0)
        for a, b in zip(br[:-1], br[1:], strict=True):
            pst.append(len(al))
            ps.append(k)
            pa.append(a)
            pb.append(b)
            pan.extend([len(pa) - 1] * p)
            sph.extend([k] * p)
            al.extend(a + (b - a) * t)
            wt.extend((b - a) * w)
    alpha = np.array(al)
    sphere = np.array(sph, dtype=np.int64)
    return Contour(sphere=sphere, alpha=alpha, x=centres[sphere] + np.cos(alpha),
                   rho=np.sin(alpha), weight=np.array(wt), panel=np.array(pan, dtype=np.int64),
                   panel_sphere=np.array(ps, dtype=np.int64), panel_a=np.array(pa),
                   panel_b=np.array(pb), panel_start=np.array(pst, dtype=np.int64),
                   centres=centres)


# ----------------------------------------------------------------------------------------
# kernels (numba)
# ----------------------------------------------------------------------------------------


@numba.njit(cache=True, inline="always")
def _accumulate(rx: float, ry: float, rz: float, c: float, s: float, wgt: float,
                out: np.ndarray, j: int) -> None:
    """out[a, b, j, m] += wgt · e_a(0)·G(r)·e_b(φ) · e^{imφ}, m = 0, 1, 2 (c, s = cos, sin φ)."""
    r2 = rx * rx + ry * ry + rz * rz
    ir = 1.0 / math.sqrt(r2)
    ir3 = ir * ir * ir
    g00 = ir + rx * rx * ir3
    g01 = rx * ry * ir3
    g02 = rx * rz * ir3
    g11 = ir + ry * ry * ir3
    g12 = ry * rz * ir3
    g22 = ir + rz * rz * ir3
    # rows a = x, y(=ρ at φ0 = 0), z(=φ at φ0 = 0); columns e_x, e_ρ(φ), e_φ(φ)
    e1 = complex(c, s)
    e2 = e1 * e1
    w1 = wgt * e1
    w2 = wgt * e2
    for a in range(3):
        if a == 0:
            ga0, ga1, ga2 = g00, g01, g02
        elif a == 1:
            ga0, ga1, ga2 = g01, g11, g12
        else:
            ga0, ga1, ga2 = g02, g12, g22
        kx = ga0
        kr = c * ga1 + s * ga2
        kp = -s * ga1 + c * ga2
        out[a, 0, j, 0] += wgt * kx
        out[a, 0, j, 1] += w1 * kx
        out[a, 0, j, 2] += w2 * kx
        out[a, 1, j, 0] += wgt * kr
        out[a, 1, j, 1] += w1 * kr
        out[a, 1, j, 2] += w2 * kr
        out[a, 2, j, 0] += wgt * kp
        out[a, 2, j, 1] += w1 * kp
        out[a, 2, j, 2] += w2 * kp


@numba.njit(cache=True)
def _regular(tx: np.ndarray, tr: np.ndarray, sx: np.ndarray, sr: np.ndarray,
             sw: np.ndarray, spanel: np.ndarray, near: np.ndarray, gx: np.ndarray,
             gw: np.ndarray, A: np.ndarray) -> None:
    """Far-panel part of the mode matrices A[m, 3i+a, 3j+b] (m = 0, 1, 2)."""
    M = tx.size
    S = sx.size
    buf = np.zeros((3, 3, 1, 3), dtype=np.complex128)
    for i in range(M):
        for j in range(S):
            if near[i, spanel[j]]:
                continue
            buf[:] = 0.0
            dx = tx[i] - sx[j]
            d = math.sqrt(dx * dx + (tr[i] - sr[j]) ** 2)
            width = d / math.sqrt(max(tr[i] * sr[j], 1e-300))
            lo = 0.0
            hi = min(width, PI)
            base = sw[j] * sr[j] / (8.0 * PI)
            while lo < PI:
                ln = hi - lo
                for q in range(gx.size):
                    ph = lo + ln * gx[q]
                    c = math.cos(ph)
                    s = math.sin(ph)
                    wq = base * ln * gw[q]
                    ry = tr[i] - sr[j] * c
                    rz = sr[j] * s
                    _accumulate(dx, ry, -rz, c, s, wq, buf, 0)
                    _accumulate(dx, ry, rz, c, -s, wq, buf, 0)
                lo = hi
                hi = min(2.0 * hi, PI)
            for a in range(3):
                for b in range(3):
                    for m in range(3):
                        A[m, 3 * i + a, 3 * j + b] += buf[a, b, 0, m]


@numba.njit(cache=True)
def _lagrange(t: float, nodes: np.ndarray, denom: np.ndarray, out: np.ndarray) -> None:
    p = nodes.size
    for j in range(p):
        v = 1.0
        for k in range(p):
            if k != j:
                v *= t - nodes[k]
        out[j] = v / denom[j]


@numba.njit(cache=True)
def _point(x0: float, r0: float, cx: float, al: float, ph: float, wq: float,
           nodes: np.ndarray, denom: np.ndarray, out: np.ndarray, lag: np.ndarray) -> None:
    """Add one quadrature point (α, φ) of weight wq (in dα dφ) of a source panel."""
    rho = math.sin(al)
    c = math.cos(ph)
    s = math.sin(ph)
    rx = x0 - (cx + math.cos(al))
    ry = r0 - rho * c
    rz = -rho * s
    _lagrange(al, nodes, denom, lag)
    w = wq * rho / (8.0 * PI)
    for j in range(nodes.size):
        _accumulate(rx, ry, rz, c, s, w * lag[j], out, j)


@numba.njit(cache=True)
def _corner_square(x0: float, r0: float, cx: float, ast: float, rs: float, sa: float,
                   sf: float, size: float, d: float, nodes: np.ndarray, denom: np.ndarray,
                   ux: np.ndarray, uw: np.ndarray, out: np.ndarray, lag: np.ndarray) -> None:
    """The square [0, size]² (isotropic coordinates ξ = sa (α − α*), η = sf ρ* φ) with the
    singular/closest point at its corner: two Duffy triangles with that apex, graded
    radially (ratio 1/4) down to the target distance d when d > 0."""
    nlev = 0
    if d > 0.0:
        nlev = int(math.ceil(math.log(1.5 * size / d) / math.log(4.0))) + 1
        nlev = max(1, min(nlev, 40))
    for tri in range(2):
        # triangle (0,0), (size, 0), (size, size)  or  (0,0), (size, size), (0, size)
        hi = 1.0
        for lev in range(nlev + 1):
            lo = 0.0 if lev == nlev else hi * 0.25
            ln = hi - lo
            for iu in range(ux.size):
                u = lo + ln * ux[iu]
                for iv in range(ux.size):
                    v = ux[iv]
                    if tri == 0:
                        xi = u * size
                        eta = u * v * size
                    else:
                        xi = u * v * size
                        eta = u * size
                    wq = u * size * size * ln * uw[iu] * uw[iv] / rs
                    _point(x0, r0, cx, ast + sa * xi, sf * eta / rs, wq, nodes, denom, out, lag)
            hi = lo


@numba.njit(cache=True)
def _rect(x0: float, r0: float, cx: float, ast: float, rs: float, sa: float, sf: float,
          xi0: float, xi1: float, eta0: float, eta1: float, nodes: np.ndarray,
          denom: np.ndarray, ux: np.ndarray, uw: np.ndarray, out: np.ndarray,
          lag: np.ndarray) -> None:
    """Tensor Gauss rule on the isotropic rectangle [ξ0, ξ1] × [η0, η1]."""
    lx = xi1 - xi0
    ly = eta1 - eta0
    for iu in range(ux.size):
        xi = xi0 + lx * ux[iu]
        for iv in range(ux.size):
            eta = eta0 + ly * ux[iv]
            wq = lx * ly * uw[iu] * uw[iv] / rs
            _point(x0, r0, cx, ast + sa * xi, sf * eta / rs, wq, nodes, denom, out, lag)


@numba.njit(cache=True)
def _quadrant(x0: float, r0: float, cx: float, ast: float, rs: float, sa: float, sf: float,
              A: float, B: float, d: float, nodes: np.ndarray, denom: np.ndarray,
              ux: np.ndarray, uw: np.ndarray, out: np.ndarray, lag: np.ndarray) -> None:
    """The quadrant rectangle [0, A] × [0, B] (isotropic) with the singular point at the
    origin: a corner square of side min(A, B) (Duffy) and, along the longer side, cells
    doubling in length (each at a distance ≥ its width: tensor Gauss)."""
    c = min(A, B)
    _corner_square(x0, r0, cx, ast, rs, sa, sf, c, d, nodes, denom, ux, uw, out, lag)
    if A > c * (1.0 + 1e-12):
        lo = c
        while lo < A * (1.0 - 1e-14):
            hi = min(2.0 * lo, A)
            if A - hi < 0.5 * lo:
                hi = A
            _rect(x0, r0, cx, ast, rs, sa, sf, lo, hi, 0.0, c, nodes, denom, ux, uw, out, lag)
            lo = hi
    elif B > c * (1.0 + 1e-12):
        lo = c
        while lo < B * (1.0 - 1e-14):
            hi = min(2.0 * lo, B)
            if B - hi < 0.5 * lo:
                hi = B
            _rect(x0, r0, cx, ast, rs, sa, sf, 0.0, c, lo, hi, nodes, denom, ux, uw, out, lag)
            lo = hi


@numba.njit(cache=True)
def _near(tx: np.ndarray, tr: np.ndarray, pairs: np.ndarray, astar: np.ndarray,
          dist: np.ndarray, pcx: np.ndarray, pa: np.ndarray, pb: np.ndarray,
          pstart: np.ndarray, p: int, t01: np.ndarray, ux: np.ndarray, uw: np.ndarray,
          gx: np.ndarray, gw: np.ndarray, A: np.ndarray) -> None:
    """Near/self-panel part of the mode matrices (graded Duffy cells about (α*, 0))."""
    out = np.zeros((3, 3, p, 3), dtype=np.complex128)
    lag = np.empty(p)
    nodes = np.empty(p)
    denom = np.empty(p)
    for n in range(pairs.shape[0]):
        i = pairs[n, 0]
        P = pairs[n, 1]
        a0 = pa[P]
        a1 = pb[P]
        h = a1 - a0
        for j in range(p):
            nodes[j] = a0 + h * t01[j]
        for j in range(p):
            v = 1.0
            for k in range(p):
                if k != j:
                    v *= nodes[j] - nodes[k]
            denom[j] = v
        out[:] = 0.0
        x0 = tx[i]
        r0 = tr[i]
        cx = pcx[P]
        ast = astar[n]
        d = dist[n]
        rs = max(math.sin(ast), 1e-300)
        fc = min(PI, 1.5 * h / rs)
        for sa in (-1.0, 1.0):
            ext = (a1 - ast) if sa > 0 else (ast - a0)
            if ext <= 1e-15 * h:
                continue
            for sf in (-1.0, 1.0):
                _quadrant(x0, r0, cx, ast, rs, sa, sf, ext, rs * fc, d, nodes, denom,
                          ux, uw, out, lag)
        if fc < PI:
            # outer φ range: panel Gauss × graded φ rule from φ_c
            for ia in range(ux.size):
                al = a0 + h * ux[ia]
                wa = h * uw[ia]
                lo = fc
                hi = min(2.0 * fc, PI)
                while lo < PI:
                    ln = hi - lo
                    for q in range(gx.size):
                        ph = lo + ln * gx[q]
                        _point(x0, r0, cx, al, ph, wa * ln * gw[q], nodes, denom, out, lag)
                        _point(x0, r0, cx, al, -ph, wa * ln * gw[q], nodes, denom, out, lag)
                    lo = hi
                    hi = min(2.0 * hi, PI)
        j0 = pstart[P]
        for a in range(3):
            for b in range(3):
                for j in range(p):
                    for m in range(3):
                        A[m, 3 * i + a, 3 * (j0 + j) + b] += out[a, b, j, m]


# ----------------------------------------------------------------------------------------
# assembly, solve, moments
# ----------------------------------------------------------------------------------------


def _near_pairs(c: Contour) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(near mask (M, P), pair list (n, 2), α*, distance) of targets and source panels."""
    cx = c.centres[c.panel_sphere]  # (P,)
    dx = c.x[:, None] - cx[None, :]
    beta = np.arctan2(c.rho[:, None], dx)  # angle of the target seen from the centre
    ast = np.clip(beta, c.panel_a[None, :], c.panel_b[None, :])
    dist = np.hypot(dx - np.cos(ast), c.rho[:, None] - np.sin(ast))
    near = dist < NEAR_ETA * (c.panel_b - c.panel_a)[None, :]
    # a node's own panel is always near (singular)
    near[np.arange(c.x.size), c.panel] = True
    ii, pp = np.nonzero(near)
    d = dist[ii, pp]
    a = ast[ii, pp]
    own = pp == c.panel[ii]
    d[own] = 0.0
    a[own] = c.alpha[ii[own]]
    return near, np.stack([ii, pp], axis=1).astype(np.int64), a, d


def mode_matrices(c: Contour) -> np.ndarray:
    """The single-layer mode matrices A[m] (m = 0, 1, 2), each (3M, 3M) complex, with the
    null-space completion added to m = 0."""
    M = c.x.size
    A = np.zeros((3, 3 * M, 3 * M), dtype=np.complex128)
    near, pairs, ast, dist = _near_pairs(c)
    gx, gw = _gauss01(N_PHI)
    ux, uw = _gauss01(N_DUFFY)
    t01, _ = _gauss01(P_NODES)
    _regular(c.x, c.rho, c.x, c.rho, c.weight, c.panel, near, gx, gw, A)
    _near(c.x, c.rho, pairs, ast, dist, c.centres[c.panel_sphere], c.panel_a, c.panel_b,
          c.panel_start, P_NODES, t01, ux, uw, gx, gw, A)
    # completion: u += n (1/4π) ∫_{S_k} n·f dS, n = (cos α, sin α, 0) in (x, ρ, φ)
    n = np.zeros((M, 3))
    n[:, 0] = np.cos(c.alpha)
    n[:, 1] = np.sin(c.alpha)
    wa = 2.0 * PI * c.rho * c.weight
    for k in range(c.centres.size):
        idx = np.nonzero(c.sphere == k)[0]
        rows = (3 * idx[:, None] + np.arange(3)[None, :]).ravel()
        left = n[idx].ravel()
        right = (n[idx] * wa[idx, None]).ravel()
        A[0][np.ix_(rows, rows)] += np.outer(left, right) / (4.0 * PI)
    return A


#: number of φ samples for the Fourier analysis / moments (exact for |m| ≤ 3 integrands)
_NQ = 16


def _boundary_fields(c: Contour) -> np.ndarray:
    """Cartesian boundary velocities (11, M, Q, 3) of the 11 generalised-velocity columns
    on the φ grid φ_q = 2πq/Q."""
    phi = 2.0 * PI * np.arange(_NQ) / _NQ
    X = np.stack([np.broadcast_to(c.x[:, None], (c.x.size, _NQ)),
                  c.rho[:, None] * np.cos(phi)[None, :],
                  c.rho[:, None] * np.sin(phi)[None, :]], axis=-1)  # (M, Q, 3)
    u = np.zeros((11,) + X.shape)
    for i in range(3):
        u[i, ..., i] = 1.0
        e = np.zeros(3)
        e[i] = 1.0
        u[3 + i] = np.cross(e, X)
    for m in range(5):
        u[6 + m] = X @ BASIS[m].T
    return u


def _to_cyl(v: np.ndarray, phi: np.ndarray) -> np.ndarray:
    c, s = np.cos(phi), np.sin(phi)
    return np.stack([v[..., 0], c * v[..., 1] + s * v[..., 2], -s * v[..., 1] + c * v[..., 2]],
                    axis=-1)


def _from_cyl(v: np.ndarray, phi: np.ndarray) -> np.ndarray:
    c, s = np.cos(phi), np.sin(phi)
    return np.stack([v[..., 0], c * v[..., 1] - s * v[..., 2], s * v[..., 1] + c * v[..., 2]],
                    axis=-1)


def resistance_from_modes(c: Contour, A: np.ndarray) -> np.ndarray:
    """Raw (unsymmetrised) 11 × 11 resistance from the mode matrices."""
    M = c.x.size
    phi = 2.0 * PI * np.arange(_NQ) / _NQ
    ub = _to_cyl(_boundary_fields(c), phi[None, None, :])  # (11, M, Q, 3) cylindrical
    uhat = np.fft.fft(ub, axis=2) / _NQ  # coefficient of e^{+imφ} is index m (mod Q)
    fhat = np.zeros_like(uhat, dtype=np.complex128)
    for m in range(3):
        lu = sla.lu_factor(A[m])
        rhs = uhat[:, :, m, :].reshape(11, 3 * M).T
        fhat[:, :, m, :] = sla.lu_solve(lu, rhs).T.reshape(11, M, 3)
        if m > 0:
            rhs = np.conj(uhat[:, :, -m, :].reshape(11, 3 * M).T)
            fhat[:, :, _NQ - m, :] = np.conj(sla.lu_solve(lu, rhs)).T.reshape(11, M, 3)
    f_cyl = np.real(np.fft.ifft(fhat, axis=2) * _NQ)  # (11, M, Q, 3)
    f = _from_cyl(f_cyl, phi[None, None, :])
    X = np.stack([np.broadcast_to(c.x[:, None], (M, _NQ)),
                  c.rho[:, None] * np.cos(phi)[None, :],
                  c.rho[:, None] * np.sin(phi)[None, :]], axis=-1)
    dS = (2.0 * PI / _NQ) * (c.rho * c.weight)[:, None] * np.ones(_NQ)[None, :]  # (M, Q)
    R = np.zeros((11, 11))
    R[:3] = np.einsum("mq,cmqi->ic", dS, f)
    R[3:6] = np.einsum("mq,cmqi->ic", dS, np.cross(X[None], f))
    first = np.einsum("mq,mqi,cmqj->cij", dS, X, f)
    R[6:] = np.einsum("kij,cij->kc", BASIS, first)
    return R


def resistance_at_level(n_spheres: int, spacing: float, n_uniform: int) -> dict[str, Any]:
    """One resolution: raw R, symmetrised R, asymmetry, unknowns and wall time."""
    t0 = time.perf_counter()
    c = chain_contour(n_spheres, spacing, n_uniform)
    A = mode_matrices(c)
    R = resistance_from_modes(c, A)
    Rs = 0.5 * (R + R.T)
    asym = float(np.max(np.abs(R - R.T)) / np.max(np.abs(R)))
    return {"R_raw": R, "R": Rs, "asymmetry": asym, "n_nodes": int(c.x.size),
            "wall_time_s": time.perf_counter() - t0}
