"""The bispherical-coordinate reference (reference/bispherical.py) and sd against it.

Every check compares with something independent of the code under test: closed forms from the
papers (Stimson & Jeffery 1926, Brenner 1961, Jeffery 1915), the pointwise Stokes equations and
no-slip conditions, far-field reflections, published tables, and the truncation itself.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from reference import bispherical as bs
from reference.two_sphere import load_table, reference_data_dir

ZETA3 = 1.2020569031595942
NAMES = bs.TWO_SPHERE_NAMES


def _exp_factors(alpha: float, n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(2 sinh(k a) + k sinh 2a) e^{-k a} and (4 sinh^2(k a/2) - k^2 sinh^2 a) e^{-k a}, k=2n+1."""
    k = 2 * n + 1
    e = np.exp(-k * alpha)
    return 1 - e * e + k * math.sinh(2 * alpha) * e, 1 - 2 * e + e * e - k * k * math.sinh(
        alpha
    ) ** 2 * e


def brenner_lambda(alpha: float, n_max: int = 40000) -> float:
    """Brenner (1961) eq. 2.19, sphere moving normal to a plane (overflow-free rewriting)."""
    n = np.arange(1, n_max + 1, dtype=float)
    num, den = _exp_factors(alpha, n)
    return (
        4
        / 3
        * math.sinh(alpha)
        * float(np.sum(n * (n + 1) / ((2 * n - 1) * (2 * n + 3)) * (num / den - 1)))
    )


def stimson_jeffery(alpha: float, n_max: int = 40000) -> float:
    """Stimson & Jeffery (1926): drag factor of two equal spheres moving together along the axis."""
    n = np.arange(1, n_max + 1, dtype=float)
    num, den = _exp_factors(alpha, n)
    return (
        4
        / 3
        * math.sinh(alpha)
        * float(np.sum(n * (n + 1) / ((2 * n - 1) * (2 * n + 3)) * (1 - den / num)))
    )


# ----------------------------------------------------------------------------------------
# the method: expansions, the Stokes equations, reciprocity
# ----------------------------------------------------------------------------------------


def test_generating_expansions():
    """zeta^{-1/2} and rho^2/2 expansions used for the boundary data, summed at random points.

    Tolerance 1e-12: truncation at 200 terms is e^{-200 x} < 1e-17 for x >= 0.2, so only
    rounding remains.  A wrong k_n (Stimson & Jeffery's boundary data) fails at O(1).
    """
    from numpy.polynomial import legendre

    rng = np.random.default_rng(3)
    n = np.arange(0, 201, dtype=float)
    for x in (0.2, 0.9, 2.0):
        mu = rng.uniform(-1, 1, 7)
        zeta = math.cosh(x) - mu
        g = math.sqrt(2) * np.exp(-(n + 0.5) * x)
        assert np.allclose(legendre.legval(mu, g), zeta**-0.5, rtol=1e-12, atol=0)
        c = 1.7
        k, _ = bs._k_coeffs(n[1:], x, c)
        # C^{-1/2}_{n+1} = (P_{n-1} - P_{n+1}) / (2n+1)
        coef = np.zeros(203)
        for j, kn in enumerate(k, start=1):
            coef[j - 1] += kn / (2 * j + 1)
            coef[j + 1] -= kn / (2 * j + 1)
        rho2_half = 0.5 * c * c * (1 - mu * mu) / zeta**2
        assert np.allclose(
            zeta**-1.5 * legendre.legval(mu, coef), rho2_half, rtol=1e-12, atol=1e-14
        )


@pytest.mark.parametrize("geometry", ["two_spheres", "sphere_plane"])
def test_transverse_flow_is_stokes_flow_with_no_slip(geometry):
    """The m = 1 solution evaluated pointwise: no slip on both bodies, div u = 0, lap u = grad p.

    This checks the recurrences derived for the module (continuity operators, products with
    mu, sin eta) independently of them.  Tolerances: boundary values 1e-8 (truncation is
    < 1e-10; points near the gap see the largest terms); divergence and momentum residuals
    by central differences with h = 1e-3: O(h^2 |u'''|) ~ 1e-6, so 2e-5.  A wrong sign or
    index in any recurrence gives O(0.1) residuals.
    """
    rng = np.random.default_rng(7)
    if geometry == "two_spheres":
        alpha = beta = math.acosh(1.25)
    else:
        alpha, beta = math.acosh(1.3), 0.0
    c = math.sinh(alpha)
    zc = c / math.tanh(alpha)
    motions = [{"U1": 1.0}, {"Om1": 1.0}, {"S": 1.0}, {"U2": 1.0, "Om2": 0.7}]
    sols = bs.transverse_solution(alpha, beta, c, bs.default_terms(alpha), motions)
    d = rng.normal(size=(24, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    x1 = np.array([0.0, 0.0, zc]) + d
    ey = np.array([0.0, 1.0, 0.0])
    pts = rng.uniform(-3, 3, size=(400, 3))
    far1 = np.linalg.norm(pts - [0, 0, zc], axis=1) > 1.2
    far2 = np.linalg.norm(pts + [0, 0, zc], axis=1) > 1.2 if beta > 0 else pts[:, 2] > 0.2
    pts = pts[far1 & far2][:24]
    for j, sol in enumerate(sols):
        if beta == 0.0 and j == 3:
            continue  # the plane does not move
        u1, _ = bs.transverse_velocity(sol, x1)
        want1 = [np.tile([1.0, 0.0, 0.0], (24, 1)), np.cross(ey, d),
                 np.stack([-x1[:, 2], 0 * d[:, 0], 0 * d[:, 0]], axis=1), 0 * d][j]  # fmt: skip
        assert np.abs(u1 - want1).max() < 1e-8, (j, "sphere 1")
        if beta > 0:
            u2, _ = bs.transverse_velocity(sol, np.array([0.0, 0.0, -zc]) + d)
            want2 = np.tile([1.0, 0.0, 0.0], (24, 1)) + 0.7 * np.cross(ey, d) if j == 3 else 0 * d
            assert np.abs(u2 - want2).max() < 1e-8, (j, "sphere 2")
        else:
            xw = np.column_stack([rng.normal(size=(24, 2)) * 3, np.zeros(24)])
            assert np.abs(bs.transverse_velocity(sol, xw)[0]).max() < 1e-12, (j, "wall")
        h = 1e-3
        u0, _ = bs.transverse_velocity(sol, pts)
        div = np.zeros(len(pts))
        res = np.zeros_like(u0)
        for k in range(3):
            e = np.zeros(3)
            e[k] = h
            up, pp = bs.transverse_velocity(sol, pts + e)
            um, pm = bs.transverse_velocity(sol, pts - e)
            div += (up[:, k] - um[:, k]) / (2 * h)
            res += (up - 2 * u0 + um) / h**2
            res[:, k] -= (pp - pm) / (2 * h)
        assert np.abs(div).max() < 2e-5 and np.abs(res).max() < 2e-5, j


def test_reciprocity_and_force_by_two_routes():
    """Lorentz reciprocity F_x(rotation) = T_y(translation); Stokeslet from p and from w.

    The two force routes (pressure dipole sum n(n+1) q_n, monopole of w sum u0_n) agree
    only if continuity holds; reciprocity only if the torque formula (rotlet of w minus
    z_c F) is right.  Tolerance 1e-10 relative: both are identities up to truncation/rounding.
    """
    for alpha, beta in ((math.acosh(1.05), math.acosh(1.05)), (math.acosh(1.2), 0.0)):
        c = math.sinh(alpha)
        tr, ro = bs.transverse_solution(
            alpha, beta, c, bs.default_terms(alpha), [{"U1": 1.0}, {"Om1": 1.0}]
        )
        f_t, t_t, f_t2 = tr.force_torque(1)
        f_r, t_r, f_r2 = ro.force_torque(1)
        assert f_r == pytest.approx(t_t, rel=1e-10)
        assert f_t2 == pytest.approx(f_t, rel=1e-10) and f_r2 == pytest.approx(f_r, rel=1e-10)


# ----------------------------------------------------------------------------------------
# closed forms of the papers
# ----------------------------------------------------------------------------------------


@pytest.mark.parametrize("h", [1.0001, 1.01, 1.5, 3.0, 10.0])
def test_axisymmetric_closed_forms(h):
    """Per-n 4x4 solves vs the closed-form sums: Brenner (1961) lambda and Stimson & Jeffery
    (1926) for two spheres moving together (= X^A_11 + X^A_12 at s = 2h), and Jeffery's
    (1915) rotation about the normal, Tn = sinh^3 alpha sum_k csch^3(k alpha) (an image sum,
    not our splitting of the swirl field).  Tolerance 1e-10: same sums, different algebra."""
    alpha = math.acosh(h)
    v = bs.sphere_plane(h, shear=False)
    w = bs.two_sphere_functions(2 * h)
    assert v["lambda"] == pytest.approx(brenner_lambda(alpha), rel=1e-10)
    assert w["XA11"] + w["XA12"] == pytest.approx(stimson_jeffery(alpha), rel=1e-10)
    k = np.arange(1, 60000, dtype=float)
    tn = math.sinh(alpha) ** 3 * float(
        np.sum(np.exp(-3 * k * alpha) * 8 / (1 - np.exp(-2 * k * alpha)) ** 3)
    )
    assert v["Tn"] == pytest.approx(tn, rel=1e-10)


# ----------------------------------------------------------------------------------------
# large-gap limits (method of reflections)
# ----------------------------------------------------------------------------------------


@pytest.mark.parametrize("s", [30.0, 100.0])
def test_two_sphere_far_field(s):
    """Leading reflection terms (Faxen + Stokeslet/rotlet, Kim & Karrila ch. 11; JO 1984 f_k):

    X11A = 1 + 9/(4s^2), X12A = -3/(2s) - 19/(8s^3) (first reflection -3/(2s) + 1/s^3 plus the
    third, -27/(8s^3)), Y11A = 1 + 9/(16s^2), Y12A = -3/(4s) - 59/(64s^3), Y11B = -9/(8s^3),
    Y12B = 3/(2s^2), X11C = 1 + s^-6, X12C = -1/s^3, Y11C = 1 + 3/(4s^4), Y12C = 1/(2s^3).
    Each bound is a few times the next order: an error in a leading coefficient (e.g. the
    sign of a pair function) fails by orders of magnitude.
    """
    v = bs.two_sphere_functions(s)
    assert abs(v["XA11"] - 1 - 9 / (4 * s**2)) < 20 / s**4
    assert abs(v["XA12"] + 3 / (2 * s) + 19 / (8 * s**3)) < 20 / s**5
    assert abs(v["YA11"] - 1 - 9 / (16 * s**2)) < 5 / s**4
    assert abs(v["YA12"] + 3 / (4 * s) + 59 / (64 * s**3)) < 5 / s**5
    assert abs(v["YB11"] + 9 / (8 * s**3)) < 5 / s**5
    assert abs(v["YB12"] - 3 / (2 * s**2)) < 5 / s**4
    assert abs(v["XC11"] - 1 - 1 / s**6) < 5 / s**8
    assert abs(v["XC12"] + 1 / s**3) < 5 / s**9
    assert abs(v["YC11"] - 1 - 3 / (4 * s**4)) < 5 / s**6
    assert abs(v["YC12"] - 1 / (2 * s**3)) < 5 / s**5


@pytest.mark.parametrize("h", [30.0, 100.0])
def test_sphere_plane_far_field(h):
    """Reflections off a plane (Lorentz/Faxen; GCB 1967; Jeffery 1915): lambda = 1 + 9/(8h),
    Ft = -1/(1 - 9/(16h)), Tr = -1/(1 - 5/(16h^3)), Tn = 1 + 1/(8h^3), Tt = 3/(32h^4),
    Fr = 4/3 Tt, Fs = 1 + 9/(16h), Ts = 1 - 3/(16h^3); bounds a few times the next order."""
    v = bs.sphere_plane(h)
    assert abs(v["lambda"] - 1 - 9 / (8 * h)) < 3 / h**2
    assert abs(v["Ft"] + 1 / (1 - 9 / (16 * h))) < 1 / h**3
    assert abs(v["Tr"] + 1 / (1 - 5 / (16 * h**3))) < 1 / h**6
    assert abs(v["Tn"] - 1 - 1 / (8 * h**3)) < 1 / h**5
    assert abs(v["Tt"] - 3 / (32 * h**4)) < 0.1 / h**5
    assert v["Fr"] == pytest.approx(4 / 3 * v["Tt"], rel=1e-8)  # symmetry of the resistance
    assert abs(v["Fs"] - 1 - 9 / (16 * h)) < 1 / h**2
    assert abs(v["Ts"] - 1 + 3 / (16 * h**3)) < 1 / h**4


# ----------------------------------------------------------------------------------------
# contact limits
# ----------------------------------------------------------------------------------------


def test_two_sphere_contact_limits():
    """Stimson & Jeffery's touching-sphere drag 0.645 (printed to 3 digits: tol 5e-4); X^C at
    contact 7 zeta(3)/8 and -zeta(3)/8 (JO 1984: O(xi log xi) away at xi = 1e-5, tol 1e-4);
    the lubrication log coefficients of JO 1984 (X11A: 1/(4 xi) + (9/40) log(1/xi), Y11A 1/6,
    Y11B -1/4, Y11C 1/5, Y12C 1/20) as slopes between xi = 1e-5 and 1e-4 (next term
    O(xi log xi): tol 2e-3).  A wrong singular part fails by O(0.1)."""
    v5 = bs.two_sphere_functions(2.00001)
    v4 = bs.two_sphere_functions(2.0001)
    assert abs(v5["XA11"] + v5["XA12"] - 0.645) < 5e-4
    assert abs(v5["XC11"] - 7 * ZETA3 / 8) < 1e-4 and abs(v5["XC12"] + ZETA3 / 8) < 1e-4
    dl = math.log(10.0)
    slope_xa = ((v5["XA11"] - 1 / (4e-5)) - (v4["XA11"] - 1 / (4e-4))) / dl
    assert abs(slope_xa - 9 / 40) < 2e-3
    for name, g2 in (
        ("YA11", 1 / 6),
        ("YB11", -1 / 4),
        ("YC11", 1 / 5),
        ("YC12", 1 / 20),
        ("XA12", None),
    ):
        if g2 is None:
            slope = ((v5[name] + 1 / (4e-5)) - (v4[name] + 1 / (4e-4))) / dl
            g2 = -9 / 40
        else:
            slope = (v5[name] - v4[name]) / dl
        assert abs(slope - g2) < 2e-3, name


def test_table_A_near_contact_rows():
    """Rows s <= 2.0001 of table A (Townsend 2023 near-contact forms, truncated constants):
    agree to 1e-4 (floored relative, floor 0.1): what they neglect is O(xi) ~ 1e-4 and their
    100-200-term constants ~1e-5.  Measured: <= 6.5e-5 (Y^C_12)."""
    tab = load_table("two_sphere_resistance_equal_A.csv")
    worst = 0.0
    for i, s in enumerate(tab["s"]):
        if s > 2.0001 + 1e-12:
            continue
        v = bs.two_sphere_functions(float(s))
        for k in NAMES:
            worst = max(worst, abs(tab[k][i] - v[k]) / max(abs(v[k]), 0.1))
    assert worst < 1e-4


def test_sphere_plane_contact_limits():
    """Sphere-plane near contact (delta = gap/a):

    * lambda - 1/delta - (1/5) log(1/delta) -> 0.971 (Cox & Brenner 1967, 3 digits: tol 1e-3);
    * Tn -> zeta(3) (Jeffery 1915 at contact; O(delta) away: tol 1e-3 at delta = 1e-5);
    * GCB (1967) log coefficients 8/15, -1/10, -2/15, 2/5 (slopes between 1e-5 and 1e-4,
      next term O(delta log delta): tol 2e-3);
    * GCB's constants -0.9588, -0.1895, -0.2526, -0.3817 come from matched asymptotics and
      are only approximate: the exact series gives -0.9543, -0.1929, -0.2572, -0.3710 at
      delta = 1e-5 (while it reproduces GCB's exact-solution tables to 1e-5); checked to
      0.012 absolute, the size of that discrepancy (a finding, reported).
    """
    d5, d4 = 1e-5, 1e-4
    v5, v4 = bs.sphere_plane(1 + d5), bs.sphere_plane(1 + d4)
    L5, dl = math.log(d5), math.log(10.0)
    assert abs(v5["lambda"] - 1 / d5 + 0.2 * L5 - 0.971) < 1e-3
    assert abs(v5["Tn"] - ZETA3) < 1e-3
    for name, g, const in (("Ft", 8 / 15, -0.9588), ("Tt", -1 / 10, -0.1895),
                           ("Fr", -2 / 15, -0.2526), ("Tr", 2 / 5, -0.3817)):  # fmt: skip
        slope = (v5[name] - v4[name]) / (-dl)
        assert abs(slope - g) < 2e-3, name
        assert abs(v5[name] - g * L5 - const) < 0.012, name


# ----------------------------------------------------------------------------------------
# published tables
# ----------------------------------------------------------------------------------------


def test_table_A_lamb_rows():
    """Rows 2.025 <= s <= 4 of table A (Wilson 2013 Lamb's-solution code, stated tol 1e-8).

    Tolerance 1e-5 relative: measured <= 1.0e-6 for Y^A..Y^C, but X^A_11, X^A_12 deviate by
    6.8e-6, 1.7e-6, 3.7e-7 at s = 2.025, 2.05, 2.1 (the Lamb code's X^A near contact; sd's
    independent twin-multipole series agrees with the bispherical values to 4e-8 there).
    """
    tab = load_table("two_sphere_resistance_equal_A.csv")
    worst = 0.0
    for i, s in enumerate(tab["s"]):
        if s < 2.0249 or s > 4.0 + 1e-9:
            continue
        v = bs.two_sphere_functions(float(s))
        for k in NAMES:
            worst = max(worst, abs(tab[k][i] - v[k]) / abs(v[k]))
    assert worst < 1e-5


def test_table_B_deviations_are_where_documented():
    """Table B (JO 1984 forms via libstokes) vs the exact values, floored relative (0.1).

    It is within 1e-3 everywhere except X^C_12 at s = 2.001 (1.1e-3) and Y^C_12 for
    s <= 2.05 (up to 7.4e-3): exactly the entries the table tests set aside.  Elsewhere
    s >= 2.2 it agrees to 5e-5 (the JO far-field series are converged there).
    """
    tb = load_table("two_sphere_resistance_equal_B.csv")
    bad = set()
    for i, s in enumerate(tb["s"]):
        if s > 4.0 + 1e-9:
            continue
        v = bs.two_sphere_functions(float(s))
        for k in NAMES:
            e = abs(tb[k][i] - v[k]) / max(abs(v[k]), 0.1)
            if e > 1e-3:
                bad.add((k, float(s)))
            if s >= 2.2:
                assert e < 5e-5, (k, s)
    assert bad == {("XC12", 2.001)} | {("YC12", x) for x in (2.001, 2.005, 2.01, 2.02, 2.05)}


def _gcb_rows() -> list[tuple[list[str], list[str]]]:
    path = Path(reference_data_dir()) / "sphere_wall_resistance_GCB1967.csv"
    lines = [
        ln.strip() for ln in path.read_text().splitlines() if ln.strip() and not ln.startswith("#")
    ]
    head = lines[0].split(",")
    return [(head, ln.split(",")) for ln in lines[1:]]


def _last_digit(txt: str) -> float:
    """One unit of the last printed digit of a decimal string such as '-1.0591' or '8.7744e-6'."""
    mant, _, exp = txt.lower().partition("e")
    frac = mant.split(".")[1] if "." in mant else ""
    return 10.0 ** (-len(frac) + (int(exp) if exp else 0))


def test_sphere_plane_tables():
    """GCB (1967) Tables (Ft, Tt, Fr, Tr; Fs, Ts) and Brenner (1961) lambda.

    The table's h are cosh(alpha) rounded (alpha = 3, 2, 1.5, 1, 0.5, 0.3, 0.1, 0.08 in GCB),
    so we evaluate at the exact alpha.  Tolerance in units of the last printed digit (5
    significant digits from GCB's own truncated sums): Part I (Ft, Tt, Fr, Tr) 1.5 units,
    measured <= 1.33 (Tt at alpha = 3: 8.7744e-6 vs 8.77453e-6); Part II (Fs, Ts, transcribed
    from a public code) 4 units, measured <= 3.6 (Ts at alpha = 1: 0.97419 vs 0.974154).
    A wrong sign convention or a 1e-4 error in the solution fails.  Brenner's
    lambda: the summed series column to one unit of 1e-7; the column transcribed from his
    Table 1 disagrees by 7.9e-6 at alpha = 2 (1.4128629 vs 1.4128741): checked at 2e-5.
    """
    for head, row in _gcb_rows():
        if row[0] == "inf":
            continue
        alpha = round(math.acosh(float(row[0])), 2)
        v = bs.sphere_plane(math.cosh(alpha))
        for name in ("Ft", "Tt", "Fr", "Tr", "Fs", "Ts"):
            txt = row[head.index(name)]
            units = 1.5 if name in ("Ft", "Tt", "Fr", "Tr") else 4.0
            assert abs(float(txt) - v[name]) <= units * _last_digit(txt), (alpha, name)
        ser = row[head.index("Brenner_lambda_series_computed")]
        assert abs(float(ser) - v["lambda"]) <= _last_digit(ser)
        tab = row[head.index("Brenner61_table")]
        if tab:
            assert abs(float(tab) - v["lambda"]) < 2e-5 * v["lambda"]


# ----------------------------------------------------------------------------------------
# truncation
# ----------------------------------------------------------------------------------------


def test_truncation_study():
    """n = default_terms vs 2n: every function agrees to 1e-8 (floored relative, floor 1e-3)
    for gaps 1e-4 ... 1 (the brief's requirement).  Measured <= 1e-11."""
    gaps = [1e-4, 1e-3, 1e-2, 1e-1, 1.0]
    for kind in ("two_sphere", "sphere_plane"):
        st = bs.truncation_study(kind, gaps)
        assert max(st["max_rel_change"]) < 1e-8, (kind, st["max_rel_change"])


@pytest.mark.slow
def test_truncation_study_to_1e_6():
    """Slow: gaps down to 1e-6 (N ~ 18000 terms); relative change still < 1e-8 except where
    double precision limits X^A (~2.5e5 at xi = 1e-6, rounding ~1e-8 relative)."""
    for kind in ("two_sphere", "sphere_plane"):
        st = bs.truncation_study(kind, [1e-6, 1e-5])
        assert max(st["max_rel_change"]) < 1e-7, (kind, st["max_rel_change"])


def test_input_validation():
    """Overlapping or touching geometry is refused with a message naming the argument."""
    with pytest.raises(ValueError, match="s = r/a"):
        bs.two_sphere_functions(2.0)
    with pytest.raises(ValueError, match="h/a"):
        bs.sphere_plane(1.0)


# ----------------------------------------------------------------------------------------
# the solver's functions against the exact reference
# ----------------------------------------------------------------------------------------

#: Separations of the sd comparison: gaps 1e-4 ... 1 logarithmically, then 3 ... 4.
S_GRID = np.concatenate([2.0 + np.logspace(-4, 0, 21), np.linspace(3.0, 4.0, 6)[1:]])
SD_TOL = 1e-5


def block_error(v: dict[str, float], w: dict[str, float]) -> dict[str, float]:
    """|F - F_ref| / max(|F11_ref|, |F12_ref|) for each function.

    The solver uses each pair of functions as the 2x2 block [[F11, F12], [F12, F11]] (times
    6 pi, 4 pi or 8 pi) of the pair resistance, so the error that matters is relative to the
    norm of that block, not to a small pair entry (X^C_12 ~ 0.15 next to X^C_11 ~ 1.05).
    """
    out = {}
    for k in NAMES:
        scale = max(abs(w[k[:2] + "11"]), abs(w[k[:2] + "12"]))
        out[k] = abs(v[k] - w[k]) / scale
    return out


def test_sd_resistance_scalars_against_bispherical():
    """sd.nearfield.resistance_functions.resistance_scalars (the solver path) vs the exact
    functions,
    s = 2.0001 ... 4, tolerance 1e-5 relative to the 2x2 block (see block_error).

    Measured <= 2.3e-6 (Y^B_12 near contact, sd's 200-term truncation of the
    singular-subtracted series).  The plain relative error of X^C_12 reaches 1.34e-5 at
    s = 2.0001 (2.0e-6 absolute): reported, not hidden (it is the absolute error of X^C_11
    too, and X^C_12 is the smaller entry of the block).  A wrong near-contact constant or
    singular coefficient in sd (1e-4 or more) fails.
    """
    from sd.nearfield import resistance_functions as rf

    vals = rf.resistance_scalars_array(S_GRID)
    worst = {k: 0.0 for k in NAMES}
    for s, row in zip(S_GRID, vals, strict=True):
        w = bs.two_sphere_functions(float(s))
        v = {k: float(row[rf.NAMES.index(k)]) for k in NAMES}
        for k, e in block_error(v, w).items():
            worst[k] = max(worst[k], e)
    assert max(worst.values()) < SD_TOL, worst
