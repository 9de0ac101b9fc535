"""The Ewald split of the periodic two-wall far field: its parameters (:class:`SlabSplit`,
:func:`choose_split`), the Fourier modes, the Hankel rule and Bessel table of the real-space
sum, and the plan of the two-wall residual's modes.  Shared by the pair sums
(:mod:`sd.farfield.periodic_slab`, whose docstring has the equations and references) and
the per-cell table (:mod:`sd.farfield.periodic_table`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np

from sd.farfield.periodic_slab_kernels import _residual_terms

__all__ = ["DEFAULT_TOL", "SlabSplit", "choose_split"]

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

    def chi(self, k: np.ndarray) -> np.ndarray:
        """The filter χ(k) = ½ erfc((k − k_m)/w) (:mod:`sd.farfield.periodic_slab`)."""
        from scipy.special import erfc

        return 0.5 * erfc((np.asarray(k) - self.k_m) / self.w)

    def fourier_modes(self, monolayer: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(k_x, k_z, weight) of the Fourier sum's half-plane modes; for a ``monolayer``
        (one z) the modes (k_x, ±k_z) give the same even components and cancelling odd
        ones (sin(k_z Δz) = 0), so only k_z ≥ 0 is kept, with weight 2 where both exist."""
        kx, kz = _modes(self.Lx, self.Lz, self.k_max)
        if not monolayer:
            return kx, kz, np.ones(kx.size)
        keep = (kz >= 0.0) | (kx == 0.0)
        kx, kz = kx[keep], kz[keep]
        return kx, kz, np.where((kx > 0.0) & (kz > 0.0), 2.0, 1.0)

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


#: Most rows of the residual's per-|k| table built up front (5·8·4 doubles each).
_D_ROWS = 20000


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
