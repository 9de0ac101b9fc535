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

import math
from dataclasses import dataclass
from functools import cache

import numba
import numpy as np

from sd.dynamics.assembly import position_map
from sd.farfield.blake import _SCALE as _BLAKE_SCALE
from sd.farfield.blake import SIGNS, _wall_block
from sd.farfield.mobility import BASIS, _pair_block, _scatter, _self_block

__all__ = ["SlabSplit", "DEFAULT_TOL", "choose_split", "periodic_rpb", "oseen_remainder",
           "periodic_plane_mobility", "periodic_oseen", "blake_oseen"]

#: Default error control: relative size of the neglected Fourier and real-space tails.
DEFAULT_TOL = 1e-9
#: Gauss–Legendre nodes per panel of the Hankel rule; panels are ≤ π/ρ_c wide (half a
#: period of J_n(kρ)).  Measured (60 spheres, default cell, tol 1e-10 against 16 nodes at
#: tol 1e-13): 8 nodes 2e-7, 9: 6e-9, 10: 1.4e-10, 12: 6.5e-11 (the tol floor).
_NODES_PER_PANEL = 12
#: Step of the Bessel table (cubic Hermite, error ≤ h⁴/384 max|J''''| ≈ 4e-10).
_BESSEL_STEP = 0.02


@dataclass(frozen=True)
class SlabSplit:
    """Parameters of the Ewald split (module docstring): ``w`` the width of the erfc step,
    ``tol`` the tail tolerance; the rest derived."""

    H: float
    Lx: float
    Lz: float
    w: float
    tol: float = DEFAULT_TOL

    @property
    def c(self) -> float:
        """c = √(−ln tol)."""
        return math.sqrt(-math.log(self.tol))

    @property
    def k_m(self) -> float:
        """Centre of the erfc step."""
        return self.c * self.w

    @property
    def k_max(self) -> float:
        """Largest wavenumber kept in the Fourier sum: max(2cw, −ln(tol)/H) (the residual
        decays as e^{-kH} at worst)."""
        return max(2.0 * self.c * self.w, -math.log(self.tol) / self.H)

    @property
    def k_filter(self) -> float:
        """Where χ falls below tol: 2cw (the end of the Hankel rule)."""
        return 2.0 * self.c * self.w

    @property
    def rho_c(self) -> float:
        """Real-space cut-off 2c/w."""
        return 2.0 * self.c / self.w

    def n_modes(self) -> int:
        """Fourier modes (k ≠ 0, half plane) within k_max."""
        return _modes(self.Lx, self.Lz, self.k_max)[0].shape[0]


def choose_split(H: float, Lx: float, Lz: float, tol: float = DEFAULT_TOL) -> SlabSplit:
    """The width w balancing the cost of the two sums for one pair: Fourier modes
    ≈ A k_max²/(8π) against real-space images ≈ π ρ_c²/A times the Hankel work per image
    (~ k_filter ρ_c nodes), so A (2cw)²/(8π) = π (2c/w)² (8 c²/π)/A."""
    c = math.sqrt(-math.log(tol))
    A = Lx * Lz
    # modes(w) = A c² w²/(2π);  images(w)·nodes = (4π c²/(A w²))·(4c²·8/π) = 128 c⁴/(A w²)
    w = (2.0 * math.pi * 128.0 * c * c / (A * A)) ** 0.25
    w = min(w, 4.0)  # no need to resolve beyond k ~ 30: the spheres have radius 1
    return SlabSplit(float(H), float(Lx), float(Lz), float(w), float(tol))


# ------------------------------------------------------------------- lattice bookkeeping
@cache
def _modes(Lx: float, Lz: float, k_max: float) -> tuple[np.ndarray, np.ndarray]:
    """Half-plane wavevectors 0 < |k| ≤ k_max: (kx, kz) pairs (one of each ±k)."""
    mx = int(math.floor(k_max * Lx / (2 * math.pi)))
    mz = int(math.floor(k_max * Lz / (2 * math.pi)))
    ix, iz = np.meshgrid(np.arange(-mx, mx + 1), np.arange(-mz, mz + 1), indexing="ij")
    ix, iz = ix.ravel(), iz.ravel()
    half = (ix > 0) | ((ix == 0) & (iz > 0))
    kx = 2 * math.pi * ix[half] / Lx
    kz = 2 * math.pi * iz[half] / Lz
    keep = np.hypot(kx, kz) <= k_max
    return kx[keep], kz[keep]


@cache
def _bessel_table(z_max: float) -> np.ndarray:
    """J0, J1, J2 and derivatives on z = 0, h, 2h, … ≥ z_max: array (6, n)."""
    from scipy.special import jv

    z = np.arange(0.0, z_max + 4 * _BESSEL_STEP, _BESSEL_STEP)
    j0, j1, j2, j3 = (jv(n, z) for n in range(4))
    # J0' = −J1, J1' = (J0 − J2)/2, J2' = (J1 − J3)/2
    return np.array([j0, j1, j2, -j1, 0.5 * (j0 - j2), 0.5 * (j1 - j3)])


@cache
def _hankel_rule(k_filter: float, rho_c: float) -> tuple[np.ndarray, np.ndarray]:
    """Composite Gauss–Legendre nodes and weights on [0, k_filter], panels ≤ π/ρ_c."""
    x, wt = np.polynomial.legendre.leggauss(_NODES_PER_PANEL)
    n = max(4, math.ceil(k_filter / (math.pi / rho_c)))
    edges = np.linspace(0.0, k_filter, n + 1)
    a, b = edges[:-1, None], edges[1:, None]
    return ((0.5 * (b - a) * x + 0.5 * (b + a)).ravel(), (0.5 * (b - a) * wt).ravel())


# ---------------------------------------------------------------------- numba kernels
@numba.njit(cache=True)
def _bessel(tab: np.ndarray, z: float, out: np.ndarray) -> None:
    """J0, J1, J2 at z ≥ 0 by cubic Hermite interpolation of ``tab``."""
    h = 0.02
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
                 out: np.ndarray) -> None:
    """out += B (3×3): Oseen tensor (if ``free``) + Blake's point-force images of both planes.

    Field at (r0, y, r2) relative to a source at (0, y0, 0) in the plane; Blake (1971):
    8π G_ij = J_ij(r) − J_ij(R) + 2h P_jj ∂_{R_j}[h R_i/R³ − J_iy(R)], R = x − P x₀.
    """
    c = 1.0 / (8.0 * math.pi)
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
    for t in numba.prange(2 * ((n + 1) // 2)):  # rows t and n−1−t alternate: balanced
        i = t // 2 if t % 2 == 0 else n - 1 - t // 2
        if t % 2 == 1 and i == t // 2:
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
                        _oseen_blake(r0, r2, x[i, 1], x[j, 1], H, True, blk)
                    if rho > 0.0:
                        _hankel_add(gq, kq, rho, r0 / rho, r2 / rho, tab, -1.0, blk)
                    else:
                        _hankel_add(gq, kq, 0.0, 1.0, 0.0, tab, -1.0, blk)
            if not in_w:  # n₀ outside W: B − B^χ is below tol there, but −B(n₀) remains
                for a in range(3):
                    for b in range(3):
                        blk[a, b] = -blk[a, b]
                _oseen_blake(r0m, r2m, x[i, 1], x[j, 1], H, True, blk)
                for a in range(3):
                    for b in range(3):
                        blk[a, b] = -blk[a, b]
            for a in range(3):
                for b in range(3):
                    out[3 * i + a, 3 * j + b] += blk[a, b]
                    if j != i:
                        out[3 * j + b, 3 * i + a] += blk[a, b]
    return out


#: Most rows of the residual's per-|k| table built up front (5·8·4 doubles each).
_D_ROWS = 20000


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
    on_the_fly = D.shape[0] == 0
    nrc = 0
    for m in range(nm):
        nrc = max(nrc, rc_index[m] + 1)
    # e^{q y_i/H} of the closed-form residual modes (one row per distinct |k|)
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
    for t in numba.prange(2 * ((n + 1) // 2)):  # rows t and n−1−t alternate: balanced
        i = t // 2 if t % 2 == 0 else n - 1 - t // 2
        if t % 2 == 1 and i == t // 2:
            continue
        g = np.empty(5)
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
                    if on_the_fly:
                        _residual_terms(k * H, Cc, a_exp, dq, Dm)
                    else:
                        Dm[:, :, :] = D[r]
                    u = x[i, 1] / H
                    s = x[j, 1] / H
                    us = u * s
                    for tt in range(nt):
                        eb = ep[r, i] if bc[tt, 0] > 0 else 1.0 / ep[r, i]
                        ec = ep[r, j] if bc[tt, 1] > 0 else 1.0 / ep[r, j]
                        ee = eb * ec
                        for c in range(5):
                            d = Dm[c, tt]
                            g[c] += wm[m] * ee * (d[0] + d[1] * u + d[2] * s + d[3] * us)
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
            blk = np.array([[xx, xy, xz], [yx, yy, yz], [xz, zy, zz]])
            for a in range(3):
                for b in range(3):
                    out[3 * i + a, 3 * j + b] += blk[a, b]
                    if j != i:
                        out[3 * j + b, 3 * i + a] += blk[a, b]
    return out


@numba.njit(cache=True, parallel=True)
def _rpb_kernel(x: np.ndarray, H: float, Lx: float, Lz: float, basis: np.ndarray,
                scale: np.ndarray, signs: np.ndarray, where: np.ndarray, size: int
                ) -> np.ndarray:
    """M_RPB of every pair at its nearest image (rows of sphere a owned by iteration a)."""
    n = x.shape[0]
    M = np.zeros((size, size))
    for a in numba.prange(n):
        blk = np.empty((11, 11))
        wb = np.empty((11, 11))
        work = np.empty((3, 11, 11))
        r = np.empty(3)
        xa = np.empty(3)
        xb = np.empty(3)
        for b in range(n):
            r[0] = x[a, 0] - x[b, 0]
            r[1] = x[a, 1] - x[b, 1]
            r[2] = x[a, 2] - x[b, 2]
            r[0] -= Lx * round(r[0] / Lx)
            r[2] -= Lz * round(r[2] / Lz)
            if b == a:
                _self_block(blk)
            else:
                _pair_block(r, basis, blk)
            # lower plane y = 0 (frame as is), upper plane y = H (reflected, parities)
            for wall in range(2):
                for k in range(3):
                    xa[k] = x[a, k]
                    xb[k] = x[a, k] - r[k]
                if wall == 1:
                    xa[1] = H - xa[1]
                    xb[1] = H - xb[1]
                _wall_block(xa, xb, basis, scale, wb, work)
                for i in range(11):
                    for j in range(11):
                        s = signs[i] * signs[j] if wall == 1 else 1.0
                        blk[i, j] += s * wb[i, j]
            _scatter(M, blk, a, b, n, where)
    return M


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
        return _rpb_kernel(x, float(H), float(Lx), float(Lz), BASIS, _BLAKE_SCALE, SIGNS,
                           where, c.size)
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
        x[:, ax] = np.mod(x[:, ax], period)
        x[x[:, ax] >= period, ax] = 0.0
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


_COMPS = ("LL", "TT", "yy", "Ly", "yL")


def _residual_plan(x: np.ndarray, split: SlabSplit, k: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                              np.ndarray]:
    """The residual's modes (e^{-kH} above tol): which are done from the closed form inside
    the Fourier kernel and which (kH below the closed form's range, ``slab._Q0``) from the
    Cauchy reconstruction here.

    Returns (rc_index, D, bc, gr_index, gr, Cc, a_exp, dq): rc_index[m] ≥ 0 points into D
    (distinct |k|, 5 components, terms, 4) = q e^{qa}/den × the (1, u, s, us) coefficients
    of each term e^{q(a + bu + cs)} of ``slab._PAIR_TERMS`` (exponents b, c in ``bc``
    (terms, 2); D empty: the kernel builds each row from Cc, a_exp, dq, see
    :func:`_residual_terms`); gr_index[m] ≥ 0 points into gr (modes, pairs i ≤ j, 5), k r̂
    by the Cauchy integral.
    """
    from sd.farfield.slab import (
        _PAIR_COMPONENTS,
        _PAIR_DEN_Q,
        _Q0,
        _oseen_unit_gap,
        _pair_coefficients,
        _residual_remainder,
    )

    H = split.H
    q_all = k * H
    live = q_all <= -math.log(split.tol) + 5.0
    rc_index = np.full(k.size, -1, dtype=np.int64)
    gr_index = np.full(k.size, -1, dtype=np.int64)
    keys, coef = _pair_coefficients()
    bc = np.array([[b, c] for _, b, c in keys], dtype=float)
    closed = np.flatnonzero(live & (q_all >= _Q0))
    # one table row per distinct |k| (a large cell has many modes of equal |k|); above
    # _D_ROWS rows (a cell much wider than H) the kernel evaluates them per pair instead
    qu, inv = np.unique(np.round(q_all[closed], 12), return_inverse=True)
    Cc = np.zeros((5, len(keys), 5, 4))
    for c, name in enumerate(_COMPS):
        C = coef[name]
        Cc[c, :, :, 0], Cc[c, :, :, 1] = C[:, :, 0, 0], C[:, :, 1, 0]
        Cc[c, :, :, 2], Cc[c, :, :, 3] = C[:, :, 0, 1], C[:, :, 1, 1]
    a_exp = np.array([a for a, _, _ in keys], dtype=float)
    dq = np.array([0.0 if name == "TT" else float(_PAIR_DEN_Q[name]) for name in _COMPS])
    if qu.size <= _D_ROWS:
        D = np.zeros((qu.size, 5, len(keys), 4))
        for r in range(qu.size):
            _residual_terms(float(qu[r]), Cc, a_exp, dq, D[r])
    else:
        D = np.zeros((0, 5, len(keys), 4))
    rc_index[closed] = inv
    assert set(_PAIR_COMPONENTS) == set(_COMPS)
    small = np.flatnonzero(live & (q_all < _Q0))
    n = x.shape[0]
    i, j = np.triu_indices(n)
    gr = np.zeros((small.size, i.size, 5))
    if small.size:
        q = q_all[small]
        g = _residual_remainder(q, x[i, 1] / H, x[j, 1] / H)  # (pairs, nq)
        add = _oseen_unit_gap(q)
        for c, name in enumerate(_COMPS):
            v = g[name] + (add[name][None, :] if name in add else 0.0)
            gr[:, :, c] = v.T
        gr_index[small] = np.arange(small.size)
    return rc_index, D, bc, gr_index, gr, Cc, a_exp, dq


def oseen_remainder(x: np.ndarray, split: SlabSplit) -> np.ndarray:
    """Q (3n × 3n, U–F rows x, y, z per sphere): the periodic two-wall point-force tensor
    minus the superposed Blake tensor at the nearest image (module docstring)."""
    x = _check(x, split.H)
    kx, kz = _modes(split.Lx, split.Lz, split.k_max)
    wm = np.ones(kx.size)
    if x.shape[0] and np.ptp(x[:, 2]) == 0.0:
        # a monolayer (one z): the modes (k_x, ±k_z) give the same even components and
        # cancelling odd ones (sin(k_z Δz) = 0), so sum k_z ≥ 0 with weight 2
        keep = (kz >= 0.0) | (kx == 0.0)
        kx, kz = kx[keep], kz[keep]
        wm = np.where((kx > 0.0) & (kz > 0.0), 2.0, 1.0)
    k = np.hypot(kx, kz)
    from scipy.special import erfc

    chi_m = 0.5 * erfc((k - split.k_m) / split.w)
    F = _fourier_sum(x, split.H, split.Lx * split.Lz, kx, kz, chi_m * wm, wm,
                     *_residual_plan(x, split, k))
    kq, wq = _hankel_rule(split.k_filter, split.rho_c)
    chi_q = 0.5 * erfc((kq - split.k_m) / split.w)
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
    _oseen_blake(float(dx), float(dz), float(y), float(y0), float(H), bool(free), out)
    return out


def periodic_plane_mobility(x: np.ndarray, H: float, Lx: float, Lz: float,
                            components: np.ndarray | None = None,
                            split: SlabSplit | None = None) -> np.ndarray:
    """The far field of the periodic plane cell: M_RPB (nearest images) + Q on the U–F rows."""
    x = _check(x, H)
    n = x.shape[0]
    c = np.arange(11 * n) if components is None else np.asarray(components, dtype=np.int64)
    if n == 0:
        return np.zeros((c.size, c.size))
    M = periodic_rpb(x, H, Lx, Lz, c)
    sp = choose_split(H, Lx, Lz) if split is None else split
    Q = oseen_remainder(x, sp)
    where = position_map(11 * n, c)
    rows = where[: 3 * n]
    keep = np.flatnonzero(rows >= 0)
    M[np.ix_(rows[keep], rows[keep])] += Q[np.ix_(keep, keep)]
    return M
