"""Validation of the 3D boundary-integral reference ``reference.bem`` against exact results.

Every test compares with an independent exact result (closed forms, published tables,
identities of the Green's functions); its comment says why the tolerance is what it is
and which bug would make it fail.  The fast tests use mesh levels 0–2 (≤ 1000 nodes per
sphere); the full tables are ``@pytest.mark.slow``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from reference.bem import chain_in_shear, richardson
from reference.bem.assembly import element_integral
from reference.bem.greens import green
from reference.bem.mesh import body_mesh
from reference.bem.problems import (
    pair_resistance,
    sphere_resistance,
    spheroid_in_shear,
)
from reference.two_sphere import doublet_coefficients, load_table

PI = math.pi


# ------------------------------------------------------------------------- Green's functions
def test_blake_no_slip_reciprocity_divergence() -> None:
    # Exact properties of Blake's tensor (Blake 1971): zero on the wall, reciprocity
    # G_ij(x, y) = G_ji(y, x), and zero divergence in x (central differences, h = 1e-5:
    # truncation ~1e-10, round-off ~1e-11).  A wrong image term or a sign of the
    # source dipole breaks all three at O(1); the 1e-12/1e-8 bounds are round-off.
    rng = np.random.default_rng(3)
    for _ in range(5):
        y = rng.uniform(-2, 2, 3)
        y[1] = rng.uniform(0.2, 3.0)
        xw = rng.uniform(-3, 3, 3)
        xw[1] = 0.0
        assert np.abs(green(xw, y, wall=True)).max() < 1e-12
        x = rng.uniform(-3, 3, 3)
        x[1] = rng.uniform(0.2, 3.0)
        assert np.abs(green(x, y, True) - green(y, x, True).T).max() < 1e-12
        h = 1e-5
        div = sum((green(x + h * e, y, True)[i] - green(x - h * e, y, True)[i]) / (2 * h)
                  for i, e in enumerate(np.eye(3)))
        assert np.abs(div).max() < 1e-8


def test_blake_far_from_wall_is_stokeslet() -> None:
    # The image system decays like (distance to the image)^-1 relative... at a source
    # height 1e4 the Blake tensor equals the Stokeslet to O(r/h) = 1e-4 relative; a
    # missing Stokeslet or a wrong overall factor fails at O(1).
    y = np.array([0.1, 1e4, 0.2])
    x = y + np.array([0.3, -0.5, 0.4])
    G0 = green(x, y, False)
    assert np.abs(green(x, y, True) - G0).max() < 2e-4 * np.abs(G0).max()


# ------------------------------------------------------------------------------ quadrature
_V = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
_FLAT = np.vstack([_V, (_V[0] + _V[1]) / 2, (_V[1] + _V[2]) / 2, (_V[2] + _V[0]) / 2])


def _ray(p: np.ndarray, th: float) -> float:
    """Distance from p (in the triangle's plane) to the boundary of _V along θ."""
    d = np.array([math.cos(th), math.sin(th)])
    best = math.inf
    for a, b in ((_V[0], _V[1]), (_V[1], _V[2]), (_V[2], _V[0])):
        e = b[:2] - a[:2]
        M = np.array([d, -e]).T
        if abs(np.linalg.det(M)) < 1e-14:
            continue
        t, s = np.linalg.solve(M, a[:2] - p)
        if t > 1e-12 and -1e-12 <= s <= 1 + 1e-12:
            best = min(best, t)
    return best


@pytest.mark.parametrize("node,lo,hi", [(0, 0.0, 0.5 * PI), (3, 0.0, PI),
                                        (4, 0.75 * PI, 1.75 * PI)])
def test_duffy_singular_flat_triangle(node: int, lo: float, hi: float) -> None:
    # Exact: in polar coordinates about the singular point p the Stokeslet integrals over
    # a flat triangle are 1D, ∫G_xx dS = ∫(1 + cos²θ) R(θ) dθ, ∫G_zz dS = ∫R(θ) dθ (R: ray
    # length to the edge), integrated by adaptive scipy quad to 1e-13; for p at a vertex
    # ∫1/r dS = √2 ln(1 + √2).  The 8×8 Duffy rule on sub-triangles with apex angles
    # ≤ 90° is exact to ~1e-7 (measured 1e-7 at a mid-edge node, 1e-11 at a vertex); a
    # Duffy Jacobian without the factor u, or a missed sub-triangle, fails at O(1).
    p = np.array(_FLAT[node][:2])
    blk = element_integral(np.array([p[0], p[1], 0.0]), _FLAT, "duffy", node=node).sum(0)
    brk = [a for a in (math.atan2(*(v[:2] - p)[::-1]) % (2 * PI) for v in _V) if lo < a < hi]
    Gxx = quad(lambda t: _ray(p, t) * (1 + math.cos(t) ** 2), lo, hi, points=brk,
               limit=200, epsabs=1e-13)[0]
    Gzz = quad(lambda t: _ray(p, t), lo, hi, points=brk, limit=200, epsabs=1e-13)[0]
    assert blk[0, 0] == pytest.approx(Gxx, rel=1e-6)
    assert blk[2, 2] == pytest.approx(Gzz, rel=1e-6)
    assert abs(blk[0, 2]) < 1e-12        # in-plane point: no xz coupling
    if node == 0:
        assert Gzz == pytest.approx(math.sqrt(2) * math.log(1 + math.sqrt(2)), rel=1e-12)


@pytest.mark.parametrize("eps", [1e-1, 1e-2])
def test_near_singular_subdivision(eps: float) -> None:
    # Exact: at height ε above the point p of a flat triangle, ∫G_zz dS = ∫(1/r + ε²/r³)dS
    # = ∫_0^{2π} [√(R²+ε²) − ε + ε − ε²/√(R²+ε²)] dθ (1D, scipy quad to 1e-14).  The plain
    # 3×3 rule is off by 15–22 % there (checked below), adaptive subdivision to
    # distance/size > 2 brings it to ~1e-7 (measured 5e-8..8e-8); 1e-6 fails if the
    # subdivision stopped early or a child triangle were lost.
    p = np.array([0.2, 0.2])
    x = np.array([0.2, 0.2, eps])
    brk = sorted(math.atan2(*(v[:2] - p)[::-1]) % (2 * PI) for v in _V)

    def f(t: float) -> float:
        R = _ray(p, t)
        return math.sqrt(R * R + eps * eps) - eps * eps / math.sqrt(R * R + eps * eps)

    exact = quad(f, 0.0, 2 * PI, points=brk, limit=400, epsabs=1e-14)[0]
    blk = element_integral(x, _FLAT, "adaptive").sum(0)
    assert blk[2, 2] == pytest.approx(exact, rel=1e-6)
    plain = element_integral(x, _FLAT, "regular").sum(0)
    assert abs(plain[2, 2] / exact - 1) > 0.1


# ---------------------------------------------------------------------------------- meshes
def test_sphere_mesh_symmetric_closed_outward() -> None:
    # Geometry facts: nodes on the unit sphere (gmsh places mid-edge nodes on the CAD
    # surface; 1e-9 = CAD tolerance), the mirror map is an exact z-reflection, and the
    # outward-normal flux ∫ n·x dS = 3 V_enclosed ≈ 4π (to the O(h³) isoparametric
    # error, 1e-2 at level 0).  A reversed element or a broken mirror fails at O(1).
    from reference.bem.quadrature import element_moments

    m = body_mesh(1.0, 0.8, 0, near=(((1.0, 0.0), 0.2),))
    assert np.abs(np.linalg.norm(m.nodes, axis=1) - 1).max() < 1e-9
    assert np.abs(m.nodes[m.mirror] * [1, 1, -1] - m.nodes).max() == 0.0
    _, _, area, w2 = element_moments(m.nodes, m.tri)
    assert area == pytest.approx(4 * PI, rel=1e-2)
    assert (w2 * m.nodes).sum() == pytest.approx(4 * PI, rel=1e-2)


# ------------------------------------------------------------------------- Richardson
def test_richardson_recovers_order_and_limit() -> None:
    # Exact: q(h) = 1 + 3h⁴ with h = 2^(-l/2) has order 4 and limit 1 (round-off 1e-12);
    # with an added h⁶ term the step still removes most of the finest error.  A wrong
    # ratio (h halving per level instead of √2) would give order 8 / a wrong limit.
    hs = [2.0 ** (-0.5 * lv) for lv in (0, 1, 2)]
    e = richardson([1 + 3 * h**4 for h in hs])
    assert e.order == pytest.approx(4.0, abs=1e-9)
    assert abs(e.value - 1) < 1e-12
    e = richardson([1 + 3 * h**4 + 0.3 * h**6 for h in hs])
    assert abs(e.value - 1) < 0.3 * 3 * hs[-1] ** 4
    # an oscillating sequence is not extrapolated
    assert richardson([1.0, 0.9, 1.05]).value == 1.05


# -------------------------------------------------------------------------------- sphere
@pytest.fixture(scope="module")
def free_sphere() -> list[dict]:
    # levels 1–3: level 0 (143 unknowns) is not yet in the asymptotic range of the
    # stresslet (observed order 3.2 from levels 0–2, 4.5 from 1–3)
    return [sphere_resistance(lv) for lv in (1, 2, 3)]


def test_sphere_stokes_drag_torque_observed_order(free_sphere: list[dict]) -> None:
    # Exact: drag F = −6π U (Stokes 1851), torque T = −8π Ω.  Measured: O(h⁴) (drag
    # errors 4.5e-4, 1.0e-4, 1.7e-5 at levels 1–3, observed order 4.0), order 3–5 on
    # these non-nested meshes; extrapolated ≤ 1e-4 is the bound (measured 1e-5).  A wrong
    # 1/(8π) factor, a singular-rule error or a lost mirror column fails at O(1e-2).
    for idx, ref in ((0, -6 * PI), (1, -6 * PI), (2, -8 * PI)):
        vals = [r["R"][idx, idx] for r in free_sphere]
        e = richardson(vals)
        assert 2.5 < e.order < 6.0
        assert abs(e.value / ref - 1) < 1e-4
    # off-diagonal couplings vanish by symmetry: the residual is mesh asymmetry noise
    R = free_sphere[-1]["R"]
    assert np.abs(R - np.diag(np.diag(R))).max() < 1e-3 * 6 * PI


def test_sphere_in_shear_spin_and_stresslet(free_sphere: list[dict]) -> None:
    # Exact (free sphere in u = y e_x, Jeffery 1922 / Batchelor 1970): the sphere held
    # fixed feels T_z = 8π·(Ω∞) = −4π and stresslet S_xy = (20/3)π E_xy with E_xy = 1/2;
    # a free sphere spins at Ω = −1/2 (= T/R_TT exactly).  Extrapolated ≤ 1e-4 (issue
    # bound; measured 1e-6..3e-6).  Sign errors in u∞ or in the stresslet fail at O(1).
    om = richardson([-r["G"][2] / r["R"][2, 2] for r in free_sphere])
    assert abs(om.value / -0.5 - 1) < 1e-4
    sxy = richardson([r["S_fixed"][0, 1] for r in free_sphere])
    assert abs(sxy.value / (20.0 / 3.0 * PI * 0.5) - 1) < 1e-4
    # rotation and translation of a sphere carry no stresslet: residual ≤ 1e-4 × 20π/3
    assert np.abs(free_sphere[-1]["S_mode"]).max() < 1e-4 * 20 * PI / 3


def test_sphere_given_force_and_flow_field() -> None:
    # Exact Stokes (1851) solution: a sphere under an external force F e_x moves at
    # U = F/(6π) and the fluid velocity is u = ¾(U/r + (U·x)x/r³) + ¼(U/r³ − 3(U·x)x/r⁵).
    # Level 2: U to its drag error (1.0e-4 measured, 3e-4 allowed); u at r = 1.05 (near-
    # singular: a gap of 0.05 to elements of size ~0.4) and r = 2 to 5e-4 (measured 8e-5,
    # 7e-5: the traction and the O(h³) isoparametric surface).  Without subdivision the
    # r = 1.05 error is 4.4e-3; a sign error in the mobility right-hand side fails at O(1).
    from reference.bem.problems import sphere_meshes
    from reference.bem.solve import BemSolver

    c = np.zeros((1, 3))
    s = BemSolver(sphere_meshes(c, 2), [0], c, parity="even")
    mob = s.mobility(external=np.array([1.0, 0.0, 0.0]))
    U = mob["V"][0]
    assert U == pytest.approx(1.0 / (6 * PI), rel=3e-4)
    f = s.traction(s.mode_velocities()[:, :, 0]) * U
    rng = np.random.default_rng(7)
    for r in (1.05, 2.0):
        d = rng.normal(size=(4, 3))
        x = r * d / np.linalg.norm(d, axis=1, keepdims=True)
        Uv = np.array([U, 0.0, 0.0])
        xu = x @ Uv
        rr = np.linalg.norm(x, axis=1)[:, None]
        exact = (0.75 * (Uv / rr + xu[:, None] * x / rr**3)
                 + 0.25 * (Uv / rr**3 - 3 * xu[:, None] * x / rr**5))
        assert np.abs(s.velocity(x, f) - exact).max() < 5e-4 * U


# ------------------------------------------------------------------------- sphere and wall
def test_sphere_wall_goldman_cox_brenner_one_height() -> None:
    # Goldman, Cox & Brenner (1967) Tables (5 significant digits) and Brenner's (1961)
    # series at h/a = 1.5431 (gap 0.54): errors ≤ 1e-3 (issue bound; the level-2 BEM
    # error is ~2e-4, measured).  The couplings Tt = (3/4) Fr (Lorentz reciprocity) are
    # checked to 1e-4 absolute (value 1.5e-2; floor 0.1 as for the two-sphere tables,
    # benchmarks/cases/two_sphere.py; measured error 1.8e-5).  A wrong image
    # system (Blake) changes these by 1e-2..1 at this height.
    tab = load_table("sphere_wall_resistance_GCB1967.csv")
    k = int(np.argmin(np.abs(tab["h_over_a"] - 1.5431)))
    h = float(tab["h_over_a"][k])
    r = sphere_resistance(2, h)
    R, G = r["R"], r["G"]
    assert R[0, 0] / (6 * PI) == pytest.approx(tab["Ft"][k], rel=1e-3)
    assert R[2, 2] / (8 * PI) == pytest.approx(tab["Tr"][k], rel=1e-3)
    assert -R[1, 1] / (6 * PI) == pytest.approx(tab["Brenner_lambda_series_computed"][k],
                                                rel=1e-3)
    assert G[0] / (6 * PI * h) == pytest.approx(tab["Fs"][k], rel=1e-3)
    assert -G[2] / (4 * PI) == pytest.approx(tab["Ts"][k], rel=1e-3)
    assert abs(-R[2, 0] / (8 * PI) - tab["Tt"][k]) < 1e-4
    assert abs(-R[0, 2] / (6 * PI) - tab["Fr"][k]) < 1e-4


# --------------------------------------------------------------------------- two spheres
def test_two_spheres_resistance_table_s25() -> None:
    # Exact two-sphere functions (Lamb's-solution code, table A) at s = 2.5, mesh level 1:
    # the level-1 error is ≤ 8e-4 at s = 2.1 (measured), smaller at 2.5, so 2e-3 leaves
    # the mesh error's scatter; the full table at ≤ 1e-3 extrapolated is a slow test.
    # Normalisation: Kim & Karrila, hydrodynamic force = −(6π XA11 U1 + 6π XA12 U2), and
    # T1 = 4π YB12 (d × U2)·... with d = e_x from sphere 1 to 2 (here R[Tz1, Uy2] = 4π YB12).
    from reference.two_sphere import resistance_function as rf

    s = 2.5
    R = pair_resistance(s, 1)
    got = {"XA11": -R[0, 0] / (6 * PI), "XA12": -R[0, 3] / (6 * PI),
           "YA11": -R[1, 1] / (6 * PI), "YA12": -R[1, 4] / (6 * PI),
           "YB11": R[2, 1] / (4 * PI), "YB12": R[2, 4] / (4 * PI),
           "YC11": -R[2, 2] / (8 * PI), "YC12": -R[2, 5] / (8 * PI)}
    for name, v in got.items():
        assert v == pytest.approx(float(rf(name, s)[0]), rel=2e-3), name


# --------------------------------------------------------------------------------- chains
def test_doublet_chain_in_shear_exact() -> None:
    # Exact rigid doublet at s = 2.1 from the two-sphere functions: Ω(θ) = −½(1 − B cos 2θ),
    # B = −R_s/R_r (reference.two_sphere.doublet_coefficients).  Level 1 is within 1e-4
    # (measured 4e-5 at θ = 0); 5e-4 allows for the mesh error's scatter.  At θ = π/4
    # Ω = −1/2 exactly for any Jeffery-like body.  The centroid stays at rest (U = V = 0
    # by point symmetry, to the mesh asymmetry ~1e-4).  A rigid-mode velocity about the
    # wrong point, or a stray wall, fails at O(1e-2).
    s = 2.1
    rr, rs = doublet_coefficients(s)
    B = float(-rs[0] / rr[0])
    U, V, W = chain_in_shear(2, s, 0.0, mesh_level=1)
    assert W == pytest.approx(-0.5 * (1 - B), rel=5e-4)
    assert abs(U) < 1e-3 and abs(V) < 1e-3
    U, V, W = chain_in_shear(2, s, PI / 4, mesh_level=1)
    assert W == pytest.approx(-0.5, rel=5e-4)


def test_chain_near_wall_translates_slower_than_flow() -> None:
    # A single sphere (N = 1 chain) at height 3 in wall-bounded shear: Goldman, Cox &
    # Brenner (1967) give U/(γ̇ h) and Ω/γ̇ of the free sphere from (Ft, Fr, Tt, Tr, Fs, Ts)
    # by force and torque balance; compare to 2e-3 at level 1 (the table is 5 digits, the
    # interpolation in h/a between rows is not needed: h = 3.7622 is a table row).
    tab = load_table("sphere_wall_resistance_GCB1967.csv")
    k = int(np.argmin(np.abs(tab["h_over_a"] - 3.7622)))
    h = float(tab["h_over_a"][k])
    Ft, Tt, Fr, Tr, Fs, Ts = (float(tab[c][k]) for c in ("Ft", "Tt", "Fr", "Tr", "Fs", "Ts"))
    # GCB frame (normal z, rotation about y) -> ours (normal y, rotation about z: Ω_z = −Ω_y)
    # 6π(U Ft + Ω_y Fr) + 6π h Fs = 0,  8π(U Tt + Ω_y Tr) + 4π Ts = 0
    A = np.array([[6 * PI * Ft, 6 * PI * Fr], [8 * PI * Tt, 8 * PI * Tr]])
    U_ref, Oy = np.linalg.solve(A, [-6 * PI * h * Fs, -4 * PI * Ts])
    U, V, W = chain_in_shear(1, 2.5, 0.0, height=h, mesh_level=1)
    assert U == pytest.approx(U_ref, rel=2e-3)
    assert W == pytest.approx(-Oy, rel=2e-3)
    assert abs(V) < 1e-4 * abs(U)     # no lift in Stokes flow (symmetry)


def test_chain_far_above_wall_tends_to_unbounded() -> None:
    # Exact limit: far from the wall the chain moves with the local flow, U = γ̇h, V = 0,
    # with Ω of the unbounded chain; the wall corrections are O((a/h)³) ≈ 4e-5 at h = 30
    # (the 1e-3 bound leaves the level-0 mesh difference between the two runs, whose
    # wall-graded meshes are identical here: no sphere is within 1.5 a of the wall).  A
    # u∞ not evaluated at the true heights, or Blake's images placed at +y, fail at O(1).
    h = 30.0
    U, V, W = chain_in_shear(2, 2.1, 0.5 * PI, height=h, mesh_level=0)
    _, _, W0 = chain_in_shear(2, 2.1, 0.5 * PI, mesh_level=0)
    assert U / h == pytest.approx(1.0, rel=1e-3)
    assert abs(V) < 1e-3
    assert W == pytest.approx(W0, rel=1e-3)


# ------------------------------------------------------------------------------ spheroid
def test_spheroid_jeffery_ar2_level1() -> None:
    # Jeffery (1922): Ω = −(r² sin²θ + cos²θ)/(r² + 1).  a_r = 2 at θ = π/2, level 1:
    # measured error 2.4e-5; 2e-4 allows mesh scatter.  The extrapolated ≤ 1e-4 check at
    # θ = 0, π/4, π/2 for a_r = 2 and 4 is the slow test.  A spheroid dilated along the
    # wrong axis gives Ω = −r²/(r²+1)... at θ = 0 instead, off by O(1).
    r = 2.0
    om = spheroid_in_shear(r, 0.5 * PI, 1)["U"][2]
    assert om == pytest.approx(-r * r / (r * r + 1), rel=2e-4)


# ------------------------------------------------------------------------------ slow ones
@pytest.mark.slow
@pytest.mark.parametrize("r", [2.0, 4.0])
def test_spheroid_jeffery_extrapolated(r: float) -> None:
    # Issue bound ≤ 1e-4 after extrapolation (levels 0–2; measured ≤ 4e-5 at level 2).
    for th in (0.0, 0.25 * PI, 0.5 * PI):
        ref = -(r * r * math.sin(th) ** 2 + math.cos(th) ** 2) / (r * r + 1)
        e = richardson([spheroid_in_shear(r, th, lv)["U"][2] for lv in (0, 1, 2)])
        assert abs(e.value / ref - 1) < 1e-4, (r, th, e)


@pytest.mark.slow
def test_sphere_wall_full_table() -> None:
    # GCB (1967) / Brenner (1961) for h/a = 1.1276 … 10.07: ≤ 1e-3 (issue bound) for the
    # diagonal coefficients and the fixed-sphere force/torque, extrapolated over levels
    # 1–3; couplings Tt, Fr (values 9e-6 … 0.1) to 1e-3 absolute on the unit scale of the
    # normalised coefficients (their relative error is dominated by mesh-asymmetry noise
    # ~2e-5 at h/a = 10 where Tt = 9e-6): relative with the absolute floor 0.1 of the
    # two-sphere tables (benchmarks/cases/two_sphere.py), i.e. 1e-4 absolute.
    tab = load_table("sphere_wall_resistance_GCB1967.csv")
    for k, h in enumerate(tab["h_over_a"]):
        if not (1.12 < h < 11):
            continue
        rs = [sphere_resistance(lv, float(h)) for lv in (1, 2, 3)]

        def ex(fn, rs=rs):  # noqa: ANN001, ANN202
            return richardson([fn(r) for r in rs]).value

        assert ex(lambda r: r["R"][0, 0] / (6 * PI)) == pytest.approx(tab["Ft"][k], rel=1e-3)
        assert ex(lambda r: r["R"][2, 2] / (8 * PI)) == pytest.approx(tab["Tr"][k], rel=1e-3)
        assert ex(lambda r: -r["R"][1, 1] / (6 * PI)) == pytest.approx(
            tab["Brenner_lambda_series_computed"][k], rel=1e-3)
        assert ex(lambda r, h=h: r["G"][0] / (6 * PI * h)) == pytest.approx(tab["Fs"][k],
                                                                           rel=1e-3)
        assert ex(lambda r: -r["G"][2] / (4 * PI)) == pytest.approx(tab["Ts"][k], rel=1e-3)
        assert abs(ex(lambda r: -r["R"][2, 0] / (8 * PI)) - tab["Tt"][k]) < 1e-4
        assert abs(ex(lambda r: -r["R"][0, 2] / (6 * PI)) - tab["Fr"][k]) < 1e-4


@pytest.mark.slow
@pytest.mark.parametrize("s", [2.1, 2.5, 3.0, 4.0])
def test_two_spheres_table_extrapolated(s: float) -> None:
    # Issue bound ≤ 1e-3 for s = 2.1 … 4 (measured ≤ 2e-4 at level 2, s = 2.1); even
    # parity gives XA, YA, YB, YC, odd parity XC (rotation about the line of centres).
    from reference.two_sphere import resistance_function as rf

    Re = [pair_resistance(s, lv) for lv in (0, 1, 2)]
    Ro = [pair_resistance(s, lv, parity="odd") for lv in (0, 1, 2)]
    picks = {"XA11": (Re, 0, 0, -6), "XA12": (Re, 0, 3, -6), "YA11": (Re, 1, 1, -6),
             "YA12": (Re, 1, 4, -6), "YB11": (Re, 2, 1, 4), "YB12": (Re, 2, 4, 4),
             "YC11": (Re, 2, 2, -8), "YC12": (Re, 2, 5, -8), "XC11": (Ro, 1, 1, -8),
             "XC12": (Ro, 1, 4, -8)}
    for name, (Rs, i, j, c) in picks.items():
        e = richardson([R[i, j] / (c * PI) for R in Rs])
        ref = float(rf(name, s)[0])
        # relative with the project's absolute floor 0.1 (benchmarks/cases/two_sphere.py):
        # YB11(s = 4) = −0.020 is a coupling known to ~2e-5 absolute (mesh asymmetry)
        assert abs(e.value - ref) <= 1e-3 * max(abs(ref), 0.1), name
