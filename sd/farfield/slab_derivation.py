r"""Derivations and independent checks of :mod:`sd.farfield.slab` (not on the solver's path).

* :func:`reflected_transform`, :func:`single_wall_self_quad`: the slab and single-wall
  boundary-value problems solved numerically in Fourier space, which the closed forms of
  :mod:`sd.farfield.slab` are checked against (``tests/test_slab.py``);
* :func:`derive_symbolic`, :func:`pair_terms_symbolic`: the closed forms re-derived with
  sympy (a test extra, ~10 s).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike
from scipy.integrate import quad

from sd.farfield.slab import (
    _PAIR_COMPONENTS,
    _PAIR_DEN_Q,
    _Q0,
    _assemble,
    _blake_pair,
    _check_heights,
    _hankel_frame,
    _pair_rule,
    residual_integrand,
)

__all__ = ["reflected_transform", "single_wall_self_quad", "derive_symbolic",
           "pair_terms_symbolic", "self_residual_quad", "blake_pair_fourier"]


# ----------------------------------------------------------------- numerical BVP (checks)
def _free_transform(k: float, d: float) -> dict[str, complex]:
    """Partial Fourier transform of the Oseen tensor at height offset d = y - y0 (mu = 1)."""
    ad = abs(d)
    e = math.exp(-k * ad)
    return {
        "LL": (1.0 - k * ad) * e / (4.0 * k),
        "TT": e / (2.0 * k),
        "yy": (1.0 + k * ad) * e / (4.0 * k),
        "Ly": -0.25j * d * e,
        "yL": -0.25j * d * e,
    }


def reflected_transform(k: float, y: float, y0: float, H: float | None = None,
                        walls: str = "both") -> dict[str, complex]:
    """Fourier transform w^(k; y, y0) of the reflected field, by solving the wall BVP numerically.

    The generic machinery behind the closed forms (module docstring): homogeneous Stokes
    solutions e^{±ky}, y e^{±ky} fitted so that G^_inf + w^ vanishes on the walls.

    Parameters
    ----------
    k : float
        Wavenumber magnitude (> 0); the frame is (L along k, y, T).
    y, y0 : float
        Field and source heights.
    H : float, optional
        Upper wall height (needed for ``walls`` "both" and "upper").
    walls : {"both", "lower", "upper"}
        No-slip planes: y = 0 and y = H, y = 0 only (Blake), or y = H only.

    Returns
    -------
    dict
        Keys "LL", "Ly", "yL", "yy", "TT": velocity component (first letter) per unit force
        component (second letter); "Ly", "yL" are imaginary.
    """
    if k <= 0.0:
        raise ValueError("reflected_transform: k must be positive")
    if walls not in ("both", "lower", "upper"):
        raise ValueError(f"reflected_transform: unknown walls {walls!r}")
    if walls != "lower" and (H is None or H <= 0.0):
        raise ValueError("reflected_transform: H is needed for this wall set")
    Hh = float(H) if H is not None else 0.0

    # basis for u_y (value, d/dy) and u_T at height z
    def basis(z: float) -> tuple[list[float], list[float], list[float]]:
        v, dv, vt = [], [], []
        if walls in ("both", "upper"):
            eu = math.exp(k * (z - Hh))
            v += [eu, k * (z - Hh) * eu]
            dv += [k * eu, k * eu + k * k * (z - Hh) * eu]
            vt += [eu]
        if walls in ("both", "lower"):
            el = math.exp(-k * z)
            v += [el, k * z * el]
            dv += [-k * el, k * el - k * k * z * el]
            vt += [el]
        return v, dv, vt

    planes = {"both": (0.0, Hh), "lower": (0.0,), "upper": (Hh,)}[walls]
    rows, rows_t = [], []
    rhs_l, rhs_y, rhs_t = [], [], []
    for yw in planes:
        v, dv, vt = basis(yw)
        g = _free_transform(k, yw - y0)
        rows.append(np.array(v, complex))                  # u_y
        rows.append(1j / k * np.array(dv, complex))        # u_L = (i/k) du_y/dy
        rhs_l += [-g["yL"], -g["LL"]]                      # force along L
        rhs_y += [-g["yy"], -g["Ly"]]                      # force along y
        rows_t.append(np.array(vt, complex))
        rhs_t.append(-g["TT"])
    A = np.array(rows)
    cl = np.linalg.solve(A, np.array(rhs_l, complex))
    cy = np.linalg.solve(A, np.array(rhs_y, complex))
    ct = np.linalg.solve(np.array(rows_t), np.array(rhs_t, complex))
    v, dv, vt = basis(y)
    v = np.array(v, complex)
    dvl = 1j / k * np.array(dv, complex)
    return {
        "LL": complex(dvl @ cl),
        "yL": complex(v @ cl),
        "Ly": complex(dvl @ cy),
        "yy": complex(v @ cy),
        "TT": complex(np.array(vt, complex) @ ct),
    }


def single_wall_self_quad(h: float) -> tuple[float, float]:
    """Blake self-terms (parallel, normal) at height h above one wall, from the numerical BVP.

    (1/4 pi) ∫ k (w^_LL + w^_TT) dk and (1/2 pi) ∫ k w^_yy dk with :func:`reflected_transform`
    (walls="lower"); the known values are -(9/16)/(6 pi h) and -(9/8)/(6 pi h).
    """
    if h <= 0.0:
        raise ValueError("single_wall_self_quad: h must be positive")

    def fpar(k: float) -> float:
        w = reflected_transform(k, h, h, walls="lower")
        return k * (w["LL"].real + w["TT"].real) / (4.0 * math.pi)

    def fperp(k: float) -> float:
        w = reflected_transform(k, h, h, walls="lower")
        return k * w["yy"].real / (2.0 * math.pi)

    opts = dict(epsabs=0.0, epsrel=1e-13, limit=200)
    par = quad(fpar, 0.0, 1.0 / h, **opts)[0] + quad(fpar, 1.0 / h, np.inf, **opts)[0]
    perp = quad(fperp, 0.0, 1.0 / h, **opts)[0] + quad(fperp, 1.0 / h, np.inf, **opts)[0]
    return par, perp


def derive_symbolic() -> dict[str, object]:
    """Re-derive the transforms with sympy (H = 1, q = kH, s = y0/H); takes ~10 s.

    Returns the sympy expressions of q r^_LL, q r^_yy, q r^_TT (residuals against the two
    Blake images) and of the single-wall q w^ (keys "LL", "yy", "TT", "blake_LL", ...), the
    source of the closed forms coded in this module.  Needs sympy (a test extra).
    """
    import sympy as sp

    q, s, y = sp.symbols("q s y", positive=True)

    def free(d: object, sgn: int) -> dict[str, object]:
        ad = sgn * d
        e = sp.exp(-q * ad)
        return {"LL": (1 - q * ad) * e / (4 * q), "TT": e / (2 * q),
                "yy": (1 + q * ad) * e / (4 * q), "yL": -sp.I * d * e / 4}

    lo, up = free(-s, -1), free(1 - s, 1)  # at y = 0 (d = -s < 0) and y = 1 (d = 1 - s > 0)
    a, b, c, d = sp.symbols("a b c d")

    def solve_ly(uy: object, walls: list[tuple[object, dict]], unknowns: list) -> tuple:
        ul = sp.I / q * sp.diff(uy, y)
        out = []
        for force in ("L", "y"):
            eqs = []
            for yw, g in walls:
                gy = g["yL"] if force == "L" else g["yy"]
                gl = g["LL"] if force == "L" else g["yL"]
                eqs += [sp.Eq(uy.subs(y, yw), -gy), sp.Eq(ul.subs(y, yw), -gl)]
            sol = sp.solve(eqs, unknowns, dict=True)[0]
            out.append(sp.simplify((ul if force == "L" else uy).subs(sol).subs(y, s)))
        return tuple(out)

    uy2 = (a + b * y) * sp.exp(q * y) + (c + d * y) * sp.exp(-q * y)
    w_ll, w_yy = solve_ly(uy2, [(0, lo), (1, up)], [a, b, c, d])
    A, B = sp.symbols("A B")
    ut = A * sp.exp(q * y) + B * sp.exp(-q * y)
    sol = sp.solve([sp.Eq(ut.subs(y, 0), -lo["TT"]), sp.Eq(ut.subs(y, 1), -up["TT"])], [A, B],
                   dict=True)[0]
    w_tt = sp.simplify(ut.subs(sol).subs(y, s))
    uy1 = (c + d * y) * sp.exp(-q * y)
    b_ll, b_yy = solve_ly(uy1, [(0, lo)], [c, d])
    b_tt = -lo["TT"] * sp.exp(-q * s)
    res = {}
    for name, w, bl in (("LL", w_ll, b_ll), ("yy", w_yy, b_yy), ("TT", w_tt, b_tt)):
        res[name] = q * (w - bl - bl.subs(s, 1 - s))
        res["blake_" + name] = sp.simplify(q * bl)
    return res


def pair_terms_symbolic() -> dict[str, tuple[tuple[int, int, int, tuple], ...]]:
    """Re-derive ``_PAIR_TERMS`` with sympy (~10 s; sympy is a test extra).

    Solves the slab and the two single-wall BVPs for field height u and source height s
    (H = 1), forms N = num(w_slab) - den(w_slab) (w_lower + w_upper), normalises by the
    leading exponential of the denominator and collects N as sum exp(q (a + b u + c s)) P(q,
    u, s); returns the same structure as the module table (Ly, yL as X with r^ = i X).
    """
    import sympy as sp

    q, s, u, y = sp.symbols("q s u y", positive=True)

    def free(d: object, sgn: int) -> dict[str, object]:
        ad = sgn * d
        e = sp.exp(-q * ad)
        return {"LL": (1 - q * ad) * e / (4 * q), "TT": e / (2 * q),
                "yy": (1 + q * ad) * e / (4 * q), "yL": -sp.I * d * e / 4}

    lo, up = free(-s, -1), free(1 - s, 1)
    a, b, c, d, A = sp.symbols("a b c d A")

    def solve_ly(uy: object, walls: list, unknowns: list) -> dict[str, object]:
        ul = sp.I / q * sp.diff(uy, y)
        out = {}
        for force in ("L", "y"):
            eqs = []
            for yw, g in walls:
                gy = g["yL"] if force == "L" else g["yy"]
                gl = g["LL"] if force == "L" else g["yL"]
                eqs += [sp.Eq(uy.subs(y, yw), -gy), sp.Eq(ul.subs(y, yw), -gl)]
            sol = sp.solve(eqs, unknowns, dict=True)[0]
            out["L" + force] = ul.subs(sol).subs(y, u)
            out["y" + force] = uy.subs(sol).subs(y, u)
        return out

    W = solve_ly((a + b * y) * sp.exp(q * y) + (c + d * y) * sp.exp(-q * y),
                 [(0, lo), (1, up)], [a, b, c, d])
    B = sp.Symbol("B")
    ut = A * sp.exp(q * y) + B * sp.exp(-q * y)
    sol = sp.solve([sp.Eq(ut.subs(y, 0), -lo["TT"]), sp.Eq(ut.subs(y, 1), -up["TT"])], [A, B],
                   dict=True)[0]
    W["TT"] = ut.subs(sol).subs(y, u)
    Bl = solve_ly((c + d * y) * sp.exp(-q * y), [(0, lo)], [c, d])
    Bl["TT"] = -lo["TT"] * sp.exp(-q * u)
    Bu = solve_ly((a + b * y) * sp.exp(q * y), [(1, up)], [a, b])
    Bu["TT"] = -up["TT"] * sp.exp(q * (u - 1))

    def terms(e: object) -> dict[tuple, object]:
        e = sp.expand(sp.powsimp(sp.expand(e), combine="exp"))
        out: dict[tuple, object] = {}
        for term in sp.Add.make_args(e):
            fs = sp.Mul.make_args(term)
            arg = sp.expand(sum((f.args[0] for f in fs if f.func == sp.exp), sp.Integer(0)) / q)
            coeff = sp.Mul(*[f for f in fs if f.func != sp.exp])
            key = (arg.subs({s: 0, u: 0}), arg.coeff(u), arg.coeff(s))
            out[key] = sp.expand(out.get(key, 0) + coeff)
        return {k: v for k, v in out.items() if v != 0}

    result = {}
    for comp in _PAIR_COMPONENTS:
        num, den = (sp.expand(x) for x in sp.fraction(sp.together(W[comp])))
        dt = terms(den)
        lead = max(dt, key=lambda k: k[0])
        rt = terms(num - den * (Bl[comp] + Bu[comp]))
        entries = []
        for (a0, b0, c0), v in sorted(rt.items()):
            key = (int(a0 - lead[0]), int(b0 - lead[1]), int(c0 - lead[2]))
            if comp in ("Ly", "yL"):
                v = sp.expand(v / sp.I)
            # the table's denominators are D_c: divide out the den's common factor (q or 1)
            v = sp.expand(v * _pair_den_scale(comp, dt, lead, q))
            monos = tuple((int(i), int(j), int(k), int(cf))
                          for (i, j, k), cf in sorted(sp.Poly(v, q, u, s).terms()))
            entries.append(key + (monos,))
        result[comp] = tuple(entries)
    return result


def _pair_den_scale(comp: str, dt: dict, lead: tuple, q: object) -> object:
    """Factor turning sympy's normalised denominator into the table's D_c (checked equal)."""
    import sympy as sp

    E = sp.exp(-2 * q)
    dn = sp.expand(sum(v * sp.exp(q * (k[0] - lead[0])) for k, v in dt.items()))
    if comp == "TT":
        target = 2 * q * (1 - E)
    else:
        target = -4 * q ** _PAIR_DEN_Q[comp] * ((1 - E) ** 2 - 4 * q**2 * E)
    ratio = sp.simplify(target / dn)
    if ratio.free_symbols:
        raise RuntimeError(f"pair_terms_symbolic: unexpected denominator for {comp}: {dn}")
    return ratio


def self_residual_quad(y: float, H: float, epsrel: float = 1e-13,
                       epsabs: float = 1e-15) -> tuple[float, float]:
    """Direct adaptive quadrature (scipy ``quad``) of the self residual at one height.

    Parameters
    ----------
    y, H : float
        Height and gap, 0 <= y <= H.
    epsrel, epsabs : float
        Tolerances passed to ``quad`` (for H = 1; the parallel integrand changes sign, so a
        purely relative tolerance can be unattainable on a sub-interval).

    Returns
    -------
    (r_par, r_perp) : floats, as :func:`self_residual`.
    """
    yy, HH = _check_heights(y, H)
    if yy.ndim:
        raise ValueError("self_residual_quad takes scalar y and H")
    s = float(yy / HH)
    out = []
    for comp in (0, 1):
        def f(q: float, comp: int = comp) -> float:
            return float(residual_integrand(q, s)[comp])

        head = quad(f, 0.0, _Q0, epsabs=epsabs, epsrel=epsrel, limit=200)[0]
        tail = quad(f, _Q0, np.inf, epsabs=epsabs, epsrel=epsrel, limit=200)[0]
        out.append((head + tail) / float(HH))
    return out[0], out[1]


def blake_pair_fourier(dx: ArrayLike, dz: ArrayLike, y1: ArrayLike, y2: ArrayLike) -> np.ndarray:
    """Blake's image W_lower(x1, x2) for the wall y = 0 via the same Fourier/Hankel route.

    A check of the transform, Hankel and frame conventions used by :func:`pair_residual`
    against the real-space image system (``reference/blake.py``).  Heights y1, y2 > 0.
    """
    dxa, dza, y1a, y2a = np.broadcast_arrays(*(np.asarray(v, float) for v in (dx, dz, y1, y2)))
    if np.any(y1a <= 0.0) or np.any(y2a <= 0.0):
        raise ValueError("blake_pair_fourier: heights must be positive")
    L = y1a + y2a  # the image distance sets the decay scale
    rho = np.hypot(dxa, dza) / L
    u, s = y1a / L, y2a / L
    res = np.empty(rho.shape + (3, 3)).reshape(-1, 3, 3)
    for i, (r_i, u_i, s_i) in enumerate(zip(rho.ravel(), u.ravel(), s.ravel(), strict=True)):
        qn, wn = _pair_rule(float(r_i))  # decays as e^{-q} q^2 in units of y1 + y2
        g = _blake_pair(qn, u_i, s_i)
        f = _hankel_frame(g, qn, wn, np.array(r_i))
        res[i] = _assemble(f, np.array(dxa.ravel()[i] / L.ravel()[i]),
                           np.array(dza.ravel()[i] / L.ravel()[i])) / L.ravel()[i]
    return res.reshape(rho.shape + (3, 3))
