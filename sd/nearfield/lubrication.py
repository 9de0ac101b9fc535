r"""Pairwise lubrication (near-field) corrections for Stokesian dynamics.

Brady & Bossis (1988, Annu. Rev. Fluid Mech. 20:111); Durlofsky, Brady & Bossis (1987,
JFM 180:21): the grand resistance of N spheres is approximated by

    R = (M_inf)^-1 + sum_pairs (R2B - R2B_inf),

where R2B is the exact resistance of an isolated pair (the two-sphere functions of
:mod:`sd.nearfield.resistance_functions`) and R2B_inf the inverse of the far-field (Rotne-Prager
FTS)
grand mobility of the same isolated pair, :func:`sd.farfield.mobility.grand_mobility`, so that
the two-body interactions already contained in (M_inf)^-1 are not counted twice.

Layout (CONVENTIONS.md).  A pair matrix is 22 x 22 in the N = 2 project layout
``[F1, F2 | T1, T2 | S1, S2]`` (rows 0-2, 3-5, 6-8, 9-11, 12-16, 17-21) acting on
``[U1, U2 | W1, W2 | -E1, -E2]``; F, T, S are exerted ON the fluid, so R is SPD.  With
e the unit vector from sphere 1 to sphere 2 the blocks are (Kim & Karrila 1991, ch. 11;
Jeffrey & Onishi 1984; Jeffrey 1992), for sphere indices (alpha, beta):

    A_ij = 6 pi [X^A e_i e_j + Y^A (d_ij - e_i e_j)]              F <- U
    B_ij = 4 pi Y^B eps_ijk e_k                                      T <- U
    C_ij = 8 pi [X^C e_i e_j + Y^C (d_ij - e_i e_j)]              T <- W
    G_ijk = 4 pi [X^G (e_i e_j - d_ij/3) e_k + Y^G (e_i d_jk + e_j d_ik - 2 e_i e_j e_k)]
                                                                     S <- U
    H_ijk = 8 pi Y^H (e_i eps_jkl e_l + e_j eps_ikl e_l)            S <- W
    M_ijkl = (20/3) pi [X^M d0 + Y^M d1 + Z^M d2]                   S <- E

(a = mu = 1), with the 11 functions for (1,1) and the 12 functions for (1,2).  The blocks
(2,2) and (2,1) follow by relabelling the spheres, i.e. the same formulas with e -> -e
(so Y^B, X^G, Y^G change sign: B_21 = -B_12 etc. for the pseudo/odd tensors), and the
upper triangle is the transpose (B~ = B^T, G~ = G^T, H~ = H^T; KK eq 7.x).  In the basis
b1..b5 (orthonormal, S:E = s.e) with p = e.b.e and q = b.e, the stresslet rows are

    G: X^G p_m e_k + 2 Y^G (q_m - p_m e)_k,   H: 2 Y^H (e x q_m)_k,
    M: X^M (3/2) p_m p_n + 2 Y^M (q_m.q_n - p_m p_n) + Z^M (d_mn - 2 q_m.q_n + p_m p_n / 2).

The far-field pair resistance R2B_inf is tabulated once (22 scalar functions, KK
normalisation, from inverting the 22 x 22 :func:`sd.farfield.mobility.grand_mobility` of a pair on
e = x) on a grid uniform in u = log(s - 2) and interpolated by cubic splines inside the
numba kernels (interpolation error < 1e-9, :func:`far_table_interpolation_error`).

Near-contact floor: pairs closer than ``2 + min_gap`` (also overlapping ones) are evaluated
at ``s = 2 + min_gap``.  Pairs with centre distance >= ``cutoff`` are skipped (the
correction there is < 1e-4 of the self terms for cutoff = 4, see the tests).
"""

from __future__ import annotations

import math

import numba
import numpy as np
from scipy.interpolate import CubicSpline
from scipy.spatial import cKDTree

from sd.farfield.mobility import BASIS  # orthonormal b1..b5 (CONVENTIONS.md)
from sd.nearfield import resistance_functions as rf

_S2 = math.sqrt(2.0)
_S6 = math.sqrt(6.0)

__all__ = [
    "DEFAULT_CUTOFF",
    "DEFAULT_FLOOR",
    "PREFACTORS",
    "pair_resistance",
    "pair_resistance_from_scalars",
    "far_pair_resistance",
    "far_field_scalars",
    "scalars_from_pair_matrix",
    "lubrication_pairs",
    "lubrication_correction",
    "global_indices",
    "far_table_interpolation_error",
    "mixed_mobility",
    "mobility_scalars",
]

from sd.nearfield import DEFAULT_CUTOFF, DEFAULT_FLOOR, periodic_wrap  # noqa: E402

#: Dimensional prefactors of the A, B, C, G, H, M families (a = mu = 1).
PREFACTORS = (6 * math.pi, 4 * math.pi, 8 * math.pi, 4 * math.pi, 8 * math.pi, 20 * math.pi / 3)

# local 22-layout offsets: F1 0, F2 3, T1 6, T2 9, S1 12, S2 17
_F = (0, 3)
_T = (6, 9)
_S = (12, 17)


@numba.njit(cache=True)
def _block(e: np.ndarray, f: np.ndarray, off: int, out: np.ndarray, a: int, b: int) -> None:
    """Lower-triangle entries of block (a <- b) from the functions f[off + 0, 2, ..., 20].

    ``off`` = 0 selects the 11 functions, 1 the 12 functions; ``f`` in rf.NAMES order.
    Writes R[F_a, U_b], R[T_a, U_b], R[T_a, W_b], R[S_a, U_b], R[S_a, W_b], R[S_a, E_b].
    """
    pA = 6.0 * math.pi
    pB = 4.0 * math.pi
    pC = 8.0 * math.pi
    pG = 4.0 * math.pi
    pH = 8.0 * math.pi
    pM = 20.0 * math.pi / 3.0
    xa = f[0 + off]
    ya = f[2 + off]
    yb = f[4 + off]
    xc = f[6 + off]
    yc = f[8 + off]
    xg = f[10 + off]
    yg = f[12 + off]
    yh = f[14 + off]
    xm = f[16 + off]
    ym = f[18 + off]
    zm = f[20 + off]
    fa = 3 * a
    fb = 3 * b
    ta = 6 + 3 * a
    tb = 6 + 3 * b
    sa = 12 + 5 * a
    sb = 12 + 5 * b
    for i in range(3):
        for j in range(3):
            d = 1.0 if i == j else 0.0
            out[fa + i, fb + j] = pA * (xa * e[i] * e[j] + ya * (d - e[i] * e[j]))
            out[ta + i, tb + j] = pC * (xc * e[i] * e[j] + yc * (d - e[i] * e[j]))
    # B_ij = Y^B eps_ijk e_k
    out[ta + 0, fb + 1] = pB * yb * e[2]
    out[ta + 0, fb + 2] = -pB * yb * e[1]
    out[ta + 1, fb + 2] = pB * yb * e[0]
    out[ta + 1, fb + 0] = -pB * yb * e[2]
    out[ta + 2, fb + 0] = pB * yb * e[1]
    out[ta + 2, fb + 1] = -pB * yb * e[0]
    out[ta + 0, fb + 0] = 0.0
    out[ta + 1, fb + 1] = 0.0
    out[ta + 2, fb + 2] = 0.0
    p = np.empty(5)
    q = np.empty((5, 3))
    for m in range(5):
        pm = 0.0
        for i in range(3):
            qi = 0.0
            for j in range(3):
                qi += BASIS[m, i, j] * e[j]
            q[m, i] = qi
            pm += e[i] * qi
        p[m] = pm
    for m in range(5):
        # e x q_m
        c0 = e[1] * q[m, 2] - e[2] * q[m, 1]
        c1 = e[2] * q[m, 0] - e[0] * q[m, 2]
        c2 = e[0] * q[m, 1] - e[1] * q[m, 0]
        for k in range(3):
            out[sa + m, fb + k] = pG * (xg * p[m] * e[k] + 2.0 * yg * (q[m, k] - p[m] * e[k]))
        out[sa + m, tb + 0] = pH * 2.0 * yh * c0
        out[sa + m, tb + 1] = pH * 2.0 * yh * c1
        out[sa + m, tb + 2] = pH * 2.0 * yh * c2
        for n in range(5):
            qq = q[m, 0] * q[n, 0] + q[m, 1] * q[n, 1] + q[m, 2] * q[n, 2]
            pp = p[m] * p[n]
            dmn = 1.0 if m == n else 0.0
            out[sa + m, sb + n] = pM * (
                xm * 1.5 * pp + ym * 2.0 * (qq - pp) + zm * (dmn - 2.0 * qq + 0.5 * pp)
            )


@numba.njit(cache=True)
def _assemble_pair(e: np.ndarray, f: np.ndarray, out: np.ndarray) -> None:
    """22 x 22 pair matrix (layout in the module docstring) from the 22 functions f."""
    # blocks (row, col) = (0,0), (0,1) from e and (1,0), (1,1) from −e, with the 11 or
    # 12 functions; one call site (four inlined copies cost seconds of compilation)
    ee = np.empty(3)
    for q in range(4):
        a, b = q // 2, q % 2
        sign = 1.0 - 2.0 * a
        for i in range(3):
            ee[i] = sign * e[i]
        _block(ee, f, 1 if a != b else 0, out, a, b)
    # symmetric completion: upper triangle (F<-W, F<-E, T<-E) from the lower blocks
    for i in range(22):
        for j in range(22):
            ri = 0 if i < 6 else (1 if i < 12 else 2)
            cj = 0 if j < 6 else (1 if j < 12 else 2)
            if ri < cj:
                out[i, j] = out[j, i]


def pair_resistance_from_scalars(r_vec: np.ndarray, scalars: np.ndarray) -> np.ndarray:
    """22 x 22 pair matrix for separation r_vec = x2 - x1 and the 22 KK-normalised functions."""
    r = np.asarray(r_vec, dtype=float)
    e = r / np.linalg.norm(r)
    out = np.zeros((22, 22))
    _assemble_pair(np.ascontiguousarray(e), np.ascontiguousarray(scalars, dtype=float), out)
    return out


def pair_resistance(r_vec: np.ndarray) -> np.ndarray:
    """Exact two-sphere resistance R2B (22, 22) for r_vec = x2 - x1, |r_vec| > 2.

    Ordering ``[F1, F2, T1, T2, S1, S2]`` x ``[U1, U2, W1, W2, -E1, -E2]`` (the N = 2
    CONVENTIONS.md layout, quantities exerted on the fluid; SPD).
    """
    r = np.asarray(r_vec, dtype=float)
    return pair_resistance_from_scalars(r, rf.resistance_scalars(float(np.linalg.norm(r))))


def mixed_mobility(s: float) -> np.ndarray:
    """Exact two-sphere mobility in the mixed form (U, Ω, S) ← (F, T, E), pair on e = x.

    From the 22 × 22 exact resistance R2B partitioned into velocity (V = U, Ω) and
    strain (E) parts: M_VV = R_VV⁻¹, M_VE = R_VV⁻¹ R_VE, M_EV = −R_EV R_VV⁻¹,
    M_EE = R_EE − R_EV R_VV⁻¹ R_VE (Kim & Karrila 1991, ch. 7).
    """
    R = pair_resistance(np.array([s, 0.0, 0.0]))
    V, E = slice(0, 12), slice(12, 22)
    Mi = np.linalg.inv(R[V, V])
    M = np.zeros((22, 22))
    M[V, V] = Mi
    M[V, E] = Mi @ R[V, E]
    M[E, V] = -R[E, V] @ Mi
    M[E, E] = R[E, E] - R[E, V] @ Mi @ R[V, E]
    return M


def mobility_scalars(s: float) -> np.ndarray:
    """The 22 two-sphere mobility functions x^a … z^m at s, in the shared table's normalisation.

    a, b, c: tensor coefficients over 6π, 4π, 8π; g: −½ of the S←F coefficient; h: −1 ×
    the S←T coefficient; m: coefficient / (20π/3) (Townsend's convention, matched to
    the Wilson 2013 table in ../shared/reference-data).
    """
    fam = [0] * 4 + [1] * 2 + [2] * 4 + [3] * 4 + [4] * 2 + [5] * 6
    P = np.array([PREFACTORS[f] for f in fam])
    raw = scalars_from_pair_matrix(mixed_mobility(s)) * P
    out = raw * P
    out[10:14] = -0.5 * raw[10:14]
    out[14:16] = -raw[14:16]
    out[16:] = raw[16:] / P[16:]
    return out


def scalars_from_pair_matrix(R: np.ndarray) -> np.ndarray:
    """Project a 22 x 22 pair matrix for e = +x onto the 22 functions (KK normalisation).

    Inverse of :func:`pair_resistance_from_scalars` for a pair along +x (used for the
    far-field table and for the mobility functions).
    """
    pA, pB, pC, pG, pH, pM = PREFACTORS
    out = np.zeros(22)
    x, y, z = 0, 1, 2
    vX = _sym_coords(np.diag([2.0, -1.0, -1.0]) / _S6)  # e b e = 2/sqrt6 -> X^M alone
    vY = _sym_coords(np.array([[0, 1, 0], [1, 0, 0], [0, 0, 0]]) / _S2)  # b3: Y^M alone
    vZ = _sym_coords(np.diag([0.0, 1.0, -1.0]) / _S2)  # Z^M alone
    b2 = _sym_coords(np.diag([1.0, 1.0, -2.0]) / _S6)  # e b e = 1/sqrt6, q = e/sqrt6
    b3 = vY
    for o, (a, b) in enumerate(((0, 0), (0, 1))):
        F = lambda i, a=a: _F[a] + i  # noqa: E731
        U = lambda i, b=b: _F[b] + i  # noqa: E731
        T = lambda i, a=a: _T[a] + i  # noqa: E731
        W = lambda i, b=b: _T[b] + i  # noqa: E731
        Sa = slice(_S[a], _S[a] + 5)
        Sb = slice(_S[b], _S[b] + 5)
        out[0 + o] = R[F(x), U(x)] / pA
        out[2 + o] = R[F(y), U(y)] / pA
        out[4 + o] = R[T(y), U(z)] / pB
        out[6 + o] = R[T(x), W(x)] / pC
        out[8 + o] = R[T(y), W(y)] / pC
        out[10 + o] = _S6 * (b2 @ R[Sa, U(x)]) / pG
        out[12 + o] = (b3 @ R[Sa, U(y)]) / (_S2 * pG)
        out[14 + o] = (b3 @ R[Sa, W(z)]) / (_S2 * pH)
        Mab = R[Sa, Sb]
        out[16 + o] = vX @ Mab @ vX / pM
        out[18 + o] = vY @ Mab @ vY / pM
        out[20 + o] = vZ @ Mab @ vZ / pM
    return out


def _sym_coords(t: np.ndarray) -> np.ndarray:
    return np.einsum("mij,ij->m", BASIS, t)


# ----------------------------------------------------------------------------------------
# far-field pair resistance (inverse of the Rotne-Prager FTS pair mobility)
# ----------------------------------------------------------------------------------------


def _pair_mobility(s: float) -> np.ndarray:
    """22 x 22 far-field grand mobility of two spheres at x1 = 0, x2 = s e_x
    (sd.farfield.mobility)."""
    from sd.farfield.mobility import grand_mobility

    return grand_mobility(np.array([[0.0, 0.0, 0.0], [s, 0.0, 0.0]]))


def far_field_scalars(s: float) -> np.ndarray:
    """The 22 functions of R2B_inf = inv(M_inf(pair)) at separation s (direct inversion)."""
    return scalars_from_pair_matrix(np.linalg.inv(_pair_mobility(float(s))))


def far_pair_resistance(r_vec: np.ndarray) -> np.ndarray:
    """R2B_inf (22, 22) of an isolated pair, by direct inversion of its far-field mobility."""
    from sd.farfield.mobility import grand_mobility

    r = np.asarray(r_vec, dtype=float)
    return np.linalg.inv(grand_mobility(np.array([np.zeros(3), r])))


_U_MIN = math.log(1e-9)
_FAR_CACHE: dict[float, tuple[float, float, np.ndarray]] = {}


def _far_table(s_max: float, n_nodes: int = 801) -> tuple[float, float, np.ndarray]:
    """Cubic-spline table of the far-field pair functions in u = log(s - 2).

    Returns (u0, du, coeffs) with coeffs (n_nodes - 1, 4, 22): on [u_i, u_i + du] the
    function is sum_p coeffs[i, p] (u - u_i)^(3 - p).
    """
    key = float(s_max)
    if key in _FAR_CACHE:
        return _FAR_CACHE[key]
    u = np.linspace(_U_MIN, math.log(s_max - 2.0), n_nodes)
    vals = np.array([far_field_scalars(2.0 + math.exp(ui)) for ui in u])
    spl = CubicSpline(u, vals, axis=0, bc_type="not-a-knot")
    coeffs = np.ascontiguousarray(np.transpose(spl.c, (1, 0, 2)))  # (n-1, 4, 22)
    out = (float(u[0]), float(u[1] - u[0]), coeffs)
    _FAR_CACHE[key] = out
    return out


@numba.njit(cache=True)
def _far_eval(s: float, u0: float, du: float, coeffs: np.ndarray, out: np.ndarray) -> None:
    u = math.log(s - 2.0)
    x = (u - u0) / du
    i = int(math.floor(x))
    if i < 0:
        i = 0
        # below the table: the far-field functions are regular at contact; clamp
        u = u0
    if i > coeffs.shape[0] - 1:
        i = coeffs.shape[0] - 1
    h = u - (u0 + i * du)
    for f in range(22):
        out[f] = ((coeffs[i, 0, f] * h + coeffs[i, 1, f]) * h + coeffs[i, 2, f]) * h + coeffs[
            i, 3, f
        ]


def far_table_interpolation_error(s_max: float = 4.0, n_test: int = 400) -> float:
    """Max |spline - direct| of the far-field functions at mid-nodes, relative to max(|f|, 1)."""
    u0, du, coeffs = _far_table(max(s_max, 12.0))
    u = u0 + (np.arange(n_test) + 0.5) * du * ((math.log(s_max - 2.0) - u0) / du) / n_test
    err = 0.0
    buf = np.empty(22)
    for ui in u:
        s = 2.0 + math.exp(ui)
        _far_eval(s, u0, du, coeffs, buf)
        ref = far_field_scalars(s)
        err = max(err, float(np.max(np.abs(buf - ref) / np.maximum(np.abs(ref), 1.0))))
    return err


# ----------------------------------------------------------------------------------------
# many pairs
# ----------------------------------------------------------------------------------------


@numba.njit(cache=True)
def _pair_blocks(
    rvec: np.ndarray,
    min_gap: float,
    c: np.ndarray,
    r: np.ndarray,
    h: np.ndarray,
    u0: float,
    du: float,
    coeffs: np.ndarray,
) -> np.ndarray:
    """(npairs, 22, 22) corrections R2B - R2B_inf for separations rvec (npairs, 3).

    Serial on purpose: ~10 µs a pair (2000 pairs at N = 1000 take ~20 ms), while a
    parallel build of this kernel cost ~7 s more compilation at cold start.
    """
    n = rvec.shape[0]
    out = np.zeros((n, 22, 22))
    for k in range(n):
        d = math.sqrt(rvec[k, 0] ** 2 + rvec[k, 1] ** 2 + rvec[k, 2] ** 2)
        e = np.empty(3)
        for i in range(3):
            e[i] = rvec[k, i] / d
        s = d if d > 2.0 + min_gap else 2.0 + min_gap
        fe = np.empty(22)
        ff = np.empty(22)
        rf.eval_scalars(s, c, r, h, fe)
        _far_eval(s, u0, du, coeffs, ff)
        for f in range(22):
            fe[f] -= ff[f]
        blk = np.zeros((22, 22))
        _assemble_pair(e, fe, blk)
        out[k] = blk
    return out


@numba.njit(cache=True)
def _scatter_dense(L: np.ndarray, pairs: np.ndarray, blocks: np.ndarray, n: int) -> None:
    loc = np.empty(22, dtype=np.int64)
    for k in range(pairs.shape[0]):
        a = pairs[k, 0]
        b = pairs[k, 1]
        for i in range(3):
            loc[i] = 3 * a + i
            loc[3 + i] = 3 * b + i
            loc[6 + i] = 3 * n + 3 * a + i
            loc[9 + i] = 3 * n + 3 * b + i
        for m in range(5):
            loc[12 + m] = 6 * n + 5 * a + m
            loc[17 + m] = 6 * n + 5 * b + m
        for i in range(22):
            gi = loc[i]
            for j in range(22):
                L[gi, loc[j]] += blocks[k, i, j]


def _find_pairs(
    x: np.ndarray, cutoff: float, box: np.ndarray | None, nearest_image_only: bool = False,
    shear: float = 0.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Pairs (i < j) closer than cutoff and their separations x_j - x_i (minimum image).

    ``nearest_image_only``: allow a cut-off of half a box length or more, taking each
    pair once at its nearest image (further images and a sphere's own images are left to
    the far field) instead of refusing the cell.  ``shear``: the Lees–Edwards offset s of
    a sheared cell (the image row above is displaced by s in x; :mod:`sd.boundaries.lees_edwards`).
    """
    if box is not None and shear != 0.0:
        from sd.boundaries.lees_edwards import pairs_within

        L = np.asarray(box, dtype=float)
        if np.any(cutoff >= 0.5 * L):
            raise ValueError(f"lubrication cutoff {cutoff} must be < half the box lengths {L}")
        return pairs_within(x, cutoff, L, shear)
    if box is None:
        tree = cKDTree(x)
        pairs = tree.query_pairs(cutoff, output_type="ndarray")
        rvec = x[pairs[:, 1]] - x[pairs[:, 0]] if len(pairs) else np.zeros((0, 3))
        return pairs.astype(np.int64), rvec
    L = np.asarray(box, dtype=float)
    if np.any(cutoff >= 0.5 * L) and not nearest_image_only:
        raise ValueError(f"lubrication cutoff {cutoff} must be < half the box lengths {L}")
    tree = cKDTree(periodic_wrap(x, L), boxsize=L)
    pairs = tree.query_pairs(cutoff, output_type="ndarray").astype(np.int64)
    if len(pairs) == 0:
        return pairs.reshape(0, 2), np.zeros((0, 3))
    rvec = x[pairs[:, 1]] - x[pairs[:, 0]]
    rvec -= L * np.round(rvec / L)
    return pairs, rvec


def lubrication_pairs(
    positions: np.ndarray,
    cutoff: float = DEFAULT_CUTOFF,
    min_gap: float = DEFAULT_FLOOR,
    box: np.ndarray | None = None,
    exclude_same_body: np.ndarray | None = None,
    nearest_image_only: bool = False,
    shear: float = 0.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Pair list (npairs, 2) and their 22 x 22 corrections R2B - R2B_inf (npairs, 22, 22).

    ``exclude_same_body``: optional (N,) body labels; pairs within one body are skipped.
    ``nearest_image_only``: see :func:`_find_pairs` (small periodic cells).
    ``shear``: Lees–Edwards offset s of a sheared ``box`` (finite; 0: orthorhombic).
    """
    shear = float(shear)
    if not math.isfinite(shear):
        raise ValueError(f"shear (the Lees-Edwards offset) must be finite, got {shear!r}")
    x = np.ascontiguousarray(positions, dtype=float)
    if x.ndim != 2 or x.shape[1] != 3:
        raise ValueError(f"positions must have shape (N, 3), got {x.shape}")
    if not cutoff > 2.0:
        raise ValueError(f"cutoff must be > 2 (centre distance), got {cutoff!r}")
    if not min_gap > 0.0:
        raise ValueError(f"min_gap must be > 0, got {min_gap!r}")
    pairs, rvec = _find_pairs(x, float(cutoff), None if box is None else np.asarray(box),
                              nearest_image_only, shear)
    if exclude_same_body is not None and len(pairs):
        lab = np.asarray(exclude_same_body)
        keep = lab[pairs[:, 0]] != lab[pairs[:, 1]]
        pairs, rvec = pairs[keep], rvec[keep]
    if len(pairs) == 0:
        return pairs.reshape(0, 2), np.zeros((0, 22, 22))
    c, r, h = rf.kernel_tables()
    u0, du, coeffs = _far_table(max(12.0, float(cutoff) + 1.0))
    blocks = _pair_blocks(np.ascontiguousarray(rvec), float(min_gap), c, r, h, u0, du, coeffs)
    return pairs, blocks


def lubrication_correction(
    positions: np.ndarray,
    cutoff: float = DEFAULT_CUTOFF,
    min_gap: float = DEFAULT_FLOOR,
    box: np.ndarray | None = None,
    exclude_same_body: np.ndarray | None = None,
    sparse: bool = False,
    shear: float = 0.0,
):
    """Sum over pairs of (R2B - R2B_inf), as a dense (11N, 11N) array (or scipy CSR).

    positions (N, 3); ``cutoff`` centre distance beyond which pairs are skipped (default
    :data:`DEFAULT_CUTOFF`, System's); ``min_gap`` near-contact floor on the gap s - 2
    (default :data:`DEFAULT_FLOOR`); ``box`` optional
    periodic cell lengths (3,) (minimum-image pairs, cutoff < L/2); ``exclude_same_body``
    optional body labels (pairs of one rigid body skipped); ``shear`` the Lees–Edwards
    offset of a sheared box.  Layout CONVENTIONS.md.
    """
    x = np.ascontiguousarray(positions, dtype=float)
    n = x.shape[0]
    pairs, blocks = lubrication_pairs(x, cutoff, min_gap, box, exclude_same_body, shear=shear)
    if sparse:
        import scipy.sparse as sps

        loc = global_indices(pairs, n)  # (npairs, 22)
        rows = np.repeat(loc, 22, axis=1).ravel()
        cols = np.tile(loc, (1, 22)).ravel()
        return sps.csr_matrix((blocks.ravel(), (rows, cols)), shape=(11 * n, 11 * n))
    L = np.zeros((11 * n, 11 * n))
    if len(pairs):
        _scatter_dense(L, pairs, blocks, n)
    return L


def global_indices(pairs: np.ndarray, n: int) -> np.ndarray:
    """(npairs, 22) rows of each pair's [F1, F2, T1, T2, S1, S2] entries in the full 11 n
    grand layout (CONVENTIONS.md)."""
    a = pairs[:, 0:1]
    b = pairs[:, 1:2]
    i3 = np.arange(3)[None, :]
    i5 = np.arange(5)[None, :]
    return np.hstack(
        [3 * a + i3, 3 * b + i3, 3 * n + 3 * a + i3, 3 * n + 3 * b + i3,
         6 * n + 5 * a + i5, 6 * n + 5 * b + i5]
    )  # fmt: skip
