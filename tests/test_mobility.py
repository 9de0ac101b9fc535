"""Far-field FTS grand mobility M_inf against exact results.

References: Stokes drag / rotation / stresslet of one sphere (exact); the exact
two-sphere mobility functions from a Lamb's-solution code (Wilson 2013, table in
../shared/reference-data, Kim & Karrila normalisation); Batchelor & Green (1972)
far-field relative-motion functions A(r) = 5/r³ − 8/r⁵ + O(r⁻⁶), B(r) = 16/(3r⁵) + O(r⁻⁶);
and (slow) a symbolic re-derivation of every block from the Faxén laws.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from sd.farfield.mobility import BASIS, grand_mobility, pair_block, self_block, sym_to_vec
from tests.conftest import random_configuration, reference_data_dir


def test_basis_orthonormal_symmetric_traceless() -> None:
    G = np.einsum("mij,nij->mn", BASIS, BASIS)
    np.testing.assert_allclose(G, np.eye(5), atol=1e-15)
    np.testing.assert_allclose(BASIS, BASIS.transpose(0, 2, 1), atol=0)
    np.testing.assert_allclose(np.einsum("mii->m", BASIS), 0, atol=1e-15)


def test_single_sphere_self_mobility() -> None:
    """Stokes: U = F/6π, Ω = T/8π, rigid sphere in strain: S = (20/3)π E (a = μ = 1)."""
    B = self_block()
    np.testing.assert_allclose(np.diag(B)[:3], 1 / (6 * math.pi), rtol=1e-15)
    np.testing.assert_allclose(np.diag(B)[3:6], 1 / (8 * math.pi), rtol=1e-15)
    np.testing.assert_allclose(np.diag(B)[6:], 3 / (20 * math.pi), rtol=1e-15)


@pytest.mark.parametrize("planar", [False, True])
def test_symmetric_positive_definite(rng: np.random.Generator, planar: bool) -> None:
    for _ in range(4):
        x = random_configuration(25, 14.0, rng, planar=planar, min_dist=2.0001)
        M = grand_mobility(x)
        # symmetry is exact by construction up to round-off of the pair formulas
        np.testing.assert_allclose(M, M.T, atol=1e-15)
        assert np.linalg.eigvalsh(M).min() > 0.0


def _table(name: str) -> dict[str, np.ndarray]:
    path = reference_data_dir() / name
    if not path.is_file():
        pytest.skip(f"reference table {path} not available")
    rows = [ln for ln in path.read_text().splitlines() if ln and not ln.startswith("#")]
    head = rows[0].split(",")
    vals = np.array([[float(v) if v else np.nan for v in r.split(",")] for r in rows[1:]])
    return {h: vals[:, i] for i, h in enumerate(head)}


def _kk_abc(s: float) -> dict[str, float]:
    """Pair a, b, c mobility functions of sd in Kim & Karrila normalisation.

    Sphere 1 at the origin, sphere 2 at +s ẑ (d = x2 − x1 = ẑ); block rows are
    sphere 1, columns sphere 2, i.e. r = x1 − x2 = −s ẑ.
    """
    B = pair_block(np.array([0.0, 0.0, -s]))
    pi = math.pi
    return {
        "xa12": B[2, 2] * 6 * pi,
        "ya12": B[0, 0] * 6 * pi,
        "yb12": B[3, 1] * 4 * pi,  # Ω_x of 1 from F_y of 2: b_ij = y^b ε_ijk d_k
        "xc12": B[5, 5] * 8 * pi,
        "yc12": B[3, 3] * 8 * pi,
    }


def test_pair_mobility_matches_exact_far_field() -> None:
    """Rotne–Prager pair terms are the exact two-sphere functions to O(s^-4) and beyond.

    The far-field series of Jeffrey & Onishi (1984) start with exactly the RPY terms
    (x^a_12 = 3/2s − 1/s³, y^a_12 = 3/4s + 1/2s³, y^b_12 = −1/2s², x^c_12 = 1/s³,
    y^c_12 = −1/2s³); so the difference from the exact Lamb's-solution table must
    decay at least like s^-4 — a wrong 1/s, 1/s² or 1/s³ coefficient fails this.
    """
    tab = _table("two_sphere_mobility_equal.csv")
    sel = tab["s"] >= 3.0
    s = tab["s"][sel]
    for key in ("xa12", "ya12", "yb12", "xc12", "yc12"):
        ours = np.array([_kk_abc(v)[key] for v in s])
        diff = np.abs(ours - tab[key][sel])
        # omitted terms are O(s^-4) or smaller with O(1) coefficients
        assert np.all(diff <= s**-4), key
        slope = np.polyfit(np.log(s), np.log(diff + 1e-300), 1)[0]
        assert slope <= -3.5, (key, slope)


def test_pair_self_blocks_of_exact_functions_tend_to_one() -> None:
    """Sanity of the normalisation: the exact self functions → 1 as s grows (table)."""
    tab = _table("two_sphere_mobility_equal.csv")
    for key in ("xa11", "ya11", "xc11", "yc11"):
        assert abs(tab[key][-1] - 1.0) < 1e-2


def _batchelor_green_AB(r: float) -> tuple[float, float]:
    """A, B of two force- and torque-free spheres in pure strain from M_inf.

    Relative velocity V = U2 − U1 = E·r − [A ee + B (I − ee)]·E·r (Batchelor &
    Green 1972). Solve the FTS mobility problem with F = T = 0: the stresslets
    follow from −E∞ = M_ES S, then U = M_US S.
    """
    x = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, r]])
    M = grand_mobility(x)
    n = 2
    E = np.zeros((3, 3))
    # axial strain along the line of centres, and a shear in the x–z plane
    out = []
    for kind in ("axial", "shear"):
        E[:] = 0.0
        if kind == "axial":
            E[2, 2], E[0, 0], E[1, 1] = 1.0, -0.5, -0.5
        else:
            E[0, 2] = E[2, 0] = 1.0
        e = np.tile(sym_to_vec(E), n)
        iE = slice(6 * n, 11 * n)
        S = np.linalg.solve(M[iE, iE], -e)
        U = (M[:, iE] @ S)[: 3 * n].reshape(n, 3)
        V = U[1] - U[0]
        Er = E @ np.array([0, 0, r])
        # the mobility gives U − u∞, i.e. only the disturbance part −[A ee + B(I − ee)]·E·r
        if kind == "axial":
            out.append(-V[2] / Er[2])
        else:
            out.append(-V[0] / Er[0])
    return out[0], out[1]


def test_batchelor_green_far_field_coefficients() -> None:
    """A = 5/r³ − 8/r⁵ + O(r⁻⁶), B = 16/(3r⁵) + O(r⁻⁶) (Batchelor & Green 1972).

    These exercise the stresslet couplings (E–S and U–S blocks) with their
    Faxén corrections. The residual after the known terms must fall like r⁻⁶.
    """
    rs = np.array([10.0, 14.0, 20.0, 28.0, 40.0])
    AB = np.array([_batchelor_green_AB(r) for r in rs])
    resA = np.abs(AB[:, 0] - (5 / rs**3 - 8 / rs**5))
    resB = np.abs(AB[:, 1] - 16 / (3 * rs**5))
    for res in (resA, resB):
        slope = np.polyfit(np.log(rs), np.log(res), 1)[0]
        assert slope <= -5.5, slope


@pytest.mark.slow
def test_blocks_against_symbolic_faxen_derivation() -> None:
    """Every 11×11 pair block against sympy applied to the singularity fields.

    Independent route: the Stokeslet/rotlet/stresslet fields with Faxén operators
    (1 + ∇²/6), ½∇×, (1 + ∇²/10) differentiated symbolically (Durlofsky, Brady &
    Bossis 1987 construction), evaluated at one generic point; agreement to
    round-off (1e-14 absolute on entries of size ~1e-2).
    """
    sp = pytest.importorskip("sympy")
    x, y, z = sp.symbols("x y z", real=True)
    X = [x, y, z]
    r = sp.sqrt(x**2 + y**2 + z**2)

    def lap(f):
        return sum(sp.diff(f, v, 2) for v in X)

    J = [[sp.KroneckerDelta(i, j) / r + X[i] * X[j] / r**3 for j in range(3)] for i in range(3)]
    Bs = [sp.Matrix(BASIS[m]).applyfunc(sp.nsimplify) for m in range(5)]
    P = {x: sp.Rational(13, 10), y: sp.Rational(-7, 10), z: sp.Rational(21, 10)}
    fields = []
    for j in range(3):
        fields.append([(J[i][j] + lap(J[i][j]) / 6) / (8 * sp.pi) for i in range(3)])
    for j in range(3):
        fields.append([sum(sp.LeviCivita(i, j, k) * X[k] for k in range(3)) / (8 * sp.pi * r**3)
                       for i in range(3)])
    for m in range(5):
        col = []
        for i in range(3):
            f = sum(-sp.diff(J[i][j], X[k]) * Bs[m][j, k] for j in range(3) for k in range(3))
            f = f / (8 * sp.pi)
            col.append(f + lap(f) / 10)
        fields.append(col)
    ours = pair_block(np.array([1.3, -0.7, 2.1]))
    for c, u in enumerate(fields):
        for i in range(3):
            assert float((u[i] + lap(u[i]) / 6).subs(P)) == pytest.approx(ours[i, c], abs=1e-14)
        curl = [sp.diff(u[2], y) - sp.diff(u[1], z), sp.diff(u[0], z) - sp.diff(u[2], x),
                sp.diff(u[1], x) - sp.diff(u[0], y)]
        for i in range(3):
            assert float((curl[i] / 2).subs(P)) == pytest.approx(ours[3 + i, c], abs=1e-14)
        e = [[(sp.diff(u[i], X[j]) + sp.diff(u[j], X[i])) / 2 for j in range(3)] for i in range(3)]
        for m in range(5):
            em = sum(e[i][j] * Bs[m][i, j] for i in range(3) for j in range(3))
            assert float((em + lap(em) / 10).subs(P)) == pytest.approx(ours[6 + m, c], abs=1e-14)
