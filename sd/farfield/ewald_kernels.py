r"""The Ewald sums' kernels (numba): real-space pair blocks over the lattice images and the
reciprocal-space rank update, for :class:`sd.farfield.ewald.EwaldOperator` (Beenakker 1986;
the formulas and the splitting are in :mod:`sd.farfield.ewald`'s docstring).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from sd.farfield.mobility import BASIS

__all__: list[str] = []

_SQPI = math.sqrt(math.pi)
_PI32 = math.pi * _SQPI


# --------------------------------------------------------------------------------------
# real space
# --------------------------------------------------------------------------------------


@numba.njit(cache=True, fastmath=False)
def _real_coeffs(R: float, xi: float, c: np.ndarray) -> None:
    """Screened real-space scalars c[0..10] = (a_perp, a_par, b, c_perp, c_par, gx, gy, h,
    m0, m1, m2) at distance R (already divided by 8π: same normalisation as
    sd.farfield.mobility)."""
    R2 = R * R
    iR = 1.0 / R
    iR2 = iR * iR
    iR3 = iR2 * iR
    iR4 = iR2 * iR2
    iR5 = iR4 * iR
    iR6 = iR4 * iR2
    q = xi * xi * R2
    q2 = q * q
    q3 = q2 * q
    q4 = q2 * q2
    q5 = q4 * q
    q6 = q3 * q3
    C = math.erfc(xi * R) / math.pi
    E = math.exp(-q) * xi / _PI32
    # erfc part: the unbounded RP coefficients; exp part: sympy-derived polynomials
    c[0] = C * (3.0 * R2 + 2.0) / 24.0 * iR3 + E * (
        -0.25
        + (-q2 / 3.0 + 2.0 * q / 3.0 + 1.0 / 6.0) * iR2
        + (-q4 / 9.0 + 11.0 * q3 / 18.0 - 7.0 * q2 / 18.0) * iR4
    )
    c[1] = C * (3.0 * R2 - 2.0) / 12.0 * iR3 + E * (
        (q / 3.0 - 1.0 / 3.0) * iR2 + (q3 / 9.0 - 7.0 * q2 / 18.0) * iR4
    )
    c[2] = C / 8.0 * iR2 + E * ((0.25 - 0.25 * q) * iR + (-q3 / 6.0 + 7.0 * q2 / 12.0) * iR3)
    c[3] = -C / 16.0 * iR3 + E * (0.25 * q2 - 0.5 * q - 0.125) * iR2
    c[4] = C / 8.0 * iR3 + E * (0.25 - 0.25 * q) * iR2
    c[5] = -3.0 * C * (5.0 * R2 - 8.0) / 40.0 * iR4 + E * (
        -0.75 * iR + (-0.8 * q2 + 0.8 * q + 1.2) * iR3 + (-0.2 * q4 + 0.9 * q3) * iR5
    )
    c[6] = -0.2 * C * iR4 + E * (
        0.25 * q * iR
        + (4.0 * q3 / 15.0 - 2.0 * q2 / 3.0 - 4.0 * q / 15.0 - 0.4) * iR3
        + (q5 / 15.0 - 7.0 * q4 / 15.0 + 0.45 * q3) * iR5
    )
    c[7] = -3.0 * C / 16.0 * iR3 + E * (
        (0.25 * q2 - 0.25 * q - 0.375) * iR2 + (0.1 * q4 - 0.45 * q3) * iR4
    )
    c[8] = -3.0 * C * (5.0 * R2 - 12.0) / 20.0 * iR5 + E * (
        (-1.5 * q - 1.5) * iR2
        + (-1.2 * q3 + 1.8 * q2 + 2.4 * q + 3.6) * iR4
        + (-0.24 * q5 + 1.44 * q4 - 0.54 * q3) * iR6
    )
    c[9] = 3.0 * C * (5.0 * R2 - 16.0) / 40.0 * iR5 + E * (
        (0.5 * q2 + 0.75) * iR2
        + (0.4 * q4 - 1.4 * q3 + 0.2 * q2 - 1.6 * q - 2.4) * iR4
        + (0.08 * q6 - 0.72 * q5 + 1.22 * q4 - 0.54 * q3) * iR6
    )
    c[10] = 0.3 * C * iR5 + E * (
        -0.5 * q * iR2
        + (-0.4 * q3 + q2 + 0.4 * q + 0.6) * iR4
        + (-0.08 * q5 + 0.56 * q4 - 0.54 * q3) * iR6
    )


@numba.njit(cache=True)
def _assemble(
    r: np.ndarray,
    R: float,
    c: np.ndarray,
    basis: np.ndarray,
    out: np.ndarray,
    v: np.ndarray,
    s: np.ndarray,
) -> None:
    """Add the 11×11 block built from the scalars c (see _real_coeffs) at r (|r| = R) to out.

    v (5, 3) and s (5,) are scratch arrays (v_m = b_m·e, s_m = e·b_m·e)."""
    e0 = r[0] / R
    e1 = r[1] / R
    e2 = r[2] / R
    e = (e0, e1, e2)
    a_perp, a_par, b, c_perp, c_par = c[0], c[1], c[2], c[3], c[4]
    gx, gy, h, m0, m1, m2 = c[5], c[6], c[7], c[8], c[9], c[10]
    for i in range(3):
        for j in range(3):
            ee = e[i] * e[j]
            d = 1.0 if i == j else 0.0
            out[i, j] += a_par * ee + a_perp * (d - ee)
            out[3 + i, 3 + j] += c_par * ee + c_perp * (d - ee)
    # ΩF = UT = b ε_ijl e_l
    be0 = b * e0
    be1 = b * e1
    be2 = b * e2
    out[3, 1] += be2
    out[4, 0] -= be2
    out[4, 2] += be0
    out[5, 1] -= be0
    out[5, 0] += be1
    out[3, 2] -= be1
    out[0, 4] += be2
    out[1, 3] -= be2
    out[1, 5] += be0
    out[2, 4] -= be0
    out[2, 3] += be1
    out[0, 5] -= be1
    # v_m = b_m e, s_m = e·b_m·e
    for m in range(5):
        for i in range(3):
            v[m, i] = basis[m, i, 0] * e0 + basis[m, i, 1] * e1 + basis[m, i, 2] * e2
        s[m] = v[m, 0] * e0 + v[m, 1] * e1 + v[m, 2] * e2
    for m in range(5):
        # E(F)_mk = gx s_m e_k + 2 gy (v_mk − s_m e_k);  US = −E(F)ᵀ
        for k in range(3):
            val = gx * s[m] * e[k] + 2.0 * gy * (v[m, k] - s[m] * e[k])
            out[6 + m, k] += val
            out[k, 6 + m] -= val
        # E(T)_mk = 2h (e × v_m)_k;  ΩS = E(T)ᵀ
        x0 = e1 * v[m, 2] - e2 * v[m, 1]
        x1 = e2 * v[m, 0] - e0 * v[m, 2]
        x2 = e0 * v[m, 1] - e1 * v[m, 0]
        out[6 + m, 3] += 2.0 * h * x0
        out[6 + m, 4] += 2.0 * h * x1
        out[6 + m, 5] += 2.0 * h * x2
        out[3, 6 + m] += 2.0 * h * x0
        out[4, 6 + m] += 2.0 * h * x1
        out[5, 6 + m] += 2.0 * h * x2
        # E(S)_mn = m2 δ + 1.5 (m0 − m2) s_m s_n + 2 (m1 − m2)(v_m·v_n − s_m s_n)
        for n in range(5):
            vv = v[m, 0] * v[n, 0] + v[m, 1] * v[n, 1] + v[m, 2] * v[n, 2]
            ss = s[m] * s[n]
            val = 1.5 * (m0 - m2) * ss + 2.0 * (m1 - m2) * (vv - ss)
            if m == n:
                val += m2
            out[6 + m, 6 + n] += val


@numba.njit(cache=True)
def _assemble_mono(
    r: np.ndarray,
    R: float,
    c: np.ndarray,
    basis: np.ndarray,
    out: np.ndarray,
    v: np.ndarray,
    s: np.ndarray,
) -> None:
    """As :func:`_assemble`, restricted to the z-even local set (0, 1, 5, 6, 7, 8)."""
    e0 = r[0] / R
    e1 = r[1] / R
    e2 = r[2] / R
    e = (e0, e1, e2)
    a_perp, a_par, b, c_perp, c_par = c[0], c[1], c[2], c[3], c[4]
    gx, gy, h, m0, m1, m2 = c[5], c[6], c[7], c[8], c[9], c[10]
    for i in range(2):
        for j in range(2):
            ee = e[i] * e[j]
            d = 1.0 if i == j else 0.0
            out[i, j] += a_par * ee + a_perp * (d - ee)
    out[5, 5] += c_par * e2 * e2 + c_perp * (1.0 - e2 * e2)
    out[5, 0] += b * e1
    out[5, 1] -= b * e0
    out[0, 5] -= b * e1
    out[1, 5] += b * e0
    for m in range(3):
        for i in range(3):
            v[m, i] = basis[m, i, 0] * e0 + basis[m, i, 1] * e1 + basis[m, i, 2] * e2
        s[m] = v[m, 0] * e0 + v[m, 1] * e1 + v[m, 2] * e2
    for m in range(3):
        for k in range(2):
            val = gx * s[m] * e[k] + 2.0 * gy * (v[m, k] - s[m] * e[k])
            out[6 + m, k] += val
            out[k, 6 + m] -= val
        x2 = 2.0 * h * (e0 * v[m, 1] - e1 * v[m, 0])
        out[6 + m, 5] += x2
        out[5, 6 + m] += x2
        for n in range(3):
            vv = v[m, 0] * v[n, 0] + v[m, 1] * v[n, 1] + v[m, 2] * v[n, 2]
            ss = s[m] * s[n]
            val = 1.5 * (m0 - m2) * ss + 2.0 * (m1 - m2) * (vv - ss)
            if m == n:
                val += m2
            out[6 + m, 6 + n] += val


@numba.njit(cache=True)
def _image_sum(
    r0: np.ndarray,
    shifts: np.ndarray,
    rc2: float,
    xi: float,
    basis: np.ndarray,
    blk: np.ndarray,
    work: np.ndarray,
    mono: bool,
) -> int:
    """blk = Σ_n M_real(r0 + shift_n) over shifts with 0 < |r| < r_c; returns the count.

    work: scratch (40,); mono: fill only the z-even local set (0, 1, 5, 6, 7, 8)."""
    c = work[0:11]
    r = work[11:14]
    s = work[14:19]
    v = work[19:34].reshape((5, 3))
    for i in range(11):
        for j in range(11):
            blk[i, j] = 0.0
    cnt = 0
    for t in range(shifts.shape[0]):
        r[0] = r0[0] + shifts[t, 0]
        r[1] = r0[1] + shifts[t, 1]
        r[2] = r0[2] + shifts[t, 2]
        R2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2]
        if R2 >= rc2 or R2 < 1e-24:
            continue
        R = math.sqrt(R2)
        _real_coeffs(R, xi, c)
        if mono:
            _assemble_mono(r, R, c, basis, blk, v, s)
        else:
            _assemble(r, R, c, basis, blk, v, s)
        cnt += 1
    return cnt


@numba.njit(cache=True)
def _do_row(
    a: int,
    x: np.ndarray,
    L: np.ndarray,
    shifts: np.ndarray,
    rc2: float,
    xi: float,
    basis: np.ndarray,
    diag: np.ndarray,
    loc: np.ndarray,
    toff: np.ndarray,
    tcnt: np.ndarray,
    tpos: np.ndarray,
    mono: bool,
    skip_far: bool,
    shear: float,
    M: np.ndarray,
) -> None:
    n = x.shape[0]
    blk = np.empty((11, 11))
    work = np.empty(40)
    r0 = np.empty(3)
    nl = loc.shape[0]
    ia = np.empty(nl, dtype=np.int64)
    ib = np.empty(nl, dtype=np.int64)
    for p in range(nl):
        ia[p] = toff[p] * n + a * tcnt[p] + tpos[p]
    for p in range(nl):
        for q in range(nl):
            M[ia[p], ia[q]] += diag[loc[p], loc[q]]
    for b in range(a + 1, n):
        if shear == 0.0:
            for k in range(3):
                d = x[a, k] - x[b, k]
                r0[k] = d - L[k] * math.floor(d / L[k] + 0.5)
        else:
            # Lees–Edwards: whole rows in y first (each carries the offset in x), then x, z;
            # r0 then lies in the orthorhombic box |r0_k| ≤ L_k/2 (sd.boundaries.lees_edwards)
            d = x[a, 1] - x[b, 1]
            n2 = math.floor(d / L[1] + 0.5)
            r0[1] = d - L[1] * n2
            d = x[a, 0] - x[b, 0] - n2 * shear
            r0[0] = d - L[0] * math.floor(d / L[0] + 0.5)
            d = x[a, 2] - x[b, 2]
            r0[2] = d - L[2] * math.floor(d / L[2] + 0.5)
        # with r_c ≤ min(L)/2 no image is nearer than the minimum image (also sheared: any
        # other image has a component |r_k| ≥ L_k/2, sd.boundaries.lees_edwards)
        if skip_far and r0[0] * r0[0] + r0[1] * r0[1] + r0[2] * r0[2] >= rc2:
            continue
        if _image_sum(r0, shifts, rc2, xi, basis, blk, work, mono) == 0:
            continue
        for p in range(nl):
            ib[p] = toff[p] * n + b * tcnt[p] + tpos[p]
        for p in range(nl):
            cp = loc[p]
            for q in range(nl):
                v = blk[cp, loc[q]]
                M[ia[p], ib[q]] += v
                M[ib[q], ia[p]] += v  # M_ba = M_abᵀ


@numba.njit(cache=True, parallel=True)
def _real_space(
    x: np.ndarray,
    L: np.ndarray,
    shifts: np.ndarray,
    rc2: float,
    xi: float,
    basis: np.ndarray,
    diag: np.ndarray,
    loc: np.ndarray,
    toff: np.ndarray,
    tcnt: np.ndarray,
    tpos: np.ndarray,
    mono: bool,
    skip_far: bool,
    shear: float,
    M: np.ndarray,
) -> None:
    """Add the real-space pair sums and the diagonal (self) blocks into M in place.

    Each matrix element belongs to exactly one pair (a ≤ b), so rows a and n−1−a are
    handled by the same thread (balanced triangular work, no write conflicts)."""
    n = x.shape[0]
    for t in numba.prange((n + 1) // 2):
        _do_row(t, x, L, shifts, rc2, xi, basis, diag, loc, toff, tcnt, tpos, mono, skip_far,
                shear, M)
        if n - 1 - t != t:
            _do_row(
                n - 1 - t,
                x,
                L,
                shifts,
                rc2,
                xi,
                basis,
                diag,
                loc,
                toff,
                tcnt,
                tpos,
                mono,
                skip_far,
                shear,
                M,
            )


# --------------------------------------------------------------------------------------
# reciprocal space
# --------------------------------------------------------------------------------------


@numba.njit(cache=True, parallel=True)
def _recip_matrix_G(
    x: np.ndarray,
    kvec: np.ndarray,
    amp: np.ndarray,
    kind: np.ndarray,
    loc: np.ndarray,
    toff: np.ndarray,
    tcnt: np.ndarray,
    tpos: np.ndarray,
    G: np.ndarray,
) -> None:
    """Fill G (rows: selected components, cols: 4 per k) so that M_recip = G Gᵀ.

    amp[k, p, c] already carries √(2 w_k); kind[c] = 0 for a real amplitude (F),
    1 for an imaginary one (T, S)."""
    n = x.shape[0]
    nk = kvec.shape[0]
    nl = loc.shape[0]
    for a in numba.prange(n):
        for k in range(nk):
            th = kvec[k, 0] * x[a, 0] + kvec[k, 1] * x[a, 1] + kvec[k, 2] * x[a, 2]
            cs = math.cos(th)
            sn = math.sin(th)
            for p in range(nl):
                c = loc[p]
                row = toff[p] * n + a * tcnt[p] + tpos[p]
                for pol in range(2):
                    A = amp[k, pol, c]
                    if kind[c] == 0:  # z = A e^{-iθ}
                        G[row, 4 * k + 2 * pol] = A * cs
                        G[row, 4 * k + 2 * pol + 1] = -A * sn
                    else:  # z = i A e^{-iθ}
                        G[row, 4 * k + 2 * pol] = A * sn
                        G[row, 4 * k + 2 * pol + 1] = A * cs


def _kvectors(L: np.ndarray, kc: float, offset: float = 0.0) -> np.ndarray:
    """Half-space wave vectors 0 < |k| ≤ kc of the reciprocal lattice (one of each ±k).

    For the Lees–Edwards lattice (a2 = (s, Ly, 0), s = ``offset``) the reciprocal vectors
    b_i (a_i·b_j = 2π δ_ij) give k = 2π(m1/Lx, (m2 − m1 s/Lx)/Ly, m3/Lz): for each m1 the
    m2 that keep |k_y| ≤ kc are centred on m1 s/Lx, so the m2 range is widened by
    ⌈m1max |s|/Lx⌉ on both sides (a superset, then cut at |k| ≤ kc).  s = 0 takes the
    orthorhombic path unchanged (same k-vectors, same order, same bits).
    """
    mmax = [int(math.floor(kc * L[d] / (2 * math.pi))) for d in range(3)]
    if offset != 0.0:
        mmax_y = mmax[1] + int(math.ceil(mmax[0] * abs(offset) / L[0]))
        ranges = [np.arange(-mmax[0], mmax[0] + 1), np.arange(-mmax_y, mmax_y + 1),
                  np.arange(-mmax[2], mmax[2] + 1)]
    else:
        ranges = [np.arange(-mm, mm + 1) for mm in mmax]
    m = np.stack(np.meshgrid(*ranges, indexing="ij"), axis=-1).reshape(-1, 3)
    # one of each ±k: a half-space in the integer indices (k is linear in m)
    half = (
        (m[:, 0] > 0)
        | ((m[:, 0] == 0) & (m[:, 1] > 0))
        | ((m[:, 0] == 0) & (m[:, 1] == 0) & (m[:, 2] > 0))
    )
    if offset != 0.0:
        mf = m[half].astype(float)
        mf[:, 1] -= mf[:, 0] * (offset / L[0])
        k = 2 * math.pi * mf / L
    else:
        k = 2 * math.pi * m[half] / L
    k2 = np.einsum("ij,ij->i", k, k)
    return k[k2 <= kc * kc]


def _lattice_shifts(L: np.ndarray, reach: float, offset: float = 0.0) -> np.ndarray:
    """Lattice vectors n1 a1 + n2 a2 + n3 a3 of length ≤ reach (a2 = (offset, Ly, 0)).

    |n2| Ly ≤ reach bounds n2 and n3 as in the orthorhombic cell; |n1 Lx + n2 s| ≤ reach
    needs |n1| ≤ (reach + |n2 s|)/Lx, so the n1 range is widened by ⌈n2max |s|/Lx⌉.
    s = 0 is the orthorhombic enumeration unchanged.
    """
    nmax = [int(math.ceil(reach / L[d])) for d in range(3)]
    if offset != 0.0:
        nmax[0] += int(math.ceil(nmax[1] * abs(offset) / L[0]))
    m = np.stack(
        np.meshgrid(*[np.arange(-nm, nm + 1) for nm in nmax], indexing="ij"), axis=-1
    ).reshape(-1, 3)
    s = m * L
    if offset != 0.0:
        s[:, 0] += m[:, 1] * offset
    return np.ascontiguousarray(s[np.linalg.norm(s, axis=1) <= reach])


def _amplitudes(kvec: np.ndarray, xi: float, V: float) -> np.ndarray:
    """amp[k, p, c]: √(2φ/(V k²)) (ê_p · c_c(k)) without the i of T/S sources."""
    nk = kvec.shape[0]
    amp = np.zeros((nk, 2, 11))
    if nk == 0:
        return amp
    k2 = np.einsum("ij,ij->i", kvec, kvec)
    kn = np.sqrt(k2)
    khat = kvec / kn[:, None]
    # two unit vectors ⊥ k̂
    ref = np.where(np.abs(khat[:, [0]]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    e1 = np.cross(khat, ref)
    e1 /= np.linalg.norm(e1, axis=1)[:, None]
    e2 = np.cross(khat, e1)
    phi = (1.0 + k2 / (4 * xi * xi)) * np.exp(-k2 / (4 * xi * xi))
    sw = np.sqrt(2.0 * phi / (V * k2))
    bk = np.einsum("mij,kj->kmi", BASIS, kvec)  # b_m k
    for p, ep in enumerate((e1, e2)):
        amp[:, p, 0:3] = ((1.0 - k2 / 6.0) * sw)[:, None] * ep
        amp[:, p, 3:6] = 0.5 * sw[:, None] * np.cross(ep, kvec)
        amp[:, p, 6:11] = -((1.0 - k2 / 10.0) * sw)[:, None] * np.einsum("kmi,ki->km", bk, ep)
    return amp
