r"""Far field of spheres between two no-slip planes, periodic along the planes (x: Lx, z: Lz).

Geometry (CONVENTIONS.md): planes y = 0 and y = H, x the flow and z the vorticity direction,
a = μ = 1, the cell periodic in x with L_x and in z with L_z (area A = L_x L_z).  The
mobility is

    M = M_RPB(nearest image)  +  Q  on the U–F rows,

* M_RPB: the Rotne–Prager–Blake FTS mobility (:mod:`sd.farfield.blake`, both planes'
  images superposed, RPY-regularised, torques and stresslets included) of every pair at its
  **nearest periodic image** (and of each sphere with its own images in the planes);
* Q: the exact periodic two-wall Green's function at the point-force (Oseen) level, minus
  the point-force part already in M_RPB:

      Q_ij = Σ_n G_slab(x_i − x_j + n) − B(x_i − x_j + n₀)

  over all lattice vectors n = (m L_x, 0, l L_z), n₀ the nearest image, B = G∞ + W_lower +
  W_upper the superposed Blake tensor (point forces).  Q carries the slab residual of the
  nearest image (Faxén's 1.004 instead of 2·9/16 at the midplane; the Hele-Shaw decay of
  far pairs, :mod:`sd.farfield.slab`) and every other image at the point-force level.

Orders included: the self and nearest-image couplings to RPB order (Oseen + a²∇² Faxén terms,
torques, stresslets; the two-wall residual at Oseen level, as in the isolated plane model);
the other periodic images to O(a/ρ) (U–F, point forces).  Left out: the images' torque and
stresslet couplings and their Faxén terms, O(a²/ρ²) with ρ ≥ min(L_x, L_z)/2 — measured by
the ``periodic_plane_cell`` convergence tables in L_z.

Ewald split of the lattice sum (2-D Fourier in the plane, exact in y).  With the partial
Fourier transform f̂(k, y, y₀) = ∫ f e^{-ik·x_h} d²x_h and any filter χ(|k|) with χ(0) = 1,

    Σ_n G_slab(x + n) = Σ_n [B − B^χ](x + n)  +  (1/A) Σ_k [B̂ χ + r̂](k) e^{ik·x},

B^χ the field of B̂χ (the filtered superposed Blake tensor), r̂ = Ĝ_slab − B̂ the residual
(:func:`sd.farfield.slab._pair_closed`, every term O(e^{-kH})).  All transforms are closed
forms in the frame (L, y, T) of k (:mod:`sd.farfield.slab`): the free Oseen tensor
k Ĝ∞ = ((1 − k|d|)/4, 1/2, (1 + k|d|)/4) e^{-k|d|} (LL, TT, yy), k X_Ly = k X_yL = −k d e^{-k|d|}/4
(Ĝ_Ly = i X), d = y − y₀; Blake's image of each plane (``_blake_pair``; the upper plane by
y → H − y with the Ly, yL signs reversed).  The filter is an erfc step

    χ(k) = ½ erfc((k − k_m)/w),    k_m = c w,   c = √(−ln tol),

so 1 − χ is below tol at k = 0 (the long-range 1/|k| parts of B̂ go entirely to the Fourier
sum) and χ is below tol beyond k_max = 2 c w; B − B^χ, the field of B̂ (1 − χ), then decays
like exp(−(wρ)²/4) and is summed over the images within ρ_c = 2c/w.  B^χ is the Hankel
transform (J0, J1, J2) of the frame components, on a Gauss–Legendre rule over [0, k_max]
with Bessel functions from a cubic Hermite table.  The k = 0 term is the exact mean flow of
a net force per cell between two walls at rest, ū_x = F_x y_<(H − y_>)/(H A) (same for z;
none along y): the pressure is periodic, so a net force is balanced by the walls' shear.

The width w is chosen per cell to balance the Fourier modes (∝ A w²) against the real-space
images per pair (∝ 1/(A w²)); the result does not depend on it (checked, ``periodic_plane_cell``).

References: Blake, J. R. (1971), Proc. Camb. Phil. Soc. 70, 303; Liron, N. & Mochon, S.
(1976), J. Eng. Math. 10, 287 (the two-wall Stokeslet by the same transform); Swan, J. W. &
Brady, J. F. (2007), Phys. Fluids 19, 113306 and (2010), Phys. Fluids 22, 103301 (RPB, two
walls); Ewald, P. P. (1921), Ann. Phys. 369, 253 and Hasimoto, H. (1959), J. Fluid Mech. 5,
317 (the split of a lattice sum); Lindbo, D. & Tornberg, A.-K. (2011), J. Comput. Phys. 230,
8744 (Ewald sums periodic in two directions).
"""

from __future__ import annotations

import numpy as np

from sd.dynamics.assembly import position_map
from sd.farfield.blake import _SCALE as _BLAKE_SCALE
from sd.farfield.blake import SIGNS
from sd.farfield.mobility import BASIS, local_rows, needs_only_monolayer
from sd.farfield.periodic_slab_kernels import (
    _fourier_sum,
    _oseen_blake,
    _real_sum,
    _rpb_kernel,
)
from sd.farfield.periodic_split import (
    DEFAULT_TOL,
    SlabSplit,
    _bessel_table,
    _hankel_rule,
    _residual_plan,
    choose_split,
)
from sd.farfield.periodic_table import (
    monolayer_table,
    table_nbytes,
    table_remainder,
    table_step,  # noqa: F401  (re-exported: the table's grid step is this module's API too)
)
from sd.nearfield import periodic_wrap

__all__ = ["SlabSplit", "DEFAULT_TOL", "METHODS", "TABLE_MIN_SPHERES", "choose_split",
           "periodic_rpb", "oseen_remainder", "remainder", "table_step",
           "periodic_plane_mobility", "periodic_oseen", "blake_oseen"]

# ------------------------------------------------------------------------ public API
def _check(x: np.ndarray, H: float) -> np.ndarray:
    x = np.ascontiguousarray(x, dtype=float)
    if x.ndim != 2 or x.shape[1] != 3:
        raise ValueError(f"positions must have shape (N, 3), got {x.shape}")
    if np.any(x[:, 1] <= 0.0) or np.any(x[:, 1] >= H):
        raise ValueError("every centre must lie strictly between the planes 0 < y < H")
    return x


def _sphere_of(n: int, c: np.ndarray) -> np.ndarray:
    """The sphere each grand-layout index of ``c`` ([F 3n | T 3n | S 5n]) belongs to."""
    return np.where(c < 3 * n, c // 3, np.where(c < 6 * n, (c - 3 * n) // 3, (c - 6 * n) // 5))


#: From this many spheres on, :func:`periodic_rpb` uses its own threaded kernel (one pass,
#: ~6× faster at 300 spheres); below, the copies of :func:`_rpb_by_copies` (no compile of a
#: second copy of the Blake blocks: ~18 s saved on a cold start)
RPB_KERNEL_MIN_SPHERES = 150


def periodic_rpb(x: np.ndarray, H: float, Lx: float, Lz: float,
                 components: np.ndarray | None = None, kernel: bool | None = None
                 ) -> np.ndarray:
    """M_RPB of the spheres at ``x`` with each pair at its nearest periodic image (FTS,
    layout of :func:`sd.farfield.mobility.grand_mobility`); ``kernel``: force the threaded
    kernel (True) or the copies (False); None: by size (:data:`RPB_KERNEL_MIN_SPHERES`)."""
    x = _check(x, H)
    n = x.shape[0]
    c = np.arange(11 * n) if components is None else np.asarray(components, dtype=np.int64)
    if kernel is None:
        kernel = n >= RPB_KERNEL_MIN_SPHERES
    if kernel:
        where = position_map(11 * n, c)
        rows = local_rows(where, n)
        act = np.flatnonzero((rows >= 0).any(axis=0))
        return _rpb_kernel(x, float(H), float(Lx), float(Lz), BASIS, _BLAKE_SCALE, SIGNS,
                           rows, act, c.size, needs_only_monolayer(rows))
    return _rpb_by_copies(x, H, Lx, Lz, c)


def _rpb_by_copies(x: np.ndarray, H: float, Lx: float, Lz: float, c: np.ndarray
                   ) -> np.ndarray:
    """:func:`periodic_rpb` from the unbounded-plane kernels
    (:func:`sd.farfield.blake.blake_mobility`) on up to four copies of the configuration:
    wrapped into the cell, and with the spheres of the cell's lower half moved up by one
    period in x and/or z; a pair's block is taken from the copy in which its separation is
    the nearest image (the spheres of the monolayer share one z, so usually two copies).
    """
    from sd.farfield.blake import blake_mobility

    x = x.copy()
    n = x.shape[0]
    L = {0: float(Lx), 2: float(Lz)}
    for ax, period in L.items():
        x[:, ax] = periodic_wrap(x[:, ax], period)
    low = {ax: x[:, ax] < 0.5 * L[ax] for ax in L}
    axes = [ax for ax in L if np.ptp(x[:, ax]) > 0.5 * L[ax]]  # else no pair wraps
    owner = _sphere_of(n, c)
    planes = ((0.0, 1), (float(H), -1))
    best = None
    out = np.zeros((c.size, c.size))
    for k in range(2 ** len(axes)):
        shift = {ax: (k >> b) & 1 for b, ax in enumerate(axes)}
        xv = x.copy()
        ok = np.ones((n, n), dtype=bool)
        for ax in axes:
            xv[:, ax] += shift[ax] * L[ax] * low[ax]
            d = xv[:, None, ax] - xv[None, :, ax]
            ok &= np.abs(d) <= 0.5 * L[ax] + 1e-12 * L[ax]
        take = ok if best is None else ok & ~best
        if not take.any():
            continue
        M = blake_mobility(xv, planes, components=c)
        sel = take[owner[:, None], owner[None, :]]
        out[sel] = M[sel]
        best = take if best is None else best | take
    return out


def oseen_remainder(x: np.ndarray, split: SlabSplit) -> np.ndarray:
    """Q (3n × 3n, U–F rows x, y, z per sphere): the periodic two-wall point-force tensor
    minus the superposed Blake tensor at the nearest image (module docstring)."""
    x = _check(x, split.H)
    kx, kz, wm = split.fourier_modes(x.shape[0] > 0 and np.ptp(x[:, 2]) == 0.0)
    k = np.hypot(kx, kz)
    chi_m = split.chi(k)
    F = _fourier_sum(x, split.H, split.Lx * split.Lz, kx, kz, chi_m * wm, wm,
                     *_residual_plan(x, split, k))
    kq, wq = _hankel_rule(split.k_filter, split.rho_c)
    chi_q = split.chi(kq)
    tab = _bessel_table(float(kq.max() * split.rho_c))
    R = _real_sum(x, split.H, split.Lx, split.Lz, split.rho_c, kq, wq, chi_q, tab)
    return F + R


def periodic_oseen(x: np.ndarray, split: SlabSplit) -> np.ndarray:
    """The periodic two-wall point-force tensor Σ_n G_slab(x_i − x_j + n) (3n × 3n); in the
    self blocks the free Stokeslet of n = 0 is left out (Q + B at the nearest image)."""
    x = _check(x, split.H)
    Q = oseen_remainder(x, split)
    n = x.shape[0]
    for i in range(n):
        for j in range(n):
            d = x[i] - x[j]
            d[0] -= split.Lx * round(d[0] / split.Lx)
            d[2] -= split.Lz * round(d[2] / split.Lz)
            Q[3 * i:3 * i + 3, 3 * j:3 * j + 3] += blake_oseen(d[0], d[2], x[i, 1], x[j, 1],
                                                               split.H, free=i != j)
    return Q


def blake_oseen(dx: float, dz: float, y: float, y0: float, H: float, free: bool = True
                ) -> np.ndarray:
    """B (3×3) at in-plane offset (dx, dz), field height y, source y0: the Oseen tensor (if
    ``free``) plus both planes' Blake images of a point force."""
    out = np.zeros((3, 3))
    _oseen_blake(float(dx), float(dz), float(y), float(y0), float(H), bool(free), 1.0, out)
    return out


#: ``method="auto"`` tabulates Q (:mod:`sd.farfield.periodic_table`) for monolayers of at
#: least this many spheres: the table costs 0.3–1 s to build (once per cell and process),
#: the pair sums ~13 µs a pair, so from ~40 spheres on a run of a few hundred solves gains
#: (a suspension run of 76 spheres: 79 s → 39 s).
TABLE_MIN_SPHERES = 40
#: Largest table ``method="auto"`` builds (bytes); a bigger one falls back to the pair sums.
TABLE_MAX_BYTES = 256 * 2**20
METHODS = ("auto", "ewald", "table")


def remainder(x: np.ndarray, split: SlabSplit, method: str = "auto") -> np.ndarray:
    """Q by ``method``: "ewald" (:func:`oseen_remainder`), "table" (a monolayer only:
    :func:`sd.farfield.periodic_table.table_remainder`) or "auto" (the table for a monolayer
    of ≥ :data:`TABLE_MIN_SPHERES` spheres whose table fits :data:`TABLE_MAX_BYTES`)."""
    if _table_applies(x, split, method):
        return table_remainder(x, monolayer_table(split))
    return oseen_remainder(x, split)


def _table_applies(x: np.ndarray, split: SlabSplit, method: str) -> bool:
    """Whether :func:`remainder` takes the table ("auto": a monolayer of ≥
    TABLE_MIN_SPHERES spheres whose table fits TABLE_MAX_BYTES)."""
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    n = x.shape[0]
    mono = n > 0 and np.ptp(x[:, 2]) == 0.0
    if method == "auto":
        return bool(mono and n >= TABLE_MIN_SPHERES
                    and table_nbytes(split) <= TABLE_MAX_BYTES)
    if method == "table" and not mono:
        raise ValueError("method='table' needs a monolayer (every sphere at one z); "
                         "use method='ewald' or 'auto'")
    return method == "table"


def periodic_plane_mobility(x: np.ndarray, H: float, Lx: float, Lz: float,
                            components: np.ndarray | None = None,
                            split: SlabSplit | None = None, method: str = "auto"
                            ) -> np.ndarray:
    """The far field of the periodic plane cell: M_RPB (nearest images) + Q on the U–F rows
    (Q by ``method``: :func:`remainder`)."""
    x = _check(x, H)
    n = x.shape[0]
    c = np.arange(11 * n) if components is None else np.asarray(components, dtype=np.int64)
    if n == 0:
        return np.zeros((c.size, c.size))
    M = periodic_rpb(x, H, Lx, Lz, c)
    sp = choose_split(H, Lx, Lz) if split is None else split
    rows = position_map(11 * n, c)[: 3 * n]
    if _table_applies(x, sp, method):  # added in place, straight into M's U–F rows
        table_remainder(x, monolayer_table(sp), out=M, rows=rows)
        return M
    Q = remainder(x, sp, method)
    keep = np.flatnonzero(rows >= 0)
    M[np.ix_(rows[keep], rows[keep])] += Q[np.ix_(keep, keep)]
    return M
