"""``sd.bodies.exact_body``: the exact grand resistance of an isolated rigid sphere chain.

Independent references only: the single sphere (6π, 8π, 20π/3 exactly), the two-sphere
resistance functions and the touching-doublet constant of ``reference.two_sphere``, and the
shipped 3-D BEM table ``reference/data/bem_chains.json`` (``reference.bem.tables``; a
different formulation, mesh and quadrature).  Every tolerance is the reference's stated
accuracy or a measured convergence error of ``sd.bodies.exact_body``
(docs/exact_body_notes.md), never the size of the difference it tests.  Fast tests use
low resolutions (the method converges spectrally: levels 2, 4 and 8 agree to ~1e-10 for
N = 2, 8 at s = 2 and 2.05).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from reference import two_sphere as ts
from reference.bem import tables as bt
from sd.bodies import exact_body as eb

PI = math.pi
#: relative accuracy floor of the BEM table (its header: level-independent quadrature error)
BEM_FLOOR = 5e-5
#: BASIS components of E∞ of u∞ = y e_x in the body frame at θ = 0 (b3 = (xy + yx)/√2)
E_SHEAR = np.array([0.0, 0.0, 1.0 / math.sqrt(2.0), 0.0, 0.0])


@pytest.fixture(scope="module")
def table() -> bt.Tables:
    return bt.load()


def _level(n_spheres: int, spacing: float, n: int = 2) -> np.ndarray:
    return eb.resistance_at_level(n_spheres, spacing, n)["R"]


def test_single_sphere_exact() -> None:
    # The single-layer density of a sphere in rigid motion or strain is a low-degree
    # polynomial on the sphere, so only quadrature error remains: measured ≤ 1e-10
    # relative at 2, 4, 8 panels; 1e-8 allows for other BLAS/numba round-off.
    R = _level(1, 2.0, 2)
    exact = np.diag([6 * PI] * 3 + [8 * PI] * 3 + [20 * PI / 3] * 5)
    assert np.max(np.abs(R - exact)) <= 1e-8 * 8 * PI


@pytest.mark.parametrize("spacing", [2.05, 2.5, 3.0])
def test_doublet_vs_two_sphere_functions(spacing: float) -> None:
    # Wilson's Lamb-solution table (s ≥ 2.02) and the Jeffrey–Onishi series agree to
    # ~1e-7 for s ≥ 2.1 (reference/data/README.md); the cubic spline in log(s − 2) between
    # rows (Δs ≤ 0.05 here) adds well under 1e-7.  exact_body's own level-to-level change
    # is ≤ 1e-9 here.  Tolerance 1e-6 relative covers the reference.
    R = _level(2, spacing)
    f = {n: float(ts.resistance_function(n, spacing)[0])
         for n in ("XA11", "XA12", "YA11", "YA12", "XC11", "XC12")}
    rr, rs = ts.doublet_coefficients(spacing)
    pairs = [
        (R[0, 0], 12 * PI * (f["XA11"] + f["XA12"])),  # axial translation
        (R[1, 1], 12 * PI * (f["YA11"] + f["YA12"])),  # transverse translation
        (R[3, 3], 16 * PI * (f["XC11"] + f["XC12"])),  # spin about the axis
        (R[5, 5], float(rr[0])),  # tumbling rotation R_r about the centre
        (-math.sqrt(2.0) * R[5, 8], float(rs[0])),  # strain–torque coupling R_s
    ]
    for got, exact in pairs:
        assert abs(got / exact - 1.0) <= 1e-6, (got, exact)


def test_touching_doublet_constant() -> None:
    # reference.two_sphere.doublet_bretherton fits the near-contact forms of the table
    # below s = 2.001; the README rates the table's rows below s = 2.02 as good to 0.1 %
    # (1e-3).  exact_body at s = 2 is converged to ~1e-10 (levels 2, 4, 8).
    b_ref, _ = ts.doublet_bretherton()
    b = eb.jeffery_b(_level(2, 2.0))
    assert abs(b / b_ref - 1.0) <= 1e-3
    T = 4 * PI / math.sqrt(1 - b * b)
    assert abs(T / ts.doublet_period() - 1.0) <= 1e-3


def test_symmetry_and_positive_definite() -> None:
    # Structure of a fore-aft symmetric body of revolution about x (D∞h): no force
    # couplings to rotation or strain, equal transverse blocks; the raw Nyström matrix is
    # symmetric to its discretisation error (measured ≤ 1e-11 relative at level 2 for
    # N ≤ 8; 1e-8 allows round-off), and R is positive definite.
    out = eb.resistance_at_level(4, 2.0, 2)
    R = out["R"]
    assert out["asymmetry"] <= 1e-8
    scale = np.max(np.abs(R))
    assert np.max(np.abs(R[:3, 3:])) <= 1e-9 * scale
    assert abs(R[1, 1] - R[2, 2]) <= 1e-9 * scale and abs(R[4, 4] - R[5, 5]) <= 1e-9 * scale
    assert np.min(np.linalg.eigvalsh(R)) > 0.0


def test_isolated_body_resistance_api_and_cache(tmp_path, monkeypatch) -> None:
    # The public entry point: extrapolated record, block properties, on-disk cache.
    monkeypatch.setenv("SDFIBER_CACHE_DIR", str(tmp_path))
    r1 = eb.isolated_body_resistance(2, 2.05, resolution=1)
    assert r1.R.shape == (11, 11) and np.allclose(r1.R, r1.R.T)
    assert r1.FU.shape == (6, 6) and r1.FE.shape == (6, 5)
    assert r1.SU.shape == (5, 6) and r1.SE.shape == (5, 5)
    assert r1.min_eigenvalue > 0 and r1.levels == (1, 2, 4)
    assert list(tmp_path.glob("exact_body_N2-*.npz")), "no cache file written"
    r2 = eb.isolated_body_resistance(2, 2.05, resolution=1)
    np.testing.assert_array_equal(r1.R, r2.R)
    # the error estimate is an upper bound of the level changes (levels agree to ~1e-9)
    assert np.all(r1.error <= 1e-6 * np.max(np.abs(r1.R)))


@pytest.mark.parametrize(("n_spheres", "spacing"), [(3, 2.05), (4, 2.5)])
def test_chain_vs_bem(table: bt.Tables, n_spheres: int, spacing: float) -> None:
    # Ω(0) and Ω(90°) of the free chain against the BEM table: tolerance the row's
    # Richardson error estimate plus the table's relative accuracy floor (5e-5, header),
    # plus exact_body's level-to-level change (≤ 1e-9 relative, measured).
    row = table.free_row(n_spheres, spacing)
    R = _level(n_spheres, spacing)
    b = eb.jeffery_b(R)
    for key, omega in (("omega_0", -0.5 * (1 - b)), ("omega_90", -0.5 * (1 + b))):
        ref = row[key]
        tol = ref["error_estimate"] + BEM_FLOOR * abs(ref["value"])
        assert abs(omega - ref["value"]) <= tol, (key, omega, ref)


@pytest.mark.slow
@pytest.mark.parametrize("spacing", [2.05, 2.1, 2.5, 3.0])
@pytest.mark.parametrize("n_spheres", [2, 3, 4, 6, 8])
def test_all_chains_vs_bem(table: bt.Tables, n_spheres: int, spacing: float) -> None:
    # Every free row of the BEM table, with the default (extrapolated) resolution;
    # tolerance as in test_chain_vs_bem plus the extrapolation error estimate of B.
    row = table.free_row(n_spheres, spacing)
    body = eb.isolated_body_resistance(n_spheres, spacing)
    b = body.jeffery_b()
    R55, R58 = body.R[5, 5], body.R[5, 8]
    db = math.sqrt(2) * (body.error[5, 8] / abs(R55) + abs(R58) * body.error[5, 5] / R55**2)
    for key, omega in (("omega_0", -0.5 * (1 - b)), ("omega_90", -0.5 * (1 + b))):
        ref = row[key]
        tol = ref["error_estimate"] + BEM_FLOOR * abs(ref["value"]) + 0.5 * db
        assert abs(omega - ref["value"]) <= tol, (key, omega, ref)
    assert abs(body.period() / bt.period(row["omega_0"]["value"], row["omega_90"]["value"])
               - 1) <= 2 * bt.period_error(row) + BEM_FLOOR + db


@pytest.mark.slow
@pytest.mark.parametrize(("n_spheres", "spacing"), [(3, 2.5), (3, 2.05)])
def test_free_stresslet_vs_bem(n_spheres: int, spacing: float) -> None:
    # Stresslet of the free chain at θ = 0 against a direct BEM solve (levels 1-3,
    # Richardson): tolerance the BEM's Richardson step plus its accuracy floor.
    from reference.bem.problems import chain_centers, richardson, rigid_in_shear, sphere_meshes

    vals = []
    for lv in (1, 2, 3):
        cen = chain_centers(n_spheres, spacing, 0.0, (0.0, 0.0))
        res = rigid_in_shear(sphere_meshes(cen, lv, False), cen.mean(axis=0), False, 1.0)
        vals.append(float(res["S"][0, 1]))  # the fluid's stresslet on the body
    ref = richardson(vals)
    S = eb.free_stresslet(_level(n_spheres, spacing), E_SHEAR)  # body on the fluid
    sxy = -S[2] / math.sqrt(2.0)
    assert abs(sxy - ref.value) <= ref.error_estimate + BEM_FLOOR * abs(ref.value)
