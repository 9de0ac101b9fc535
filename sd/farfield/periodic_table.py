r"""The periodic remainder Q of a monolayer, tabulated once per cell (a fast path of
:func:`sd.farfield.periodic_slab.oseen_remainder`).

In a monolayer every sphere has the same z, so every pair's separation is (Δx, y_i − y_j, 0)
up to the period, and Q (module docstring of :mod:`sd.farfield.periodic_slab`)

    Q_ij = T(Δx_ij; y_i, y_j),   T(Δx; y, y₀) = Σ_n G_slab(Δx e_x + n) − B(Δx e_x)

(n₀ = 0, Δx the nearest-image separation, |Δx| ≤ L_x/2) is a function of three variables with
five non-zero components (xx, xy, yx, yy, zz: the reflection z → −z of the monolayer makes
xz, zx, yz, zy vanish).  T is smooth on [0, L_x/2] × [0, H]²: B(Δx) holds the only singular
part (the free Stokeslet and the planes' images of the pair itself); what is left are the
other images (at distance ≥ min(L_z, L_x/2)) and the two-wall residual of the nearest one
(singular only at the images of the second reflections, ≥ H away).

The table holds T on a uniform grid Δx_a = (a − p) h, y_b = b h_y (p nodes of margin below
Δx = 0 and above L_x/2), and a pair is evaluated by tensor-product Lagrange interpolation of
degree p on the p + 1 nearest nodes in each variable; the error is O((h/δ)^{p+1}), δ the
distance of the nearest singularity (the z-images: δ ≈ L_z).  The other signs of Δx follow
from the reflection x → −x, T(−Δx) = S T(Δx) S with S = diag(−1, 1, 1) (xy and yx odd), and
the lower triangle y_b > y_c from reciprocity, T(Δx; y_c, y_b) = S T(Δx; y_b, y_c)ᵀ S.

The grid values are the same Ewald split as the pair sums (:mod:`sd.farfield.periodic_slab`),
but separable on the grid: the Fourier sum is Σ_m g_m(y_b, y_c) cos/sin(k_x,m Δx_a), one
matrix product over the modes, and the filtered Blake field B^χ of each real-space image is
the Hankel sum Σ_q J_ν(k_q ρ) g(k_q; y_b, y_c), one matrix product over the nodes.

Accuracy (max |Q_table − Q_pairsums| × 6π, 204 spheres in the 40 × 80 × 8 cell,
``periodic_plane_convergence``): h = 1, 0.5, 0.4, 1/3, 0.25 at degree 7 give 5.5e-6,
1.8e-8, 3.1e-9, 7.6e-10, 8.7e-11 (order 7.7); degree 5 and 9 at h = 0.5: 4.3e-7, 2.1e-9.
The default h = min(0.5, δ/16), δ = min(L_z, L_x/2, H), degree 7 costs 22 MB and 0.8 s to
build for that cell; the check against the pair sums in two other cells is in
``periodic_plane_cell``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numba
import numpy as np

from sd.farfield.periodic_slab_kernels import (
    _blake_frame,
    _fourier_modes,
    _oseen_blake,
)
from sd.farfield.periodic_split import SlabSplit, _hankel_rule, _residual_plan

__all__ = ["MonolayerTable", "DEFAULT_STEP", "DEFAULT_DEGREE", "monolayer_table",
           "table_remainder", "table_step", "table_nbytes", "clear_tables"]

#: Grid step (Δx and y) of the table, in sphere radii.
DEFAULT_STEP = 0.5
#: Degree of the Lagrange interpolation in each variable (degree + 1 nodes).
DEFAULT_DEGREE = 7

@dataclass(frozen=True)
class MonolayerTable:
    """T(Δx; y, y₀) on the grid (module docstring): ``values`` (n_x, n_y, n_y, 5) with
    components xx, xy, yx, yy, zz; Δx_a = x0 + a·hx, y_b = b·hy."""

    split: SlabSplit
    hx: float
    hy: float
    x0: float
    degree: int
    values: np.ndarray

    @property
    def nbytes(self) -> int:
        """Memory held by the table."""
        return int(self.values.nbytes)


def table_step(H: float, Lx: float, Lz: float) -> float:
    """Grid step of the table of a cell: the default 0.5, finer where the nearest
    singularity of the tabulated function (the z-images at L_z, the x-images at L_x/2, the
    two-wall residual's second reflections at ≥ H) is closer than 8."""
    return min(DEFAULT_STEP, min(Lz, 0.5 * Lx, H) / 16.0)


def _grid(split: SlabSplit, step: float, degree: int
          ) -> tuple[np.ndarray, np.ndarray, float, float]:
    """The nodes (Δx, y) of the table and their spacings (h_x, h_y): y on [0, H], Δx on
    [0, L_x/2] with a margin of (degree + 1)/2 nodes either side (centred stencils at 0 and
    L_x/2)."""
    ny = max(int(math.ceil(split.H / step)), degree) + 1
    hy = split.H / (ny - 1)
    nx_half = max(int(math.ceil(0.5 * split.Lx / step)), 1)
    hx = 0.5 * split.Lx / nx_half
    margin = (degree + 1) // 2
    return np.arange(-margin, nx_half + margin + 1) * hx, np.arange(ny) * hy, hx, hy


def table_nbytes(split: SlabSplit, step: float | None = None,
                 degree: int = DEFAULT_DEGREE) -> int:
    """Memory the table of ``split`` would hold (``step`` None: :func:`table_step`)."""
    dx, y, _, _ = _grid(split, table_step(split.H, split.Lx, split.Lz) if step is None
                        else step, degree)
    return 8 * 5 * dx.size * y.size ** 2


def monolayer_table(split: SlabSplit, step: float | None = None,
                    degree: int = DEFAULT_DEGREE) -> MonolayerTable:
    """The table of ``split``'s cell at grid ``step`` (None: :func:`table_step`), cached:
    a cell's table is built once per process (:func:`clear_tables` frees them)."""
    if step is None:
        step = table_step(split.H, split.Lx, split.Lz)
    if not step > 0.0:
        raise ValueError(f"table step must be > 0, got {step}")
    if degree < 1:
        raise ValueError(f"table degree must be ≥ 1, got {degree}")
    return _build(split, float(step), int(degree))


def clear_tables() -> None:
    """Free the cached tables."""
    _build.cache_clear()


@lru_cache(maxsize=4)
def _build(split: SlabSplit, step: float, degree: int) -> MonolayerTable:
    """The grid values (module docstring) of :func:`monolayer_table`."""
    dx, y, hx, hy = _grid(split, step, degree)
    ny = y.size
    upper = _fourier_part(dx, y, split) + _real_part(dx, y, split)  # (n_x, pairs, 5)
    values = np.empty((dx.size, ny, ny, 5))
    ib, ic = np.triu_indices(ny)
    values[:, ib, ic, :] = upper
    # reciprocity: T(Δx; y_c, y_b) = S T(Δx; y_b, y_c)ᵀ S
    values[:, ic, ib, 0] = upper[:, :, 0]
    values[:, ic, ib, 1] = -upper[:, :, 2]
    values[:, ic, ib, 2] = -upper[:, :, 1]
    values[:, ic, ib, 3] = upper[:, :, 3]
    values[:, ic, ib, 4] = upper[:, :, 4]
    return MonolayerTable(split, hx, hy, float(dx[0]), degree, values)


def _fourier_part(dx: np.ndarray, y: np.ndarray, split: SlabSplit) -> np.ndarray:
    """(1/A) Σ_k [B̂χ + r̂] e^{ik_x Δx} + the k = 0 mean flow on the grid (n_x, pairs, 5),
    the modes ±k_z folded (Δz = 0)."""
    H, A = split.H, split.Lx * split.Lz
    kx, kz, wm = split.fourier_modes(monolayer=True)
    k = np.hypot(kx, kz)
    chi = split.chi(k) * wm
    pts = np.column_stack([np.zeros_like(y), y, np.zeros_like(y)])
    g = _fourier_modes(pts, H, kx, kz, chi, wm, *_residual_plan(pts, split, k))
    ck, sk = kx / k, kz / k
    cs = np.cos(np.outer(dx, kx)) * (2.0 / (A * k))  # (n_x, modes)
    sn = np.sin(np.outer(dx, kx)) * (2.0 / (A * k))
    out = np.empty((dx.size, g.shape[2], 5))
    out[:, :, 0] = cs @ ((ck * ck)[:, None] * g[:, 0] + (sk * sk)[:, None] * g[:, 1])
    out[:, :, 1] = -(sn * ck) @ g[:, 3]
    out[:, :, 2] = -(sn * ck) @ g[:, 4]
    out[:, :, 3] = cs @ g[:, 2]
    out[:, :, 4] = cs @ ((sk * sk)[:, None] * g[:, 0] + (ck * ck)[:, None] * g[:, 1])
    ib, ic = np.triu_indices(y.size)
    lo, hi = np.minimum(y[ib], y[ic]), np.maximum(y[ib], y[ic])
    mean = lo * (H - hi) / (H * A)  # k = 0
    out[:, :, 0] += mean
    out[:, :, 4] += mean
    return out


def _images(dx: np.ndarray, split: SlabSplit
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The real-space window W: the images within ρ_c of each grid Δx as (node index, r_x,
    r_z, whether it is n = 0), the image n = 0 included where it lies in W."""
    mx = int(math.ceil(split.rho_c / split.Lx)) + 1
    mz = int(math.ceil(split.rho_c / split.Lz)) + 1
    p, lz = np.meshgrid(np.arange(-mx, mx + 1), np.arange(-mz, mz + 1), indexing="ij")
    rx = dx[:, None] + (p.ravel() * split.Lx)[None, :]
    rz = np.broadcast_to((lz.ravel() * split.Lz)[None, :], rx.shape)
    zero = np.broadcast_to(((p == 0) & (lz == 0)).ravel()[None, :], rx.shape)
    inside = np.hypot(rx, rz) < split.rho_c
    a = np.broadcast_to(np.arange(dx.size)[:, None], rx.shape)
    return a[inside], rx[inside], rz[inside], zero[inside]


def _real_part(dx: np.ndarray, y: np.ndarray, split: SlabSplit) -> np.ndarray:
    """Σ_{n∈W}(B − B^χ)(Δx + n) − B(Δx) on the grid (n_x, pairs, 5)."""
    from scipy.special import jv

    H = split.H
    kq, wq = _hankel_rule(split.k_filter, split.rho_c)
    gq = _hankel_nodes(y, H, kq, wq * split.chi(kq))  # (nodes, 5, pairs)
    npair = gq.shape[2]
    a_idx, rx, rz, zero = _images(dx, split)
    # + B of every image in W but n = 0; − B(Δx) where n = 0 lies outside W
    out_w = np.setdiff1d(np.arange(dx.size), a_idx[zero])
    b_idx = np.concatenate([a_idx[~zero], out_w])
    out = _blake_at(dx.size, y, H, b_idx, np.concatenate([rx[~zero], dx[out_w]]),
                    np.concatenate([rz[~zero], np.zeros(out_w.size)]),
                    np.concatenate([np.ones((~zero).sum()), -np.ones(out_w.size)]))
    # −B^χ of every image in W: Hankel sums, one matrix product per Bessel order
    ga = (gq[:, 0] + gq[:, 1]).reshape(kq.size, npair)
    gd = (gq[:, 0] - gq[:, 1]).reshape(kq.size, npair)
    f = 1.0 / (2.0 * math.pi)
    chunk = max(1, int(2.0e7 // max(npair, 1)))
    for s in range(0, a_idx.size, chunk):
        sl = slice(s, s + chunk)
        rho = np.hypot(rx[sl], rz[sl])
        z = np.outer(rho, kq)
        j0, j1, j2 = jv(0, z), jv(1, z), jv(2, z)
        a0 = j0 @ ga
        d2 = j2 @ gd
        rr = 0.5 * (a0 - d2) * f
        pp = 0.5 * (a0 + d2) * f
        yy = (j0 @ gq[:, 2]) * f
        ry = -(j1 @ gq[:, 3]) * f
        yr = -(j1 @ gq[:, 4]) * f
        with np.errstate(invalid="ignore", divide="ignore"):
            cx = np.where(rho > 0.0, rx[sl] / rho, 1.0)[:, None]
            cz = np.where(rho > 0.0, rz[sl] / rho, 0.0)[:, None]
        blk = np.empty((rho.size, npair, 5))
        blk[:, :, 0] = rr * cx * cx + pp * cz * cz
        blk[:, :, 1] = ry * cx
        blk[:, :, 2] = yr * cx
        blk[:, :, 3] = yy
        blk[:, :, 4] = rr * cz * cz + pp * cx * cx
        np.subtract.at(out, a_idx[sl], blk)
    return out


@numba.njit(cache=True)
def _hankel_nodes(y: np.ndarray, H: float, kq: np.ndarray, wchi: np.ndarray) -> np.ndarray:
    """k B̂ χ w on the Hankel nodes for every pair b ≤ c of grid heights: (nodes, 5, pairs)."""
    n = y.shape[0]
    npair = n * (n + 1) // 2
    out = np.empty((kq.shape[0], 5, npair))
    for q in range(kq.shape[0]):
        g = np.empty(5)
        p = 0
        for b in range(n):
            for c in range(b, n):
                _blake_frame(kq[q], y[b], y[c], H, g)
                for m in range(5):
                    out[q, m, p] = g[m] * wchi[q]
                p += 1
    return out


@numba.njit(cache=True)
def _blake_at(n_nodes: int, y: np.ndarray, H: float, a_idx: np.ndarray, rx: np.ndarray,
              rz: np.ndarray, sign: np.ndarray) -> np.ndarray:
    """Σ sign·B(r_x, r_z) into node a_idx for every pair b ≤ c of grid heights
    (n_nodes, pairs, 5)."""
    n = y.shape[0]
    out = np.zeros((n_nodes, n * (n + 1) // 2, 5))
    blk = np.zeros((3, 3))
    for e in range(a_idx.shape[0]):
        a = a_idx[e]
        p = 0
        for b in range(n):
            for c in range(b, n):
                for u in range(3):
                    for v in range(3):
                        blk[u, v] = 0.0
                _oseen_blake(rx[e], rz[e], y[b], y[c], H, True, sign[e], blk)
                out[a, p, 0] += blk[0, 0]
                out[a, p, 1] += blk[0, 1]
                out[a, p, 2] += blk[1, 0]
                out[a, p, 3] += blk[1, 1]
                out[a, p, 4] += blk[2, 2]
                p += 1
    return out


@numba.njit(cache=True)
def _stencil(t: float, n: int, p: int, w: np.ndarray) -> int:
    """First node s and the Lagrange weights w[0..p] of the p + 1 nodes s … s + p around
    the grid coordinate t (the stencil centred on t, shifted inside [0, n − 1])."""
    s = int(math.floor(t)) - (p - 1) // 2
    s = min(max(s, 0), n - 1 - p)
    for k in range(p + 1):
        num = 1.0
        den = 1.0
        for m in range(p + 1):
            if m != k:
                num *= t - (s + m)
                den *= k - m
        w[k] = num / den
    return s


#: Width, in grid steps, of the |Δx| windows the evaluation walks the table in: with the
#: stencil, (16 + 8) Δx rows × 8 y rows of the table (~0.6 MB) stay in cache while every
#: pair of a y group in the window reads them (:func:`_table_eval`)
WINDOW_STEPS = 16


@numba.njit(cache=True)
def _ranges(xs: np.ndarray, lo: float, hi: float, Lx: float, out: np.ndarray) -> int:
    """Index ranges of the sorted positions ``xs`` (in [0, L_x)) inside [lo, hi] on the
    circle of length L_x (hi − lo < L_x): writes (start, stop) pairs to out, returns how
    many (1 or 2)."""
    a = lo - Lx * math.floor(lo / Lx)
    b = a + (hi - lo)
    if b <= Lx:
        out[0, 0] = np.searchsorted(xs, a)
        out[0, 1] = np.searchsorted(xs, b, side="right")
        return 1
    out[0, 0] = np.searchsorted(xs, a)
    out[0, 1] = xs.shape[0]
    out[1, 0] = 0
    out[1, 1] = np.searchsorted(xs, b - Lx, side="right")
    return 2


@numba.njit(cache=True, parallel=True, fastmath=True)
def _table_eval(x: np.ndarray, xs: np.ndarray, order: np.ndarray, rows: np.ndarray,
                out: np.ndarray, Lx: float, values: np.ndarray, x0: float, hx: float,
                hy: float, p: int, window: int) -> None:
    """out[rows[3a + u], rows[3b + v]] += Q_ab,uv of a monolayer from the table (module
    docstring), for the spheres a, b and components u, v whose ``rows`` are ≥ 0 (a
    mobility's U–F rows, or 0 … 3n − 1 for Q alone); ``values`` flattened to
    (n_x, n_y, 5 n_y); ``x`` sorted by ``xs``, its x wrapped into [0, L_x), sphere i of
    the sorted order being sphere ``order[i]``.  Each pair's block and its transpose
    (reciprocity) are added by the one thread that computes it.

    The pairs i ≤ j are visited by groups of rows i with the same y stencil, and within a
    group by windows of |Δx| (``window`` grid steps): the table rows a group's pairs in one
    window read then stay in cache (the pairs in order of x read the whole table once per
    row i, ~7 GB at 1000 spheres, and were memory-bound).  Per pair, :func:`_interpolate`;
    ``fastmath`` only reorders its sums; each pair's value does not depend on the order
    the pairs are visited in.
    """
    n = x.shape[0]
    nx, ny = values.shape[0], values.shape[1]
    L = 5 * (p + 1)
    # the y stencil of every sphere (first node, weights), and the rows grouped by it
    sy = np.empty(n, dtype=np.int64)
    wy = np.empty((n, p + 1))
    for i in range(n):
        sy[i] = _stencil(x[i, 1] / hy, ny, p, wy[i])
    by_y = np.argsort(sy, kind="mergesort")
    starts = [0]
    for t in range(1, n):
        if sy[by_y[t]] != sy[by_y[t - 1]]:
            starts.append(t)
    starts.append(n)
    width = window * hx
    n_win = int(math.ceil(0.5 * Lx / width)) + 1
    pad = 1e-9 * Lx + 1e-12
    for g in numba.prange(len(starts) - 1):
        wx = np.empty(p + 1)
        acc = np.empty(L)
        r = np.empty(5)
        blk = np.zeros((3, 3))
        rng = np.empty((2, 2), dtype=np.int64)
        for w in range(n_win):
            lo = w * width
            hi = (w + 1) * width if w < n_win - 1 else np.inf
            span = min(hi, 0.5 * Lx) + pad
            for t in range(starts[g], starts[g + 1]):
                i = by_y[t]
                si = sy[i]
                for side in range(2):  # x_j left of x_i, then right of it
                    if side == 0:
                        nr = _ranges(xs, xs[i] - span, xs[i] - lo + pad, Lx, rng)
                    else:
                        nr = _ranges(xs, xs[i] + lo - pad, xs[i] + span, Lx, rng)
                    for q in range(nr):
                        for j in range(max(rng[q, 0], i), rng[q, 1]):
                            d = x[i, 0] - x[j, 0]
                            d -= Lx * round(d / Lx)
                            ad = abs(d)
                            if ad < lo or ad >= hi:  # another window's pair
                                continue
                            # each pair once: Δx ≥ 0 on the left side, < 0 on the right
                            # (the padded ranges of the two sides overlap)
                            if (d < 0.0) != (side == 1):
                                continue
                            sx = _stencil((ad - x0) / hx, nx, p, wx)
                            _interpolate(values, sx, wx, si, wy[i], 5 * sy[j], wy[j], acc, r)
                            # xy, yx odd in Δx (and exactly 0 at Δx = 0: x → −x)
                            sg = 1.0 if d > 0.0 else (-1.0 if d < 0.0 else 0.0)
                            blk[0, 0] = r[0]
                            blk[0, 1] = sg * r[1]
                            blk[1, 0] = sg * r[2]
                            blk[1, 1] = r[3]
                            blk[2, 2] = r[4]
                            _add_block(out, rows, 3 * order[i], 3 * order[j], blk, j != i)


@numba.njit(cache=True, fastmath=True, inline="always")
def _interpolate(values: np.ndarray, sx: int, wx: np.ndarray, si: int, wyi: np.ndarray,
                 c0: int, wyj: np.ndarray, acc: np.ndarray, r: np.ndarray) -> None:
    """r = the five components of one pair from its Δx, y_i and y_j stencils: the
    (p + 1)² rows of the Δx and y_i stencils summed as contiguous runs of 5(p + 1) values
    (the y_j stencil's nodes, five components each: SIMD), the y_j weights applied last."""
    n1 = wx.shape[0]
    L = acc.shape[0]
    acc[:] = 0.0
    for a in range(n1):
        for b in range(n1):
            wab = wx[a] * wyi[b]
            run = values[sx + a, si + b, c0:c0 + L]
            for m in range(L):
                acc[m] += wab * run[m]
    r[:] = 0.0
    for e in range(n1):
        for c in range(5):
            r[c] += wyj[e] * acc[5 * e + c]


@numba.njit(cache=True, inline="always")
def _add_block(out: np.ndarray, rows: np.ndarray, oi: int, oj: int, blk: np.ndarray,
               mirror: bool) -> None:
    """out[rows[oi + u], rows[oj + v]] += blk[u, v] for the kept rows, and the transpose
    block when ``mirror`` (reciprocity)."""
    for u in range(3):
        ru = rows[oi + u]
        if ru < 0:
            continue
        for v in range(3):
            cv = rows[oj + v]
            if cv < 0:
                continue
            out[ru, cv] += blk[u, v]
            if mirror:
                out[cv, ru] += blk[u, v]


def table_remainder(x: np.ndarray, table: MonolayerTable, out: np.ndarray | None = None,
                    rows: np.ndarray | None = None) -> np.ndarray:
    """Q (3n × 3n, U–F rows) of the monolayer at ``x`` (one z) from ``table``; or, given
    ``out`` and ``rows`` (the row of each of the 3n U–F components in ``out``, −1: not
    kept), Q added into ``out`` in place (a mobility: no 3n × 3n array, no gathers)."""
    x = np.ascontiguousarray(x, dtype=float)
    if x.shape[0] and np.ptp(x[:, 2]) != 0.0:
        raise ValueError("the table holds monolayers only (every sphere at one z)")
    sp = table.split
    if np.any(x[:, 1] <= 0.0) or np.any(x[:, 1] >= sp.H):
        raise ValueError("every centre must lie strictly between the planes 0 < y < H")
    v = table.values
    flat = v.reshape(v.shape[0], v.shape[1], v.shape[2] * v.shape[3])
    # spheres in order of x in [0, L_x): a window's pairs j are index ranges
    xw = x[:, 0] - sp.Lx * np.floor(x[:, 0] / sp.Lx)
    xw[xw >= sp.Lx] = 0.0  # −1e-17 + L_x rounds to L_x
    order = np.argsort(xw, kind="stable")
    n = x.shape[0]
    if out is None:
        out = np.zeros((3 * n, 3 * n))
        rows = np.arange(3 * n)
    elif rows is None or rows.shape != (3 * n,):
        raise ValueError(f"rows must give the row in out of each of the {3 * n} U-F "
                         "components")
    _table_eval(x[order], xw[order], order, np.asarray(rows, dtype=np.int64), out, sp.Lx,
                flat, table.x0, table.hx, table.hy, table.degree, WINDOW_STEPS)
    return out

