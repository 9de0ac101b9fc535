r"""Rotne–Prager–Blake wall correction derived symbolically from Blake's image system.

An independent derivation of the far-field FTS mobility of spheres (a = μ = 1) next to a
no-slip plane (Swan & Brady 2007, Phys. Fluids 19, 113306): every block is obtained by exact
polynomial algebra (sympy polynomial rings over QQ) from the Green's function, with the
Faxén operators applied at both ends exactly as the unbounded M∞ is built.  It never imports
``sd``.

Geometry (CONVENTIONS.md): the wall normal is **y**.  Wall plane y = 0 here (shift by the
plane position), source sphere β at y (its height h = y₁, *signed*: h < 0 is a source below
an upper wall, fluid y < 0), receiver sphere α at x.  Image point y* = P y, P = diag(1, −1, 1),
r = x − y, R = x − y*.

Green's function (Blake 1971, Proc. Camb. Phil. Soc. 70, 303, eq. 10, rotated so that the
wall normal is index 1):

    8π G_ij(x, y) = J_ij(r) − J_ij(R) + 2h P_jk ∂/∂R_k [ h R_i/|R|³ − J_i1(R) ],
    J_ij(r) = δ_ij/|r| + r_i r_j/|r|³          (Stokeslet; image Stokeslet, source doublet
                                                  h² term, Stokeslet doublet h term).

u(x) = G(x, y)·F is the velocity at x of a point force F (exerted on the fluid) at y.  The
formula holds for either sign of h (it is a polynomial identity in h; the image singularity
lies on the other side of the wall), so the upper wall is obtained here *directly*, not by
reflection.  :func:`check_green_function` verifies symbolically: no slip on y = 0 (both
signs of h), ∇ₓ·G = 0, ∇ₓ×∇ₓ²G = 0 (∇²u is a pressure gradient: Stokes), and the
reciprocity G_ij(x, y) = G_ji(y, x).

Faxén operators (the same conventions as sd/farfield/mobility.py's M∞).  Source side (acting on y
and
on the second index of G), for a unit generalised force component:

    F_j:  v_i = (1 + ∇_y²/6) G_ij
    T_l:  v_i = ½ ε_lpj ∂_{y_p} G_ij                       (rotlet)
    S_m:  v_i = (1 + ∇_y²/10) (b_m)_jk ∂_{y_k} G_ij         (stresslet)

receiver side (acting on x):

    U_i = (1 + ∇_x²/6) v_i,   Ω_i = ½ ε_ipq ∂_{x_p} v_q,   E_m = (1 + ∇_x²/10) (b_m)_jk ∂_{x_j} v_k,

b_m the orthonormal strain basis b1..b5 of CONVENTIONS.md.  Applied to the free part
J(r)/8π this reproduces the unbounded pair block of M∞ (tests compare with
``sd.farfield.mobility.pair_block``), which pins every sign convention; applied to the image part
(everything but J(r)) it gives the wall correction ΔM_αβ, including α = β (a sphere and its
own image: the image part is regular at x = y).

Algebra.  With s = 1/|R| the image part is a polynomial in (R₀, R₁, R₂, h, s); the chain rule
is ∂_{x_k} = D_k, ∂_{y_0} = −D_0, ∂_{y_2} = −D_2, ∂_{y_1} = D_1 + ∂_h (R₁ = x₁ + y₁, h = y₁),
with D_k = ∂/∂R_k − R_k s³ ∂/∂s.  The free part uses r and ∂_y = −∂_x.  All 121 entries
of the 11×11 block are derived in a fraction of a second; they are evaluated numerically
by summing their monomials.

Second, derivative-free route (:func:`faxen_quadrature_block`): for a Stokes field the Faxén
operators are surface moments over the sphere (|n| = 1):

    (1 + ∇²/6) u = (1/4π) ∮ u dS,   ½∇×u = (3/8π) ∮ n × u dS,
    (1 + ∇²/10) sym∇u = (3/4π) ∮ sym(u n) dS       (mean value theorem, ∇⁴u = 0, ∇·u = 0),

and likewise at the source, so each block is a double surface integral of G itself.  It is
evaluated with Gauss–Legendre × trapezoid quadrature and needs only the Blake tensor — an
independent check of the derivative algebra above.

:func:`kernel_source` prints the planar-frame closed forms used by ``sd/farfield/blake.py`` (entries
as polynomials in e = R/|R|, t = h/|R|, s = 1/|R| with e₂ = 0, reduced by e₀² = 1 − e₁²);
``sd`` carries the printed text, so it has no sympy dependency.
"""

from __future__ import annotations

import math
from fractions import Fraction
from functools import cache

import numpy as np
from sympy import QQ
from sympy.polys.rings import ring

__all__ = [
    "BASIS",
    "SIGNS",
    "check_green_function",
    "faxen_quadrature_block",
    "free_pair_reference",
    "green_function",
    "green_function_numeric",
    "kernel_source",
    "wall_block_reference",
    "wall_correction_reference",
]

_S2, _S6 = math.sqrt(2.0), math.sqrt(6.0)
#: the orthonormal strain basis b1..b5 of CONVENTIONS.md, written out again (not imported)
BASIS = np.zeros((5, 3, 3))
BASIS[0] = np.diag([1.0, -1.0, 0.0]) / _S2
BASIS[1] = np.diag([1.0, 1.0, -2.0]) / _S6
BASIS[2][0, 1] = BASIS[2][1, 0] = 1 / _S2
BASIS[3][0, 2] = BASIS[3][2, 0] = 1 / _S2
BASIS[4][1, 2] = BASIS[4][2, 1] = 1 / _S2
#: the same basis with integer entries (b_m = _BASIS_INT[m] / _NORM[m]) for exact algebra
_BASIS_INT = (
    {(0, 0): 1, (1, 1): -1},
    {(0, 0): 1, (1, 1): 1, (2, 2): -2},
    {(0, 1): 1, (1, 0): 1},
    {(0, 2): 1, (2, 0): 1},
    {(1, 2): 1, (2, 1): 1},
)
_NORM = np.array([_S2, _S6, _S2, _S2, _S2])
#: 1/(8π) and the basis normalisation of row i, column j of an 11×11 block
_SCALE = np.outer(np.r_[np.ones(6), 1 / _NORM], np.r_[np.ones(6), 1 / _NORM]) / (8 * math.pi)
#: parity of each component of the 11 (U|Ω|E) under the reflection y → −y
SIGNS = np.array([1, -1, 1, -1, 1, -1, 1, 1, -1, 1, -1], dtype=float)

_EPS = {}
for _a, _b, _c in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
    _EPS[(_a, _b, _c)], _EPS[(_b, _a, _c)] = 1, -1

# ---------------------------------------------------------------- exact polynomial algebra
_RING, _R0, _R1, _R2, _H, _S = ring("R0,R1,R2,h,s", QQ)
_RV = (_R0, _R1, _R2)
_ZERO = _RING.zero
_NOSLIP_N = 1  # wall-normal index (y)


def _dR(p, k: int):
    """∂/∂R_k of a polynomial in (R, h, s) with s = 1/|R| (h held fixed)."""
    return p.diff(_RV[k]) - _RV[k] * _S**3 * p.diff(_S)


def _dx_image(p, k: int):
    return _dR(p, k)


def _dy_image(p, k: int):
    # R = x − P y, h = y₁:  ∂/∂y₁ = ∂/∂R₁ + ∂/∂h,  ∂/∂y₀,₂ = −∂/∂R₀,₂
    return _dR(p, k) + p.diff(_H) if k == _NOSLIP_N else -_dR(p, k)


def _dy_free(p, k: int):
    return -_dR(p, k)


def _oseen(rv):
    """J_ij = δ_ij s + r_i r_j s³ (s = 1/|r|) as ring elements."""
    return [[(_S if i == j else _ZERO) + rv[i] * rv[j] * _S**3 for j in range(3)]
            for i in range(3)]


def green_function():
    """(8π G_img, 8π G_free): the image part and the Stokeslet J(r) as 3×3 ring elements.

    Image part in (R, h, s = 1/|R|) (Blake 1971 eq. 10, wall normal y); free part J(r) in
    the same generators read as (r, −, s = 1/|r|).
    """
    J = _oseen(_RV)
    P = (1, -1, 1)
    img = [[-J[i][j] + 2 * _H * P[j] * _dR(_H * _RV[i] * _S**3 - J[i][_NOSLIP_N], j)
            for j in range(3)] for i in range(3)]
    return img, _oseen(_RV)


def _lap(p, d):
    return sum((d(d(p, k), k) for k in range(3)), _ZERO)


def _blocks(G, dx, dy):
    """The 11×11 ring elements L_row^x L_col^y G (unnormalised strain basis, no 1/8π)."""
    cols = []
    for j in range(3):  # force
        cols.append([G[i][j] + _lap(G[i][j], dy) * QQ(1, 6) for i in range(3)])
    for l in range(3):  # torque: rotlet ½ ε_lpj ∂_{y_p} G_ij
        cols.append([sum((QQ(_EPS[(l, p, j)], 2) * dy(G[i][j], p)
                          for p in range(3) for j in range(3) if (l, p, j) in _EPS), _ZERO)
                     for i in range(3)])
    for m in range(5):  # stresslet
        v = []
        for i in range(3):
            q = sum((QQ(c) * dy(G[i][j], k) for (j, k), c in _BASIS_INT[m].items()), _ZERO)
            v.append(q + _lap(q, dy) * QQ(1, 10))
        cols.append(v)
    M = [[_ZERO] * 11 for _ in range(11)]
    for c, v in enumerate(cols):
        for i in range(3):
            M[i][c] = v[i] + _lap(v[i], dx) * QQ(1, 6)
            M[3 + i][c] = sum((QQ(_EPS[(i, p, q)], 2) * dx(v[q], p)
                               for p in range(3) for q in range(3) if (i, p, q) in _EPS), _ZERO)
        for m in range(5):
            q = sum((QQ(c) * dx(v[k], j) for (j, k), c in _BASIS_INT[m].items()), _ZERO)
            M[6 + m][c] = q + _lap(q, dx) * QQ(1, 10)
    return M


@cache
def _image_blocks():
    img, _ = green_function()
    return _blocks(img, _dx_image, _dy_image)


@cache
def _free_blocks():
    _, free = green_function()
    return _blocks(free, _dR, _dy_free)


def _tables(M):
    """Monomial tables of an 11×11 array of ring elements: (exponents, coefficients, entry)."""
    ex, co, ent = [], [], []
    for i in range(11):
        for j in range(11):
            for mon, c in M[i][j].terms():
                ex.append(mon)
                co.append(float(Fraction(int(c.numerator), int(c.denominator))))
                ent.append(11 * i + j)
    return np.array(ex, dtype=np.int64), np.array(co), np.array(ent, dtype=np.int64)


@cache
def _image_tables():
    return _tables(_image_blocks())


@cache
def _free_tables():
    return _tables(_free_blocks())


def _evaluate(tables, v: np.ndarray) -> np.ndarray:
    """Evaluate the 121 entries at points v (P, 5) = (R0, R1, R2, h, s) → (P, 11, 11)."""
    ex, co, ent = tables
    mono = np.prod(v[:, None, :] ** ex[None, :, :], axis=2) * co[None, :]
    out = np.zeros((v.shape[0], 121))
    for p in range(v.shape[0]):
        out[p] = np.bincount(ent, weights=mono[p], minlength=121)
    return out.reshape(-1, 11, 11) * _SCALE


def wall_block_reference(xa: np.ndarray, xb: np.ndarray) -> np.ndarray:
    """ΔM_αβ (11×11, rows U,Ω,E of α; columns F,T,S of β), wall plane y = 0.

    Fluid on the side of the centres (both heights of one sign, h = x_β,y signed); α = β
    (the sphere and its own image) allowed.
    """
    xa, xb = np.asarray(xa, float), np.asarray(xb, float)
    R = np.array([xa[0] - xb[0], xa[1] + xb[1], xa[2] - xb[2]])
    v = np.array([[R[0], R[1], R[2], xb[1], 1.0 / np.linalg.norm(R)]])
    return _evaluate(_image_tables(), v)[0]


def free_pair_reference(r: np.ndarray) -> np.ndarray:
    """The unbounded pair block M∞_αβ for r = x_α − x_β from the same Faxén algebra."""
    r = np.asarray(r, float)
    v = np.array([[r[0], r[1], r[2], 0.0, 1.0 / np.linalg.norm(r)]])
    return _evaluate(_free_tables(), v)[0]


def wall_correction_reference(x: np.ndarray, plane_y: float, side: int = 1) -> np.ndarray:
    """Full 11N × 11N wall correction ΔM (layout [F|T|S] × [U|Ω|E], CONVENTIONS.md).

    ``side`` = +1: fluid at y > plane_y; −1: fluid at y < plane_y (handled by the signed
    height in Blake's formula, not by reflection).  Every ordered pair (α, β) is evaluated
    separately (no transposes), so the symmetry of the result is a check.
    """
    x = np.array(x, dtype=float)
    if side not in (1, -1):
        raise ValueError("side must be +1 or -1")
    x[:, 1] -= plane_y
    if np.any(side * x[:, 1] <= 0):
        raise ValueError("all centres must lie on the fluid side of the wall")
    n = x.shape[0]
    a, b = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    a, b = a.ravel(), b.ravel()
    R = x[a] - x[b] * np.array([1.0, -1.0, 1.0])
    v = np.column_stack([R, x[b, 1], 1.0 / np.linalg.norm(R, axis=1)])
    blk = _evaluate(_image_tables(), v)
    out = np.zeros((11 * n, 11 * n))
    for k in range(a.size):
        ra = np.r_[3 * a[k] + np.arange(3), 3 * n + 3 * a[k] + np.arange(3),
                   6 * n + 5 * a[k] + np.arange(5)]
        cb = np.r_[3 * b[k] + np.arange(3), 3 * n + 3 * b[k] + np.arange(3),
                   6 * n + 5 * b[k] + np.arange(5)]
        out[np.ix_(ra, cb)] = blk[k]
    return out


# ------------------------------------------------------------- symbolic checks of Blake's G
_URING, _E0, _E1, _E2, _T, _US = ring("e0,e1,e2,t,s", QQ)


def _to_unit(p):
    """Rewrite in e = R s, t = h s, s and reduce by e₀² = 1 − e₁² − e₂² (canonical form).

    Monomials {e₀^{0,1} e₁^b e₂^c t^d s^f} are independent functions, so a polynomial that
    vanishes identically has canonical form zero.
    """
    out = _URING.zero
    rel = 1 - _E1**2 - _E2**2
    for (a, b, c, d, f), co in p.terms():
        out += co * rel ** (a // 2) * _E0 ** (a % 2) * _E1**b * _E2**c * _T**d * _US ** (
            f - a - b - c - d)
    return out


def check_green_function() -> dict[str, int]:
    """Exact checks of Blake's tensor; returns the number of nonzero terms left in each.

    ``no_slip``: G_free + G_img at x₁ = 0 (h = R₁, r = (R₀, −R₁, R₂), |r| = |R|);
    ``divergence``: ∂_{x_i} G_img,ij;  ``stokes``: ε_kli ∂_{x_l} ∇ₓ² G_img,ij;
    ``reciprocity``: G_ij(R, h) − G_ji(−R₀, R₁, −R₂; R₁ − h).  All must be 0.
    """
    img, _ = green_function()
    r_wall = (_R0, -_R1, _R2)
    J_wall = _oseen(r_wall)
    res = {"no_slip": 0, "divergence": 0, "stokes": 0, "reciprocity": 0}
    for i in range(3):
        for j in range(3):
            g = img[i][j].compose(_H, _R1)
            res["no_slip"] += len(_to_unit(g + J_wall[i][j]))
            swapped = img[j][i].compose([(_R0, -_R0), (_R2, -_R2), (_H, _R1 - _H)])
            res["reciprocity"] += len(_to_unit(img[i][j] - swapped))
    for j in range(3):
        res["divergence"] += len(_to_unit(sum((_dR(img[i][j], i) for i in range(3)), _ZERO)))
        lap = [_lap(img[i][j], _dx_image) for i in range(3)]
        for k in range(3):
            c = sum((_EPS[(k, l, i)] * _dR(lap[i], l) for l in range(3) for i in range(3)
                     if (k, l, i) in _EPS), _ZERO)
            res["stokes"] += len(_to_unit(c))
    return res


# -------------------------------------------------------- derivative-free quadrature route
def green_function_numeric(x: np.ndarray, y: np.ndarray, image_only: bool = True) -> np.ndarray:
    """G(x, y) (…, 3, 3) of Blake's formula, wall y = 0, by direct numeric evaluation."""
    x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
    h = y[..., 1]
    R = x - y * np.array([1.0, -1.0, 1.0])
    Rn = np.linalg.norm(R, axis=-1)
    I3 = np.eye(3)
    RR = R[..., :, None] * R[..., None, :]
    JR = I3 / Rn[..., None, None] + RR / Rn[..., None, None] ** 3
    # ∂_k [h R_i/R³ − J_i1(R)] with J_i1 = δ_i1/R + R_i R_1/R³:
    #   h(δ_ik/R³ − 3R_iR_k/R⁵) − [−δ_i1 R_k/R³ + (δ_ik R_1 + R_i δ_1k)/R³ − 3R_iR_1R_k/R⁵]
    R3, R5 = Rn[..., None, None] ** 3, Rn[..., None, None] ** 5
    e1 = I3[1]
    dk = (h[..., None, None] * (I3 / R3 - 3 * RR / R5)
          - (-(e1[:, None] * R[..., None, :]) / R3  # ∂_k δ_i1/R
             + (I3 * R[..., None, 1:2] + R[..., :, None] * e1[None, :]) / R3
             - 3 * RR * R[..., None, 1:2] / R5))
    P = np.array([1.0, -1.0, 1.0])
    img = -JR + 2 * h[..., None, None] * dk * P[None, :]  # index (i, j=k) times P_jj
    G = img
    if not image_only:
        r = x - y
        rn = np.linalg.norm(r, axis=-1)[..., None, None]
        G = G + I3 / rn + r[..., :, None] * r[..., None, :] / rn**3
    return G / (8 * math.pi)


def _sphere_rule(n_theta: int, n_phi: int):
    """Nodes n (Q, 3) and weights w (Q,) on the unit sphere, Σ w = 4π (Gauss × trapezoid)."""
    z, wz = np.polynomial.legendre.leggauss(n_theta)
    phi = 2 * math.pi * np.arange(n_phi) / n_phi
    zz, pp = np.meshgrid(z, phi, indexing="ij")
    st = np.sqrt(1 - zz**2)
    nodes = np.stack([st * np.cos(pp), st * np.sin(pp), zz], axis=-1).reshape(-1, 3)
    w = (wz[:, None] * np.full(n_phi, 2 * math.pi / n_phi)[None, :]).ravel()
    return nodes, w


def _moment_weights(nodes: np.ndarray, w: np.ndarray) -> np.ndarray:
    """(11, 3, Q): row c gives the surface functional of component c acting on u_k(n_q)."""
    Q = nodes.shape[0]
    W = np.zeros((11, 3, Q))
    for k in range(3):
        W[k, k] = w / (4 * math.pi)  # mean value: (1 + ∇²/6) u
    for i in range(3):  # (3/8π) ∮ (n × u)_i
        for (a, b, c), sgn in _EPS.items():
            if a == i:
                W[3 + i, c] += 3 / (8 * math.pi) * sgn * nodes[:, b] * w
    for m in range(5):  # (3/4π) ∮ b_m : (u n)
        for j in range(3):
            for k in range(3):
                if BASIS[m, j, k] != 0.0:
                    W[6 + m, j] += 3 / (4 * math.pi) * BASIS[m, j, k] * nodes[:, k] * w
    return W


def faxen_quadrature_block(xa: np.ndarray, xb: np.ndarray, n_theta: int = 24,
                           n_phi: int = 48, image_only: bool = True) -> np.ndarray:
    """ΔM_αβ (11×11) as a double surface integral of Blake's G over spheres α and β.

    Wall y = 0, fluid on the side of the centres.  ``image_only=False`` (α ≠ β) gives the
    full pair block M∞ + ΔM.  Spectrally accurate while the image singularities stay away
    from both spheres (heights ≳ 1.5).
    """
    nodes, w = _sphere_rule(n_theta, n_phi)
    W = _moment_weights(nodes, w)
    px = np.asarray(xa, float) + nodes  # receiver points
    py = np.asarray(xb, float) + nodes  # source points
    out = np.zeros((11, 11))
    for q in range(nodes.shape[0]):  # receiver node by node: G (Qs, 3, 3)
        G = green_function_numeric(px[q][None, :], py, image_only)
        # u_i(x_q) for each source component c: Σ_s W[c, j, s] G[s, i, j]
        u = np.einsum("cjs,sij->ci", W, G)  # (11 cols, 3)
        out += np.einsum("ri,ci->rc", W[:, :, q], u)
    return out


# ------------------------------------------------------------------ code for sd/farfield/blake.py
def _planar(p):
    """Canonical form with e₂ = 0 (the frame in which R lies in the x–y plane)."""
    return _to_unit(p).compose(_E2, _URING.zero)


def _fmt(c) -> str:
    f = Fraction(int(c.numerator), int(c.denominator))
    return f"{f.numerator}" if f.denominator == 1 else f"{f.numerator}/{f.denominator}"


def _monomial(e0: int, e1: int, t: int) -> str:
    parts = []
    if e0:
        parts.append("e0")
    if e1:
        parts.append("e1" if e1 == 1 else f"e1**{e1}")
    if t:
        parts.append("t" if t == 1 else f"t**{t}")
    return "*".join(parts)


_BLOCK_NAMES = ("U", "U", "U", "W", "W", "W", "E", "E", "E", "E", "E")
_COL_NAMES = ("F", "F", "F", "T", "T", "T", "S", "S", "S", "S", "S")


def _wrap(lhs: str, name: str, groups: list[tuple[int, str]], width: int = 100) -> list[str]:
    """``lhs = Σ sf*(poly)`` as lines of at most ``width`` characters (4-space indent)."""
    one = f"    {lhs} = " + " + ".join(f"s{f}*({p})" for f, p in groups) + f"  # {name}"
    if len(one) <= width:
        return [one]
    out = [f"    {lhs} = (  # {name}"]
    for g, (f, poly) in enumerate(groups):
        head = ("" if g == 0 else "+ ") + f"s{f}*("
        toks = poly.replace(" - ", " \0- ").replace(" + ", " \0+ ").split(" \0")
        line = " " * 8 + head + toks[0]
        cont = " " * (8 + len(head))
        for tok in toks[1:]:
            if len(line) + 1 + len(tok) + 1 > width:
                out.append(line)
                line = cont + tok
            else:
                line += " " + tok
        out.append(line + ")")
    out.append("    )")
    return out


def kernel_source() -> str:
    """Body of ``sd.farfield.blake._frame_block``: the 121 raw entries in the planar frame.

    out[i, j] (rows U,Ω,E; columns F,T,S; strain in the integer basis √2 b₁, √6 b₂, √2 b₃,
    √2 b₄, √2 b₅; without the factor 1/8π) as Σ_f s^f p_f(e₀, e₁, t), s^f written ``sf``.
    Deterministic text (terms sorted).
    """
    M = _image_blocks()
    lines = []
    for i in range(11):
        for j in range(11):
            p = _planar(M[i][j])
            if not p:
                continue
            by_s: dict[int, list[tuple[tuple[int, int, int], object]]] = {}
            for (a, b, _c, d, f), co in p.terms():
                by_s.setdefault(f, []).append(((a, b, d), co))
            groups = []
            for f in sorted(by_s):
                terms = sorted(by_s[f], key=lambda x: x[0])
                txt = []
                for mon, co in terms:
                    m = _monomial(*mon)
                    cs = _fmt(co)
                    neg = cs.startswith("-")
                    cs = cs.lstrip("-")
                    body = (cs if not m else (m if cs == "1" else f"{cs}*{m}"))
                    txt.append(("- " if neg else "+ ") + body)
                poly = " ".join(txt)
                poly = poly[2:] if poly.startswith("+ ") else "-" + poly[2:]
                groups.append((f, poly))
            name = f"{_BLOCK_NAMES[i]}{_COL_NAMES[j]}"
            lines.extend(_wrap(f"out[{i}, {j}]", name, groups))
    return "\n".join(lines) + "\n"


if __name__ == "__main__":  # print the generated kernel body
    print(kernel_source(), end="")
