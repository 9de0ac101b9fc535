r"""Ewald-summed far-field FTS grand mobility of N spheres in a periodic orthorhombic cell.

The periodic version of :func:`sd.farfield.mobility.grand_mobility`: the same
Rotne–Prager-level operators (Durlofsky, Brady & Bossis 1987), summed over all
periodic images of a cell of sides (Lx, Ly, Lz) with the Ewald technique of
Beenakker (1986, J. Chem. Phys. 85, 1581) extended to every F/T/S block as in
Brady, Phillips, Lester & Bossis (1988, J. Fluid Mech. 195, 257).  a = μ = 1.

Scalar kernel.  Every block is a polynomial in derivatives applied to the
biharmonic scalar χ(r) = r: the Oseen tensor is J_ij = (δ_ij∇² − ∂_i∂_j) χ, with
Fourier transform Ĵ/8π = (I − k̂k̂)/k².  With D = r⁻¹ d/dr (so that ∂_i f = x_i Df,
∂_i∂_j f = δ_ij Df + x_i x_j D²f, ∇²f = 3Df + r²D²f) the eleven scalar functions
of the pair blocks written in :mod:`sd.farfield.mobility` are, times 8π,

    a_∥ = 2Dψ,  a_⊥ = 2Dψ + r²D²ψ,                      ψ  = (1+∇²/6)² χ      (UF)
    b = −½ r D∇²ψ₁,                                       ψ₁ = (1+∇²/6) χ       (ΩF = UT)
    c_∥ = −½ Dw,  c_⊥ = −¼(2Dw + r²D²w),                  w  = ∇²χ              (ΩT)
    g_x = 3r D²ψ₂,  g_y = (3/2) r D²ψ₂ + ½ r³ D³ψ₂,       ψ₂ = (1+∇²/10)(1+∇²/6)χ (EF, US)
    h = −¼ r² D²w₃,                                       w₃ = (1+∇²/10)∇²χ     (ET, ΩS)
    m₂ = A,  m₁ = A + r²(½DA + B),  m₀ = A − 2r²B,        A = 2D²ψ₄ − D∇²ψ₄, B = D³ψ₄,
                                                          ψ₄ = (1+∇²/10)² χ     (ES)

(with χ = r they reproduce sd.farfield.mobility's closed forms exactly; the torque
source ½∇×(J·T) and the Ω = ½∇×u response carry no Faxén Laplacian, which for
the unscreened kernel is immaterial because ∇⁴J = 0 away from r = 0, and which
is applied identically to the real and the reciprocal parts below).

Splitting (Hasimoto 1959).  χ = χ_real + χ_recip with, in Fourier space,
χ̂_recip = χ̂ φ(k), φ(k) = (1 + k²/4ξ²) e^{−k²/4ξ²}.  One finds
dχ_recip/dr = erf(ξr), i.e.

    dχ_real/dr = erfc(ξr),      D χ_real = erfc(ξr)/r,

and each of the eleven real-space scalar functions is (derived with sympy from the
formulas above with Dχ = erfc(ξr)/r; re-derived in tests/test_ewald.py)

    f_real(r) = f_RP(r) erfc(ξr) + (ξ/π^{3/2}) e^{−ξ²r²} Q_f(ξ²r², 1/r),

with f_RP the unbounded coefficient of sd.farfield.mobility and Q_f a polynomial (see
``_real_coeffs``).  As ξ → 0 the real-space part is exactly the unbounded RP block.

Reciprocal space.  For wave vectors k = 2π(m₁/Lx, m₂/Ly, m₃/Lz) ≠ 0 the
periodic sum of the smooth part is (1/V) Σ_k M̂(k) e^{ik·(x_α − x_β)} with

    M̂_{AB}(k) = (φ(k)/k²) c_A(k)^† (I − k̂k̂) c_B(k),
    c_F = (1 − k²/6) e_j,   c_T = ½ i k × e_j,   c_S = −i (1 − k²/10) b_m·k,

(b_m the basis tensors).  Writing I − k̂k̂ = Σ_{p=1,2} ê_p ê_p and pairing ±k,
M_recip = G Gᵀ with G real, one column pair per (k, p): a single symmetric
rank-update (BLAS syrk), positive semi-definite by construction.

Sheared (Lees–Edwards) cell.  With ``strain_offset`` s the lattice is a1 = (Lx, 0, 0),
a2 = (s, Ly, 0), a3 = (0, 0, Lz) (Lees & Edwards 1972; Ewald sums in the sheared lattice:
Brady, Phillips, Lester & Bossis 1988): the real-space sum runs over the images
n1 a1 + n2 a2 + n3 a3, the reciprocal sum over k = m1 b1 + m2 b2 + m3 b3 with
a_i·b_j = 2π δ_ij, i.e. k = 2π(m1/Lx, (m2 − m1 s/Lx)/Ly, m3/Lz).  The volume, the
lattice densities, and hence ξ, r_c and k_c are those of the orthorhombic cell; only the
enumerations change (both cover every lattice/reciprocal vector within their cut-off at
any s) and a pair vector is reduced by whole rows in y first (each shifts x by s), then
in x and z.  s = 0 takes the orthorhombic code path unchanged.

Self terms.  For α = β the sum runs over the images n ≠ 0 only:

    M_αα = M_self + Σ_{n≠0} M_real(nL) + (1/V) Σ_{k≠0} M̂(k) − M_recip(r=0),
    M_self = diag(I/6π, I/8π, 3/20π),
    M_recip(0) = ∫ d³k/(2π)³ M̂(k):
        UF: ξ(9 − 10ξ² + 7ξ⁴)/(18 π^{3/2}) I
        ΩT: 5ξ³/(12 π^{3/2}) I
        ES: ξ³(25 − 42ξ² + 27ξ⁴)/(50 π^{3/2}) I₅
    (ΩF, EF, ET vanish at r = 0 by isotropy).

Mean flow.  The k = 0 term is omitted: the net force on the cell is balanced by
a uniform mean pressure gradient and all velocities are relative to the
cell-average (suspension-average) velocity ⟨u⟩ = 0, the standard convention
(Hasimoto 1959; Beenakker 1986; Brady et al. 1988).  For one sphere in a cubic
cell this gives 6π U/F = 1 − 2.837297 a/L + (4π/3) a³/L³ (Hasimoto).  The real
part has no k = 0 component (1 − φ(k) = O(k⁴)), so the omission concerns the
reciprocal part only.  The same argument gives two further exact results for a
simple cubic array (φ = 4πa³/3L³): the symbol of ΩT, ¼(I − k̂k̂), and the trace of
the ES symbol over the five strain modes, (1 − k²/10)², have direction-independent
traces, so their image sums are those of δ-functions (−1/V each with k = 0
omitted): 8πΩ/T = 1 − φ and (20π/3)·⅕ tr(E/S) = 1 − φ (tested; the split of the
strain self-mobility between the (b1, b2) and (b3, b4, b5) cubic modes is a lattice
constant for which no published value was checked).

Cut-offs.  Given a relative accuracy ``tol`` (relative to the self mobility
1/6π), the real-space cut-off r_c and wave-number cut-off k_c are the smallest
radii at which the neglected tails (largest single neglected term, and the
continuum estimate of the sum beyond the cut-off) fall below tol/(6π) times a
safety factor; ξ is then chosen to minimise a cost model of the two sums
(≈ √π/V^{1/3} for small cells).  The result is independent of ξ to ≈ tol
(tested).

Layout and components: exactly that of :func:`sd.farfield.mobility.grand_mobility`
([F|T|S] columns, [U|Ω|E] rows).  ``components="monolayer"`` builds only the
z-even in-plane set (Ux, Uy, Ωz, b1, b2, b3), ordered as
``np.concatenate(sd.bodies.rigid.component_index(n, True))``.
"""

from __future__ import annotations

import copy
import math
import time
from collections.abc import Sequence
from functools import lru_cache

import numba
import numpy as np

from sd.farfield.ewald_kernels import (
    _amplitudes,
    _assemble,
    _image_sum,
    _kvectors,
    _lattice_shifts,
    _real_coeffs,
    _real_space,
    _recip_matrix_G,
)
from sd.farfield.mobility import BASIS

__all__ = [
    "EwaldOperator",
    "ewald_mobility",
    "real_space_block",
    "real_space_coefficients",
    "self_constants",
    "MONOLAYER_COMPONENTS",
]

#: Local component indices (0..10 in [U0 U1 U2 | Ω0 Ω1 Ω2 | E0..E4]) of the monolayer set.
MONOLAYER_COMPONENTS = (0, 1, 5, 6, 7, 8)

_SQPI = math.sqrt(math.pi)
_PI32 = math.pi * _SQPI


# --------------------------------------------------------------------------------------
# constants, cut-offs, operator
# --------------------------------------------------------------------------------------


def self_constants(xi: float) -> tuple[float, float, float]:
    """M_recip(r = 0): the (UF, ΩT, ES) diagonal values removed from each self block."""
    uf = xi * (9.0 - 10.0 * xi**2 + 7.0 * xi**4) / (18.0 * _PI32)
    ot = 5.0 * xi**3 / (12.0 * _PI32)
    es = xi**3 * (25.0 - 42.0 * xi**2 + 27.0 * xi**4) / (50.0 * _PI32)
    return uf, ot, es


def real_space_coefficients(R: float, xi: float) -> np.ndarray:
    """The eleven screened scalars (a_⊥, a_∥, b, c_⊥, c_∥, g_x, g_y, h, m0, m1, m2) at R."""
    c = np.empty(11)
    _real_coeffs(float(R), float(xi), c)
    return c


def real_space_block(r: np.ndarray, xi: float) -> np.ndarray:
    """The 11×11 screened real-space pair block at r = x_α − x_β (ξ = 0: sd.farfield.mobility's)."""
    r = np.ascontiguousarray(r, dtype=float)
    R = float(np.linalg.norm(r))
    c = np.empty(11)
    out = np.zeros((11, 11))
    _real_coeffs(R, float(xi), c)
    _assemble(r, R, c, BASIS, out, np.empty((5, 3)), np.empty(5))
    return out


@numba.njit(cache=True)
def _real_envelope(r: np.ndarray, xi: float) -> np.ndarray:
    out = np.empty(r.size)
    c = np.empty(11)
    for i in range(r.size):
        _real_coeffs(r[i], xi, c)
        m = 0.0
        for j in range(11):
            m = max(m, abs(c[j]))
        out[i] = 2.0 * m
    return out


def _k_envelope(k: np.ndarray) -> np.ndarray:
    """Largest |symbol| of any block (times k²/φ): bounds each Fourier term."""
    k2 = k * k
    f6 = np.abs(1 - k2 / 6)
    f10 = np.abs(1 - k2 / 10)
    return np.max(
        np.stack([f6**2, k2 / 4, k2 * f10**2, k * f6 / 2, k * f6 * f10, k2 * f10 / 2]), axis=0
    )


_SAFETY = 0.1


def _cutoffs(xi: float, L: np.ndarray, tol: float) -> tuple[float, float]:
    """(r_c, k_c) at which the neglected real/reciprocal tails are below the target."""
    V = float(np.prod(L))
    eps = _SAFETY * tol / (6.0 * math.pi)
    # real space: tail ≈ max(single term, ∫ 4πr² f dr / V)
    r = np.linspace(1e-3, 12.0 / xi, 1200)
    f = _real_envelope(r, xi)
    dr = r[1] - r[0]
    tail = np.cumsum((4 * math.pi * r * r * f)[::-1])[::-1] * dr / V
    err = np.maximum(f, tail)
    ok = np.nonzero(err > eps)[0]
    rc = r[ok[-1] + 1] if ok.size and ok[-1] + 1 < r.size else (r[-1] if ok.size else r[0])
    # reciprocal space: tail ≈ max(single term φ g/(V k²), ∫ g φ dk / 2π²)
    k = np.linspace(1e-3, 20.0 * xi, 2000)
    g = _k_envelope(k) * (1 + k * k / (4 * xi * xi)) * np.exp(-k * k / (4 * xi * xi))
    dk = k[1] - k[0]
    ktail = np.cumsum(g[::-1])[::-1] * dk / (2 * math.pi**2)
    kerr = np.maximum(g / (V * k * k), ktail)
    ok = np.nonzero(kerr > eps)[0]
    kc = k[ok[-1] + 1] if ok.size and ok[-1] + 1 < k.size else (k[-1] if ok.size else k[0])
    return float(rc), float(kc)


# cost model (seconds on the 2-core development machine; used only to choose ξ)
_COST_REAL = 2.6e-7  # per (pair, image) real-space block, all 11 components
_COST_REAL_MONO = 1.8e-7  # the same, monolayer set only
_COST_RECIP = 3.5e-11  # per row² × column of the rank update G Gᵀ


def _choose_xi(L: np.ndarray, tol: float, n: int, nrows: int, mono: bool) -> float:
    """ξ minimising the modelled cost of both sums for n spheres (nrows matrix rows)."""
    V = float(np.prod(L))
    c_real = _COST_REAL_MONO if mono else _COST_REAL
    best, best_cost = 1.0, math.inf
    for xi in np.geomspace(0.2, 4.0, 40) * (math.sqrt(math.pi) / V ** (1 / 3)):
        rc, kc = _cutoffs(float(xi), L, tol)
        ball = (4 * math.pi / 3) * rc**3 / V
        n_img = (0.5 * n * (n - 1)) * ball
        nk = (2 * math.pi / 3) * kc**3 * V / (8 * math.pi**3)
        cost = c_real * n_img + _COST_RECIP * nrows**2 * 4 * nk
        if cost < best_cost:
            best, best_cost = float(xi), cost
    return best


@lru_cache(maxsize=64)
def _choose_xi_cached(L: tuple[float, ...], tol: float, n: int, nrows: int, mono: bool) -> float:
    """:func:`_choose_xi` memoised: it does not depend on the Lees–Edwards offset, and a
    sheared run builds an operator per offset."""
    return _choose_xi(np.asarray(L), tol, n, nrows, mono)


def _finite_offset(s: float) -> float:
    try:
        v = float(s)
    except (TypeError, ValueError):
        raise ValueError(f"strain_offset must be a finite number, got {s!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"strain_offset must be a finite number, got {s!r}")
    return v


def _local_components(components: str | Sequence[int] | None) -> np.ndarray:
    if components is None or (isinstance(components, str) and components == "all"):
        return np.arange(11, dtype=np.int64)
    if isinstance(components, str):
        if components != "monolayer":
            raise ValueError(
                f"components must be None, 'all', 'monolayer' or indices, got {components!r}"
            )
        return np.asarray(MONOLAYER_COMPONENTS, dtype=np.int64)
    loc = np.unique(np.asarray(components, dtype=np.int64))
    if loc.size == 0 or loc.min() < 0 or loc.max() > 10:
        raise ValueError(f"component indices must lie in 0..10, got {components!r}")
    return loc


class EwaldOperator:
    """Cached Ewald machinery for one periodic cell (and a given sphere count).

    Holds ξ, the cut-offs, the half-space k-vectors with their amplitude table,
    the real-space lattice shifts and the cell's self/image constants; calling
    :meth:`matrix` recomputes only what depends on the positions (real-space
    pairs, phases e^{ik·x}, and the rank update G Gᵀ).

    Parameters
    ----------
    box : (3,) cell side lengths (Lx, Ly, Lz).
    tol : requested relative accuracy of every matrix element (relative to 1/6π).
    xi : splitting parameter; ``None`` picks the cheapest one for ``n_spheres``.
    n_spheres : sphere count used by the cost model that picks ξ (default 100).
    components : ``None`` (all 11 per sphere), ``"monolayer"`` (Ux, Uy, Ωz, b1, b2,
        b3) or a sequence of local indices 0..10 ([U0 U1 U2 | Ω0 Ω1 Ω2 | E0..E4]).
    strain_offset : Lees–Edwards offset s (finite; default 0, the orthorhombic cell): the
        lattice is a1 = (Lx, 0, 0), a2 = (s, Ly, 0), a3 = (0, 0, Lz) (Lees & Edwards 1972;
        Brady et al. 1988).  Only s mod Lx matters physically; any finite s is summed as
        given (the image enumeration covers it), which the tests use to check the lattice
        periodicity.
    """

    def __init__(
        self,
        box: Sequence[float] | np.ndarray,
        tol: float = 1e-6,
        xi: float | None = None,
        n_spheres: int | None = None,
        components: str | Sequence[int] | None = None,
        strain_offset: float = 0.0,
    ) -> None:
        L = np.asarray(box, dtype=float).reshape(-1)
        if L.shape != (3,) or not np.all(np.isfinite(L)) or np.any(L <= 0):
            raise ValueError(f"box must be 3 positive lengths, got {box!r}")
        if not (0 < tol < 1):
            raise ValueError(f"tol must lie in (0, 1), got {tol!r}")
        self.box = L
        self.volume = float(np.prod(L))
        self.tol = float(tol)
        self.loc = _local_components(components)
        nloc = self.loc.size
        n_hint = 100 if n_spheres is None else int(n_spheres)
        mono = bool(set(self.loc.tolist()) <= set(MONOLAYER_COMPONENTS))
        self.xi = (float(xi) if xi is not None
                   else _choose_xi_cached(tuple(L.tolist()), float(tol), n_hint, nloc * n_hint,
                                          mono))
        if not self.xi > 0:
            raise ValueError(f"xi must be > 0, got {xi!r}")
        self.r_cut, self.k_cut = _cutoffs(self.xi, L, tol)
        # component bookkeeping: output row of (sphere i, p-th selected local comp c) is
        # toff[p]*n + i*tcnt[p] + tpos[p]: blocks [U | Ω | E] of the selected comps,
        # sphere-major inside each block (as sd.bodies.rigid.component_index)
        types = np.array([0] * 3 + [1] * 3 + [2] * 5)
        sel_t = types[self.loc]
        cnt_t = np.array([np.sum(sel_t == t) for t in range(3)])
        off_t = np.concatenate([[0], np.cumsum(cnt_t)[:-1]])
        first_t = np.array([np.argmax(sel_t == t) if cnt_t[t] else 0 for t in range(3)])
        self._toff = off_t[sel_t].astype(np.int64)
        self._tcnt = cnt_t[sel_t].astype(np.int64)
        self._tpos = (np.arange(nloc) - first_t[sel_t]).astype(np.int64)
        self._kind = np.array([0] * 3 + [1] * 8, dtype=np.int64)
        self._mono = mono
        # the sheared lattice's shortest vector is still ≥ min(L) (sd.boundaries.lees_edwards), and
        # the
        # reduced pair vector lies in the orthorhombic box: the same skip rule holds
        self._skip_far = bool(self.r_cut <= 0.5 * float(L.min()))
        self._set_lattice(_finite_offset(strain_offset))

    def _set_lattice(self, offset: float) -> None:
        """The offset-dependent parts: k-vectors, amplitudes, real-space shifts, diagonal.

        ξ and the cut-offs depend only on V and tol, the same for every offset: the
        lattice point densities in real and reciprocal space are 1/V and V/(2π)³ at any s,
        so the continuum tail estimates of :func:`_cutoffs` hold for the sheared lattice.
        """
        L = self.box
        self.strain_offset = float(offset)
        # reciprocal lattice
        self.kvec = _kvectors(L, self.k_cut, offset)
        self._amp = _amplitudes(self.kvec, self.xi, self.volume)
        # real-space lattice shifts that can bring a reduced pair vector (|r0| ≤ |L|/2)
        # within r_c
        reach = self.r_cut + 0.5 * float(np.linalg.norm(L))
        self._shifts = _lattice_shifts(L, reach, offset)
        # diagonal block: self mobility − M_recip(0) + Σ_{n≠0} M_real(n·a)
        uf, ot, es = self_constants(self.xi)
        diag = np.zeros((11, 11))
        diag[0:3, 0:3] = np.eye(3) * (1 / (6 * math.pi) - uf)
        diag[3:6, 3:6] = np.eye(3) * (1 / (8 * math.pi) - ot)
        diag[6:11, 6:11] = np.eye(5) * (3 / (20 * math.pi) - es)
        img = np.empty((11, 11))
        _image_sum(
            np.zeros(3), self._shifts, self.r_cut**2, self.xi, BASIS, img, np.empty(40), False
        )
        self._diag = np.ascontiguousarray(diag + img)

    def at_offset(self, strain_offset: float) -> EwaldOperator:
        """The same operator (ξ, cut-offs, components) for another Lees–Edwards offset.

        Only the lattice-dependent tables are rebuilt (a time-stepped sheared cell needs
        a new offset at every stage)."""
        s = _finite_offset(strain_offset)
        if s == self.strain_offset:
            return self
        op = copy.copy(self)
        op._set_lattice(s)
        return op

    @property
    def n_kvectors(self) -> int:
        """Number of half-space wave vectors kept (each stands for ±k)."""
        return int(self.kvec.shape[0])

    def index(self, n: int) -> np.ndarray:
        """Indices into the full 11N layout of the rows/cols that :meth:`matrix` returns."""
        out = np.empty(n * self.loc.size, dtype=np.int64)
        full_off = np.array([0, 0, 0, 3, 3, 3, 6, 6, 6, 6, 6])
        full_cnt = np.array([3, 3, 3, 3, 3, 3, 5, 5, 5, 5, 5])
        i = np.arange(n)
        for p, c in enumerate(self.loc):
            rows = self._toff[p] * n + i * self._tcnt[p] + self._tpos[p]
            out[rows] = full_off[c] * n + i * full_cnt[c] + (c - full_off[c])
        return out

    def matrix(self, positions: np.ndarray, timings: dict | None = None) -> np.ndarray:
        """Ewald-summed mobility for sphere centres (N, 3) in the selected components.

        If ``timings`` is a dict, the wall times of the reciprocal part (``"recip"``)
        and of the real-space part with the self blocks (``"real"``) are stored in it."""
        x = np.ascontiguousarray(positions, dtype=float)
        if x.ndim != 2 or x.shape[1] != 3:
            raise ValueError(f"positions must have shape (N, 3), got {x.shape}")
        n = x.shape[0]
        nrow = n * self.loc.size
        nk = self.n_kvectors
        t0 = time.perf_counter()
        if nk:
            G = np.empty((nrow, 4 * nk))
            _recip_matrix_G(
                x, self.kvec, self._amp, self._kind, self.loc, self._toff, self._tcnt, self._tpos, G
            )
            M = G @ G.T  # NumPy dispatches A @ A.T to BLAS syrk
        else:
            M = np.zeros((nrow, nrow))
        t1 = time.perf_counter()
        _real_space(
            x,
            self.box,
            self._shifts,
            self.r_cut**2,
            self.xi,
            BASIS,
            self._diag,
            self.loc,
            self._toff,
            self._tcnt,
            self._tpos,
            self._mono,
            self._skip_far,
            self.strain_offset,
            M,
        )
        if timings is not None:
            timings["recip"] = t1 - t0
            timings["real"] = time.perf_counter() - t1
        return M


_CACHE: dict[tuple, EwaldOperator] = {}
_SHEARED: dict[tuple, EwaldOperator] = {}


def ewald_mobility(
    positions: np.ndarray,
    box: Sequence[float] | np.ndarray,
    tol: float = 1e-6,
    xi: float | None = None,
    components: str | Sequence[int] | None = None,
    strain_offset: float = 0.0,
) -> np.ndarray:
    """Far-field FTS grand mobility (11N, 11N) of N spheres in a periodic cell.

    Same layout as :func:`sd.farfield.mobility.grand_mobility`; velocities are relative to the
    cell-average velocity (k = 0 term omitted).  ``components="monolayer"`` returns
    only the in-plane set (6N, 6N), ordered as ``np.concatenate(component_index(n,
    True))``.  ``strain_offset`` s is the Lees–Edwards offset of the image row above
    (lattice a2 = (s, Ly, 0), see :class:`EwaldOperator`); 0 (default) is the
    orthorhombic cell, bit-for-bit the sum without the argument.  The cell's k-vectors
    and constants are cached between calls.
    """
    x = np.asarray(positions, dtype=float)
    n = x.shape[0] if x.ndim == 2 else 0
    L = tuple(float(v) for v in np.asarray(box, dtype=float).reshape(-1))
    comp = (
        components
        if components is None or isinstance(components, str)
        else tuple(int(c) for c in components)
    )
    s = _finite_offset(strain_offset)
    key = (L, float(tol), None if xi is None else float(xi), n, comp)
    op = _CACHE.get(key)
    if op is None:
        if len(_CACHE) > 16:
            _CACHE.clear()
        op = EwaldOperator(L, tol=tol, xi=xi, n_spheres=max(n, 1), components=comp)
        _CACHE[key] = op
    if s != 0.0:
        # a sheared run asks for a new offset at every stage: the few most recent are kept
        # (RK4 revisits t + h/2 and passes t + h on to the next step)
        skey = (key, s)
        sop = _SHEARED.get(skey)
        if sop is None:
            if len(_SHEARED) >= 8:
                _SHEARED.pop(next(iter(_SHEARED)))
            sop = op.at_offset(s)
            _SHEARED[skey] = sop
        op = sop
    return op.matrix(x)
