r"""Exact Stokes flows for two equal spheres and for a sphere and a plane (bispherical coordinates).

An independent near-contact reference (never imports ``sd``): the exact solutions of the
Stokes equations in bispherical coordinates, truncated and solved, for every rigid motion of
two equal spheres and of a sphere next to a plane wall at rest.  Units a = mu = 1.

Coordinates (Jeffery 1912).  With z + i rho = i c cot((eta + i xi)/2), mu = cos eta,
zeta = cosh xi - mu:

    z = c sinh xi / zeta,    rho = c sin eta / zeta,

the sphere xi = alpha > 0 has centre z = c coth alpha and radius c / sinh alpha; xi = -beta the
sphere below; xi = 0 the plane z = 0.  Two equal spheres at s = r/a: cosh alpha = cosh beta = s/2,
c = sinh alpha; a sphere at height h above the plane: cosh alpha = h, c = sinh alpha, beta = 0.
Harmonic functions regular in the fluid and decaying at infinity are sums of

    Phi^{m,+-}_n = zeta^{1/2} exp(+-(n + 1/2) xi) P_n^m(mu) e^{i m phi},

(``+`` singular only at the focus z = +c inside the upper sphere, ``-`` at z = -c), with
P_n^m = (1 - mu^2)^{m/2} d^m P_n / d mu^m (no Condon-Shortley phase) and the generating
function zeta^{-1/2} = sqrt2 sum_n exp(-(n + 1/2)|xi|) P_n(mu).

1. Translation along the line of centres (Stimson & Jeffery 1926; Maude 1961; Brenner 1961).
   Stream function (u_z = rho^-1 d psi / d rho) psi = zeta^{-3/2} sum_n U_n(xi) C^{-1/2}_{n+1}(mu),

       U_n = A e^{(n-1/2) xi} + B e^{-(n-1/2) xi} + C e^{(n+3/2) xi} + D e^{-(n+3/2) xi},

   with U_n = U k_n, U_n' = +-U k_n' on each sphere, where rho^2 / 2 on xi = x0 is
   zeta^{-3/2} sum_n k_n(|x0|) C^{-1/2}_{n+1}(mu),
   k_n(x) = c^2 n(n+1)/sqrt2 [e^{-(n-1/2)x}/(2n-1) - e^{-(n+3/2)x}/(2n+3)].  One 4x4 system per n.
   The force on the fluid is the Stokeslet of the part singular inside each sphere,
   F_upper = (4 sqrt2 pi / c) sum_n (A_n + C_n),  F_lower = (4 sqrt2 pi / c) sum_n (B_n + D_n).

2. Rotation about the line of centres (Jeffery 1915).  v_phi = zeta^{1/2} sum_n
   [a_n e^{(n+1/2) xi} + b_n e^{-(n+1/2) xi}] P_n^1(mu), with v_phi = Omega rho, i.e.
   a_n e^{(n+1/2)x0} + b_n e^{-(n+1/2)x0} = 2 sqrt2 Omega c e^{-(n+1/2)|x0|} on each sphere.
   Torques (rotlets of the two parts): T_upper = 8 sqrt2 pi c^2 sum n(n+1) a_n, T_lower with b_n.

3. Translation perpendicular to the line of centres and rotation about a perpendicular axis
   (O'Neill 1964; Dean & O'Neill 1963; Goldman, Cox & Brenner 1967; O'Neill & Majumdar 1970):
   the Fourier mode m = 1.  With u = x p / 2 + w (p, w harmonic),

       p = Q cos phi,  w_x + i w_y = U_0 + U_2 e^{2 i phi},  w_z = W cos phi,

   Q, W in Phi^{1}, U_0 in Phi^{0}, U_2 in Phi^{2} (O'Neill's representation).  The operators
   needed are three-term in n (derived and checked numerically for this module; see
   tests/test_bispherical.py, which checks the assembled flow pointwise):

       c d_z Phi^m_n            = +-[(n+1/2) Phi^m_n - (n+m)/2 Phi^m_{n-1} - (n-m+1)/2 Phi^m_{n+1}]
       (x.grad) Phi^m_n         = (n+m)/2 Phi^m_{n-1} - Phi^m_n / 2 - (n-m+1)/2 Phi^m_{n+1}
       c (d_rho - m/rho) Phi^m_n = -Phi^{m+1}_{n-1}/2 + Phi^{m+1}_n - Phi^{m+1}_{n+1}/2
       c (d_rho + m/rho) Phi^m_n = (n+m-1)(n+m)/2 Phi^{m-1}_{n-1} - (n+m)(n-m+1) Phi^{m-1}_n
                                  + (n-m+1)(n-m+2)/2 Phi^{m-1}_{n+1}

   so continuity, 0 = (3 Q + x.grad Q)/2 + d_rho U_0 + (d_rho + 2/rho) U_2 + d_z W (coefficient
   of cos phi), gives two three-term equations per n (one per family +-), and the no-slip
   conditions multiplied by zeta^{1/2} (U_0 + rho Q/4 = u_x-part, U_2 + rho Q/4 = 0,
   W + z Q/2 = u_z-part) give six, with mu P^m_n, sin(eta) P^1_n and sin(eta) P_n three-term.
   Truncated at n = N, the block-tridiagonal system (8N unknowns) is solved by sparse LU.
   Force and torque on the fluid (about the origin) of the part singular inside a sphere:

       F_x = 4 sqrt2 pi c^2 sum n(n+1) q_n,      T_y = 4 pi (b_xz - b_zx),
       b_xz = +-2 sqrt2 c^2 sum (n+1/2) u0_n,    b_zx = sqrt2 c^2 sum n(n+1) w_n,

   (the pressure dipole of the Stokeslet, and the rotlet = antisymmetric dipole of w; the
   Stokeslet is also the monopole of w, F_x = 8 sqrt2 pi c sum u0_n, a built-in check).

4. A sphere near a plane wall at rest is the same with beta = 0 (the plane xi = 0), and the
   sphere held fixed in the shear flow u = S z e_x (Goldman, Cox & Brenner 1967 Part II;
   O'Neill 1968) is the m = 1 problem with u' = -S z e_x on the sphere.

Truncation: the coefficients decay like exp(-2 n alpha) with alpha ~ sqrt(gap) (sphere-plane:
sqrt(2 delta)), so N = ceil(18 / alpha) + 16 terms (:func:`default_terms`) change by less than
1e-9 relative when doubled (measured, gaps 1e-4 ... 1); ``n_terms`` overrides it for a
truncation study (:func:`truncation_study`).
Double precision suffices: all exponentials are scaled to be <= 1 in the fluid.

Normalisation of the two-sphere results: Kim & Karrila (1991) ch. 11, forces/torques exerted
by the spheres on the fluid, F_1 = 6 pi (X^A_11 U_1 + X^A_12 U_2) along the line of centres,
X^C/(8 pi), Y^B/(4 pi) with T_1 = 4 pi (Y^B_11 U_1 + Y^B_12 U_2) x d (d from sphere 1 to 2).
The sphere-plane results follow Goldman, Cox & Brenner (1967) exactly as in
``reference/data/sphere_wall_resistance_GCB1967.csv`` (hydrodynamic force/torque ON the
sphere): F = 6 pi a (U Ft + a Omega Fr), T = 8 pi a^2 (U Tt + a Omega Tr) (Omega > 0 is the
rolling sense), F = 6 pi a h S Fs, T = 4 pi a^3 S Ts; plus Brenner's (1961) lambda
(F = -6 pi a U lambda for motion normal to the wall) and Jeffery's (1915) rotation about the
normal, T = -8 pi a^3 Omega Tn.

References: G. B. Jeffery, Proc. Lond. Math. Soc. (2) 14, 327 (1915); M. Stimson & G. B.
Jeffery, Proc. R. Soc. A 111, 110 (1926); H. Brenner, Chem. Eng. Sci. 16, 242 (1961); A. D.
Maude, Br. J. Appl. Phys. 12, 293 (1961); W. R. Dean & M. E. O'Neill, Mathematika 10, 13 (1963);
M. E. O'Neill, Mathematika 11, 67 (1964); A. J. Goldman, R. G. Cox & H. Brenner, Chem. Eng. Sci.
22, 637 and 653 (1967); M. D. A. Cooley & M. E. O'Neill, Mathematika 16, 37 (1969);
M. E. O'Neill, Chem. Eng. Sci. 23, 1293 (1968); R. G. Cox & H. Brenner, Chem. Eng. Sci.
22, 1753 (1967); M. E. O'Neill & S. R. Majumdar, ZAMP 21, 164 and 180 (1970);
S. Kim & S. J. Karrila, *Microhydrodynamics* (1991) ch. 11.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sps
from scipy.sparse.linalg import splu

__all__ = [
    "TWO_SPHERE_NAMES",
    "SPHERE_PLANE_NAMES",
    "default_terms",
    "two_sphere_functions",
    "sphere_plane",
    "truncation_study",
    "TransverseSolution",
    "transverse_solution",
    "transverse_velocity",
]

#: Keys of :func:`two_sphere_functions` (Kim & Karrila normalisation).
TWO_SPHERE_NAMES = (
    "XA11", "XA12", "YA11", "YA12", "YB11", "YB12", "XC11", "XC12", "YC11", "YC12",
)  # fmt: skip
#: Keys of :func:`sphere_plane` (GCB 1967 / Brenner 1961 / Jeffery 1915 conventions).
SPHERE_PLANE_NAMES = ("lambda", "Ft", "Tt", "Fr", "Tr", "Fs", "Ts", "Tn")

SQ2 = math.sqrt(2.0)


def default_terms(alpha: float) -> int:
    """Number of Legendre terms for coordinate value alpha of the (nearest) sphere surface.

    The coefficients decay like exp(-2 n alpha) (times powers of n), so
    N = ceil(18/alpha) + 16 leaves a relative truncation error far below 1e-8
    (the truncation study in tests/test_bispherical.py checks N against 2N).
    """
    return int(math.ceil(18.0 / alpha)) + 16


# ----------------------------------------------------------------------------------------
# 1. Axisymmetric translation (Stimson & Jeffery 1926 stream function)
# ----------------------------------------------------------------------------------------


def _k_coeffs(n: np.ndarray, x: float, c: float) -> tuple[np.ndarray, np.ndarray]:
    """k_n(x), k_n'(x): rho^2/2 on xi = x (x >= 0) in the zeta^{-3/2} C^{-1/2}_{n+1} basis."""
    p, q = n - 0.5, n + 1.5
    f = c * c * n * (n + 1) / SQ2
    ep, eq = np.exp(-p * x), np.exp(-q * x)
    return f * (ep / (2 * n - 1) - eq / (2 * n + 3)), f * (
        -p * ep / (2 * n - 1) + q * eq / (2 * n + 3)
    )


def _axial_translation(
    alpha: float, beta: float, c: float, n_terms: int, u1: float, u2: float
) -> tuple[float, float]:
    """Forces on the fluid (along +z) of the upper (xi=alpha) and lower (xi=-beta) body.

    Upper sphere moves with u1 e_z, the lower body (sphere, or the plane if beta = 0) with u2.
    Unknowns scaled so that each exponential is 1 on the surface where it is largest.
    """
    n = np.arange(1, n_terms + 1, dtype=float)
    p, q = n - 0.5, n + 1.5
    ep, eq = np.exp(-p * (alpha + beta)), np.exp(-q * (alpha + beta))
    one = np.ones_like(n)
    # rows: U(alpha), U'(alpha), U(-beta), U'(-beta); columns A, B, C, D (scaled)
    M = np.empty((len(n), 4, 4))
    M[:, 0] = np.stack([one, ep, one, eq], axis=1)
    M[:, 1] = np.stack([p, -p * ep, q, -q * eq], axis=1)
    M[:, 2] = np.stack([ep, one, eq, one], axis=1)
    M[:, 3] = np.stack([p * ep, -p * one, q * eq, -q * one], axis=1)
    k1, dk1 = _k_coeffs(n, alpha, c)
    k2, dk2 = _k_coeffs(n, beta, c)
    rhs = np.stack([u1 * k1, u1 * dk1, u2 * k2, -u2 * dk2], axis=1)
    A, B, C, D = np.linalg.solve(M, rhs[..., None])[..., 0].T
    f_up = 4 * SQ2 * math.pi / c * float(np.sum(A * np.exp(-p * alpha) + C * np.exp(-q * alpha)))
    f_lo = 4 * SQ2 * math.pi / c * float(np.sum(B * np.exp(-p * beta) + D * np.exp(-q * beta)))
    return f_up, f_lo


# ----------------------------------------------------------------------------------------
# 2. Rotation about the line of centres (Jeffery 1915)
# ----------------------------------------------------------------------------------------


def _axial_rotation(
    alpha: float, beta: float, c: float, n_terms: int, om1: float, om2: float
) -> tuple[float, float]:
    """Torques on the fluid (about +z) of the upper and lower body rotating at om1, om2."""
    n = np.arange(1, n_terms + 1, dtype=float)
    k = n + 0.5
    e = np.exp(-k * (alpha + beta))
    r1 = 2 * SQ2 * c * om1 * np.exp(-k * alpha)
    r2 = 2 * SQ2 * c * om2 * np.exp(-k * beta)
    det = 1.0 - e * e
    a_hat = (r1 - e * r2) / det  # coefficient of exp((n+1/2)(xi - alpha))
    b_hat = (r2 - e * r1) / det  # coefficient of exp(-(n+1/2)(xi + beta))
    w = 8 * SQ2 * math.pi * c * c * n * (n + 1)
    return float(np.sum(w * a_hat * np.exp(-k * alpha))), float(
        np.sum(w * b_hat * np.exp(-k * beta))
    )


# ----------------------------------------------------------------------------------------
# 3. The m = 1 problem (O'Neill 1964 representation)
# ----------------------------------------------------------------------------------------

# fields: (name, m, lowest n)
_FIELDS = (("u0", 0, 0), ("u2", 2, 2), ("w", 1, 1), ("q", 1, 1))


@dataclass
class TransverseSolution:
    """Solution of one m = 1 problem: scaled coefficients and the geometry.

    ``coef[(field, s)]`` is an array over n = 0..N (zero below the field's lowest n) of the
    coefficient of exp(s (n + 1/2)(xi - s * x_s)) zeta^{1/2} P^m_n(mu), x_+ = alpha,
    x_- = beta, for field in ("u0", "u2", "w", "q").
    """

    alpha: float
    beta: float
    c: float
    n_terms: int
    coef: dict[tuple[str, int], np.ndarray]

    def unscaled(self, field: str, s: int) -> np.ndarray:
        """Coefficient of exp(s (n + 1/2) xi) zeta^{1/2} P^m_n (no scaling)."""
        n = np.arange(self.n_terms + 1)
        x = self.alpha if s > 0 else self.beta
        return self.coef[(field, s)] * np.exp(-(n + 0.5) * x)

    def force_torque(self, s: int) -> tuple[float, float, float]:
        """(F_x, T_y about the body centre, F_x from the w monopole) on the fluid, body s.

        s = +1: the upper sphere (xi = alpha); s = -1: the lower body (xi = -beta).
        """
        n = np.arange(self.n_terms + 1, dtype=float)
        c = self.c
        q = self.unscaled("q", s)
        u0 = self.unscaled("u0", s)
        w = self.unscaled("w", s)
        fx = 4 * SQ2 * math.pi * c * c * float(np.sum(n * (n + 1) * q))
        fx_mono = 8 * SQ2 * math.pi * c * float(np.sum(u0))
        b_xz = s * 2 * SQ2 * c * c * float(np.sum((n + 0.5) * u0))
        b_zx = SQ2 * c * c * float(np.sum(n * (n + 1) * w))
        ty = 4 * math.pi * (b_xz - b_zx)
        x0 = self.alpha if s > 0 else self.beta
        zc = s * c / math.tanh(x0) if x0 > 0 else 0.0
        return fx, ty - zc * fx, fx_mono


def _index(n_terms: int) -> dict[tuple[str, int], np.ndarray]:
    """Unknown index of (field, s) for n = 0..N (-1 where the coefficient does not exist)."""
    idx = {}
    k = 0
    for name, _m, nmin in _FIELDS:
        for s in (1, -1):
            a = -np.ones(n_terms + 2, dtype=np.int64)  # n = 0 .. N+1 (N+1 absent)
            cnt = n_terms + 1 - nmin
            a[nmin : n_terms + 1] = np.arange(k, k + cnt)
            k += cnt
            idx[(name, s)] = a
    return idx


def _g(n: np.ndarray, x0: float) -> np.ndarray:
    """zeta^{-1/2} = sum g_n P_n(mu) on xi = x0."""
    return SQ2 * np.exp(-(n + 0.5) * abs(x0))


def _transverse_system(
    alpha: float, beta: float, c: float, n_terms: int
) -> tuple[sps.csc_matrix, dict, dict]:
    """Assemble the m = 1 matrix; returns (matrix, unknown index, equation row index)."""
    N = n_terms
    idx = _index(N)
    n_unk = 1 + max(int(v.max()) for v in idx.values())
    rows: list[int] = []
    cols: list[int] = []
    vals: list[float] = []
    eq: dict[tuple[str, int], dict[int, int]] = {}
    row = 0

    def add(r: int, field: str, s: int, n: int, v: float) -> None:
        if n < 0 or n > N or v == 0.0:
            return
        j = idx[(field, s)][n]
        if j >= 0:
            rows.append(r)
            cols.append(int(j))
            vals.append(v)

    surfaces = ((1, alpha), (-1, -beta))  # (sigma, xi0)

    def trace(r: int, sigma: int, field: str, n: int, v: float) -> None:
        """Add v * (value of field's P_n^m coefficient on surface sigma) to row r."""
        if n < 0 or n > N:
            return
        e = math.exp(-(n + 0.5) * (alpha + beta))
        if sigma == 1:
            add(r, field, 1, n, v)
            add(r, field, -1, n, v * e)
        else:
            add(r, field, 1, n, v * e)
            add(r, field, -1, n, v)

    for sigma, x0 in surfaces:
        ch, sh = math.cosh(x0), math.sinh(x0)
        # BC1 (P_k), k = 0..N:  (ch - mu) u0 + (c/4) sin(eta) q  = rhs1
        d: dict[int, int] = {}
        for k in range(0, N + 1):
            trace(row, sigma, "u0", k, ch)
            trace(row, sigma, "u0", k - 1, -k / (2 * k - 1))
            trace(row, sigma, "u0", k + 1, -(k + 1) / (2 * k + 3))
            trace(row, sigma, "q", k + 1, 0.25 * c * (k + 1) * (k + 2) / (2 * k + 3))
            if k >= 1:
                trace(row, sigma, "q", k - 1, -0.25 * c * (k - 1) * k / (2 * k - 1))
            d[k] = row
            row += 1
        eq[("bc1", sigma)] = d
        # BC2 (P^2_k), k = 2..N:  (ch - mu) u2 + (c/4) sin(eta) q = 0
        d = {}
        for k in range(2, N + 1):
            trace(row, sigma, "u2", k, ch)
            trace(row, sigma, "u2", k - 1, -(k - 2) / (2 * k - 1))
            trace(row, sigma, "u2", k + 1, -(k + 3) / (2 * k + 3))
            trace(row, sigma, "q", k - 1, 0.25 * c / (2 * k - 1))
            trace(row, sigma, "q", k + 1, -0.25 * c / (2 * k + 3))
            d[k] = row
            row += 1
        eq[("bc2", sigma)] = d
        # BC3 (P^1_k), k = 1..N:  (ch - mu) w + (c/2) sinh(xi0) q = rhs3
        d = {}
        for k in range(1, N + 1):
            trace(row, sigma, "w", k, ch)
            trace(row, sigma, "w", k - 1, -(k - 1) / (2 * k - 1))
            trace(row, sigma, "w", k + 1, -(k + 2) / (2 * k + 3))
            trace(row, sigma, "q", k, 0.5 * c * sh)
            d[k] = row
            row += 1
        eq[("bc3", sigma)] = d
    # continuity, one family at a time (scaled: row k multiplied by exp((k+1/2) x_s))
    for s, x in ((1, alpha), (-1, beta)):
        em, ep = math.exp(-x), math.exp(x)
        for k in range(1, N + 1):
            add(row, "q", s, k, 1.25 * c)
            add(row, "q", s, k + 1, 0.25 * c * (k + 2) * em)
            add(row, "q", s, k - 1, -0.25 * c * (k - 1) * ep)
            add(row, "u0", s, k + 1, -0.5 * em)
            add(row, "u0", s, k, 1.0)
            add(row, "u0", s, k - 1, -0.5 * ep)
            add(row, "u2", s, k + 1, 0.5 * (k + 2) * (k + 3) * em)
            add(row, "u2", s, k, -(k + 2) * (k - 1))
            add(row, "u2", s, k - 1, 0.5 * (k - 2) * (k - 1) * ep)
            add(row, "w", s, k, s * (k + 0.5))
            add(row, "w", s, k + 1, -s * 0.5 * (k + 2) * em)
            add(row, "w", s, k - 1, -s * 0.5 * (k - 1) * ep)
            row += 1
    if row != n_unk:
        raise AssertionError(f"m=1 system not square: {row} equations, {n_unk} unknowns")
    mat = sps.csc_matrix((vals, (rows, cols)), shape=(row, n_unk))
    return mat, idx, eq


def _rigid_rhs(
    n_rows: int, eq: dict, sigma: int, x0: float, c: float, U: float, Om: float, shear: float = 0.0
) -> np.ndarray:
    """Right-hand side: body sigma moves with U e_x + Om e_y x (x - x_c) (+ u' = -S z e_x)."""
    b = np.zeros(n_rows)
    if x0 == 0.0:
        return b  # the plane is at rest
    ch, sh = math.cosh(x0), math.sinh(x0)
    zc = c * ch / sh
    bc1, bc3 = eq[("bc1", sigma)], eq[("bc3", sigma)]
    kmax = max(bc1)
    g = _g(np.arange(kmax + 2, dtype=float), x0)

    def gg(k: int) -> float:
        return float(g[k]) if k >= 0 else 0.0

    for k, r in bc1.items():
        zeta_half = ch * gg(k) - k / (2 * k - 1) * gg(k - 1) - (k + 1) / (2 * k + 3) * gg(k + 1)
        b[r] = (U - Om * zc) * zeta_half + (Om - shear) * c * sh * gg(k)
    for k, r in bc3.items():
        b[r] = -Om * c * (gg(k - 1) / (2 * k - 1) - gg(k + 1) / (2 * k + 3))
    return b


def transverse_solution(
    alpha: float, beta: float, c: float, n_terms: int, motions: list[dict[str, float]]
) -> list[TransverseSolution]:
    """Solve m = 1 problems between xi = -beta and xi = alpha (beta = 0: the plane at rest).

    Each motion is a dict with optional keys ``U1, Om1`` (upper sphere: velocity U1 e_x,
    angular velocity Om1 e_y), ``U2, Om2`` (lower sphere) and ``S`` (upper sphere held
    in the shear u = S z e_x: the disturbance is solved, u' = -S z e_x on the sphere).
    """
    mat, idx, eq = _transverse_system(alpha, beta, c, n_terms)
    nr = mat.shape[0]
    rhs = np.zeros((nr, len(motions)))
    for j, mo in enumerate(motions):
        rhs[:, j] += _rigid_rhs(
            nr, eq, 1, alpha, c, mo.get("U1", 0.0), mo.get("Om1", 0.0), mo.get("S", 0.0)
        )
        if beta > 0:
            rhs[:, j] += _rigid_rhs(nr, eq, -1, -beta, c, mo.get("U2", 0.0), mo.get("Om2", 0.0))
    sol = splu(mat).solve(rhs)
    out = []
    for j in range(len(motions)):
        coef = {}
        for key, ix in idx.items():
            a = np.zeros(n_terms + 1)
            ok = ix[: n_terms + 1] >= 0
            a[ok] = sol[ix[: n_terms + 1][ok], j]
            coef[key] = a
        out.append(TransverseSolution(alpha, beta, c, n_terms, coef))
    return out


def _assoc_legendre(nmax: int, m: int, mu: np.ndarray) -> np.ndarray:
    """P^m_n(mu), n = 0..nmax (zero for n < m), no Condon-Shortley phase: (nmax+1, len(mu))."""
    mu = np.asarray(mu, dtype=float)
    out = np.zeros((nmax + 1, mu.size))
    sq = np.sqrt(np.maximum(1.0 - mu * mu, 0.0))
    pmm = np.ones_like(mu)
    for k in range(1, m + 1):
        pmm = pmm * (2 * k - 1) * sq
    if m > nmax:
        return out
    out[m] = pmm
    if m + 1 <= nmax:
        out[m + 1] = (2 * m + 1) * mu * pmm
    for n in range(m + 2, nmax + 1):
        out[n] = ((2 * n - 1) * mu * out[n - 1] - (n + m - 1) * out[n - 2]) / (n - m)
    return out


def transverse_velocity(sol: TransverseSolution, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Velocity (n, 3) and pressure (n,) of an m = 1 solution at Cartesian points x (n, 3).

    For checking the solution pointwise (boundary conditions, continuity); points must lie
    off the foci.  Uses u = x p/2 + w with the representation of the module docstring.
    """
    x = np.atleast_2d(np.asarray(x, dtype=float))
    c = sol.c
    rho = np.hypot(x[:, 0], x[:, 1])
    phi = np.arctan2(x[:, 1], x[:, 0])
    z = x[:, 2]
    # bispherical coordinates from (rho, z)
    d1 = np.hypot(rho, z - c)
    d2 = np.hypot(rho, z + c)
    xi = np.log(d2 / d1)
    R2 = rho * rho + z * z
    mu = (R2 - c * c) / (d1 * d2)
    zeta = np.cosh(xi) - mu
    N = sol.n_terms
    n = np.arange(N + 1)[:, None]
    fields = {}
    for name, m, _nmin in _FIELDS:
        P = _assoc_legendre(N, m, mu)
        tot = np.zeros_like(xi)
        for s, x0 in ((1, sol.alpha), (-1, sol.beta)):
            e = np.exp(s * (n + 0.5) * (xi[None, :] - s * x0))
            tot += np.sum(sol.coef[(name, s)][:, None] * e * P, axis=0)
        fields[name] = np.sqrt(zeta) * tot
    Q, U0, U2, W = fields["q"], fields["u0"], fields["u2"], fields["w"]
    p = Q * np.cos(phi)
    wx = U0 + U2 * np.cos(2 * phi)
    wy = U2 * np.sin(2 * phi)
    wz = W * np.cos(phi)
    u = 0.5 * x * p[:, None] + np.stack([wx, wy, wz], axis=1)
    return u, p


# ----------------------------------------------------------------------------------------
# Public API
# ----------------------------------------------------------------------------------------


def _two_sphere_geometry(s: float) -> tuple[float, float]:
    if not s > 2.0:
        raise ValueError(f"s = r/a must be > 2 (separated spheres), got {s!r}")
    alpha = math.acosh(0.5 * s)
    return alpha, math.sinh(alpha)


def two_sphere_functions(s: float, n_terms: int | None = None) -> dict[str, float]:
    """The ten A, B, C resistance functions of two equal spheres at s = r/a (> 2).

    Returns a dict keyed by :data:`TWO_SPHERE_NAMES`, Kim & Karrila normalisation
    (A/(6 pi a), B/(4 pi a^2), C/(8 pi a^3); forces and torques exerted on the fluid;
    d from sphere 1 to sphere 2).  ``n_terms`` (default :func:`default_terms`) is the
    Legendre truncation, the same for the three problems.
    """
    alpha, c = _two_sphere_geometry(float(s))
    N = default_terms(alpha) if n_terms is None else int(n_terms)
    # sphere 1 = upper (xi = alpha), sphere 2 = lower, d = -e_z
    f1, f2 = _axial_translation(alpha, alpha, c, N, 1.0, 0.0)
    t1, t2 = _axial_rotation(alpha, alpha, c, N, 1.0, 0.0)
    tr, ro = transverse_solution(alpha, alpha, c, N, [{"U1": 1.0}, {"Om1": 1.0}])
    F1t, T1t, _ = tr.force_torque(1)
    F2t, T2t, _ = tr.force_torque(-1)
    _F1r, T1r, _ = ro.force_torque(1)
    _F2r, T2r, _ = ro.force_torque(-1)
    six, four, eight = 6 * math.pi, 4 * math.pi, 8 * math.pi
    # T_1 = 4 pi Y^B_11 (U_1 x d) with U_1 = e_x, d = -e_z: (e_x x -e_z)_y = +1.
    # T_2 = 4 pi Y^B_21 (U_1 x d), and Y^B_12 = -Y^B_21 (mirror z -> -z swaps the spheres,
    # keeps U_x and flips the pseudovector T_y).
    return {
        "XA11": f1 / six,
        "XA12": f2 / six,
        "YA11": F1t / six,
        "YA12": F2t / six,
        "YB11": T1t / four,
        "YB12": -T2t / four,
        "XC11": t1 / eight,
        "XC12": t2 / eight,
        "YC11": T1r / eight,
        "YC12": T2r / eight,
    }


def sphere_plane(h: float, n_terms: int | None = None, shear: bool = True) -> dict[str, float]:
    """Resistance of a sphere (radius 1) with centre at height h > 1 above a plane wall at rest.

    Keys (:data:`SPHERE_PLANE_NAMES`), hydrodynamic force/torque ON the sphere, the
    conventions of ``reference/data/sphere_wall_resistance_GCB1967.csv``:

    * ``lambda``: Brenner (1961), motion normal to the wall, F = -6 pi a U lambda (lambda > 0);
    * ``Ft, Tt, Fr, Tr``: Goldman, Cox & Brenner (1967 I), translation U e_x parallel to the
      wall and rotation Omega e_y (Omega > 0: the rolling sense),
      F = 6 pi a (U Ft + a Omega Fr), T = 8 pi a^2 (U Tt + a Omega Tr); Ft, Tr -> -1 far away;
    * ``Fs, Ts``: GCB (1967 II), sphere held fixed in u = S z e_x,
      F = 6 pi a h S Fs, T = 4 pi a^3 S Ts (both -> 1 far away); only if ``shear``;
    * ``Tn``: Jeffery (1915), rotation about the normal, T = -8 pi a^3 Omega Tn (Tn -> 1).
    """
    h = float(h)
    if not h > 1.0:
        raise ValueError(f"centre height h/a must be > 1 (no contact), got {h!r}")
    alpha = math.acosh(h)
    c = math.sinh(alpha)
    N = default_terms(alpha) if n_terms is None else int(n_terms)
    f1, _ = _axial_translation(alpha, 0.0, c, N, 1.0, 0.0)
    t1, _ = _axial_rotation(alpha, 0.0, c, N, 1.0, 0.0)
    motions = [{"U1": 1.0}, {"Om1": 1.0}] + ([{"S": 1.0}] if shear else [])
    sols = transverse_solution(alpha, 0.0, c, N, motions)
    Ft, Tt, _ = sols[0].force_torque(1)
    Fr, Tr, _ = sols[1].force_torque(1)
    out = {
        "lambda": f1 / (6 * math.pi),
        "Ft": -Ft / (6 * math.pi),
        "Tt": -Tt / (8 * math.pi),
        "Fr": -Fr / (6 * math.pi),
        "Tr": -Tr / (8 * math.pi),
        "Tn": t1 / (8 * math.pi),
    }
    if shear:
        Fs, Ts, _ = sols[2].force_torque(1)
        out["Fs"] = -Fs / (6 * math.pi * h)
        out["Ts"] = -Ts / (4 * math.pi)
    return out


def truncation_study(
    kind: str, gaps: list[float] | np.ndarray, factors: tuple[int, ...] = (1, 2)
) -> dict[str, list]:
    """Values at n = f * default_terms for each gap: the data of a truncation study.

    ``kind`` = "two_sphere" (gap = s - 2) or "sphere_plane" (gap = h - 1).  Returns
    ``{"gap": [...], "n_terms": [[...] per gap], "max_rel_change": [...], "names": [...]}``
    where max_rel_change is the largest |F(f N) - F(N)| / max(|F(f N)|, 1e-3) over the
    functions and factors f > 1 (the floor 1e-3 for functions crossing zero).
    """
    out: dict[str, list] = {"gap": [], "n_terms": [], "max_rel_change": [], "names": []}
    for gap in gaps:
        gap = float(gap)
        if kind == "two_sphere":
            alpha = math.acosh(1.0 + 0.5 * gap)
            fn = two_sphere_functions
            arg = 2.0 + gap
        elif kind == "sphere_plane":
            alpha = math.acosh(1.0 + gap)
            fn = sphere_plane
            arg = 1.0 + gap
        else:
            raise ValueError(f"kind must be 'two_sphere' or 'sphere_plane', got {kind!r}")
        n0 = default_terms(alpha)
        vals = [fn(arg, n_terms=f * n0) for f in factors]
        names = sorted(vals[0])
        ref = vals[-1]
        worst = 0.0
        for v in vals[:-1]:
            for k in names:
                worst = max(worst, abs(v[k] - ref[k]) / max(abs(ref[k]), 1e-3))
        out["gap"].append(gap)
        out["n_terms"].append([f * n0 for f in factors])
        out["max_rel_change"].append(worst)
        out["names"] = names
    return out
