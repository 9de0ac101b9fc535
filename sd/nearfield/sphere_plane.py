r"""Exact resistance of a sphere near a plane no-slip wall (bispherical coordinates).

A sphere of radius a = 1 (mu = 1), centre at height h = 1 + delta above the wall z = 0 (gap
delta), the wall at rest.  Normalisation and signs are those of Goldman, Cox & Brenner (1967)
and Brenner (1961), as in the header of ``reference/data/sphere_wall_resistance_GCB1967.csv``
(x: direction of motion / flow, z: wall normal, rotation about y):

* translation parallel to the wall at U e_x, rotation Omega e_y about the centre:

      F_x = 6 pi mu a (U Ft + a Omega Fr),    T_y = 8 pi mu a^2 (U Tt + a Omega Tr),

  Ft -> -1, Tr -> -1, Tt, Fr -> 0 (> 0) as delta -> oo (O'Neill 1964; Dean & O'Neill 1963;
  GCB 1967 Part I, Chem. Eng. Sci. 22, 637).  Reciprocity: 6 Fr = 8 Tt.
* sphere held fixed in the shear flow u = S z e_x (GCB 1967 Part II, 22, 653; O'Neill 1968):

      F_x = 6 pi mu a h S Fs,    T_y = 4 pi mu a^3 S Ts,     Fs, Ts -> 1.

* translation normal to the wall, F = 6 pi mu a U Fn (Brenner 1961, Chem. Eng. Sci. 16, 242,
  his lambda, the sum of his eq 2.19), Fn -> 1 (magnitude, > 0);
* rotation about the wall normal, T = 8 pi mu a^3 Omega Cn (Jeffery 1915, Proc. Lond. Math.
  Soc. 14, 327), Cn -> 1 (magnitude, > 0):

      Cn = sinh^3(alpha) sum_{n>=1} sinh^{-3}(n alpha),     cosh(alpha) = h,

      Fn = 4/3 sinh(alpha) sum_{n>=1} n(n+1)/((2n-1)(2n+3)) [ (2 sinh(2n+1)alpha
           + (2n+1) sinh 2alpha) / (4 sinh^2 (n+1/2)alpha - (2n+1)^2 sinh^2 alpha) - 1 ].

Method for the azimuthal mode m = 1 (Ft, Tt, Fr, Tr, Fs, Ts), derived here from scratch.
Bispherical coordinates (xi, eta, phi), mu = cos(eta), c = sinh(alpha), s = cosh(xi) - mu:

    rho = c sin(eta) / s,   z = c sinh(xi) / s;   wall xi = 0, sphere xi = alpha.

Velocity (O'Neill's representation):  v = 1/2 x p + w with p, w harmonic (Stokes for any
such pair).  For the cos(phi) symmetry p = Q cos(phi), w_x + i w_y = U0 + U2 e^{2 i phi},
w_z = W cos(phi), and every harmonic function is a bispherical series

    F = s^{1/2} sum_n [a_n sinh((n+1/2)(alpha - xi)) + b_n sinh((n+1/2) xi)]
                      / sinh((n+1/2) alpha) * P_n^m(mu),     m = 1, 0, 2, 1 for Q, U0, U2, W.

div v is harmonic, so div v = 0 in the fluid iff it vanishes on the wall and on the sphere.
On each surface the four conditions (v_x + i v_y)_{m=0}, (v_x + i v_y)_{m=2}, v_z (times
s^{1/2}) and div v (times c s^{1/2}) are polynomials in mu times P_n^m; with the exact
three-term Legendre recurrences for mu P_n^m, sin(eta) P_n^m (m -> m +- 1) and dP_n^m/deta
their Legendre coefficients give a sparse banded system for (a_n, b_n), truncated at n <= N
and solved directly.  The boundary data on the sphere (rigid motion, or -S z e_x for the
shear disturbance) are expanded with s^{-1/2} = sqrt(2) sum_n e^{-(n+1/2) xi} P_n(mu).

Force and torque come from the singularities inside the sphere (Green's identities on the
sphere surface, moments about the centre x_c, w_c = w + 1/2 x_c p):

    F = -8 pi mu q,   q = monopole of w_c;     T = 4 pi mu eps : d,   d = dipole of w_c,

evaluated in closed form with  int s^{-k} P_n dmu  (k = 1/2 ... 7/2).  The shear problem uses
the same matrix as the translation and rotation ones (only the right-hand side changes), so
one factorisation serves all six functions.  N = 24 + 30 / sqrt(delta) converges to
< 1e-8 relative for delta >= 1e-4 (measured; see :func:`convergence`) and to ~1e-7 at 1e-6,
where round-off (the system's condition grows like 1/delta) sets the floor.

Near contact (delta -> 0; O'Neill & Stewartson 1967, GCB 1967, Cox & Brenner 1967):

    Ft ~ 8/15 ln(delta) + ft,   Tt ~ -1/10 ln(delta) + tt,   Fr ~ -2/15 ln(delta) + fr,
    Tr ~ 2/5 ln(delta) + tr,    Fs -> fs,  Ts -> ts,   Fn ~ 1/delta + 1/5 ln(1/delta) + fn,

with the constants ``CONTACT`` found from this solver (GCB's published ones, ``CONTACT_GCB``,
came from fits to a few bispherical values and differ by up to 0.011 in tr).

Fast evaluator: :func:`resistance` interpolates a table (cubic spline in u = ln(delta) of the
regular parts, i.e. the functions minus the singular terms above) built once from the exact
solver and cached on disk (``sd/__pycache__``, keyed by this module's source, see
:mod:`sd.cache`); for delta > 50 it returns the method-of-reflections far fields
(``far_field``), for delta < 1e-6 the contact forms.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import scipy
import scipy.sparse as sps
import scipy.sparse.linalg as spla
from scipy.interpolate import CubicSpline

from sd.cache import cache_file, load_arrays, save_arrays, source_key

__all__ = [
    "NAMES",
    "NAMES_ALL",
    "CONTACT",
    "CONTACT_GCB",
    "DELTA_MIN",
    "DELTA_MAX",
    "n_terms",
    "exact",
    "exact_m1",
    "brenner_normal",
    "jeffery_normal_rotation",
    "far_field",
    "contact_form",
    "contact_constants",
    "resistance",
    "table_interpolation_error",
    "convergence",
]

#: the seven functions returned by :func:`resistance` / :func:`exact`, in this order
NAMES = ("Ft", "Tt", "Fr", "Tr", "Fs", "Ts", "Fn")
#: with ``include_cn=True`` an eighth column, Cn (rotation about the wall normal)
NAMES_ALL = NAMES + ("Cn",)

#: coefficients of ln(delta) in the near-contact forms (Fn: also 1/delta, see module doc)
LOG_COEF = np.array([8 / 15, -1 / 10, -2 / 15, 2 / 5, 0.0, 0.0, -1 / 5, 0.0])

#: O(1) contact constants found with this solver: c0 of the fit reg = c0 + c1 delta ln delta
#: + c2 delta to the exact values on [1e-5, 1e-4] (see :func:`contact_constants`).
CONTACT = {
    "Ft": -0.954294,
    "Tt": -0.192953,
    "Fr": -0.257270,
    "Tr": -0.370893,
    "Fs": 1.700619,
    "Ts": 0.943987,
    "Fn": 0.971279,
    "Cn": 1.2020569,  # zeta(3)
}
#: the published constants (GCB 1967 I eqs 2.65, 3.13; II; Cox & Brenner 1967 for Fn)
CONTACT_GCB = {
    "Ft": -0.9588,
    "Tt": -0.1895,
    "Fr": -0.2526,
    "Tr": -0.3817,
    "Fs": 1.7005,
    "Ts": 0.9440,
    "Fn": 0.971280,
}

#: range of the spline table of exact values; above it the far fields, below it the fitted
#: contact form  reg = c0 + c1 delta ln(delta) + c2 delta  (fit to the nodes delta <= 1e-4).
#: Below ~1e-5 the bispherical system's round-off (condition ~ 1/delta) exceeds 1e-7.
DELTA_MIN = 1e-5
DELTA_MAX = 50.0
#: the gap below which the near-contact fit is used is DELTA_MIN; it is fitted on [1e-5, 1e-4]
_FIT_MAX = 1.01e-4


# ----------------------------------------------------------------------------------------
# Legendre recurrences (P_n^m without the Condon-Shortley phase), as sparse K x K matrices
# acting on coefficient vectors c_n of sum_n c_n P_n^m(mu).
# ----------------------------------------------------------------------------------------
def _proj(k: int, m: int) -> sps.dia_matrix:
    d = np.ones(k)
    d[:m] = 0.0
    return sps.diags(d)


def _mul_mu(k: int, m: int) -> sps.csr_matrix:
    """mu P_n^m = [(n - m + 1) P_{n+1}^m + (n + m) P_{n-1}^m] / (2n + 1)."""
    n = np.arange(k - 1, dtype=float)
    sub = (n - m + 1) / (2 * n + 1)
    sup = (n + 1 + m) / (2 * n + 3)
    return (_proj(k, m) @ sps.diags([sub, sup], [-1, 1]) @ _proj(k, m)).tocsr()


def _sin_up(k: int, m: int) -> sps.csr_matrix:
    """sin(eta) P_n^m = [P_{n+1}^{m+1} - P_{n-1}^{m+1}] / (2n + 1)  (family m -> m + 1)."""
    n = np.arange(k - 1, dtype=float)
    sub = 1.0 / (2 * n + 1)
    sup = -1.0 / (2 * n + 3)
    return (_proj(k, m + 1) @ sps.diags([sub, sup], [-1, 1]) @ _proj(k, m)).tocsr()


def _sin_down(k: int, m: int) -> sps.csr_matrix:
    """sin(eta) P_n^m = [(n+m)(n+m-1) P_{n-1}^{m-1} - (n-m+1)(n-m+2) P_{n+1}^{m-1}]/(2n+1)."""
    n = np.arange(k - 1, dtype=float)
    sub = -(n - m + 1) * (n - m + 2) / (2 * n + 1)
    n1 = n + 1
    sup = (n1 + m) * (n1 + m - 1) / (2 * n1 + 1)
    return (_proj(k, m - 1) @ sps.diags([sub, sup], [-1, 1]) @ _proj(k, m)).tocsr()


_FAMILIES = (("Q", 1), ("U0", 0), ("U2", 2), ("W", 1))
_ROW_FAMILIES = (0, 2, 1, 1)  # (v_x + i v_y)_0, (v_x + i v_y)_2, v_z, div v


def _assemble(alpha: float, n_max: int) -> tuple[sps.csc_matrix, dict, np.ndarray, int]:
    """Sparse system for the m = 1 problems; returns (A, maps at the sphere, nu, K)."""
    k = n_max + 7  # padding so that products of recurrences are exact for rows <= n_max
    n = np.arange(k, dtype=float)
    nu = n + 0.5
    c = math.sinh(alpha)
    P = {m: _proj(k, m) for m in (0, 1, 2)}
    M = {m: _mul_mu(k, m) for m in (0, 1, 2)}
    su0, su1 = _sin_up(k, 0), _sin_up(k, 1)
    sd1, sd2 = _sin_down(k, 1), _sin_down(k, 2)
    # sin(eta) dP_n^1/deta = 1/2 n(n+1) sin P_n^0 - 1/2 sin P_n^2   (family 1 -> family 1)
    sn_dp1 = 0.5 * su0 @ sps.diags(n * (n + 1)) @ P[1] - 0.5 * sd2 @ P[2]
    raise0 = P[1]  # dP_n/deta = -P_n^1: family-0 coefficient n -> family-1 coefficient n
    low2 = P[1] @ sps.diags((n + 2) * (n - 1)) @ P[2]  # (d/deta + 2 cot) P^2 = (n+2)(n-1) P^1

    x = np.minimum(nu * alpha, 700.0)
    coth = 1.0 / np.tanh(x)
    csch = np.where(nu * alpha < 700.0, 1.0 / np.sinh(x), 0.0)
    one, zero = sps.identity(k, format="csr"), sps.csr_matrix((k, k))
    # (a, b) -> (G, dG/dxi) on the wall and on the sphere
    maps = {
        0: (one, zero, sps.diags(-nu * coth), sps.diags(nu * csch)),
        1: (zero, one, sps.diags(-nu * csch), sps.diags(nu * coth)),
    }
    rows = []
    for surf in (0, 1):
        C = 1.0 if surf == 0 else math.cosh(alpha)
        t = 0.0 if surf == 0 else c
        s = {m: C * P[m] - M[m] for m in (0, 1, 2)}  # s = C - mu
        cm1 = {m: C * M[m] - P[m] for m in (0, 1, 2)}  # C mu - 1
        om = {m: P[m] - M[m] @ M[m] for m in (0, 1, 2)}  # 1 - mu^2 = sin^2
        omc = {m: P[m] - C * M[m] for m in (0, 1, 2)}  # 1 - C mu
        # c s^{1/2} d/drho, (d/drho + 2/rho), d/dz and s^{1/2} (x . grad) of s^{1/2} sum G P
        er_u0 = (-0.5 * t * t * su0 + 0.5 * cm1[1] @ su0 - cm1[1] @ s[1] @ raise0,
                 -t * s[1] @ su0)
        er_u2 = (-0.5 * t * t * sd2 + 0.5 * cm1[1] @ sd2 + cm1[1] @ s[1] @ low2
                 + 2 * C * s[1] @ sd2, -t * s[1] @ sd2)
        ez = (0.5 * t * omc[1] - t * (0.5 * om[1] + s[1] @ sn_dp1), omc[1] @ s[1])
        xg = (-0.5 * t * t * M[1] - C * (0.5 * om[1] + s[1] @ sn_dp1), -t * M[1] @ s[1])
        eqs = (
            {"Q": (0.25 * c * sd1, zero), "U0": (s[0], zero)},
            {"Q": (0.25 * c * su1, zero), "U2": (s[2], zero)},
            {"Q": (0.5 * c * t * P[1], zero), "W": (s[1], zero)},
            {"Q": (0.5 * c * (3 * s[1] + xg[0]), 0.5 * c * xg[1]), "U0": er_u0,
             "U2": er_u2, "W": ez},
        )
        ga, gb, da, db = maps[surf]
        for eq, rf in zip(eqs, _ROW_FAMILIES, strict=True):
            row = []
            for fam, m in _FAMILIES:
                op_g, op_d = eq.get(fam, (zero, zero))
                for g_, d_ in ((ga, da), (gb, db)):
                    blk = (op_g @ g_ + op_d @ d_).tocsr()
                    row.append(blk[rf : n_max + 1, m : n_max + 1])
            rows.append(row)
    a_mat = sps.bmat(rows, format="csc")
    return a_mat, maps[1], nu, k


def _rhs(alpha: float, n_max: int, k: int, nu: np.ndarray) -> np.ndarray:
    """Right-hand sides (3 columns: translation U = 1, rotation Omega = 1, shear S = 1)."""
    c, C = math.sinh(alpha), math.cosh(alpha)
    e = math.sqrt(2.0) * np.exp(-nu * alpha)  # s^{-1/2} on the sphere, family 0
    s0 = C * _proj(k, 0) - _mul_mu(k, 0)
    sphere_v0 = np.stack([s0 @ e, c * c * e - C * (s0 @ e), -c * c * e], axis=1)
    sphere_vz = np.zeros((k, 3))
    sphere_vz[:, 1] = -c * (_sin_up(k, 0) @ e)
    blocks = []
    for surf in (0, 1):
        for i, rf in enumerate(_ROW_FAMILIES):
            b = np.zeros((k, 3))
            if surf == 1 and i == 0:
                b = sphere_v0
            elif surf == 1 and i == 2:
                b = sphere_vz
            blocks.append(b[rf : n_max + 1])
    return np.concatenate(blocks, axis=0)


def n_terms(delta: float) -> int:
    """Default truncation N(delta) = 24 + 30 / sqrt(delta) (converged to ~1e-8, see doc)."""
    return int(24 + 30.0 / math.sqrt(delta))


def exact_m1(delta: float, n_max: int | None = None) -> np.ndarray:
    """(Ft, Tt, Fr, Tr, Fs, Ts) at one gap from the bispherical solution truncated at n_max."""
    if not delta > 0:
        raise ValueError(f"delta must be > 0, got {delta}")
    n_max = n_terms(delta) if n_max is None else int(n_max)
    if n_max < 4:
        raise ValueError(f"n_max must be >= 4, got {n_max}")
    alpha = math.acosh(1.0 + delta)
    a_mat, (ga, gb, da, db), nu, k = _assemble(alpha, n_max)
    # equilibrate columns (the unknowns' natural sizes differ by powers of n)
    lu = spla.splu(a_mat)
    rhs = _rhs(alpha, n_max, k, nu)
    sol = lu.solve(rhs)
    # unpack the coefficient vectors
    coef = {}
    pos = 0
    for fam, m in _FAMILIES:
        for ab in "ab":
            v = np.zeros((k, 3))
            cnt = n_max + 1 - m
            v[m : n_max + 1] = sol[pos : pos + cnt]
            pos += cnt
            coef[fam + ab] = v
    g = {f: ga @ coef[f + "a"] + gb @ coef[f + "b"] for f, _ in _FAMILIES}
    d = {f: da @ coef[f + "a"] + db @ coef[f + "b"] for f, _ in _FAMILIES}
    c = t = math.sinh(alpha)
    C = math.cosh(alpha)
    ee = (math.sqrt(2.0) * np.exp(-nu * alpha))[:, None]
    nuc = nu[:, None]
    # J_k(n) = int_{-1}^{1} s^{-k} P_n dmu;  I_k(n) = int sin(eta) s^{-k} P_n^1 dmu
    j1 = ee / nuc
    j3 = ee * 2 / t
    j5 = ee * 4 * (nuc * t + C) / (3 * t**3)
    j7 = ee * 8 * (nuc**2 + 3 * nuc * C / t + 2 + 3 / t**2) / (15 * t**3)
    i3 = 1.5 * t * t * j5 - C * j3 - 0.5 * j1
    i5 = 2.5 * t * t * j7 - 3 * C * j5 + 0.5 * j3
    fx = -4 * math.pi * c * np.sum(0.5 * c * g["U0"] * j3 + d["U0"] * j1, axis=0)
    gw = g["W"] + 0.5 * C * g["Q"]
    dw = d["W"] + 0.5 * C * d["Q"]
    a_term = -math.pi * np.sum(1.5 * c**3 * gw * i5 + c * c * dw * i3, axis=0)
    b_term = 2 * math.pi * np.sum(
        -1.5 * c * c * g["U0"] * (c * c * j5 - C * j3) - c * d["U0"] * (c * c * j3 - C * j1),
        axis=0,
    )
    ty = b_term - a_term
    h = 1.0 + delta
    return np.array([
        fx[0] / (6 * math.pi), ty[0] / (8 * math.pi),
        fx[1] / (6 * math.pi), ty[1] / (8 * math.pi),
        fx[2] / (6 * math.pi * h), ty[2] / (4 * math.pi),
    ])


def _sinh_diff(nu: np.ndarray, alpha: np.ndarray) -> np.ndarray:
    """sinh(nu alpha) - nu sinh(alpha), accurate for small alpha (Taylor series)."""
    x = nu * alpha
    with np.errstate(over="ignore", invalid="ignore"):
        direct = np.sinh(x) - nu * np.sinh(alpha)
    a2 = alpha * alpha
    ser = np.zeros_like(x)
    term_nu = nu.copy()
    term_a = alpha.copy()
    for j in range(1, 9):
        term_nu = term_nu * nu * nu
        term_a = term_a * a2 / ((2 * j) * (2 * j + 1))
        ser = ser + (term_nu - nu) * term_a
    return np.where(x < 0.5, ser, direct)


def brenner_normal(delta: np.ndarray | float, n_max: int | None = None) -> np.ndarray:
    """Brenner (1961) lambda = Fn, eq 2.19 summed to n_max terms (default ~ 40/alpha)."""
    d = np.atleast_1d(np.asarray(delta, dtype=float))
    alpha = np.arccosh(1.0 + d)
    nmax = int(40.0 / alpha.min()) + 10 if n_max is None else int(n_max)
    n = np.arange(1, nmax + 1, dtype=float)[None, :]
    a = alpha[:, None]
    nu = n + 0.5
    x = nu * a
    sa = np.sinh(a)
    num = 2 * (1 - np.exp(-2 * x)) + (2 * n + 1) * np.sinh(2 * a) + (2 * n + 1) ** 2 * sa * sa
    with np.errstate(over="ignore", invalid="ignore"):
        den = 4 * _sinh_diff(nu, np.broadcast_to(a, x.shape)) * (np.sinh(x) + nu * sa)
        br = np.where(x < 300, num / den, 0.0)
    s = np.sum(n * (n + 1) / ((2 * n - 1) * (2 * n + 3)) * br, axis=1)
    return 4.0 / 3.0 * np.sinh(alpha) * s


def jeffery_normal_rotation(delta: np.ndarray | float, n_max: int | None = None) -> np.ndarray:
    """Jeffery (1915) Cn = sinh^3(alpha) sum_{n>=1} sinh^{-3}(n alpha) (Euler-Maclaurin tail)."""
    d = np.atleast_1d(np.asarray(delta, dtype=float))
    alpha = np.arccosh(1.0 + d)
    out = np.empty_like(alpha)
    for i, a in enumerate(alpha):
        nmax = int(min(40.0 / a, 200000)) + 2 if n_max is None else int(n_max)
        n = np.arange(1, nmax + 1, dtype=float)
        with np.errstate(over="ignore"):
            r = np.where(n * a < 700, (math.sinh(a) / np.sinh(np.minimum(n * a, 700.0))) ** 3,
                         0.0)
        out[i] = np.sum(r)
    return out


def exact(
    delta: np.ndarray | float, n_terms: int | None = None, include_cn: bool = False
) -> np.ndarray:
    """Exact (slow) values, shape (len(delta), 7) in the order NAMES (8 with Cn).

    ``n_terms`` truncates the m = 1 bispherical system (default :func:`n_terms`); Fn and Cn
    are the closed-form series of Brenner and Jeffery summed to convergence.
    """
    d = np.atleast_1d(np.asarray(delta, dtype=float))
    if np.any(~(d > 0)):
        raise ValueError("delta must be > 0")
    out = np.empty((d.size, 8 if include_cn else 7))
    for i, di in enumerate(d):
        out[i, :6] = exact_m1(float(di), n_terms)
    out[:, 6] = brenner_normal(d)
    if include_cn:
        out[:, 7] = jeffery_normal_rotation(d)
    return out


# ----------------------------------------------------------------------------------------
# far field and contact forms
# ----------------------------------------------------------------------------------------
def far_field(delta: np.ndarray | float) -> np.ndarray:
    """Far fields used for delta > DELTA_MAX, shape (n, 8) in the order NAMES_ALL (r = 1/h).

    Ft: Faxen (1923), -1/(1 - 9/16 r + 1/8 r^3 - 45/256 r^4 - 1/16 r^5);
    Tt: (3/32) r^4 (1 - 3/8 r) (GCB 1967 I, reflections);  Fr = 4/3 Tt (reciprocity);
    Tr: -(1 + 5/16 r^3) (GCB 1967 I);
    Fn: 1/(1 - 9/8 r + 1/2 r^3 - 57/100 r^4 + 1/5 r^5 + 7/200 r^11 - 1/25 r^12)
        (method of reflections, Happel & Brenner 1965; its expansion is Brenner's
        1 + 9/8 r + (9/8 r)^2 + ...);
    Cn: 1 + 1/8 r^3 (first image of Jeffery's series);
    Fs: 1/(1 - 9/16 r + 7/16 r^3) and Ts: 1 - 3/16 r^3 -- the leading reflection terms, with
        the r^3 coefficients FITTED to this module's exact solution for delta in [50, 800]
        (7/16 and 3/16 to 4 digits), not taken from a publication.
    Measured errors vs :func:`exact` at delta = 50: < 3e-8 relative (Fs, Ts, Fn), < 1e-10
    (the others); see tests/test_sphere_plane.py.
    """
    d = np.atleast_1d(np.asarray(delta, dtype=float))
    r = 1.0 / (1.0 + d)
    out = np.empty((d.size, 8))
    out[:, 0] = -1.0 / (1 - 9 / 16 * r + r**3 / 8 - 45 / 256 * r**4 - r**5 / 16)
    out[:, 1] = 3 / 32 * r**4 * (1 - 3 / 8 * r)
    out[:, 2] = 4 / 3 * out[:, 1]
    out[:, 3] = -(1 + 5 / 16 * r**3)
    out[:, 4] = 1.0 / (1 - 9 / 16 * r + 7 / 16 * r**3)
    out[:, 5] = 1 - 3 / 16 * r**3
    out[:, 6] = 1.0 / (
        1 - 9 / 8 * r + r**3 / 2 - 57 / 100 * r**4 + r**5 / 5 + 7 / 200 * r**11 - r**12 / 25
    )
    out[:, 7] = 1 + r**3 / 8
    return out


def contact_form(delta: np.ndarray | float, constants: dict | None = None) -> np.ndarray:
    """Near-contact forms (singular terms + O(1) constant), shape (n, 8), NAMES_ALL order."""
    k = CONTACT if constants is None else constants
    d = np.atleast_1d(np.asarray(delta, dtype=float))
    lg = np.log(d)
    out = np.empty((d.size, 8))
    for j, name in enumerate(NAMES_ALL):
        out[:, j] = LOG_COEF[j] * lg + k.get(name, np.nan)
    out[:, 6] += 1.0 / d
    return out


def _regular(delta: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Subtract the singular terms: values - LOG_COEF ln(delta) (- 1/delta for Fn)."""
    reg = values - LOG_COEF[None, : values.shape[1]] * np.log(delta)[:, None]
    reg[:, 6] -= 1.0 / delta
    return reg


def _singular(delta: np.ndarray) -> np.ndarray:
    s = LOG_COEF[None, :] * np.log(delta)[:, None]
    s[:, 6] += 1.0 / delta
    return s


# ----------------------------------------------------------------------------------------
# table
# ----------------------------------------------------------------------------------------
def _table_nodes() -> np.ndarray:
    """Spline nodes in u = ln(delta): coarse near contact (regular parts ~ const + delta ln
    delta there), fine for delta ~ 1e-3 .. 50."""
    u0, u1, u2 = math.log(DELTA_MIN), -7.0, math.log(DELTA_MAX)
    coarse = np.linspace(u0, u1, 12)
    fine = np.linspace(u1, u2, 91)
    return np.concatenate([coarse[:-1], fine])


def _cache_path(u: np.ndarray) -> Path | None:
    """On-disk cache of the table on the nodes ``u`` (the cold build solves ~125 bispherical
    systems).

    The file name holds :func:`sd.cache.source_key` of this module (``_build_table``,
    ``exact`` and the bispherical solver all live here and import nothing from sd), the
    nodes and the numpy and scipy major versions, so an edit of the code gives a new file.
    """
    key = source_key(Path(__file__), inputs={
        "nodes": np.asarray(u, dtype=float),
        "numpy": np.__version__.split(".")[0],
        "scipy": scipy.__version__.split(".")[0],
    })
    return cache_file("sphere_plane_table", key)


_TABLE: dict[str, object] = {}


def _build_table() -> tuple[np.ndarray, np.ndarray]:
    u = _table_nodes()
    d = np.exp(u)
    vals = exact(d, include_cn=True)
    return u, _regular(d, vals)


def _contact_fit(u: np.ndarray, reg: np.ndarray) -> np.ndarray:
    """Least-squares (c0, c1, c2) of reg = c0 + c1 delta ln delta + c2 delta, delta <= 1e-4."""
    d = np.exp(u)
    m = d <= _FIT_MAX
    basis = np.stack([np.ones(m.sum()), d[m] * np.log(d[m]), d[m]], axis=1)
    return np.linalg.lstsq(basis, reg[m], rcond=None)[0]


def contact_constants() -> dict[str, float]:
    """The O(1) constants c0 of the fitted near-contact forms (cf. ``CONTACT``)."""
    _table()
    fit = _TABLE["fit"]
    return {name: float(fit[0, j]) for j, name in enumerate(NAMES_ALL)}  # type: ignore[index]


def _table() -> CubicSpline:
    if "spline" in _TABLE:
        return _TABLE["spline"]  # type: ignore[return-value]
    u = _table_nodes()
    path = _cache_path(u)
    z = load_arrays(path, ("u", "reg"))
    if z is not None and np.array_equal(z["u"], u) and z["reg"].shape == (u.size, 8) \
            and z["reg"].dtype == np.float64 and np.all(np.isfinite(z["reg"])):
        reg = z["reg"]
    else:
        u, reg = _build_table()
        save_arrays(path, u=u, reg=reg)
    spline = CubicSpline(u, reg, axis=0, bc_type="not-a-knot")
    _TABLE["spline"] = spline
    _TABLE["fit"] = _contact_fit(u, reg)
    return spline


def resistance(delta: np.ndarray | float, include_cn: bool = False) -> np.ndarray:
    """Fast evaluator, shape (len(delta), 7) in the order NAMES (8 = NAMES_ALL with Cn).

    DELTA_MIN <= delta <= DELTA_MAX: cubic spline (in ln delta) of the regular parts of the
    exact values; delta > DELTA_MAX: :func:`far_field`; delta < DELTA_MIN: the singular
    terms plus the fitted regular part c0 + c1 delta ln delta + c2 delta (fit on [1e-5,
    1e-4], whose residual there is < 1e-7).
    """
    d = np.atleast_1d(np.asarray(delta, dtype=float))
    if np.any(~(d > 0)):
        raise ValueError("delta must be > 0 (the gap between sphere and wall)")
    spline = _table()
    dc = np.clip(d, DELTA_MIN, DELTA_MAX)
    reg = spline(np.log(dc))
    near = d < DELTA_MIN
    if np.any(near):
        fit = _TABLE["fit"]
        dn = d[near][:, None]
        reg[near] = fit[0] + fit[1] * dn * np.log(dn) + fit[2] * dn  # type: ignore[index]
    out = reg + _singular(d)
    far = d > DELTA_MAX
    if np.any(far):
        out[far] = far_field(d[far])
    return out if include_cn else out[:, :7]


def table_interpolation_error(n_check: int = 60, seed: int = 0) -> float:
    """Max relative error |spline - exact| / max(|exact|, 1) over n_check randomly chosen
    midpoints between table nodes (the worst places for a spline)."""
    rng = np.random.default_rng(seed)
    u = _table_nodes()
    mids = 0.5 * (u[1:] + u[:-1])
    pick = np.sort(rng.choice(mids, size=min(n_check, mids.size), replace=False))
    d = np.exp(pick)
    ref = exact(d, include_cn=True)
    got = resistance(d, include_cn=True)
    return float(np.max(np.abs(got - ref) / np.maximum(np.abs(ref), 1.0)))


def convergence(delta: float, n_max: int | None = None) -> float:
    """Max relative change of (Ft..Ts) between n_max and 2 n_max terms (default N(delta))."""
    n1 = n_terms(delta) if n_max is None else int(n_max)
    a = exact_m1(delta, n1)
    b = exact_m1(delta, 2 * n1)
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300)))
