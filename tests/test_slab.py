"""Two-wall (slab) residual against superposed Blake images: sd.farfield.slab vs independent
checks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from reference import two_walls
from sd.farfield import slab, slab_derivation

SIX_PI = 6.0 * math.pi

#: r(s) for H = 1 from mpmath (60 digits, Gauss-Legendre on [0, 1, 5, 20, 60, 150]) applied to
#: the raw sympy expressions of ``slab_derivation.derive_symbolic`` (not to the hand-simplified
#: numpy forms); the slow test below recomputes them.
MPMATH_R = {
    0.5: (0.0128256512614764, 0.0847162443422829),
    0.25: (0.0206635515249122, 0.0763518745830789),
    0.1: (0.0286926695375563, 0.0661978259580466),
}


def blake_self(h: float) -> tuple[float, float]:
    """Known single-wall (Blake/Lorentz) self-terms at height h: -(9/16, 9/8)/(6 pi h)."""
    return -(9.0 / 16.0) / (SIX_PI * h), -(9.0 / 8.0) / (SIX_PI * h)


@pytest.mark.parametrize("h", [1.0, 2.7])
def test_single_wall_machinery_reproduces_blake(h: float) -> None:
    """Numerical BVP (one wall) + radial quadrature gives exactly -9/16 and -9/8 (x 1/(6 pi h)).

    Tolerance 1e-10: quad at epsrel 1e-13 and a 2x2 solve per k; anything wrong in the
    transforms, the BCs or the angular average changes these at O(1).
    """
    par, perp = slab_derivation.single_wall_self_quad(h)
    assert par * SIX_PI * h == pytest.approx(-9.0 / 16.0, abs=1e-10)
    assert perp * SIX_PI * h == pytest.approx(-9.0 / 8.0, abs=1e-10)


@pytest.mark.parametrize("H", [1.0, 3.7])
def test_closed_form_matches_numerical_bvp(H: float) -> None:
    """Hand-simplified closed-form integrand == numerical 4x4/2x2 BVP solves (slab - two Blakes).

    Checks the sympy-to-numpy transcription and the scaling w^(k; y, H) = H w^(kH; y/H, 1).
    The residual is a difference of O(1) terms, so the tolerance is 1e-12 of their size
    (rounding of the solves), not of the residual.
    """
    for q in (0.5, 0.8, 1.5, 3.0, 5.0):
        k = q / H
        for s in (0.02, 0.3, 0.5, 0.77):
            y0 = s * H
            both = slab_derivation.reflected_transform(k, y0, y0, H, "both")
            lo = slab_derivation.reflected_transform(k, y0, y0, H, "lower")
            up = slab_derivation.reflected_transform(k, y0, y0, H, "upper")
            res = {c: k * (both[c] - lo[c] - up[c]) for c in ("LL", "yy", "TT")}
            size = max(abs(k * both[c]) + abs(k * lo[c]) + abs(k * up[c])
                       for c in ("LL", "yy", "TT"))
            f_par = (res["LL"].real + res["TT"].real) / (4.0 * math.pi)
            f_perp = res["yy"].real / (2.0 * math.pi)
            fp, fn = slab.residual_integrand(q, s)
            assert abs(fp - f_par) < 1e-12 * size
            assert abs(fn - f_perp) < 1e-12 * size
            assert max(abs(both[c].imag) for c in ("LL", "yy", "TT")) < 1e-14 * size


def test_small_q_limit_and_cauchy_branch() -> None:
    """q -> 0: superposition over-subtracts one free Stokeslet, so f -> k G^_inf(k, 0).

    k G^_inf = (1/4, 1/2, 1/4) for (LL, TT, yy) gives f_par(0) = 3/(16 pi), f_perp(0) =
    1/(8 pi) for every s (1e-13: the Cauchy sum converges to ~1e-16).  Where the closed form
    is still accurate (q in [0.3, 0.5)) the Cauchy branch must agree with it to 1e-12.
    """
    s = np.array([0.0, 0.1, 0.37, 0.5, 0.9])
    fp, fn = slab.residual_integrand(np.zeros_like(s), s)
    np.testing.assert_allclose(fp, 3.0 / (16.0 * math.pi), rtol=0, atol=1e-13)
    np.testing.assert_allclose(fn, 1.0 / (8.0 * math.pi), rtol=0, atol=1e-13)
    q = np.array([0.3, 0.4, 0.49])
    for sv in s:
        cp, cn = slab._closed_form(q, np.full_like(q, sv))
        fp, fn = slab.residual_integrand(q, np.full_like(q, sv))
        np.testing.assert_allclose(fp, cp, rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(fn, cn, rtol=1e-12, atol=1e-15)


def test_regression_against_mpmath_values() -> None:
    """Table and direct quadrature == 60-digit mpmath values (1e-12 relative: double rounding)."""
    for s, (rp, rn) in MPMATH_R.items():
        tp, tn = slab.self_residual(s, 1.0)
        qp, qn = slab_derivation.self_residual_quad(s, 1.0)
        for val, ref in ((tp, rp), (qp, rp), (tn, rn), (qn, rn)):
            assert val == pytest.approx(ref, rel=1e-12)


@pytest.mark.parametrize(
    ("s", "l_over_H", "faxen"),
    [(0.5, 0.5, two_walls.FAXEN_MIDPLANE[0]), (0.25, 0.25, two_walls.FAXEN_QUARTER[0])],
)
def test_faxen_first_order_coefficients(s: float, l_over_H: float, faxen: float) -> None:
    """Superposition + residual reproduces Faxén's 1.004 (midplane) and 0.6526 (quarter plane).

    K = 1/(1 - c a/l): c = -6 pi l [W_lower + W_upper + r_par] at the sphere centre.  Tolerance
    5e-4: Faxén gives the coefficients to 4 significant figures (half a unit in his last
    digit of 1.004 is 5e-4).  Superposition alone (1.125, 0.75) fails this by > 0.09.
    """
    H = 13.0
    y = s * H
    l = l_over_H * H
    sup = blake_self(y)[0] + blake_self(H - y)[0]
    c_sup = -SIX_PI * l * sup
    assert c_sup == pytest.approx(two_walls.superposition_first_order(y, H - y), rel=1e-14)
    rp, _ = slab.self_residual(y, H)
    c = -SIX_PI * l * (sup + rp)
    assert abs(c - faxen) <= 5e-4
    assert abs(c_sup - faxen) > 0.09


def test_wall_limit_is_minus_the_far_image() -> None:
    """Source on the lower wall: slab and lower-Blake fields both vanish, so r = -W_upper(H).

    Exact limit r(0, H) = +(9/16, 9/8)/(6 pi H) (1e-12 relative: table and quad rounding).
    """
    H = 5.5
    bp, bn = blake_self(H)
    for fn in (slab.self_residual, slab_derivation.self_residual_quad):
        rp, rn = fn(0.0, H)
        assert rp == pytest.approx(-bp, rel=1e-12)
        assert rn == pytest.approx(-bn, rel=1e-12)
    rp, rn = slab.self_residual(H, H)
    assert rp == pytest.approx(-bp, rel=1e-12)
    assert rn == pytest.approx(-bn, rel=1e-12)


def test_symmetry_and_scaling() -> None:
    """r(y) = r(H - y) (direct quadrature, 1e-12) and r(λy, λH) = r(y, H)/λ (table, 1e-13)."""
    H = 7.0
    for y in (0.4, 1.9, 3.1):
        a = slab_derivation.self_residual_quad(y, H)
        b = slab_derivation.self_residual_quad(H - y, H)
        assert a[0] == pytest.approx(b[0], rel=1e-12)
        assert a[1] == pytest.approx(b[1], rel=1e-12)
    y = np.linspace(0.0, H, 9)
    for lam in (0.3, 2.5, 40.0):
        rp, rn = slab.self_residual(lam * y, lam * H)
        tp, tn = slab.self_residual(y, H)
        np.testing.assert_allclose(rp * lam, tp, rtol=1e-13)
        np.testing.assert_allclose(rn * lam, tn, rtol=1e-13)


def test_table_matches_direct_quadrature() -> None:
    """Chebyshev table vs scipy quad at random heights and gaps: relative error <= 1e-10.

    The brief asks for 1e-8; the measured error is ~6e-15 (slab.TABLE_ERROR), 1e-10 leaves
    room for platform libm differences while still catching a wrong table degree or rule.
    """
    rng = np.random.default_rng(2024)
    H = rng.uniform(2.0, 60.0, 10)
    y = rng.uniform(0.0, 1.0, 10) * H
    tp, tn = slab.self_residual(y, H)
    for i in range(10):
        qp, qn = slab_derivation.self_residual_quad(y[i], H[i])
        assert tp[i] == pytest.approx(qp, rel=1e-10)
        assert tn[i] == pytest.approx(qn, rel=1e-10)


def test_tensor_shape_and_values() -> None:
    """self_residual_tensor is diag(par, perp, par) with the broadcast shape."""
    y = np.array([[1.0, 2.0, 3.0]])
    T = slab.self_residual_tensor(y, 6.0)
    assert T.shape == (1, 3, 3, 3)
    rp, rn = slab.self_residual(y, 6.0)
    np.testing.assert_array_equal(T[..., 0, 0], rp)
    np.testing.assert_array_equal(T[..., 1, 1], rn)
    np.testing.assert_array_equal(T[..., 2, 2], rp)
    off = T.copy()
    for i in range(3):
        off[..., i, i] = 0.0
    assert np.all(off == 0.0)


@pytest.mark.parametrize(
    ("y", "H"), [(-0.1, 4.0), (4.1, 4.0), (1.0, 0.0), (1.0, -2.0), (float("nan"), 3.0)]
)
def test_bad_input(y: float, H: float) -> None:
    """Heights outside the gap, non-positive gaps and NaN raise ValueError."""
    with pytest.raises(ValueError):
        slab.self_residual(y, H)


def test_reference_series_sanity() -> None:
    """The published series start as 1 + c1 λ (their λ -> 0 slope is Faxén's coefficient)."""
    lam = 1e-6
    assert (two_walls.faxen_midplane_parallel(lam) - 1.0) / lam == pytest.approx(1.004, rel=1e-5)
    assert (two_walls.faxen_quarter_parallel(lam) - 1.0) / lam == pytest.approx(0.6526, rel=1e-5)
    with pytest.raises(ValueError):
        two_walls.faxen_midplane_parallel(1.0)


@pytest.mark.slow
def test_mpmath_values_from_sympy_derivation() -> None:
    """Recompute MPMATH_R from the sympy derivation (about 15 s; run with -m slow)."""
    mp = pytest.importorskip("mpmath")
    sp = pytest.importorskip("sympy")
    expr = slab_derivation.derive_symbolic()
    q, s = sp.symbols("q s", positive=True)
    mp.mp.dps = 60
    f_par = sp.lambdify((q, s), (expr["LL"] + expr["TT"]) / (4 * sp.pi), "mpmath")
    f_perp = sp.lambdify((q, s), expr["yy"] / (2 * sp.pi), "mpmath")
    pts = [0, 1, 5, 20, 60, 150]
    for sv, (rp, rn) in MPMATH_R.items():
        x = mp.mpf(sv)
        vp = mp.quad(lambda t, x=x: f_par(t, x), pts, method="gauss-legendre")
        vn = mp.quad(lambda t, x=x: f_perp(t, x), pts, method="gauss-legendre")
        assert float(vp) == pytest.approx(rp, rel=1e-13)
        assert float(vn) == pytest.approx(rn, rel=1e-13)


# ------------------------------------------------------------------------------ pair residual
def test_pair_closed_form_matches_numerical_bvp() -> None:
    """Pair transforms (u != s, all five components) == numerical BVP solves, 1e-12 of size.

    Same reasoning as the self test; also checks the Blake closed forms used by
    blake_pair_fourier against the one-wall BVP.
    """
    for u, s in ((0.2, 0.7), (0.9, 0.1), (0.5, 0.45), (0.0, 1.0)):
        for q in (0.5, 1.3, 4.0):
            gc = slab._pair_closed(np.array(q), np.array(u), np.array(s))
            both = slab_derivation.reflected_transform(q, u, s, 1.0, "both")
            lo = slab_derivation.reflected_transform(q, u, s, 1.0, "lower")
            up = slab_derivation.reflected_transform(q, u, s, 1.0, "upper")
            size = max(abs(q * w[c]) for w in (both, lo, up) for c in both)
            for c in ("LL", "yy", "TT"):
                assert abs(gc[c] - q * (both[c] - lo[c] - up[c]).real) < 1e-12 * size
            for c in ("Ly", "yL"):
                assert abs(gc[c] - q * (both[c] - lo[c] - up[c]).imag) < 1e-12 * size
            if u > 0.0 and s > 0.0:
                bl = slab._blake_pair(np.array(q), np.array(u), np.array(s))
                for c in ("LL", "yy", "TT"):
                    assert abs(bl[c] - q * lo[c].real) < 1e-13 * size
                for c in ("Ly", "yL"):
                    assert abs(bl[c] - q * lo[c].imag) < 1e-13 * size


def test_pair_small_q_branch() -> None:
    """Pair Cauchy reconstruction == closed form where both are accurate (q in [0.3, 0.5)).

    1e-12 relative to the largest component; at q = 0 the remainder (after the unit-gap
    Oseen subtraction) vanishes for LL, TT, yy, as superposition removes G^_inf once too often.
    """
    q = np.array([0.0, 0.3, 0.4, 0.49])
    for u, s in ((0.2, 0.7), (0.05, 0.95), (0.5, 0.5)):
        rem = slab._residual_remainder(q, np.array([u]), np.array([s]))
        closed = slab._pair_closed(q[1:], u, s)
        sub = slab._oseen_unit_gap(q[1:])
        scale = max(float(np.max(np.abs(v))) for v in closed.values())
        for c in slab._PAIR_COMPONENTS:
            ref = closed[c] - sub[c] if c in sub else closed[c]
            np.testing.assert_allclose(rem[c][0, 1:], ref, rtol=0, atol=1e-12 * scale)
        for c in ("LL", "TT", "yy"):
            assert abs(rem[c][0, 0]) < 1e-12


@pytest.mark.parametrize(
    ("dx", "dz", "y1", "y2"),
    [(0.7, 0.3, 1.2, 2.5), (3.0, -4.0, 0.5, 0.8), (0.0, 0.0, 1.0, 1.0), (10.0, 2.0, 1.5, 1.0)],
)
def test_blake_hankel_route_matches_real_space_blake(dx: float, dz: float, y1: float,
                                                     y2: float) -> None:
    """The pair's Fourier -> Hankel -> (x, y, z) route on Blake's image == reference/blake.py.

    Pins the J0/J1/J2 combinations, the sign of the i J1 cross terms and the rotation; 1e-12
    of the largest entry (fixed-rule quadrature converged to rounding).
    """
    from reference import blake as ref_blake

    M = slab_derivation.blake_pair_fourier(dx, dz, y1, y2)
    G = ref_blake.green_function_numeric(np.array([dx, y1, dz]), np.array([0.0, y2, 0.0]))
    assert np.max(np.abs(M - G)) < 1e-12 * np.max(np.abs(G))


def test_pair_coincident_points_give_self_residual() -> None:
    """ρ -> 0 at equal heights: the pair residual is the self residual (1e-12 relative)."""
    H = 4.0
    y = np.array([0.3, 1.7, 2.0, 3.9])
    M = slab.pair_residual(0.0, 0.0, y, y, H)
    T = slab.self_residual_tensor(y, H)
    assert np.max(np.abs(M - T)) < 1e-12 * np.max(np.abs(T))
    # and continuously: a small offset changes the diagonal by O(ρ²) (< 1e-7 at ρ = 1e-4 H
    # for O(1) curvature), the cross terms are odd, O(ρ) (ratio 2 for ρ doubled, 1e-6) and
    # antisymmetric at equal heights (reciprocity + x -> -x parity)
    M1 = slab.pair_residual(4e-4, 0.0, 1.7, 1.7, H)
    M2 = slab.pair_residual(8e-4, 0.0, 1.7, 1.7, H)
    diag = np.diag_indices(3)
    assert np.max(np.abs(M1[diag] - T[1][diag])) < 1e-7 * np.max(np.abs(T[1]))
    assert M2[0, 1] / M1[0, 1] == pytest.approx(2.0, rel=1e-6)
    assert M1[1, 0] == pytest.approx(-M1[0, 1], rel=1e-10)


def test_pair_reciprocity_and_rotation() -> None:
    """M(dx, dz, y1, y2) = M(-dx, -dz, y2, y1)^T and M rotates as a tensor about e_y (1e-12)."""
    H = 4.0
    M1 = slab.pair_residual(1.3, -0.4, 0.7, 3.1, H)
    M2 = slab.pair_residual(-1.3, 0.4, 3.1, 0.7, H)
    assert np.max(np.abs(M1 - M2.T)) < 1e-12 * np.max(np.abs(M1))
    c, s = math.cos(0.9), math.sin(0.9)
    R = np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])  # rotation about y
    d = R @ np.array([1.3, 0.0, -0.4])
    M3 = slab.pair_residual(d[0], d[2], 0.7, 3.1, H)
    assert np.max(np.abs(M3 - R @ M1 @ R.T)) < 1e-12 * np.max(np.abs(M1))


def test_pair_fixed_rule_matches_adaptive_quadrature() -> None:
    """Fixed composite rule vs scipy quad of the same Hankel integrands at ρ = 7.3 H (1e-10).

    Checks the panel refinement for the oscillating J_n (the only approximation there).
    """
    from scipy.integrate import quad
    from scipy.special import jv

    H, rho, u, s = 1.0, 7.3, 0.2, 0.65

    def g(q: float) -> dict[str, float]:
        out = slab._residual_remainder(np.array([q]), np.array([u]), np.array([s]))
        return {c: float(v[0, 0]) for c, v in out.items()}

    def comp(name: str, q: float) -> float:
        v = g(q)
        j0, j1, j2 = jv(0, q * rho), jv(1, q * rho), jv(2, q * rho)
        a, d = v["LL"] + v["TT"], v["LL"] - v["TT"]
        return {"rr": 0.5 * (a * j0 - d * j2), "yy": v["yy"] * j0,
                "ry": -v["Ly"] * j1}[name] / (2.0 * math.pi)

    M = slab.pair_residual(rho * H, 0.0, u * H, s * H, H)
    grr, _, gyy = slab._oseen_unit_gap_real(np.array(rho))
    for name, val, add in (("rr", M[0, 0], grr), ("yy", M[1, 1], gyy), ("ry", M[0, 1], 0.0)):
        ref = sum(quad(lambda q, n=name: comp(n, q), lo, hi, limit=400, epsabs=1e-15,
                       epsrel=1e-12)[0] for lo, hi in ((0.0, 0.5), (0.5, 10.0), (10.0, 60.0)))
        assert val == pytest.approx(float(ref + add), rel=1e-10, abs=1e-15)


def test_pair_far_field() -> None:
    """ρ ≫ H: residual -> +G_inf + slab lubrication dipole; superposition is O(1) wrong there.

    The slab's depth-averaged (Hele-Shaw) far field of a point force is the 2D dipole
    u = (3 y1(H-y1) y2(H-y2))/(2π H³) (2 e_ρe_ρ - I)·F/ρ² (derived from lubrication: flux
    F y2(H-y2)/2 drives ∇²p); the Blake images' totals are O(ρ^-3) and carry no φφ part, so
    φφ checks the dipole at ρ = 40 H to 1e-3, ρρ after removing the O(1/ρ) relative term by
    Richardson from ρ = 20 H, 40 H (2e-3: the next term), and |M - G_inf| / |G_inf| < 2e-2
    (the dipole itself is 1.3 % of G_inf at 20 H).
    """
    H, y1, y2 = 4.0, 1.0, 2.5
    C = 3.0 * y1 * (H - y1) * y2 * (H - y2) / (2.0 * math.pi * H**3)
    D = {}
    for rho in (20.0, 40.0):
        L = rho * H
        r = np.array([L, y1 - y2, 0.0])
        rn = np.linalg.norm(r)
        G = (np.eye(3) / rn + np.outer(r, r) / rn**3) / (8.0 * math.pi)
        M = slab.pair_residual(L, 0.0, y1, y2, H)
        assert np.max(np.abs(M - G)) < 2e-2 * np.max(np.abs(G))
        D[rho] = (M - G) * L**2 / C
    assert D[40.0][2, 2] == pytest.approx(-1.0, abs=1e-3)
    assert 2.0 * D[40.0][0, 0] - D[20.0][0, 0] == pytest.approx(1.0, abs=2e-3)
    assert abs(D[40.0][1, 1]) < 1e-3


@pytest.mark.slow
def test_pair_table_is_what_sympy_derives() -> None:
    """The coded _PAIR_TERMS equal a fresh sympy derivation (about 20 s; run with -m slow)."""
    pytest.importorskip("sympy")
    assert slab_derivation.pair_terms_symbolic() == slab._PAIR_TERMS
