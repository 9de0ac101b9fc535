r"""Exact two-sphere resistance scalar functions for two EQUAL rigid spheres.

Notation (Jeffrey & Onishi 1984, JFM 139:261, "JO"; Jeffrey 1992, Phys. Fluids A 4:16, "J92";
Kim & Karrila 1991, *Microhydrodynamics*, ch. 11, "KK").  Spheres of radius a = 1, centre
distance r, ``s = r/a`` (equal to JO's s = 2r/(a1 + a2)), surface gap ``xi = s - 2``.
The eleven functions X^A, Y^A, Y^B, X^C, Y^C, X^G, Y^G, Y^H, X^M, Y^M, Z^M are returned in
the Kim & Karrila normalisation A/(6 pi mu a), B/(4 pi mu a^2), C/(8 pi mu a^3),
G/(4 pi mu a^2), H/(8 pi mu a^3), M/((20/3) pi mu a^3); for lambda = a2/a1 = 1 this is
identical to JO's / J92's own normalisation.  Suffix 11 = self (same sphere), 12 = pair.

Far field (JO section 3-7, J92 sections 2-7, Ichiki et al. 2013 for the G, H, M series):
each function is a power series in t = 2/s,

    F(s) = sign * sum_{k of one parity} c_k t^k,     c_k = f_k(1) / 4^k,

where the f_k follow from the JO recurrences for the multipole coefficients P_npq, V_npq,
Q_npq (XA: JO 3.6-3.9; YA, YB: JO 4.6-4.11; YC, YH: JO 7.3-7.5; XG, XM: J92 with the XA
recurrence started at n = 2; YG: YA system, P_2; YM: YA recurrence started at n = 2;
ZM: J92 eqs 73-76).  X^C is computed instead from the exact rotlet image series
(Jeffery 1915; KK section 11.3): an axial rotlet of strength tau at distance d from the
centre of a stationary sphere of radius 1 has as exact image a rotlet of strength
-tau/d^3 at the inverse point 1/d, so with u_0 = 0, tau_0 = 1,

    u_{k+1} = 1/(s - u_k),   tau_{k+1} = -tau_k u_{k+1}^3,
    X^C_11 = sum_{k even} tau_k,   X^C_12 = sum_{k odd} tau_k,

which we expand in powers of t to obtain its c_k (and evaluate directly as a check).

Near contact (JO 3.17, 4.15, ...; J92; corrected by Townsend 2023, Phys. Fluids 35:127126,
arXiv:1802.08226) every function behaves as

    F = g1/xi + g2 log(1/xi) + F0 + g3 xi log(1/xi) + O(xi),

with the g's known in closed form (listed in ``_SINGULAR`` below for lambda = 1).  The series
coefficients therefore tend to c_k -> h1 + (2/k) h2 - 4/(k(k+2)) h3 (h = sign * g).  We
use the *singular-subtracted* ("uniform") form (the same device as JO's constants A11 etc.)

    sum c_k t^k = h1 P1(t) + h2 P2(t) - h3 P3(t) + sum_k [c_k - h1 - 2h2/k + 4h3/(k(k+2))] t^k

where P1, P2, P3 are the closed-form sums of t^k, (2/k) t^k, 4/(k(k+2)) t^k over the parity:
even: t^2/(1-t^2), -log(1-t^2), 1 + (1-t^2)/t^2 log(1-t^2);
odd:  t/(1-t^2), log((1+t)/(1-t)), 2/t - (1-t^2)/t^2 log((1+t)/(1-t)).
This is an exact rearrangement of the far-field series, valid for every s >= 2 and equal,
at s -> 2, to the JO near-contact form (g's plus the O(1) constant F0); its remainder
coefficients decay like k^-3, so K = ``N_TERMS`` terms leave a truncation error
<~ 1e-6 even at contact.  For s >= ``S_SWITCH`` the plain series (which there converges
like t^K < 1e-19) is used instead; the two agree to rounding at the switch (the "join
error", see :func:`join_error`).

All evaluators are numba ``njit`` scalar kernels: :func:`resistance_scalars` (s) -> (22,)
array in the order ``NAMES``; coefficient arrays are computed once (lazily) by the
recurrences and passed to the kernels, so lubrication pair loops can call
:func:`eval_scalars` inside ``prange``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numba
import numpy as np

from sd.cache import cache_file as cache_file_path
from sd.cache import load_arrays, save_arrays, source_key

__all__ = [
    "NAMES",
    "N_TERMS",
    "S_SWITCH",
    "coefficients",
    "resistance_scalars",
    "resistance_scalars_array",
    "eval_scalars",
    "contact_constants",
    "far_series",
    "join_error",
]

#: Order of the 22 functions (KK normalisation), as in the shared reference tables.
NAMES = (
    "XA11", "XA12", "YA11", "YA12", "YB11", "YB12", "XC11", "XC12", "YC11", "YC12",
    "XG11", "XG12", "YG11", "YG12", "YH11", "YH12", "XM11", "XM12", "YM11", "YM12",
    "ZM11", "ZM12",
)  # fmt: skip

#: Number of series terms (highest power of t kept is N_TERMS).
N_TERMS = 200
#: Above this s the plain far-field series is used (t^N_TERMS = 0.8^200 ~ 4e-20).
S_SWITCH = 2.5

# Parity (0 even, 1 odd) of the series of each function, and the sign in F = sign * series.
# JO/J92 (lambda = 1): XA11 = sum_even, XA12 = -(2/(1+l)) sum_odd, YB11 = sum_odd,
# YB12 = -(4/(1+l)^2) sum_even, YC12 = (8/(1+l)^3) sum_odd, XG11 = sum_odd,
# XG12 = -(4/(1+l)^2) sum_even, YH12, XM12, YM12 = (8/(1+l)^3) sum_odd, ZM12 = -(8/(1+l)^3)...
_PARITY = np.array([0, 1, 0, 1, 1, 0, 0, 1, 0, 1, 1, 0, 1, 0, 0, 1, 0, 1, 0, 1, 0, 1])
_SIGN = np.array(
    [1, -1, 1, -1, 1, -1, 1, 1, 1, 1, 1, -1, 1, -1, 1, 1, 1, 1, 1, 1, 1, -1], dtype=float
)

# Near-contact coefficients (g1, g2, g3) of F = g1/xi + g2 log(1/xi) + F0 + g3 xi log(1/xi)
# at lambda = 1 (JO 1984 eqs 3.17-3.19, 4.15-4.16, 5.6, 7.10; J92 eqs 19b, 27b, 35b, 48b,
# 64b, 79b; Townsend 2023 eqs 10-46 with the corrected forms).  Pair functions carry the sign
# of the published near form (e.g. X12A = -(g1/xi + ...)).
_SINGULAR = np.array(
    [
        [1 / 4, 9 / 40, 3 / 112],  # XA11
        [-1 / 4, -9 / 40, -3 / 112],  # XA12
        [0.0, 1 / 6, 0.0],  # YA11   (g3 = 2/375 (16-45+58-45+16)/8 = 0)
        [0.0, -1 / 6, 0.0],  # YA12
        [0.0, -1 / 4, -1 / 8],  # YB11
        [0.0, 1 / 4, 1 / 8],  # YB12
        [0.0, 0.0, -1 / 8],  # XC11   (lambda^2/(4(1+lambda)))
        [0.0, 0.0, 1 / 8],  # XC12
        [0.0, 1 / 5, 47 / 250],  # YC11
        [0.0, 1 / 20, 31 / 500],  # YC12
        [3 / 8, 27 / 80, 117 / 560],  # XG11
        [-3 / 8, -27 / 80, -117 / 560],  # XG12
        [0.0, 1 / 8, 1 / 16],  # YG11
        [0.0, -1 / 8, -1 / 16],  # YG12
        [0.0, 1 / 40, 137 / 2000],  # YH11
        [0.0, 1 / 10, 113 / 2000],  # YH12
        [3 / 20, 27 / 200, 353 / 2800],  # XM11
        [3 / 20, 27 / 200, 493 / 2800],  # XM12
        [0.0, 3 / 25, 57 / 2500],  # YM11
        [0.0, 3 / 100, 333 / 2500],  # YM12
        [0.0, 0.0, -3 / 40],  # ZM11
        [0.0, 0.0, 3 / 40],  # ZM12
    ]
)


# ----------------------------------------------------------------------------------------
# Recurrences for the series coefficients (lambda = 1)
# ----------------------------------------------------------------------------------------


@numba.njit(cache=True)
def _binom_table(nmax: int) -> np.ndarray:
    """Pascal's triangle as floats, B[n, k] = C(n, k) for 0 <= k <= n <= nmax."""
    B = np.zeros((nmax + 1, nmax + 1))
    for n in range(nmax + 1):
        B[n, 0] = 1.0
        for k in range(1, n + 1):
            B[n, k] = B[n - 1, k - 1] + B[n - 1, k]
    return B


@numba.njit(cache=True)
def _get(a: np.ndarray, n: int, p: int, q: int) -> float:
    if n < 0 or p < 0 or q < 0 or n >= a.shape[0] or p >= a.shape[1] or q >= a.shape[2]:
        return 0.0
    return a[n, p, q]


@numba.njit(cache=True)
def _recurrence(kind: int, n0: int, start_q: bool, kmax: int):
    """Multipole coefficients P, V, Q (n, p, q) of the JO/J92 recurrences for lambda = 1.

    kind 0: axisymmetric (X^A) system, JO eqs 3.6-3.8 (Townsend 2023 eqs 5-8);
    kind 1: transverse (Y^A) system, JO eqs 4.6-4.11; kind 2: Z^M system, J92 eqs 73-76.
    ``n0`` is the starting multipole order (P_{n0 00} = V_{n0 00} = 1, or Q_{n0 00} = 1 when
    ``start_q``, the Y^C system of JO eq 7.3-7.5).
    """
    nn = kmax + 3
    P = np.zeros((nn, kmax + 1, kmax + 1))
    V = np.zeros((nn, kmax + 1, kmax + 1))
    Q = np.zeros((nn, kmax + 1, kmax + 1))
    if start_q:
        Q[n0, 0, 0] = 1.0
    else:
        P[n0, 0, 0] = 1.0
        V[n0, 0, 0] = 1.0
    B = _binom_table(2 * nn + 2)
    smin = 2 if kind == 2 else 1
    nmin = 2 if kind == 2 else 1
    for tot in range(1, kmax + 1):
        for q in range(0, tot + 1):
            p = tot - q
            for n in range(nmin, nn):
                # only n + p <= kmax + 1 can feed P_{1 or 2, p', q'} with p' + q' <= kmax
                if n + p > kmax + 2:
                    break
                ps = 0.0
                qs = 0.0
                vs = 0.0
                for s in range(smin, q + 1):
                    if kind == 0:
                        b = B[n + s, n]
                        ps += b * (
                            n
                            * (2 * n + 1)
                            * (2 * n * s - n - s + 2)
                            / (2.0 * (n + 1) * (2 * s - 1) * (n + s))
                            * _get(P, s, q - s, p - n + 1)
                            - n * (2 * n - 1) / (2.0 * (n + 1)) * _get(P, s, q - s, p - n - 1)
                            - n
                            * (4 * n * n - 1)
                            / (2.0 * (n + 1) * (2 * s + 1))
                            * _get(V, s, q - s - 2, p - n + 1)
                        )
                        vs += b * _get(P, s, q - s, p - n - 1)
                    elif kind == 1:
                        b = B[n + s, n + 1]
                        ps += b * (
                            (2 * n + 1)
                            / (2.0 * (n + 1))
                            * (3 * (n + s) - (n * s + 1) * (2 * n * s - s - n + 2))
                            / (s * (n + s) * (2 * s - 1.0))
                            * _get(P, s, q - s, p - n + 1)
                            + n * (2 * n - 1) / (2.0 * (n + 1)) * _get(P, s, q - s, p - n - 1)
                            + n
                            * (4 * n * n - 1)
                            / (2.0 * (n + 1) * (2 * s + 1))
                            * _get(V, s, q - s - 2, p - n + 1)
                            - 2
                            * (4 * n * n - 1)
                            / (3.0 * (n + 1))
                            * _get(Q, s, q - s - 1, p - n + 1)
                        )
                        qs += b * (
                            s / (n + 1.0) * _get(Q, s, q - s - 1, p - n)
                            - 3.0 / (2.0 * n * s * (n + 1)) * _get(P, s, q - s, p - n)
                        )
                        vs += b * _get(P, s, q - s, p - n - 1)
                    else:
                        b = B[n + s, n + 2]
                        ps += b * (
                            -2.0
                            * (2 * n + 1)
                            * (2 * n - 1)
                            / (n + 1)
                            * _get(Q, s, q - s - 1, p - n + 1)
                            + n
                            * (2 * n + 1)
                            * (2 * n - 1)
                            / (2.0 * (n + 1) * (2 * s + 1))
                            * _get(V, s, q - s - 2, p - n + 1)
                            + (2 * n + 1)
                            / (n + 1.0)
                            * (
                                n * s * (n + s - 2 * n * s - 2)
                                - 4 * (2 * n * s - 4 * s - 4 * n + 2)
                            )
                            / (2.0 * s * (n + s) * (2 * s - 1))
                            * _get(P, s, q - s, p - n + 1)
                            + n * (2 * n - 1) / (2.0 * (n + 1)) * _get(P, s, q - s, p - n - 1)
                        )
                        qs += b * (
                            s / (n + 1.0) * _get(Q, s, q - s - 1, p - n)
                            - 2.0 / (n * s * (n + 1)) * _get(P, s, q - s, p - n)
                        )
                        vs += b * _get(P, s, q - s, p - n - 1)
                P[n, p, q] = ps
                Q[n, p, q] = qs
                if kind == 0:
                    V[n, p, q] = ps - 2.0 * n / ((n + 1) * (2 * n + 3)) * vs
                else:
                    V[n, p, q] = ps + 2.0 * n / ((n + 1) * (2 * n + 3)) * vs
    return P, V, Q


def _series_from(arr: np.ndarray, n: int, kmax: int, factor: float) -> np.ndarray:
    """c_k = f_k / 4^k with f_k = factor 2^k sum_q arr[n, k-q, q]  (lambda = 1)."""
    c = np.zeros(kmax + 1)
    for k in range(kmax + 1):
        tot = 0.0
        for q in range(k + 1):
            tot += arr[n, k - q, q]
        c[k] = factor * tot / 2.0**k
    return c


def _xc_series(kmax: int) -> tuple[np.ndarray, np.ndarray]:
    """Power-series coefficients in x = 1/s of X^C_11 and X^C_12 from the rotlet images."""
    m = kmax + 1
    x = np.zeros(m)
    x[1] = 1.0

    def mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.convolve(a, b)[:m]

    def recip_one_minus(a: np.ndarray) -> np.ndarray:
        # 1/(1 - a) for a series a with a[0] = 0
        out = np.zeros(m)
        out[0] = 1.0
        term = out.copy()
        for _ in range(m):
            term = mul(term, a)
            if not np.any(term):
                break
            out += term
        return out

    u = np.zeros(m)
    tau = np.zeros(m)
    tau[0] = 1.0
    xc11 = tau.copy()
    xc12 = np.zeros(m)
    k = 0
    while np.any(tau):
        w = recip_one_minus(mul(x, u))  # 1/(1 - x u)
        u = mul(x, w)  # u_{k+1} = x/(1 - x u_k)
        tau = -mul(tau, mul(u, mul(u, u)))
        k += 1
        if k % 2 == 0:
            xc11 += tau
        else:
            xc12 += tau
    # convert from powers of x = 1/s to powers of t = 2/s
    scale = 0.5 ** np.arange(m)
    return xc11 * scale, xc12 * scale


_COEFF_CACHE: dict[int, np.ndarray] = {}


def coefficients(kmax: int = N_TERMS) -> np.ndarray:
    """Series coefficients c[f, k] (22, kmax + 1) in powers of t = 2/s, KK normalisation.

    ``F_f(s) = _SIGN[f] * sum_{k = parity(f) mod 2} c[f, k] t^k``; computed once per kmax
    and cached on disk (:mod:`sd.cache`, keyed by this module's source and kmax).
    """
    if kmax in _COEFF_CACHE:
        return _COEFF_CACHE[kmax]
    cache_file = _cache_path(kmax)
    z = load_arrays(cache_file, ("c",))
    if z is not None:
        c = z["c"]
        if c.shape == (22, kmax + 1) and c.dtype == np.float64 and np.all(np.isfinite(c)):
            _COEFF_CACHE[kmax] = c
            return c
    c = _compute_coefficients(kmax)
    _COEFF_CACHE[kmax] = c
    save_arrays(cache_file, c=c)
    return c


def _cache_path(kmax: int) -> Path | None:
    """On-disk cache of the coefficients (recomputing them takes ~20 s for kmax = 200).

    The file name holds :func:`sd.cache.source_key` of this module (the recurrences, the
    X^C expansion and ``_compute_coefficients`` all live here and import nothing from sd),
    kmax and the numpy major version, so an edit of the code gives a new file.
    """
    key = source_key(Path(__file__),
                     inputs={"kmax": int(kmax), "numpy": np.__version__.split(".")[0]})
    return cache_file_path(f"two_sphere_series_k{int(kmax)}", key)


def _compute_coefficients(kmax: int) -> np.ndarray:
    """Run the six recurrences and the X^C image expansion (see :func:`coefficients`)."""
    c = np.zeros((22, kmax + 1))
    Pxa, _, _ = _recurrence(0, 1, False, kmax)
    Pxm, _, _ = _recurrence(0, 2, False, kmax)
    Pya, _, Qya = _recurrence(1, 1, False, kmax)
    Pyc, _, Qyc = _recurrence(1, 1, True, kmax)
    Pym, _, _ = _recurrence(1, 2, False, kmax)
    Pzm, _, _ = _recurrence(2, 2, False, kmax)
    xa = _series_from(Pxa, 1, kmax, 1.0)
    ya = _series_from(Pya, 1, kmax, 1.0)
    yb = _series_from(Qya, 1, kmax, 2.0)
    yc = _series_from(Qyc, 1, kmax, 1.0)
    xg = _series_from(Pxa, 2, kmax, 0.75)
    yg = _series_from(Pya, 2, kmax, 0.75)
    yh = _series_from(Pyc, 2, kmax, -0.375)
    xm = _series_from(Pxm, 2, kmax, 1.0)
    ym = _series_from(Pym, 2, kmax, 1.0)
    zm = _series_from(Pzm, 2, kmax, 1.0)
    xc11, xc12 = _xc_series(kmax)
    for i, arr in enumerate((xa, ya, yb, None, yc, xg, yg, yh, xm, ym, zm)):
        if arr is None:
            c[6] = xc11
            c[7] = xc12  # already includes its sign; _SIGN[7] = +1
            continue
        c[2 * i] = arr
        c[2 * i + 1] = arr
    # keep only the parity of each function
    k = np.arange(kmax + 1)
    for f in range(22):
        c[f, (k % 2) != _PARITY[f]] = 0.0
    return c


def _remainder_coefficients(c: np.ndarray) -> np.ndarray:
    """r[f, k] = c_k - h1 - 2 h2/k + 4 h3/(k(k+2)) (zero for k = 0 and wrong parity)."""
    kmax = c.shape[1] - 1
    k = np.arange(kmax + 1, dtype=float)
    r = np.zeros_like(c)
    for f in range(22):
        h1, h2, h3 = _SIGN[f] * _SINGULAR[f]
        kk = k[1:]
        rr = c[f, 1:] - h1 - 2.0 * h2 / kk + 4.0 * h3 / (kk * (kk + 2.0))
        r[f, 1:] = rr
        r[f, (np.arange(kmax + 1) % 2) != _PARITY[f]] = 0.0
        r[f, 0] = 0.0
    return r


_TABLE_CACHE: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}


def kernel_tables(kmax: int = N_TERMS) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(c, r, h) arrays passed to the numba kernels: series, remainder, singular coefficients."""
    if kmax not in _TABLE_CACHE:
        c = coefficients(kmax)
        r = _remainder_coefficients(c)
        h = _SIGN[:, None] * _SINGULAR
        _TABLE_CACHE[kmax] = (np.ascontiguousarray(c), np.ascontiguousarray(r), h.copy())
    return _TABLE_CACHE[kmax]


# ----------------------------------------------------------------------------------------
# numba kernels
# ----------------------------------------------------------------------------------------


@numba.njit(cache=True)
def _poly_parity(coef: np.ndarray, t: float, parity: int) -> float:
    """sum_k coef[k] t^k over k of the given parity (Horner in t^2)."""
    kmax = coef.shape[0] - 1
    top = kmax if (kmax % 2) == parity else kmax - 1
    t2 = t * t
    acc = 0.0
    k = top
    while k >= 0:
        acc = acc * t2 + coef[k]
        k -= 2
    if parity == 1:
        acc *= t
    return acc


@numba.njit(cache=True)
def _eval_uniform(s: float, c: np.ndarray, r: np.ndarray, h: np.ndarray, out: np.ndarray) -> None:
    """Singular-subtracted form of the 22 functions, valid at every s > 2."""
    t = 2.0 / s
    xi = s - 2.0
    # 1 - t^2 = xi (s + 2)/s^2 without cancellation
    omt2 = xi * (s + 2.0) / (s * s)
    l_e = math.log(omt2)
    l_o = math.log((s + 2.0) / xi)
    e1 = t * t / omt2
    e2 = -l_e
    e3 = 1.0 + omt2 / (t * t) * l_e
    o1 = t / omt2
    o2 = l_o
    o3 = 2.0 / t - omt2 / (t * t) * l_o
    for f in range(22):
        acc = _poly_parity(r[f], t, _PARITY[f])
        if _PARITY[f] == 0:
            acc += c[f, 0] + h[f, 0] * e1 + h[f, 1] * e2 - h[f, 2] * e3
        else:
            acc += h[f, 0] * o1 + h[f, 1] * o2 - h[f, 2] * o3
        out[f] = _SIGN[f] * acc


@numba.njit(cache=True)
def eval_scalars(s: float, c: np.ndarray, r: np.ndarray, h: np.ndarray, out: np.ndarray) -> None:
    """Fill ``out`` (22,) with the 22 functions at ``s`` (> 2); tables from kernel_tables()."""
    t = 2.0 / s
    if s >= S_SWITCH:
        for f in range(22):
            out[f] = _SIGN[f] * _poly_parity(c[f], t, _PARITY[f])
        return
    _eval_uniform(s, c, r, h, out)


_SIGN_NB = _SIGN
_PARITY_NB = _PARITY


@numba.njit(cache=True)
def _eval_many(s_arr: np.ndarray, c: np.ndarray, r: np.ndarray, h: np.ndarray) -> np.ndarray:
    out = np.empty((s_arr.shape[0], 22))
    buf = np.empty(22)
    for i in range(s_arr.shape[0]):
        eval_scalars(s_arr[i], c, r, h, buf)
        out[i, :] = buf
    return out


def resistance_scalars(s: float) -> np.ndarray:
    """The 22 functions (order ``NAMES``, KK normalisation) at one separation s = r/a > 2."""
    return resistance_scalars_array(np.array([float(s)]))[0]


def resistance_scalars_array(s: np.ndarray) -> np.ndarray:
    """Vectorised :func:`resistance_scalars`: (n,) -> (n, 22)."""
    s = np.asarray(s, dtype=float).ravel()
    if np.any(s <= 2.0):
        raise ValueError("two-sphere resistance functions need s = r/a > 2 (no overlap/contact)")
    c, r, h = kernel_tables()
    return _eval_many(s, c, r, h)


def far_series(s: np.ndarray | float, kmax: int = N_TERMS) -> np.ndarray:
    """Plain truncated far-field series (no singular subtraction): (n, 22)."""
    s = np.atleast_1d(np.asarray(s, dtype=float))
    c = coefficients(kmax)
    t = 2.0 / s
    powers = t[:, None] ** np.arange(kmax + 1)[None, :]
    return (powers @ c.T) * _SIGN[None, :]


def contact_constants(kmax: int = N_TERMS) -> np.ndarray:
    """O(1) constants F0 of the near-contact forms (JO 3.17 etc.), from the series (22,)."""
    c, r, h = kernel_tables(kmax)
    out = np.empty(22)
    for f in range(22):
        rem = r[f].sum()
        if _PARITY[f] == 0:
            # at t -> 1: E1 -> 1/xi - 1/4, E2 -> log(1/xi), E3 -> 1 - xi log(1/xi)
            const = c[f, 0] - 0.25 * h[f, 0] - h[f, 2]
        else:
            # O1 -> 1/xi + 1/4, O2 -> log(1/xi) + 2 log 2, O3 -> 2 - xi log(1/xi)
            const = 0.25 * h[f, 0] + 2.0 * math.log(2.0) * h[f, 1] - 2.0 * h[f, 2]
        out[f] = _SIGN[f] * (const + rem)
    return out


def join_error(s_join: float = S_SWITCH) -> float:
    """Max relative difference between the singular-subtracted and plain forms at s_join."""
    c, r, h = kernel_tables()
    s = np.array([s_join])
    a = far_series(s)[0]
    # force the uniform branch
    b = np.empty(22)
    _eval_uniform(s_join, c, r, h, b)
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(a), 1e-3)))
