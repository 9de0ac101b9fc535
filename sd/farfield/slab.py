r"""Two-wall (slab) correction to the superposition of two Blake image systems, Oseen level.

Geometry (CONVENTIONS.md): no-slip planes y = 0 and y = H, x the flow and z the vorticity
direction; a = mu = 1.  For a point force F at x0 = (0, y0, 0) in the slab the velocity is
u(x) = G(x, x0) . F.  Superposition (Swan & Brady 2010, Phys. Fluids 22, 103301) writes

    G_slab ~ G_inf + W_lower + W_upper,

where W_lower (W_upper) is the reflected (image) part of Blake's single-wall Green's function
for the wall y = 0 (y = H) alone.  This module computes the exact remainder at the source
point,

    r(y0, H) = [G_slab - G_inf - W_lower - W_upper](x0, x0) = diag(r_par, r_perp, r_par),

the self-mobility residual (velocity per unit force), diagonal by symmetry (xx = zz
parallel, yy normal).  Adding r to the superposed (RPB) self-mobility (6 pi r in units of
1/(6 pi mu a)) corrects it at first order in a/H: for a sphere the Faxén (1923) series
as quoted by Happel & Brenner (1965, §7-4, eq 7-4.28) give

    midplane  (l = H/2):  F/(6 pi mu a U) = 1/[1 - 1.004 (a/l) + ...],
    quarter   (l = H/4):  F/(6 pi mu a U) = 1/[1 - 0.6526 (a/l) + ...],

against 2 (9/16) = 1.125 and (9/16)(1 + 1/3) = 0.75 from superposition; the residual
derived here gives 1.004121 and 0.652625 (``tests/test_slab.py``).

Derivation (done with sympy, :func:`derive_symbolic`; the result is coded below in numpy)
-----------------------------------------------------------------------------------------
Partial Fourier transform in the wall-parallel plane, f^(k, y) = ∫ f(x, y, z)
exp(-i k.x_h) d²x_h, x_h = (x, z), k = |k|; components in the frame (L, y, T) with L the
in-plane direction of k and T the in-plane direction normal to it.  With d = y - y0 and
∫ e^{-ik.x_h}/r d²x_h = 2 pi e^{-k|d|}/k,  ∫ e^{-ik.x_h} r d²x_h = -2 pi (1 + k|d|)
e^{-k|d|}/k³, the Oseen tensor G_inf = (2 I/r - ∇∇r)/(8 pi) transforms to

    G^_LL = (1 - k|d|) e^{-k|d|}/(4k),   G^_TT = e^{-k|d|}/(2k),
    G^_yy = (1 + k|d|) e^{-k|d|}/(4k),   G^_Ly = G^_yL = -(i/4) d e^{-k|d|}.

The transverse (T) part obeys (∂_y² - k²) u_T = -F_T δ(y - y0) without pressure; the (L, y)
part is the Stokes system -i k p + (∂_y² - k²) u_L = -F_L δ, -∂_y p + (∂_y² - k²) u_y =
-F_y δ, i k u_L + ∂_y u_y = 0.  The reflected field w = G_wall - G_inf is the homogeneous
solution

    u_T = A e^{ky} + B e^{-ky},
    u_y = (a + b y) e^{ky} + (c + d y) e^{-ky},   u_L = (i/k) ∂_y u_y,
    p = 2 b e^{ky} + 2 d e^{-ky},

with u = -G^_inf on each wall (u_y = u_L = u_T = 0 in total: no slip).  Both walls: all four
(two) constants, y = 0 and y = H; one wall: the decaying pair only (Blake 1971; this
reproduces the known self-terms -(9/16)/(6 pi h) parallel and -(9/8)/(6 pi h) normal exactly,
:func:`single_wall_self_quad`).  With q = kH, s = y0/H, t = 1 - s, E = e^{-2q},
α = e^{-2qs}, β = e^{-2qt}, the residual transforms r^ = w^_slab - w^_lower - w^_upper at
y = y0 are (sympy, simplified by hand; polynomials P below)

    q r^_LL H^-1 = -E [P6(q) + P5(q) α + P4(q) β + E (2 + P2(q) α + P1(q) β)] / (4 D),
    q r^_yy H^-1 = same with q -> -q inside the polynomials P (not in E, α, β, D),
    q r^_TT H^-1 = E (2 - α - β) / (2 (1 - E)),
    D = (1 - E)² - 4 q² E = 4 E (sinh² q - q²),

    P6 = 8q³st - 4q² + 4q - 2,           P5 = 8q⁴s² - 8q³s + 2q²(1+s)² - 2q(1+s) + 1,
    P4 = P5(s -> t),                     P2 = -(2q²s² - 2qs + 1),   P1 = P2(s -> t).

The angular integrals at x_h = 0 are elementary (<cos²φ> = 1/2), so

    r_par(y0, H)  = (1/H) ∫_0^∞ [q r^_LL + q r^_TT] / (4 pi) dq,
    r_perp(y0, H) = (1/H) ∫_0^∞  q r^_yy / (2 pi) dq,

each integrand O(e^{-2q}) at large q (the Blake parts were subtracted inside the integrand)
and finite at q = 0 (3/(16 pi) and 1/(8 pi)).  Numerics: for q ≥ Q0 = 1/2 the forms above
are used as written (all exponentials decay); for q < Q0 they lose digits (D ~ 4q⁴/3), so the
integrand, analytic for |q| < pi (the nearest poles are q = ±i pi, E = 1), is evaluated by
the trapezoidal Cauchy integral on the circle |z| = sqrt(pi Q0), and ∫_0^{Q0} likewise with
the kernel z log(z/(z - Q0)) (geometric convergence, 64 nodes, ~1e-16).

r is analytic in s for -1 < Re s < 2 and even about s = 1/2, so :func:`self_residual` uses
a Chebyshev interpolant in w = 2(2s - 1)² - 1 (degree ``_TABLE_DEGREE``) built at first use
(a few ms) from a fixed composite Gauss–Legendre rule in q; :func:`self_residual_quad` is the
direct adaptive quadrature (scipy ``quad``).  Measured table error against the direct
quadrature: ``TABLE_ERROR`` (relative, max over s ∈ [0, 1]).

Pair residual (:func:`pair_residual`).  For a field point at height y1 and a force at y2,
in-plane offset ρ e_ρ (x1 - x2), the same BVPs give r^(q; u = y1/H, s = y2/H) in closed form
(every term decays at least as e^{-q}; table ``_PAIR_TERMS``, :func:`pair_terms_symbolic`).
With g_c = q r^_c and g_Ly = i X_Ly, and ∫ dφ e^{iqρ cos φ}(1, cos φ, cos 2φ)/2π = (J0, iJ1,
-J2):

    R_ρρ = (1/2πH) ∫ [g_LL (J0 - J2)/2 + g_TT (J0 + J2)/2] dq,   R_φφ: J2 -> -J2,
    R_yy = (1/2πH) ∫ g_yy J0 dq,   R_ρy = -(1/2πH) ∫ X_Ly J1 dq,   R_yρ = -(1/2πH) ∫ X_yL J1 dq,

(J_n of qρ/H).  As q -> 0, g -> q G^_inf (superposition removes the free Stokeslet twice,
while the slab field itself decays), so the residual tends to +G_inf at ρ ≫ H plus the
slab's lubrication dipole (3/2π) y1(H-y1) y2(H-y2)/H³ (2 e_ρe_ρ - I)/ρ² minus the Blake
images' O(ρ^-3) far fields.  Numerically the Oseen tensor at vertical separation H is
subtracted in q-space (LL, TT, yy) and added back in closed form, the rest integrated by a
fixed composite Gauss–Legendre rule refined to resolve J_n (Cauchy reconstruction below Q0).
The same Hankel/frame code applied to Blake's image (:func:`blake_pair_fourier`) reproduces
the real-space Blake tensor of ``reference/blake.py`` to rounding.

References: Faxén, H. (1923), as quoted in Happel & Brenner (1965), Low Reynolds Number
Hydrodynamics, §7-4; Blake, J. R. (1971), Proc. Camb. Phil. Soc. 70, 303; Liron, N. &
Mochon, S. (1976), J. Eng. Math. 10, 287 (the slab Stokeslet, same transform method);
Swan, J. W. & Brady, J. F. (2007), Phys. Fluids 19, 113306 (RPB); (2010), Phys. Fluids 22,
103301 (two-wall superposition); Bhattacharya, S., Bławzdziewicz, J. & Wajnryb, E. (2005),
J. Fluid Mech. 541, 263 (superposition misses the pressure build-up between close walls).
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np
from numpy.polynomial import chebyshev as _cheb
from numpy.typing import ArrayLike

__all__ = [
    "self_residual",
    "self_residual_tensor",
    "residual_integrand",
    "pair_residual",
    "TABLE_ERROR",
]

#: Switch between the Cauchy-integral (q < Q0) and the closed-form (q >= Q0) integrand.
_Q0 = 0.5
#: Radius and node count of the Cauchy circle: the integrand is analytic for |q| < pi and the
#: small-q kernel for |q| > Q0, so radius sqrt(pi Q0) balances the two geometric rates
#: ((Q0/R)^N = (R/pi)^N = 0.40^N).
_CAUCHY_R = math.sqrt(math.pi * _Q0)
_CAUCHY_N = 64
#: Composite Gauss-Legendre rule on [Q0, Q_MAX] used to build the table; the integrand is
#: below 1e-28 of its q = 0 value beyond Q_MAX = 42.
_GL_BREAKS = (0.5, 1.0, 1.75, 2.75, 4.0, 5.5, 7.5, 10.0, 13.0, 17.0, 22.0, 28.0, 35.0, 42.0)
_GL_NODES = 24
#: Degree of the Chebyshev interpolant in w = 2 (2s - 1)^2 - 1.
_TABLE_DEGREE = 16
#: Measured maximum relative error of the table against :func:`self_residual_quad` over
#: 400 random and 101 uniform s in [0, 1] (both components): 6e-15; the Chebyshev
#: coefficients fall below 1e-16 of the leading one beyond degree 13.
TABLE_ERROR = 1e-14


# --------------------------------------------------------------------------- integrand
def _poly(q: np.ndarray, s: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, ...]:
    """Polynomials P6, P5, P4, P2, P1 of the module docstring."""
    q2 = q * q
    q3 = q2 * q
    q4 = q2 * q2
    p6 = 8.0 * q3 * s * t - 4.0 * q2 + 4.0 * q - 2.0
    p5 = 8.0 * q4 * s * s - 8.0 * q3 * s + 2.0 * q2 * (1.0 + s) ** 2 - 2.0 * q * (1.0 + s) + 1.0
    p4 = 8.0 * q4 * t * t - 8.0 * q3 * t + 2.0 * q2 * (1.0 + t) ** 2 - 2.0 * q * (1.0 + t) + 1.0
    p2 = -(2.0 * q2 * s * s - 2.0 * q * s + 1.0)
    p1 = -(2.0 * q2 * t * t - 2.0 * q * t + 1.0)
    return p6, p5, p4, p2, p1


def _closed_form(q: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(f_par, f_perp) from the closed forms; q real >= Q0 or complex on the Cauchy circle."""
    t = 1.0 - s
    E = np.exp(-2.0 * q)
    al = np.exp(-2.0 * q * s)
    be = np.exp(-2.0 * q * t)
    om = -np.expm1(-2.0 * q)  # 1 - E
    D = om * om - 4.0 * q * q * E
    p6, p5, p4, p2, p1 = _poly(q, s, t)
    g_ll = -E * (p6 + p5 * al + p4 * be + E * (2.0 + p2 * al + p1 * be)) / (4.0 * D)
    p6, p5, p4, p2, p1 = _poly(-q, s, t)
    g_yy = -E * (p6 + p5 * al + p4 * be + E * (2.0 + p2 * al + p1 * be)) / (4.0 * D)
    g_tt = E * (2.0 - al - be) / (2.0 * om)
    return (g_ll + g_tt) / (4.0 * math.pi), g_yy / (2.0 * math.pi)


@cache
def _circle() -> tuple[np.ndarray, np.ndarray]:
    theta = 2.0 * math.pi * (np.arange(_CAUCHY_N) + 0.5) / _CAUCHY_N
    z = _CAUCHY_R * np.exp(1j * theta)
    return z, z * np.log(z / (z - _Q0))


def _small_q(q: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Integrand for 0 <= q < Q0 by the Cauchy integral f(q) = <f(z) z/(z - q)>_circle."""
    z, _ = _circle()
    fp, fn = _closed_form(z, s[..., None])
    ker = z / (z - q[..., None])
    return (fp * ker).mean(axis=-1).real, (fn * ker).mean(axis=-1).real


def residual_integrand(q: ArrayLike, s: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Radial integrands of the self residual, H = 1: r_par(s) = ∫_0^∞ f_par(q, s) dq.

    Parameters
    ----------
    q : array_like
        Dimensionless wavenumber k H (>= 0).
    s : array_like
        Height of the point force over the gap, y0/H, in [0, 1]; broadcast with ``q``.

    Returns
    -------
    (f_par, f_perp) : arrays
        f_par = q (r^_LL + r^_TT)/(4 pi), f_perp = q r^_yy/(2 pi) (module docstring); exact
        forms for q >= 1/2, the Cauchy integral below.
    """
    qq, ss = np.broadcast_arrays(np.asarray(q, float), np.asarray(s, float))
    fp = np.empty(qq.shape)
    fn = np.empty(qq.shape)
    small = qq < _Q0
    if np.any(small):
        fp[small], fn[small] = _small_q(qq[small], ss[small])
    if np.any(~small):
        fp[~small], fn[~small] = _closed_form(qq[~small], ss[~small])
    return fp, fn


def _head_integral(s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """∫_0^{Q0} f dq = <f(z) z log(z/(z - Q0))>_circle."""
    z, ker = _circle()
    fp, fn = _closed_form(z, s[..., None])
    return (fp * ker).mean(axis=-1).real, (fn * ker).mean(axis=-1).real


@cache
def _gl_rule() -> tuple[np.ndarray, np.ndarray]:
    x, w = np.polynomial.legendre.leggauss(_GL_NODES)
    nodes, weights = [], []
    for lo, hi in zip(_GL_BREAKS[:-1], _GL_BREAKS[1:], strict=True):
        nodes.append(0.5 * (hi - lo) * x + 0.5 * (hi + lo))
        weights.append(0.5 * (hi - lo) * w)
    return np.concatenate(nodes), np.concatenate(weights)


def _residual_fixed(s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """r(s) for H = 1 with the fixed rules (vectorised over s)."""
    hp, hn = _head_integral(s)
    qn, wn = _gl_rule()
    fp, fn = _closed_form(qn[None, :], s[:, None])
    return hp + fp @ wn, hn + fn @ wn


def _s_of_w(w: np.ndarray) -> np.ndarray:
    return 0.5 * (1.0 - np.sqrt(np.clip(0.5 * (w + 1.0), 0.0, 1.0)))


@cache
def _table() -> tuple[np.ndarray, np.ndarray]:
    """Chebyshev coefficients (in w = 2(2s-1)^2 - 1) of r_par(s), r_perp(s) for H = 1."""
    k = np.arange(_TABLE_DEGREE + 1)
    w = np.cos(math.pi * (k + 0.5) / (_TABLE_DEGREE + 1))  # Chebyshev points, first kind
    rp, rn = _residual_fixed(_s_of_w(w))
    return _cheb.chebfit(w, rp, _TABLE_DEGREE), _cheb.chebfit(w, rn, _TABLE_DEGREE)


def _check_heights(y: ArrayLike, H: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    yy, HH = np.broadcast_arrays(np.asarray(y, float), np.asarray(H, float))
    if not np.all(np.isfinite(yy)) or not np.all(np.isfinite(HH)):
        raise ValueError("slab: y and H must be finite")
    if np.any(HH <= 0.0):
        raise ValueError(f"slab: the gap H must be positive, got {H!r}")
    if np.any(yy < 0.0) or np.any(yy > HH):
        raise ValueError("slab: heights must lie in the gap, 0 <= y <= H")
    return yy, HH


def self_residual(y: ArrayLike, H: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Self-mobility residual of the slab against two superposed Blake images (table).

    Parameters
    ----------
    y : array_like
        Height(s) of the point force, 0 <= y <= H (walls at y = 0 and y = H).
    H : array_like
        Gap width(s), broadcast with ``y``.

    Returns
    -------
    (r_par, r_perp) : arrays of the broadcast shape
        [G_slab - G_inf - W_lower - W_upper](x0, x0) for mu = 1: the xx = zz and yy
        components (velocity per unit force).  r = r(y/H, 1)/H.  Relative accuracy
        ``TABLE_ERROR`` against :func:`self_residual_quad`.
    """
    yy, HH = _check_heights(y, H)
    s = yy / HH
    w = 2.0 * (2.0 * s - 1.0) ** 2 - 1.0
    cp, cn = _table()
    return _cheb.chebval(w, cp) / HH, _cheb.chebval(w, cn) / HH


def self_residual_tensor(y: ArrayLike, H: ArrayLike) -> np.ndarray:
    """The residual as 3x3 tensors diag(par, perp, par), shape broadcast(y, H).shape + (3, 3)."""
    rp, rn = self_residual(y, H)
    out = np.zeros(rp.shape + (3, 3))
    out[..., 0, 0] = rp
    out[..., 1, 1] = rn
    out[..., 2, 2] = rp
    return out


# ============================================================================ pair residual
# Residual transforms for a field point at height u and a source at height s (both over H):
# q r^_c(q; u, s) = N_c / D_c with N_c = sum over terms of exp(q (a + b u + c s)) times an
# integer polynomial sum(coeff q^i u^j s^k), and D_c = -4 q^m [(1 - E)^2 - 4 q^2 E]
# (m = 1 for LL, Ly, yy; m = 0 for yL) or 2 q (1 - E) (TT); for Ly and yL the stored
# polynomial is X with r^ = i X.  Generated by pair_terms_symbolic() (the slow test checks
# that this table is what sympy gives); every exponent a + b u + c s is <= -1 on [0, 1]^2.
_PAIR_TERMS: dict[str, tuple[tuple[int, int, int, tuple[tuple[int, int, int, int], ...]], ...]] = {
    "LL": (
        (-6, 1, 1, ((0, 0, 0, -1), (1, 0, 0, 2), (1, 0, 1, -1), (1, 1, 0, -1), (2, 0, 0, -2),
            (2, 0, 1, 2), (2, 1, 0, 2), (2, 1, 1, -2))),
        (-4, -1, -1, ((0, 0, 0, -1), (1, 0, 1, 1), (1, 1, 0, 1), (2, 1, 1, -2))),
        (-4, -1, 1, ((0, 0, 0, 1), (1, 0, 1, 1), (1, 1, 0, -1))),
        (-4, 1, -1, ((0, 0, 0, 1), (1, 0, 1, -1), (1, 1, 0, 1))),
        (-4, 1, 1, ((0, 0, 0, 1), (1, 0, 0, -4), (1, 0, 1, 1), (1, 1, 0, 1), (2, 0, 0, 8),
            (2, 0, 1, -4), (2, 1, 0, -4), (2, 1, 1, 2), (3, 0, 0, -8), (3, 0, 1, 4),
            (3, 1, 0, 4), (4, 0, 0, 8), (4, 0, 1, -8), (4, 1, 0, -8), (4, 1, 1, 8))),
        (-2, -1, -1, ((0, 0, 0, 1), (1, 0, 0, -2), (1, 0, 1, -1), (1, 1, 0, -1), (2, 0, 0, 2),
            (2, 0, 1, 2), (2, 1, 0, 2), (2, 1, 1, 2), (3, 0, 1, -4), (3, 1, 0, -4), (4, 1, 1, 8))),
        (-2, -1, 1, ((0, 0, 0, -1), (1, 0, 0, 2), (1, 0, 1, -1), (1, 1, 0, 1), (2, 0, 0, -2),
            (2, 0, 1, 2), (2, 1, 0, -2), (3, 1, 0, 4), (3, 1, 1, -4))),
        (-2, 1, -1, ((0, 0, 0, -1), (1, 0, 0, 2), (1, 0, 1, 1), (1, 1, 0, -1), (2, 0, 0, -2),
            (2, 0, 1, -2), (2, 1, 0, 2), (3, 0, 1, 4), (3, 1, 1, -4))),
    ),
    "Ly": (
        (-6, 1, 1, ((1, 0, 1, -1), (1, 1, 0, 1), (2, 0, 0, -2), (2, 0, 1, 2), (2, 1, 0, 2),
            (2, 1, 1, -2))),
        (-4, -1, -1, ((1, 0, 1, -1), (1, 1, 0, 1), (2, 1, 1, 2))),
        (-4, -1, 1, ((1, 0, 1, 1), (1, 1, 0, -1))),
        (-4, 1, -1, ((1, 0, 1, 1), (1, 1, 0, -1))),
        (-4, 1, 1, ((1, 0, 1, 1), (1, 1, 0, -1), (2, 0, 0, 4), (2, 0, 1, -4), (2, 1, 0, -4),
            (2, 1, 1, 2), (3, 0, 1, 4), (3, 1, 0, -4), (4, 0, 0, 8), (4, 0, 1, -8),
            (4, 1, 0, -8), (4, 1, 1, 8))),
        (-2, -1, -1, ((1, 0, 1, 1), (1, 1, 0, -1), (2, 0, 0, 2), (2, 0, 1, -2), (2, 1, 0, -2),
            (2, 1, 1, -2), (3, 0, 1, 4), (3, 1, 0, -4), (4, 1, 1, -8))),
        (-2, -1, 1, ((1, 0, 1, -1), (1, 1, 0, 1), (2, 0, 0, -2), (2, 0, 1, 2), (2, 1, 0, 2),
            (3, 1, 0, 4), (3, 1, 1, -4))),
        (-2, 1, -1, ((1, 0, 1, -1), (1, 1, 0, 1), (2, 0, 0, -2), (2, 0, 1, 2), (2, 1, 0, 2),
            (3, 0, 1, -4), (3, 1, 1, 4))),
    ),
    "yL": (
        (-6, 1, 1, ((0, 0, 1, -1), (0, 1, 0, 1), (1, 0, 0, 2), (1, 0, 1, -2), (1, 1, 0, -2),
            (1, 1, 1, 2))),
        (-4, -1, -1, ((0, 0, 1, -1), (0, 1, 0, 1), (1, 1, 1, -2))),
        (-4, -1, 1, ((0, 0, 1, 1), (0, 1, 0, -1))),
        (-4, 1, -1, ((0, 0, 1, 1), (0, 1, 0, -1))),
        (-4, 1, 1, ((0, 0, 1, 1), (0, 1, 0, -1), (1, 0, 0, -4), (1, 0, 1, 4), (1, 1, 0, 4),
            (1, 1, 1, -2), (2, 0, 1, 4), (2, 1, 0, -4), (3, 0, 0, -8), (3, 0, 1, 8),
            (3, 1, 0, 8), (3, 1, 1, -8))),
        (-2, -1, -1, ((0, 0, 1, 1), (0, 1, 0, -1), (1, 0, 0, -2), (1, 0, 1, 2), (1, 1, 0, 2),
            (1, 1, 1, 2), (2, 0, 1, 4), (2, 1, 0, -4), (3, 1, 1, 8))),
        (-2, -1, 1, ((0, 0, 1, -1), (0, 1, 0, 1), (1, 0, 0, 2), (1, 0, 1, -2), (1, 1, 0, -2),
            (2, 1, 0, 4), (2, 1, 1, -4))),
        (-2, 1, -1, ((0, 0, 1, -1), (0, 1, 0, 1), (1, 0, 0, 2), (1, 0, 1, -2), (1, 1, 0, -2),
            (2, 0, 1, -4), (2, 1, 1, 4))),
    ),
    "yy": (
        (-6, 1, 1, ((0, 0, 0, -1), (1, 0, 0, -2), (1, 0, 1, 1), (1, 1, 0, 1), (2, 0, 0, -2),
            (2, 0, 1, 2), (2, 1, 0, 2), (2, 1, 1, -2))),
        (-4, -1, -1, ((0, 0, 0, -1), (1, 0, 1, -1), (1, 1, 0, -1), (2, 1, 1, -2))),
        (-4, -1, 1, ((0, 0, 0, 1), (1, 0, 1, -1), (1, 1, 0, 1))),
        (-4, 1, -1, ((0, 0, 0, 1), (1, 0, 1, 1), (1, 1, 0, -1))),
        (-4, 1, 1, ((0, 0, 0, 1), (1, 0, 0, 4), (1, 0, 1, -1), (1, 1, 0, -1), (2, 0, 0, 8),
            (2, 0, 1, -4), (2, 1, 0, -4), (2, 1, 1, 2), (3, 0, 0, 8), (3, 0, 1, -4),
            (3, 1, 0, -4), (4, 0, 0, 8), (4, 0, 1, -8), (4, 1, 0, -8), (4, 1, 1, 8))),
        (-2, -1, -1, ((0, 0, 0, 1), (1, 0, 0, 2), (1, 0, 1, 1), (1, 1, 0, 1), (2, 0, 0, 2),
            (2, 0, 1, 2), (2, 1, 0, 2), (2, 1, 1, 2), (3, 0, 1, 4), (3, 1, 0, 4), (4, 1, 1, 8))),
        (-2, -1, 1, ((0, 0, 0, -1), (1, 0, 0, -2), (1, 0, 1, 1), (1, 1, 0, -1), (2, 0, 0, -2),
            (2, 0, 1, 2), (2, 1, 0, -2), (3, 1, 0, -4), (3, 1, 1, 4))),
        (-2, 1, -1, ((0, 0, 0, -1), (1, 0, 0, -2), (1, 0, 1, -1), (1, 1, 0, 1), (2, 0, 0, -2),
            (2, 0, 1, -2), (2, 1, 0, 2), (3, 0, 1, -4), (3, 1, 1, 4))),
    ),
    "TT": (
        (-4, 1, 1, ((0, 0, 0, -1),)),
        (-2, -1, -1, ((0, 0, 0, -1),)),
        (-2, -1, 1, ((0, 0, 0, 1),)),
        (-2, 1, -1, ((0, 0, 0, 1),)),
    ),
}
_PAIR_DEN_Q = {"LL": 1, "Ly": 1, "yL": 0, "yy": 1}
_PAIR_COMPONENTS = ("LL", "Ly", "yL", "yy", "TT")


@cache
def _pair_coefficients() -> tuple[tuple[tuple[int, int, int], ...], dict[str, np.ndarray]]:
    """The distinct exponents (a, b, c) and, per component, C[t, i, j, k] of q^i u^j s^k."""
    keys = sorted({(a, b, c) for comp in _PAIR_COMPONENTS for a, b, c, _ in _PAIR_TERMS[comp]})
    coef = {}
    for comp in _PAIR_COMPONENTS:
        C = np.zeros((len(keys), 5, 2, 2))
        for a, b, c, monos in _PAIR_TERMS[comp]:
            for i, j, k, v in monos:
                C[keys.index((a, b, c)), i, j, k] += v
        coef[comp] = C
    return tuple(keys), coef


def _pair_closed(q: np.ndarray, u: np.ndarray, s: np.ndarray) -> dict[str, np.ndarray]:
    """q r^_c(q; u, s) for c in LL, TT, yy and q X_c for c in Ly, yL (r^ = i X); H = 1.

    Exact closed forms (stable for real q >= Q0 and on the Cauchy circle); broadcasting.
    """
    keys, coef = _pair_coefficients()
    E = np.exp(-2.0 * q)
    om = -np.expm1(-2.0 * q)
    dm = om * om - 4.0 * q * q * E
    ex = [np.exp(q * (a + b * u + c * s)) for a, b, c in keys]
    us = u * s
    out = {}
    for comp in _PAIR_COMPONENTS:
        C = coef[comp]
        num = 0.0
        for t, e in enumerate(ex):
            if not C[t].any():
                continue
            poly = 0.0
            for i in range(4, -1, -1):  # Horner in q
                ci = C[t, i, 0, 0] + C[t, i, 1, 0] * u + C[t, i, 0, 1] * s + C[t, i, 1, 1] * us
                poly = poly * q + ci
            num = num + e * poly
        if comp == "TT":
            den = 2.0 * q * om
        else:
            den = -4.0 * dm * (q if _PAIR_DEN_Q[comp] else 1.0)
        out[comp] = q * num / den
    return out


def _blake_pair(k: np.ndarray, u: np.ndarray, s: np.ndarray) -> dict[str, np.ndarray]:
    """k w^_c of Blake's image for the wall y = 0 (field height u, source height s > 0).

    k W^_LL = -(2k²su - k(s+u) + 1) e/4,  k W^_yy = -(2k²su + k(s+u) + 1) e/4,
    k W^_TT = -e/2,  W^_Ly = i X: k X_Ly = k(2ksu - s + u) e/4,  k X_yL = -k(2ksu + s - u) e/4,
    e = exp(-k(u + s)) (sympy, ``pair_terms_symbolic``; physical units, any length scale).
    """
    e = np.exp(-k * (u + s))
    return {
        "LL": -(2.0 * k * k * s * u - k * (s + u) + 1.0) * e / 4.0,
        "yy": -(2.0 * k * k * s * u + k * (s + u) + 1.0) * e / 4.0,
        "TT": -0.5 * e,
        "Ly": k * (2.0 * k * s * u - s + u) * e / 4.0,
        "yL": -k * (2.0 * k * s * u + s - u) * e / 4.0,
    }


def _oseen_unit_gap(q: np.ndarray) -> dict[str, np.ndarray]:
    """q G^_inf(q, |d| = 1) for LL, TT, yy (subtracted so the remainder is finite at q = 0)."""
    e = np.exp(-q)
    return {"LL": (1.0 - q) * e / 4.0, "TT": 0.5 * e, "yy": (1.0 + q) * e / 4.0}


def _oseen_unit_gap_real(rho: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(ρρ, φφ, yy) of the Oseen tensor at separation (ρ, 1): the inverse of _oseen_unit_gap."""
    R2 = rho * rho + 1.0
    R = np.sqrt(R2)
    c = 1.0 / (8.0 * math.pi)
    return c * (1.0 / R + rho * rho / (R * R2)), c / R, c * (1.0 / R + 1.0 / (R * R2))


def _residual_remainder(q: np.ndarray, u: np.ndarray, s: np.ndarray) -> dict[str, np.ndarray]:
    """Residual transforms minus the unit-gap Oseen part, shape (len(u), len(q)).

    q: 1-D nodes >= 0; u, s: 1-D pair heights over H.  Nodes q < Q0 are reconstructed from
    the values on the Cauchy circle (computed once per pair), the others use the closed form.
    """
    q = np.asarray(q, float)
    u = np.asarray(u, float)[:, None]
    s = np.asarray(s, float)[:, None]
    small = q < _Q0
    out = {c: np.empty((u.shape[0], q.size)) for c in _PAIR_COMPONENTS}
    if np.any(~small):
        g = _pair_closed(q[~small][None, :], u, s)
        for c in _PAIR_COMPONENTS:
            out[c][:, ~small] = g[c].real
    if np.any(small):
        z, _ = _circle()
        g = _pair_closed(z[None, :], u, s)                       # (npairs, N)
        ker = z[None, :] / (z[None, :] - q[small][:, None]) / z.size  # (nsmall, N)
        for c in _PAIR_COMPONENTS:
            out[c][:, small] = (g[c] @ ker.T).real
    sub = _oseen_unit_gap(q)
    for c in ("LL", "TT", "yy"):
        out[c] = out[c] - sub[c][None, :]
    return out


#: Breakpoints (q = kH) of the composite Gauss-Legendre rule of the pair Hankel integrals; each
#: panel is further split to width <= pi/ρ so that J_n(qρ) is resolved; integrands are below
#: 1e-15 of their size beyond q = 50 (every residual term decays at least as e^{-q}).
_PAIR_BREAKS = (0.0, 0.25, 0.5, 1.0, 1.75, 2.75, 4.0, 5.5, 7.5, 10.0, 13.0, 17.0, 22.0, 28.0,
                35.0, 42.0, 50.0)
_PAIR_NODES = 16


def _pair_rule(rho_max: float) -> tuple[np.ndarray, np.ndarray]:
    x, w = np.polynomial.legendre.leggauss(_PAIR_NODES)
    width = math.pi / rho_max if rho_max > 0.0 else math.inf
    nodes, weights = [], []
    for lo, hi in zip(_PAIR_BREAKS[:-1], _PAIR_BREAKS[1:], strict=True):
        n = max(1, math.ceil((hi - lo) / width))
        edges = np.linspace(lo, hi, n + 1)
        for a, b in zip(edges[:-1], edges[1:], strict=True):
            nodes.append(0.5 * (b - a) * x + 0.5 * (b + a))
            weights.append(0.5 * (b - a) * w)
    return np.concatenate(nodes), np.concatenate(weights)


def _hankel_frame(g: dict[str, np.ndarray], qn: np.ndarray, wn: np.ndarray,
                  rho: np.ndarray) -> dict[str, np.ndarray]:
    """Real-space (ρρ, φφ, yy, ρy, yρ) from transforms g[c] (shape (..., nq)) at nodes qn.

    ρρ = (1/2π)∫ [g_LL (J0 - J2)/2 + g_TT (J0 + J2)/2] dq,  φφ: J2 -> -J2,
    yy = (1/2π)∫ g_yy J0 dq,  ρy = -(1/2π)∫ X_Ly J1 dq,  yρ = -(1/2π)∫ X_yL J1 dq,
    (∫ dφ e^{iqρ cos φ} (1, cos φ, cos 2φ)/2π = J0, i J1, -J2 and g_Ly = i X_Ly).
    """
    from scipy.special import j0 as bessel_j0
    from scipy.special import j1 as bessel_j1

    x = qn * rho[..., None]
    j0, j1 = bessel_j0(x), bessel_j1(x)
    tiny = x < 1e-3  # J2 = 2 J1/x - J0 loses digits; series x²/8 - x⁴/96 (error < 1e-21)
    j2 = 2.0 * j1 / np.where(tiny, 1.0, x) - j0
    j2 = np.where(tiny, x * x * (1.0 / 8.0 - x * x / 96.0), j2)
    c = 1.0 / (2.0 * math.pi)
    a = g["LL"] + g["TT"]
    d = g["LL"] - g["TT"]
    return {
        "rr": c * np.sum(0.5 * (a * j0 - d * j2) * wn, axis=-1),
        "pp": c * np.sum(0.5 * (a * j0 + d * j2) * wn, axis=-1),
        "yy": c * np.sum(g["yy"] * j0 * wn, axis=-1),
        "ry": -c * np.sum(g["Ly"] * j1 * wn, axis=-1),
        "yr": -c * np.sum(g["yL"] * j1 * wn, axis=-1),
    }


def _assemble(f: dict[str, np.ndarray], dx: np.ndarray, dz: np.ndarray) -> np.ndarray:
    """Frame (e_ρ, e_y, e_φ) components to the Cartesian 3x3 tensor (x, y, z)."""
    rho = np.hypot(dx, dz)
    safe = np.where(rho > 0.0, rho, 1.0)
    cx = np.where(rho > 0.0, dx / safe, 1.0)
    cz = np.where(rho > 0.0, dz / safe, 0.0)
    M = np.zeros(rho.shape + (3, 3))
    M[..., 0, 0] = f["rr"] * cx * cx + f["pp"] * cz * cz
    M[..., 2, 2] = f["rr"] * cz * cz + f["pp"] * cx * cx
    M[..., 0, 2] = M[..., 2, 0] = (f["rr"] - f["pp"]) * cx * cz
    M[..., 1, 1] = f["yy"]
    M[..., 0, 1] = f["ry"] * cx
    M[..., 2, 1] = f["ry"] * cz
    M[..., 1, 0] = f["yr"] * cx
    M[..., 1, 2] = f["yr"] * cz
    return M


def pair_residual(dx: ArrayLike, dz: ArrayLike, y1: ArrayLike, y2: ArrayLike,
                  H: ArrayLike) -> np.ndarray:
    """Pair residual [G_slab - G_inf - W_lower - W_upper](x1, x2), 3x3 in (x, y, z).

    u(x1) = M . F(x2) for a point force F at x2 (mu = 1), M the residual of the slab Green's
    function against two superposed Blake images.  Direct evaluation (fixed composite
    Gauss–Legendre rule in q = kH, refined to resolve J_n(qρ); no table yet), so the cost
    grows with ρ/H: ~(15 + 15 ρ/H) × 16 nodes per pair.

    Parameters
    ----------
    dx, dz : array_like
        In-plane offset x1 - x2, z1 - z2.
    y1, y2 : array_like
        Heights of the field point x1 and of the force x2, in [0, H].
    H : array_like
        Gap width.  All arguments broadcast together.

    Returns
    -------
    ndarray, shape broadcast + (3, 3)
        At dx = dz = 0, y1 = y2 it equals ``self_residual_tensor``.  Reciprocity:
        M(dx, dz, y1, y2) = M(-dx, -dz, y2, y1)^T.  For ρ ≫ H it tends to +G_inf(x1 - x2):
        superposition subtracts the free Stokeslet twice where the slab field decays.
    """
    dxa, dza, y1a, y2a, Ha = np.broadcast_arrays(*(np.asarray(v, float)
                                                   for v in (dx, dz, y1, y2, H)))
    _check_heights(y1a, Ha)
    _check_heights(y2a, Ha)
    if not (np.all(np.isfinite(dxa)) and np.all(np.isfinite(dza))):
        raise ValueError("pair_residual: dx and dz must be finite")
    rho = np.hypot(dxa, dza) / Ha
    u, s = y1a / Ha, y2a / Ha
    out = np.empty(rho.shape + (3, 3))
    flat = (rho.ravel(), u.ravel(), s.ravel())
    res = out.reshape(-1, 3, 3)
    # group by ρ so each batch gets a rule fitted to its largest ρ
    order = np.argsort(flat[0], kind="stable")
    start = 0
    n = order.size
    while start < n:
        r0 = flat[0][order[start]]
        stop = start + 1
        while stop < n and flat[0][order[stop]] <= 2.0 * r0 + 1.0 and stop - start < 256:
            stop += 1
        idx = order[start:stop]
        r_b, u_b, s_b = flat[0][idx], flat[1][idx], flat[2][idx]
        qn, wn = _pair_rule(float(r_b.max()))
        g = _residual_remainder(qn, u_b, s_b)
        f = _hankel_frame(g, qn, wn, r_b)
        grr, gpp, gyy = _oseen_unit_gap_real(r_b)
        f["rr"] = f["rr"] + grr
        f["pp"] = f["pp"] + gpp
        f["yy"] = f["yy"] + gyy
        ddx = dxa.ravel()[idx] / Ha.ravel()[idx]
        ddz = dza.ravel()[idx] / Ha.ravel()[idx]
        res[idx] = _assemble(f, ddx, ddz) / Ha.ravel()[idx][:, None, None]
        start = stop
    return out
