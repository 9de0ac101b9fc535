r"""Far-field FTS grand mobility M_inf of N equal spheres in unbounded fluid.

Rotne–Prager level couplings of forces, torques and stresslets (Durlofsky,
Brady & Bossis 1987, J. Fluid Mech. 180, 21; Kim & Karrila 1991, ch. 11 and
Table 11.x), a = μ = 1.  The pair blocks follow from the singularity field of
sphere β with the Faxén laws at sphere α:

    u_β(x) = (1 + ∇²/6) J·F/8π + T×x/(8π r³) − (1 + ∇²/10) ∂_k J_ij S_jk/8π,
    U_α = (1 + ∇²/6) u_β,   Ω_α = ½∇×u_β,   E_α = (1 + ∇²/10) sym∇u_β,

with J = I/r + xx/r³.  For r = x_α − x_β, R = |r|, e = r/R they are

    UF = 1/(8π) [(1/R + 2/(3R³))(I − ee) + (2/R − 4/(3R³)) ee]
    ΩF = UT = ε·e /(8π R²)
    ΩT = (3ee − I)/(16π R³)
    E(F) = g_x (ee − I/3)(e·F) + g_y (e F⊥ + F⊥ e),
           g_x = −3(5R² − 8)/(40π R⁴),  g_y = −1/(5π R⁴)
    E(T) = h (e (T×e) + (T×e) e),       h = −3/(16π R³)
    E(S) = m0 P0 S + m1 P1 S + m2 P2 S,
           m0 = 3(12 − 5R²)/(20π R⁵), m1 = 3(5R² − 16)/(40π R⁵), m2 = 3/(10π R⁵)

with P0 S = (3/2)(ee − I/3)(e·S·e), P1 S = e(Se)⊥ + (Se)⊥e, P2 = 1 − P0 − P1
(axial, one- and two-fold modes about e).  Reciprocity gives US = −E(F)ᵀ and
ΩS = E(T)ᵀ, and M_βα = M_αβᵀ, so M_inf is symmetric.  Self terms:
I/(6π), I/(8π), and 3/(20π) on the strain space (an isolated sphere's stresslet
S = (20/3)π E).  These scalars were derived once symbolically (sympy) from the
field above; tests compare them with the published far-field mobility
functions.

Layout (CONVENTIONS.md): generalised force [F (3N) | T (3N) | S (5N)],
generalised velocity [U − u∞ | Ω − Ω∞ | −E∞]; S and E in the orthonormal basis
b1..b5 of symmetric traceless tensors.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from sd.dynamics.assembly import position_map

__all__ = ["BASIS", "grand_mobility", "pair_block", "self_block", "sym_to_vec", "vec_to_sym"]

_S2 = math.sqrt(2.0)
_S6 = math.sqrt(6.0)

#: Orthonormal basis b1..b5 of symmetric traceless 3×3 tensors (CONVENTIONS.md).
BASIS = np.zeros((5, 3, 3))
BASIS[0, 0, 0], BASIS[0, 1, 1] = 1 / _S2, -1 / _S2  # (xx - yy)/√2
BASIS[1, 0, 0], BASIS[1, 1, 1], BASIS[1, 2, 2] = 1 / _S6, 1 / _S6, -2 / _S6  # (xx+yy-2zz)/√6
BASIS[2, 0, 1] = BASIS[2, 1, 0] = 1 / _S2  # (xy + yx)/√2
BASIS[3, 0, 2] = BASIS[3, 2, 0] = 1 / _S2  # (xz + zx)/√2
BASIS[4, 1, 2] = BASIS[4, 2, 1] = 1 / _S2  # (yz + zy)/√2


def sym_to_vec(t: np.ndarray) -> np.ndarray:
    """Coordinates (..., 5) of symmetric traceless tensors (..., 3, 3) in BASIS."""
    return np.einsum("mij,...ij->...m", BASIS, t)


def vec_to_sym(v: np.ndarray) -> np.ndarray:
    """Tensor (..., 3, 3) from BASIS coordinates (..., 5)."""
    return np.einsum("mij,...m->...ij", BASIS, v)


#: Rows/columns of an 11 × 11 pair block outside the monolayer's in-plane set (U_z, Ω_x,
#: Ω_y, b4, b5; sd.bodies.rigid.MONOLAYER_*): what ``mono=True`` leaves out
MONO_SKIPPED = (2, 3, 4, 9, 10)


def local_rows(where: np.ndarray, n: int) -> np.ndarray:
    """(n, 11): the row of each sphere's local component (U 0–2, Ω 3–5, b 6–10) in the
    active matrix, from the grand-layout map ``where`` (−1: not kept)."""
    a = np.arange(n)[:, None]
    grand = np.hstack([3 * a + np.arange(3), 3 * n + 3 * a + np.arange(3),
                       6 * n + 5 * a + np.arange(5)])
    return np.ascontiguousarray(where[grand])


def needs_only_monolayer(rows: np.ndarray) -> bool:
    """True if the :func:`local_rows` ``rows`` keep none of MONO_SKIPPED."""
    return not (rows[:, list(MONO_SKIPPED)] >= 0).any()


@numba.njit(cache=True)
def _project(E: np.ndarray, basis: np.ndarray, out: np.ndarray, nm: int = 5) -> None:
    """out[m] = b_m : E for the first ``nm`` strain basis tensors."""
    for m in range(nm):
        s = 0.0
        for i in range(3):
            for j in range(3):
                s += basis[m, i, j] * E[i, j]
        out[m] = s


#: floats of work space :func:`_pair_block_into` needs (e, E, v, t × e, S·e)
PAIR_SCRATCH = 23


@numba.njit(cache=True)
def _pair_block(r: np.ndarray, basis: np.ndarray, out: np.ndarray) -> None:
    """Fill the 11×11 block M_αβ for r = x_α − x_β (rows U,Ω,E; cols F,T,S)."""
    _pair_block_into(r, basis, out, np.empty(PAIR_SCRATCH))


@numba.njit(cache=True)
def _pair_block_into(r: np.ndarray, basis: np.ndarray, out: np.ndarray,
                     scratch: np.ndarray, mono: bool = False) -> None:
    """:func:`_pair_block` with its small work arrays in ``scratch`` (PAIR_SCRATCH floats): the
    pair loops call it once per pair, and a heap allocation per pair cost more than the
    block itself (1 µs against ~0.3 µs).  ``mono``: only the entries of the monolayer's
    in-plane set are needed (:data:`MONO_SKIPPED` rows and columns are left 0: the strain
    couplings of F_z, T_x, T_y and of b4, b5 are not computed)."""
    R2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2]
    R = math.sqrt(R2)
    e = scratch[0:3]
    for k in range(3):
        e[k] = r[k] / R
    pi = math.pi
    a_perp = (1.0 / R + 2.0 / (3.0 * R * R2)) / (8.0 * pi)
    a_par = (2.0 / R - 4.0 / (3.0 * R * R2)) / (8.0 * pi)
    b = 1.0 / (8.0 * pi * R2)
    c_perp = -1.0 / (16.0 * pi * R * R2)
    c_par = 2.0 / (16.0 * pi * R * R2)
    gx = -3.0 * (5.0 * R2 - 8.0) / (40.0 * pi * R2 * R2)
    gy = -1.0 / (5.0 * pi * R2 * R2)
    h = -3.0 / (16.0 * pi * R * R2)
    R5 = R2 * R2 * R
    m0 = 3.0 * (12.0 - 5.0 * R2) / (20.0 * pi * R5)
    m1 = 3.0 * (5.0 * R2 - 16.0) / (40.0 * pi * R5)
    m2 = 3.0 / (10.0 * pi * R5)
    for i in range(11):
        for j in range(11):
            out[i, j] = 0.0
    # UF, ΩT, ΩF = UT
    for i in range(3):
        for j in range(3):
            ee = e[i] * e[j]
            d = 1.0 if i == j else 0.0
            out[i, j] = a_par * ee + a_perp * (d - ee)
            out[3 + i, 3 + j] = c_par * ee + c_perp * (d - ee)
    # ε_ijk e_k
    out[3 + 0, 1] = b * e[2]
    out[3 + 1, 0] = -b * e[2]
    out[3 + 1, 2] = b * e[0]
    out[3 + 2, 1] = -b * e[0]
    out[3 + 2, 0] = b * e[1]
    out[3 + 0, 2] = -b * e[1]
    for i in range(3):
        for j in range(3):
            out[i, 3 + j] = out[3 + i, j]
    E = scratch[3:12].reshape((3, 3))
    v = scratch[12:17]
    nm = 3 if mono else 5  # strain components b_m computed
    # E(F) and US = -E(F)^T
    for k in range(2 if mono else 3):
        ek = e[k]
        for i in range(3):
            for j in range(3):
                d = 1.0 if i == j else 0.0
                fpi = (1.0 if i == k else 0.0) - e[i] * ek
                fpj = (1.0 if j == k else 0.0) - e[j] * ek
                E[i, j] = gx * (e[i] * e[j] - d / 3.0) * ek + gy * (e[i] * fpj + fpi * e[j])
        _project(E, basis, v, nm)
        for m in range(nm):
            out[6 + m, k] = v[m]
            out[k, 6 + m] = -v[m]
    # E(T) and ΩS = E(T)^T;  T×e for T = unit k
    for k in range(2 if mono else 0, 3):
        txe = scratch[17:20]
        txe[k] = 0.0
        k1 = (k + 1) % 3
        k2 = (k + 2) % 3
        # (t × e)_i = ε_ijl t_j e_l with t = unit k: nonzero i = k2 (+e[k1]) and i = k1 (−e[k2])
        txe[k2] = e[k1]
        txe[k1] = -e[k2]
        for i in range(3):
            for j in range(3):
                E[i, j] = h * (e[i] * txe[j] + txe[i] * e[j])
        _project(E, basis, v, nm)
        for m in range(nm):
            out[6 + m, 3 + k] = v[m]
            out[3 + k, 6 + m] = v[m]
    # E(S)
    Se = scratch[20:23]
    for n in range(nm):
        for i in range(3):
            s = 0.0
            for j in range(3):
                s += basis[n, i, j] * e[j]
            Se[i] = s
        eSe = Se[0] * e[0] + Se[1] * e[1] + Se[2] * e[2]
        for i in range(3):
            for j in range(3):
                d = 1.0 if i == j else 0.0
                p0 = 1.5 * (e[i] * e[j] - d / 3.0) * eSe
                p1 = e[i] * (Se[j] - e[j] * eSe) + (Se[i] - e[i] * eSe) * e[j]
                p2 = basis[n, i, j] - p0 - p1
                E[i, j] = m0 * p0 + m1 * p1 + m2 * p2
        _project(E, basis, v, nm)
        for m in range(nm):
            out[6 + m, 6 + n] = v[m]


@numba.njit(cache=True)
def _scatter(M: np.ndarray, blk: np.ndarray, a: int, b: int, n: int, where: np.ndarray) -> None:
    """Add block (rows of sphere a, cols of sphere b) into the grand matrix.

    ``where[k]`` is the row/column of full-layout index k in M (−1: not kept).
    """
    ro = (3 * a, 3 * n + 3 * a, 6 * n + 5 * a)
    co = (3 * b, 3 * n + 3 * b, 6 * n + 5 * b)
    sz = (3, 3, 5)
    bo = (0, 3, 6)
    for p in range(3):
        for i in range(sz[p]):
            I = where[ro[p] + i]
            if I < 0:
                continue
            for q in range(3):
                for j in range(sz[q]):
                    J = where[co[q] + j]
                    if J >= 0:
                        M[I, J] += blk[bo[p] + i, bo[q] + j]


@numba.njit(cache=True)
def _self_block(out: np.ndarray) -> None:
    for i in range(11):
        for j in range(11):
            out[i, j] = 0.0
    for i in range(3):
        out[i, i] = 1.0 / (6.0 * math.pi)
        out[3 + i, 3 + i] = 1.0 / (8.0 * math.pi)
    for m in range(5):
        out[6 + m, 6 + m] = 3.0 / (20.0 * math.pi)


def _make_grand_mobility(parallel: bool):  # one kernel source, serial and threaded builds
    rng = numba.prange if parallel else range

    @numba.njit(cache=True, parallel=parallel)
    def kernel(x: np.ndarray, basis: np.ndarray, where: np.ndarray, size: int,
               mono: bool) -> np.ndarray:
        n = x.shape[0]
        M = np.zeros((size, size))
        for a in rng(n):
            blk = np.empty((11, 11))
            r = np.empty(3)
            scratch = np.empty(PAIR_SCRATCH)
            _self_block(blk)
            _scatter(M, blk, a, a, n, where)
            for b in range(n):
                if b == a:
                    continue
                for k in range(3):
                    r[k] = x[a, k] - x[b, k]
                _pair_block_into(r, basis, blk, scratch, mono)
                # each iteration owns the rows of sphere a: no write conflicts
                _scatter(M, blk, a, b, n, where)
        return M

    return kernel


_grand_mobility_serial = _make_grand_mobility(False)
_grand_mobility_parallel = _make_grand_mobility(True)
#: below this many spheres threading costs more than it saves
PARALLEL_MIN_SPHERES = 64


def pair_block(r: np.ndarray) -> np.ndarray:
    """The 11×11 pair mobility block M_αβ for r = x_α − x_β (rows U,Ω,E; cols F,T,S)."""
    r = np.ascontiguousarray(r, dtype=float)
    out = np.empty((11, 11))
    _pair_block(r, BASIS, out)
    return out


def self_block() -> np.ndarray:
    """The 11×11 single-sphere mobility block (I/6π, I/8π, 3/20π)."""
    out = np.empty((11, 11))
    _self_block(out)
    return out


def grand_mobility(positions: np.ndarray, components: np.ndarray | None = None) -> np.ndarray:
    """Far-field FTS grand mobility M_inf for sphere centres (N, 3).

    Block layout [F | T | S] (rows: [U | Ω | E]) as in CONVENTIONS.md, (11N, 11N);
    symmetric, positive definite for non-overlapping spheres (centre distance ≥ 2).
    ``components`` (indices into the 11N layout, e.g. the monolayer set of
    :func:`sd.bodies.rigid.component_index`) builds only those rows and columns, in that
    order — equal to ``M[np.ix_(c, c)]`` without forming the full matrix.
    """
    x = np.ascontiguousarray(positions, dtype=float)
    if x.ndim != 2 or x.shape[1] != 3:
        raise ValueError(f"positions must have shape (N, 3), got {x.shape}")
    n = x.shape[0]
    c = np.arange(11 * n) if components is None else np.asarray(components, dtype=np.int64)
    where = position_map(11 * n, c)
    size = c.size
    kernel = _grand_mobility_parallel if n >= PARALLEL_MIN_SPHERES else _grand_mobility_serial
    return kernel(x, BASIS, where, size, needs_only_monolayer(local_rows(where, n)))
