r"""Numba kernels of :mod:`sd.farfield.periodic_slab` (the periodic two-wall far field):
the slab transforms in the frame of k, Blake's point-force tensor, the Hankel sums of the
real-space images, the Fourier sum with the residual's closed-form modes, and the
nearest-image RPB.  The equations and their references are in that module's docstring.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from sd.farfield.blake import _wall_block
from sd.farfield.mobility import PAIR_SCRATCH, _pair_block_into, _self_block

__all__: list[str] = []

@numba.njit(cache=True)
def _row(t: int, n: int) -> int:
    """Row of iteration t of a balanced loop over ``range(2 * ((n + 1) // 2))``: rows t/2
    and n − 1 − t/2 alternate, so consecutive iterations pair a long row (many j ≥ i)
    with a short one; −1 for the duplicate middle row of an odd n."""
    i = t // 2 if t % 2 == 0 else n - 1 - t // 2
    if t % 2 == 1 and i == t // 2:
        return -1
    return i


@numba.njit(cache=True)
def _add_pair(out: np.ndarray, i: int, j: int, blk: np.ndarray) -> None:
    """out[i, j] += blk and, for j ≠ i, out[j, i] += blkᵀ (3 × 3 blocks; reciprocity)."""
    for a in range(3):
        for b in range(3):
            out[3 * i + a, 3 * j + b] += blk[a, b]
            if j != i:
                out[3 * j + b, 3 * i + a] += blk[a, b]


@numba.njit(cache=True)
def _bessel(tab: np.ndarray, z: float, out: np.ndarray) -> None:
    """J0, J1, J2 at z ≥ 0 by cubic Hermite interpolation of ``tab``."""
    h = 0.02  # = periodic_slab._BESSEL_STEP, the table's spacing
    t = z / h
    i = int(t)
    s = t - i
    s2 = s * s
    s3 = s2 * s
    h00 = 2 * s3 - 3 * s2 + 1
    h10 = s3 - 2 * s2 + s
    h01 = -2 * s3 + 3 * s2
    h11 = s3 - s2
    for n in range(3):
        out[n] = (h00 * tab[n, i] + h01 * tab[n, i + 1]
                  + h * (h10 * tab[3 + n, i] + h11 * tab[3 + n, i + 1]))


@numba.njit(cache=True)
def _frame(k: float, y: float, y0: float, H: float, e: float, el: float, eu: float,
           g: np.ndarray) -> None:
    """k B̂ in the frame of k, g = (LL, TT, yy, X_Ly, X_yL), free + both images, from the
    exponentials e = e^{-k|y − y0|}, el = e^{-k(y + y0)}, eu = e^{-k(2H − y − y0)}."""
    d = y - y0
    ad = abs(d)
    g[0] = (1.0 - k * ad) * e / 4.0
    g[1] = 0.5 * e
    g[2] = (1.0 + k * ad) * e / 4.0
    g[3] = -k * d * e / 4.0
    g[4] = -k * d * e / 4.0
    for wall in range(2):
        if wall == 0:
            u, s, sg, ex = y, y0, 1.0, el
        else:
            u, s, sg, ex = H - y, H - y0, -1.0, eu
        g[0] += -(2.0 * k * k * s * u - k * (s + u) + 1.0) * ex / 4.0
        g[2] += -(2.0 * k * k * s * u + k * (s + u) + 1.0) * ex / 4.0
        g[1] += -0.5 * ex
        g[3] += sg * k * (2.0 * k * s * u - s + u) * ex / 4.0
        g[4] += -sg * k * (2.0 * k * s * u + s - u) * ex / 4.0


@numba.njit(cache=True)
def _blake_frame(k: float, y: float, y0: float, H: float, g: np.ndarray) -> None:
    """k B̂ in the frame of k (:func:`_frame` with its exponentials computed here)."""
    _frame(k, y, y0, H, math.exp(-k * abs(y - y0)), math.exp(-k * (y + y0)),
           math.exp(-k * (2.0 * H - y - y0)), g)


@numba.njit(cache=True)
def _exps(k: float, y: np.ndarray, H: float, out: np.ndarray) -> None:
    """out[0, i] = e^{-k y_i}, out[1, i] = e^{-k (H − y_i)}."""
    for i in range(y.shape[0]):
        out[0, i] = math.exp(-k * y[i])
        out[1, i] = math.exp(-k * (H - y[i]))


@numba.njit(cache=True)
def _pair_exps(k: float, ex: np.ndarray, i: int, j: int, yi: float, yj: float, H: float
               ) -> tuple[float, float, float]:
    """(e^{-k|yi − yj|}, e^{-k(yi + yj)}, e^{-k(2H − yi − yj)}) from the per-sphere ``ex``."""
    if k * H < 600.0:
        e = ex[0, i] / ex[0, j] if yi >= yj else ex[0, j] / ex[0, i]
    else:  # the ratio of two underflowed exponentials
        e = math.exp(-k * abs(yi - yj))
    return e, ex[0, i] * ex[0, j], ex[1, i] * ex[1, j]


@numba.njit(cache=True)
def _oseen_blake(r0: float, r2: float, y: float, y0: float, H: float, free: bool,
                 sign: float, out: np.ndarray) -> None:
    """out += sign × B (3×3): Oseen tensor (if ``free``) + Blake's point-force images of both
    planes.

    Field at (r0, y, r2) relative to a source at (0, y0, 0) in the plane; Blake (1971):
    8π G_ij = J_ij(r) − J_ij(R) + 2h P_jj ∂_{R_j}[h R_i/R³ − J_iy(R)], R = x − P x₀.
    """
    c = sign / (8.0 * math.pi)
    r = np.empty(3)
    R = np.empty(3)
    # free Stokeslet
    r[0], r[1], r[2] = r0, y - y0, r2
    if free:
        rr = math.sqrt(r[0] ** 2 + r[1] ** 2 + r[2] ** 2)
        for i in range(3):
            for j in range(3):
                out[i, j] += c * ((1.0 if i == j else 0.0) / rr + r[i] * r[j] / rr ** 3)
    for wall in range(2):
        if wall == 0:
            u, h, sg = y, y0, 1.0
        else:
            u, h, sg = H - y, H - y0, -1.0
        R[0], R[1], R[2] = r0, u + h, r2
        Rn = math.sqrt(R[0] ** 2 + R[1] ** 2 + R[2] ** 2)
        R3 = Rn ** 3
        R5 = R3 * Rn * Rn
        for i in range(3):
            for j in range(3):
                dij = 1.0 if i == j else 0.0
                di1 = 1.0 if i == 1 else 0.0
                d1j = 1.0 if j == 1 else 0.0
                Jm = dij / Rn + R[i] * R[j] / R3
                # ∂_j [h R_i/R³ − (δ_i1/R + R_i R_1/R³)]
                D = (h * (dij / R3 - 3.0 * R[i] * R[j] / R5) + di1 * R[j] / R3
                     - (dij * R[1] + R[i] * d1j) / R3 + 3.0 * R[i] * R[1] * R[j] / R5)
                P = -1.0 if j == 1 else 1.0
                val = c * (-Jm + 2.0 * h * P * D)
                # upper plane: reflect y (components i, j = 1 change sign once each)
                if sg < 0.0:
                    if i == 1:
                        val = -val
                    if j == 1:
                        val = -val
                out[i, j] += val


@numba.njit(cache=True)
def _hankel_add(gq: np.ndarray, kq: np.ndarray, rho: float, cx: float, cz: float,
                tab: np.ndarray, sign: float, out: np.ndarray) -> None:
    """out += sign × (field of the transforms gq (nq, 5) on nodes kq, weights folded in) at
    in-plane offset ρ (cx, cz) = e_ρ."""
    jb = np.empty(3)
    rr = 0.0
    pp = 0.0
    yy = 0.0
    ry = 0.0
    yr = 0.0
    for q in range(kq.shape[0]):
        _bessel(tab, kq[q] * rho, jb)
        a = gq[q, 0] + gq[q, 1]
        d = gq[q, 0] - gq[q, 1]
        rr += 0.5 * (a * jb[0] - d * jb[2])
        pp += 0.5 * (a * jb[0] + d * jb[2])
        yy += gq[q, 2] * jb[0]
        ry -= gq[q, 3] * jb[1]
        yr -= gq[q, 4] * jb[1]
    f = sign / (2.0 * math.pi)
    rr *= f
    pp *= f
    yy *= f
    ry *= f
    yr *= f
    out[0, 0] += rr * cx * cx + pp * cz * cz
    out[2, 2] += rr * cz * cz + pp * cx * cx
    out[0, 2] += (rr - pp) * cx * cz
    out[2, 0] += (rr - pp) * cx * cz
    out[1, 1] += yy
    out[0, 1] += ry * cx
    out[2, 1] += ry * cz
    out[1, 0] += yr * cx
    out[1, 2] += yr * cz


@numba.njit(cache=True, parallel=True)
def _real_sum(x: np.ndarray, H: float, Lx: float, Lz: float, rho_c: float, kq: np.ndarray,
              wq: np.ndarray, chi: np.ndarray, tab: np.ndarray) -> np.ndarray:
    """Real-space part Σ_{n∈W}(B − B^χ) − B(n₀) (3n × 3n; the self B(0) skipped)."""
    n = x.shape[0]
    out = np.zeros((3 * n, 3 * n))
    nq = kq.shape[0]
    mx = int(math.ceil(rho_c / Lx)) + 1
    mz = int(math.ceil(rho_c / Lz)) + 1
    ex = np.empty((nq, 2, n))
    for q in range(nq):
        _exps(kq[q], x[:, 1], H, ex[q])
    for t in numba.prange(2 * ((n + 1) // 2)):
        i = _row(t, n)
        if i < 0:
            continue
        gq = np.empty((nq, 5))
        g = np.empty(5)
        blk = np.zeros((3, 3))
        for j in range(i, n):
            have_g = False  # the transforms on the nodes, built when an image needs them
            for a in range(3):
                for b in range(3):
                    blk[a, b] = 0.0
            d0 = x[i, 0] - x[j, 0]
            d2 = x[i, 2] - x[j, 2]
            n0 = -Lx * round(d0 / Lx)
            n2 = -Lz * round(d2 / Lz)
            r0m, r2m = d0 + n0, d2 + n2
            in_w = False
            for p in range(-mx, mx + 1):
                for l in range(-mz, mz + 1):
                    r0 = r0m + p * Lx
                    r2 = r2m + l * Lz
                    rho = math.sqrt(r0 * r0 + r2 * r2)
                    if rho >= rho_c:
                        continue
                    if not have_g:
                        for q in range(nq):
                            e, el, eu = _pair_exps(kq[q], ex[q], i, j, x[i, 1], x[j, 1], H)
                            _frame(kq[q], x[i, 1], x[j, 1], H, e, el, eu, g)
                            for c in range(5):
                                gq[q, c] = g[c] * wq[q] * chi[q]
                        have_g = True
                    nearest = p == 0 and l == 0
                    if nearest:
                        in_w = True
                    else:
                        _oseen_blake(r0, r2, x[i, 1], x[j, 1], H, True, 1.0, blk)
                    if rho > 0.0:
                        _hankel_add(gq, kq, rho, r0 / rho, r2 / rho, tab, -1.0, blk)
                    else:
                        _hankel_add(gq, kq, 0.0, 1.0, 0.0, tab, -1.0, blk)
            if not in_w:  # n₀ outside W: B − B^χ is below tol there, but −B(n₀) remains
                _oseen_blake(r0m, r2m, x[i, 1], x[j, 1], H, True, -1.0, blk)
            _add_pair(out, i, j, blk)
    return out


@numba.njit(cache=True)
def _residual_terms(q: float, Cc: np.ndarray, a_exp: np.ndarray, dq: np.ndarray,
                    out: np.ndarray) -> None:
    """One row of the residual table (5, terms, 4) at q = kH (:func:`_residual_plan`)."""
    E = math.exp(-2.0 * q)
    om = -math.expm1(-2.0 * q)
    dm = om * om - 4.0 * q * q * E
    for c in range(5):
        den = 2.0 * q * om if c == 1 else -4.0 * dm * (q if dq[c] > 0 else 1.0)
        for t in range(a_exp.shape[0]):
            f = q * math.exp(q * a_exp[t]) / den
            for m in range(4):
                acc = 0.0
                qp = 1.0
                for i in range(5):
                    acc += qp * Cc[c, t, i, m]
                    qp *= q
                out[c, t, m] = f * acc


@numba.njit(cache=True)
def _mode_prep(x: np.ndarray, H: float, kx: np.ndarray, kz: np.ndarray, rc_index: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per-sphere factors of the Fourier modes: ep (e^{q y_i/H} of the closed-form residual
    rows), ex (:func:`_exps` per mode), ph (cos, sin of k·x_i per mode)."""
    n = x.shape[0]
    nm = kx.shape[0]
    nrc = 0
    for m in range(nm):
        nrc = max(nrc, rc_index[m] + 1)
    ep = np.empty((nrc, n))
    for m in range(nm):
        r = rc_index[m]
        if r >= 0:
            q = math.sqrt(kx[m] ** 2 + kz[m] ** 2) * H
            for i in range(n):
                ep[r, i] = math.exp(q * x[i, 1] / H)
    ex = np.empty((nm, 2, n))
    ph = np.empty((nm, 2, n))
    for m in range(nm):
        k = math.sqrt(kx[m] ** 2 + kz[m] ** 2)
        _exps(k, x[:, 1], H, ex[m])
        for i in range(n):
            th = kx[m] * x[i, 0] + kz[m] * x[i, 2]
            ph[m, 0, i] = math.cos(th)
            ph[m, 1, i] = math.sin(th)
    return ep, ex, ph


@numba.njit(cache=True)
def _mode_g(m: int, k: float, i: int, j: int, p: int, x: np.ndarray, H: float,
            ex: np.ndarray, ep: np.ndarray, chi: np.ndarray, wm: np.ndarray,
            rc_index: np.ndarray, D: np.ndarray, bc: np.ndarray, gr_index: np.ndarray,
            gr: np.ndarray, Cc: np.ndarray, a_exp: np.ndarray, dq: np.ndarray,
            Dm: np.ndarray, g: np.ndarray) -> None:
    """g = k(B̂χ + r̂) of mode m for the pair (i, j) (pair index p, i ≤ j row-major) in the
    frame of k (LL, TT, yy, X_Ly, X_yL): the filtered Blake transform plus the residual,
    by its closed-form terms (``rc_index``, ``D``, ``bc``) or the precomputed k r̂
    (``gr_index``, ``gr``); ``chi`` already carries the mode weight ``wm``."""
    e, el, eu = _pair_exps(k, ex[m], i, j, x[i, 1], x[j, 1], H)
    _frame(k, x[i, 1], x[j, 1], H, e, el, eu, g)
    for c in range(5):
        g[c] *= chi[m]
    gi = gr_index[m]
    if gi >= 0:
        for c in range(5):
            g[c] += wm[m] * gr[gi, p, c]
    r = rc_index[m]
    if r >= 0:
        if D.shape[0] == 0:
            _residual_terms(k * H, Cc, a_exp, dq, Dm)
        else:
            Dm[:, :, :] = D[r]
        u = x[i, 1] / H
        s = x[j, 1] / H
        us = u * s
        for tt in range(bc.shape[0]):
            eb = ep[r, i] if bc[tt, 0] > 0 else 1.0 / ep[r, i]
            ec = ep[r, j] if bc[tt, 1] > 0 else 1.0 / ep[r, j]
            ee = eb * ec
            for c in range(5):
                d = Dm[c, tt]
                g[c] += wm[m] * ee * (d[0] + d[1] * u + d[2] * s + d[3] * us)


@numba.njit(cache=True, parallel=True)
def _fourier_sum(x: np.ndarray, H: float, A: float, kx: np.ndarray, kz: np.ndarray,
                 chi: np.ndarray, wm: np.ndarray, rc_index: np.ndarray, D: np.ndarray,
                 bc: np.ndarray, gr_index: np.ndarray, gr: np.ndarray, Cc: np.ndarray,
                 a_exp: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """(1/A) Σ_{k≠0} [B̂χ + r̂] e^{ik·r} + the k = 0 mean flow (3n × 3n); ``wm`` the
    modes' weights (2: a folded ±k_z pair of a monolayer, ``chi`` already weighted; its
    odd components are left out).  The residual r̂:
    closed-form terms (``rc_index``, ``D``, ``bc``: :func:`_residual_plan`) or precomputed
    k r̂ (``gr_index``, ``gr`` (modes, pairs i ≤ j row-major, 5))."""
    n = x.shape[0]
    out = np.zeros((3 * n, 3 * n))
    nm = kx.shape[0]
    nt = bc.shape[0]
    ep, ex, ph = _mode_prep(x, H, kx, kz, rc_index)
    for t in numba.prange(2 * ((n + 1) // 2)):
        i = _row(t, n)
        if i < 0:
            continue
        g = np.empty(5)
        blk = np.empty((3, 3))
        Dm = np.empty((5, nt, 4))
        base = i * n - (i * (i - 1)) // 2
        for j in range(i, n):
            p = base + (j - i)
            xx = 0.0
            zz = 0.0
            xz = 0.0
            yy = 0.0
            xy = 0.0
            zy = 0.0
            yx = 0.0
            yz = 0.0
            for m in range(nm):
                k = math.sqrt(kx[m] ** 2 + kz[m] ** 2)
                _mode_g(m, k, i, j, p, x, H, ex, ep, chi, wm, rc_index, D, bc, gr_index, gr,
                        Cc, a_exp, dq, Dm, g)
                # cos, sin of k·(x_i − x_j)
                cs = (ph[m, 0, i] * ph[m, 0, j] + ph[m, 1, i] * ph[m, 1, j]) * 2.0 / (A * k)
                sn = (ph[m, 1, i] * ph[m, 0, j] - ph[m, 0, i] * ph[m, 1, j]) * 2.0 / (A * k)
                ck = kx[m] / k
                sk = kz[m] / k
                xx += cs * (ck * ck * g[0] + sk * sk * g[1])
                zz += cs * (sk * sk * g[0] + ck * ck * g[1])
                yy += cs * g[2]
                xy -= sn * ck * g[3]
                yx -= sn * ck * g[4]
                if wm[m] == 1.0:  # odd in k_z: cancels between ±k_z when folded
                    xz += cs * ck * sk * (g[0] - g[1])
                    zy -= sn * sk * g[3]
                    yz -= sn * sk * g[4]
            # k = 0: the mean flow of a net force per cell between walls at rest
            lo = min(x[i, 1], x[j, 1])
            hi = max(x[i, 1], x[j, 1])
            g1 = lo * (H - hi) / (H * A)
            xx += g1
            zz += g1
            blk[0, 0], blk[0, 1], blk[0, 2] = xx, xy, xz
            blk[1, 0], blk[1, 1], blk[1, 2] = yx, yy, yz
            blk[2, 0], blk[2, 1], blk[2, 2] = xz, zy, zz
            _add_pair(out, i, j, blk)
    return out


@numba.njit(cache=True)
def _fourier_modes(x: np.ndarray, H: float, kx: np.ndarray, kz: np.ndarray,
                   chi: np.ndarray, wm: np.ndarray, rc_index: np.ndarray, D: np.ndarray,
                   bc: np.ndarray, gr_index: np.ndarray, gr: np.ndarray, Cc: np.ndarray,
                   a_exp: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """g = k(B̂χ + r̂) (:func:`_mode_g`) of every mode and pair i ≤ j (row-major):
    array (modes, 5, pairs), for the per-cell table (:mod:`sd.farfield.periodic_table`)."""
    n = x.shape[0]
    nm = kx.shape[0]
    nt = bc.shape[0]
    npair = n * (n + 1) // 2
    out = np.empty((nm, 5, npair))
    ep, ex, _ = _mode_prep(x, H, kx, kz, rc_index)
    for m in range(nm):
        g = np.empty(5)
        Dm = np.empty((5, nt, 4))
        k = math.sqrt(kx[m] ** 2 + kz[m] ** 2)
        p = 0
        for i in range(n):
            for j in range(i, n):
                _mode_g(m, k, i, j, p, x, H, ex, ep, chi, wm, rc_index, D, bc, gr_index, gr,
                        Cc, a_exp, dq, Dm, g)
                for c in range(5):
                    out[m, c, p] = g[c]
                p += 1
    return out


@numba.njit(cache=True, parallel=True)
def _rpb_kernel(x: np.ndarray, H: float, Lx: float, Lz: float, basis: np.ndarray,
                scale: np.ndarray, signs: np.ndarray, rows: np.ndarray, act: np.ndarray,
                size: int, mono: bool) -> np.ndarray:
    """M_RPB of every pair at its nearest image: the pairs b ≥ a, each block scattered with
    its transpose (M is symmetric: Swan & Brady's RPB is reciprocal), rows balanced.

    ``rows[a, l]`` is the row of sphere a's local component l (0 … 10: U, Ω, b1 … b5) in
    M (−1: not kept), ``act`` the local components kept for some sphere: only those
    entries of a block are combined and scattered; ``mono``: the pair block may skip the
    components outside the monolayer's in-plane set."""
    n = x.shape[0]
    na = act.shape[0]
    M = np.zeros((size, size))
    for t in numba.prange(2 * ((n + 1) // 2)):
        a = _row(t, n)
        if a < 0:
            continue
        blk = np.empty((11, 11))
        wb = np.empty((11, 11))
        work = np.empty((3, 11, 11))
        scratch = np.empty(PAIR_SCRATCH)
        r = np.empty(3)
        xa = np.empty(3)
        xb = np.empty(3)
        for b in range(a, n):
            r[0] = x[a, 0] - x[b, 0]
            r[1] = x[a, 1] - x[b, 1]
            r[2] = x[a, 2] - x[b, 2]
            r[0] -= Lx * round(r[0] / Lx)
            r[2] -= Lz * round(r[2] / Lz)
            if b == a:
                _self_block(blk)
            else:
                _pair_block_into(r, basis, blk, scratch, mono)
            # lower plane y = 0 (frame as is), upper plane y = H (reflected, parities)
            for wall in range(2):
                for k in range(3):
                    xa[k] = x[a, k]
                    xb[k] = x[a, k] - r[k]
                if wall == 1:
                    xa[1] = H - xa[1]
                    xb[1] = H - xb[1]
                _wall_block(xa, xb, basis, scale, wb, work)
                for ii in range(na):
                    i = act[ii]
                    for jj in range(na):
                        j = act[jj]
                        s = signs[i] * signs[j] if wall == 1 else 1.0
                        blk[i, j] += s * wb[i, j]
            for ii in range(na):
                i = act[ii]
                ra = rows[a, i]
                if ra < 0:
                    continue
                for jj in range(na):
                    cb = rows[b, act[jj]]
                    if cb >= 0:
                        v = blk[i, act[jj]]
                        M[ra, cb] += v
                        if b != a:
                            M[cb, ra] += v  # block (b, a) = blkᵀ
    return M
