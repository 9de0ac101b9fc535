"""Reciprocity (R = Rᵀ) checked with code that can fail.

``sd.nearfield.lubrication._assemble_pair`` writes only the lower blocks (F←U, T←U, T←W, S←U, S←W,
S←E) and mirrors them onto the upper ones, and ``sd.dynamics.linalg.spd_inverse`` mirrors the
triangle LAPACK fills, so |R − Rᵀ| = 0 holds by construction there and checks nothing.
This file checks reciprocity without mirroring:

* an independent pair builder (below, numpy only) writes EVERY block of the 22 × 22 pair
  matrix from its own tensor formula (Kim & Karrila 1991 ch. 11, Jeffrey & Onishi 1984,
  Jeffrey 1992), the upper ones (F←W = B̃, F←E = G̃, T←E = H̃) included, with the unit vector
  d from sphere 1 to sphere 2 held fixed and the 2↔1 relabelling done on the functions
  (JO 1984: Y^B, X^G, Y^G change sign, the others do not), i.e. a different route from
  sd's (which flips e for the second row of spheres);
* the far-field mobility is inverted by LU (not Cholesky), and the mirrored columns of
  ``sd.farfield.mobility.grand_mobility`` (U←T, U←S, Ω←S, written there as transposes of Ω←F, E←F,
  E←T) are compared with the singularity fields written out here.

Round-off tolerances: entries are sums of at most ~30 products of O(1) numbers, so the
builders agree to a few ulps of max|R|; 1e-13 relative leaves a factor ~50.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg as sla

import sd
from benchmarks.cases.sd_core import unmirrored_resistance
from reference.pair_tensors import BASIS, EPS, SWAP, independent_pair_matrix
from sd.dynamics.linalg import spd_inverse
from sd.dynamics.solver import grand_resistance
from sd.farfield.ewald import EwaldOperator, ewald_mobility
from sd.farfield.mobility import grand_mobility
from sd.nearfield import lubrication as lub
from sd.nearfield import resistance_functions as rf

ROUND = 1e-13  # relative to max|entry|: a few ulps of ~30-term sums (see module docstring)

# ---------------------------------------------------------------------------------------
# independent pair builder
# ---------------------------------------------------------------------------------------

def _unit(rng: np.random.Generator) -> np.ndarray:
    e = rng.normal(size=3)
    return e / np.linalg.norm(e)


def _rel_asym(R: np.ndarray) -> float:
    return float(np.abs(R - R.T).max() / np.abs(R).max())


# ---------------------------------------------------------------------------------------
# (1) the pair matrix
# ---------------------------------------------------------------------------------------


def test_basis_is_the_conventions_basis() -> None:
    np.testing.assert_array_equal(BASIS, sd.farfield.mobility.BASIS)


def test_independent_builder_is_reciprocal(rng: np.random.Generator) -> None:
    """(i) R = Rᵀ of the builder: its upper formulas against its lower ones (random
    functions, so no cancellation between families can hide a wrong term)."""
    for _ in range(20):
        R = independent_pair_matrix(rng.uniform(2.0, 6.0) * _unit(rng), rng.normal(size=22))
        assert _rel_asym(R) < ROUND


def test_sd_pair_matrix_equals_independent_builder(rng: np.random.Generator) -> None:
    """(ii) sd.nearfield.lubrication.pair_resistance_from_scalars == the independent builder, with
    random functions and directions (every block, the mirrored upper ones included)."""
    for _ in range(20):
        r = rng.uniform(2.0, 6.0) * _unit(rng)
        f = rng.normal(size=22)
        R_sd = lub.pair_resistance_from_scalars(r, f)
        R_in = independent_pair_matrix(r, f)
        assert np.abs(R_sd - R_in).max() < ROUND * np.abs(R_in).max()


def test_sphere_relabelling(rng: np.random.Generator) -> None:
    """(iii) R(−r) with sphere labels swapped equals R(r), for both builders."""
    for _ in range(10):
        r = rng.uniform(2.0, 6.0) * _unit(rng)
        f = rng.normal(size=22)
        for build in (independent_pair_matrix, lub.pair_resistance_from_scalars):
            R = build(r, f)
            Rm = build(-r, f)[np.ix_(SWAP, SWAP)]
            assert np.abs(Rm - R).max() < ROUND * np.abs(R).max()


def test_exact_pair_matrix_equals_independent_builder(rng: np.random.Generator) -> None:
    """The same with the real two-sphere functions, near contact and far apart."""
    for s in (2.0001, 2.01, 2.5, 4.0):
        r = s * _unit(rng)
        f = rf.resistance_scalars(s)
        R_in = independent_pair_matrix(r, f)
        assert np.abs(lub.pair_resistance(r) - R_in).max() < ROUND * np.abs(R_in).max()
        assert _rel_asym(R_in) < ROUND
        assert np.linalg.eigvalsh(0.5 * (R_in + R_in.T)).min() > 0.0


def test_mutations_are_caught(rng: np.random.Generator) -> None:
    """The new checks fail where the old one passed.

    (a) A sign bug in the Y^B term of sd's lower T←U block propagates, by mirroring, to
        the F←W block: the old check |R − Rᵀ| = 0 still passes, the comparison with the
        independent builder fails by O(1).
    (b) One sign flipped in the builder's own upper formulas breaks its reciprocity (i).
    """
    r = 2.3 * _unit(rng)
    f = rng.normal(size=22)
    R = lub.pair_resistance_from_scalars(r, f)
    bad = R.copy()
    bad[6:12, 0:6] *= -1.0  # T <- U: the Y^B terms (the block holds nothing else)
    bad[0:6, 6:12] *= -1.0  # and its mirror F <- W
    R_in = independent_pair_matrix(r, f)
    assert _rel_asym(bad) < ROUND  # the old check: passes on the bug (round-off only)
    assert np.abs(bad - R_in).max() > 0.05 * np.abs(R_in).max()  # the new one fails
    for which in ("Bt", "Gt", "Ht"):
        assert _rel_asym(independent_pair_matrix(r, f, flip=which)) > 0.01, which


# ---------------------------------------------------------------------------------------
# (2) the far-field mobility and its general (LU) inverse
# ---------------------------------------------------------------------------------------


def _random_positions(rng: np.random.Generator, n: int, L: float, dmin: float,
                      box: np.ndarray | None = None) -> np.ndarray:
    pts: list[np.ndarray] = []
    while len(pts) < n:
        p = rng.uniform(0.0, L, 3)
        ok = True
        for q in pts:
            dv = p - q
            if box is not None:
                dv -= box * np.round(dv / box)
            if np.linalg.norm(dv) < dmin:
                ok = False
                break
        if ok:
            pts.append(p)
    return np.array(pts)


def _lu_inverse(M: np.ndarray) -> np.ndarray:
    lu = sla.lu_factor(M)
    return sla.lu_solve(lu, np.eye(M.shape[0]))


def _singularity_columns(r: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """U←T (3×3), U←S (3×5), Ω←S (3×5) at sphere α from sphere β, r = x_α − x_β.

    Fields of a rotlet and a stresslet exerted on the fluid, with Faxén's laws
    (Durlofsky, Brady & Bossis 1987), differentiated by hand:
      u_T = T × r / 8πr³ (harmonic, so U = u_T);
      u_S = −(1 + ∇²/10) ∂_k J_ij S_jk / 8π with ∂_k J_ij S_jk = −3 r_i (r·S·r)/r⁵ and
      ∇²∂_k J_ij S_jk = −12 (S r)_i/r⁵ + 30 r_i (r·S·r)/r⁷;
      U = (1 + ∇²/6) u_S = [3 r (rSr)/r⁵ + (16/5) S r/r⁵ − 8 r (rSr)/r⁷] / 8π;
      Ω = ½∇ × u_S = 3 (S r) × r / 8πr⁵ (the ∇² part is a gradient).
    """
    R = float(np.linalg.norm(r))
    UT = np.einsum("ijk,k->ij", EPS, r) / (8 * math.pi * R**3)
    US = np.zeros((3, 5))
    WS = np.zeros((3, 5))
    for n in range(5):
        Sr = BASIS[n] @ r
        rSr = float(r @ Sr)
        US[:, n] = (3 * r * rSr / R**5 + 3.2 * Sr / R**5 - 8 * r * rSr / R**7) / (8 * math.pi)
        WS[:, n] = 3 * np.cross(Sr, r) / (8 * math.pi * R**5)
    return UT, US, WS


def test_grand_mobility_mirrored_columns_against_singularity_fields(rng) -> None:
    """sd.farfield.mobility builds M_αβ and M_βα separately (from r and −r), so its symmetry is a
    real comparison for U←F, but inside each block U←T, U←S, Ω←S are written as
    (±) transposes of Ω←F, E←F, E←T.  Those columns are checked here against the
    fields written out above (a wrong g_x, g_y or h, or a wrong mirror sign, fails);
    the slow test_mobility.py::test_blocks_against_symbolic_faxen_derivation does all
    columns with sympy."""
    x = _random_positions(rng, 6, 8.0, 2.05)
    n = len(x)
    M = grand_mobility(x)
    scale = np.abs(M).max()
    for a in range(n):
        for b in range(n):
            if a == b:
                continue
            UT, US, WS = _singularity_columns(x[a] - x[b])
            Ua, Wa = slice(3 * a, 3 * a + 3), slice(3 * n + 3 * a, 3 * n + 3 * a + 3)
            Tb = slice(3 * n + 3 * b, 3 * n + 3 * b + 3)
            Sb = slice(6 * n + 5 * b, 6 * n + 5 * b + 5)
            assert np.abs(M[Ua, Tb] - UT).max() < ROUND * scale
            assert np.abs(M[Ua, Sb] - US).max() < ROUND * scale
            assert np.abs(M[Wa, Sb] - WS).max() < ROUND * scale
    # symmetry (information beyond the columns above: E←S is symmetric by its form)
    assert _rel_asym(M) < ROUND


@pytest.mark.parametrize("periodic", [False, True])
def test_far_field_lu_inverse_symmetric_and_equal_to_cholesky(rng, periodic: bool) -> None:
    """M∞ (unbounded or Ewald) and its LU inverse are symmetric; spd_inverse (Cholesky,
    one triangle mirrored) equals the LU inverse — a wrong triangle or a lost row of the
    mirror in sd.dynamics.linalg fails.

    The Ewald M is symmetric by construction (real-space blocks written twice, reciprocal
    part G Gᵀ): its symmetry is information.  What can fail there is the ξ-independence
    of the mirrored U←S columns, checked last: the real-space share (mirrored) changes
    with ξ, the reciprocal share (from c_F, c_S) does not mirror anything.
    Tolerance of the inverses: LU's backward error, n ε cond(M) ≈ 200 · 2e-16 · 1e2,
    relative to max|R|; 1e-11 is the bound used.
    """
    box = np.array([13.0, 14.0, 15.0]) if periodic else None
    x = _random_positions(rng, 18, 12.0, 2.05, box)
    M = ewald_mobility(x, box, tol=1e-8) if periodic else grand_mobility(x)
    assert _rel_asym(M) < ROUND  # information (see docstring)
    R = _lu_inverse(M)
    assert _rel_asym(R) < 1e-11
    assert np.abs(spd_inverse(M) - R).max() < 1e-11 * np.abs(R).max()
    if periodic:
        n = len(x)
        M2 = EwaldOperator(box, tol=1e-8, xi=0.6 * EwaldOperator(box, tol=1e-8).xi).matrix(x)
        U, S = slice(0, 3 * n), slice(6 * n, 11 * n)
        # requested accuracy 1e-8 (relative to 1/6π ≈ max|M|) at each ξ; 10× margin.
        # Measured 7e-10; a wrong sign of the real-space mirror changes U←S by O(1e-3)
        assert np.abs(M2[U, S] - M[U, S]).max() < 1e-7 * np.abs(M).max()
        assert np.abs(M2[S, U] - M[S, U]).max() < 1e-7 * np.abs(M).max()


@pytest.mark.parametrize("periodic", [False, True])
def test_lubricated_resistance_without_mirroring(rng, periodic: bool) -> None:
    """R = LU⁻¹(M∞) + Σ unmirrored (R2B − R2B∞) is symmetric and positive definite, and
    sd's grand_resistance (Cholesky + mirrored pair blocks + spline far-field table)
    equals it.

    Tolerances: symmetry 1e-11 relative (LU round-off, as above).  sd vs independent,
    5e-8 relative to max|R|: sd interpolates R2B∞ from a spline table, the independent
    sum inverts the pair mobility directly; the spline error is 1e-9 of max(|f|, 1)
    (lub.far_table_interpolation_error(4.5), measured) with |f∞| ≤ 2.2, times ≤ 25
    (prefactor 20π/3 and basis factors) and ≤ 6 pairs a sphere, over max|R| ≥ 6π:
    2e-8.  Measured 2.6e-10 (unbounded), 1.7e-10 (periodic).
    """
    L = 16.0
    pts: list[np.ndarray] = []
    while len(pts) < 20:
        p = rng.uniform(0.0, L, 2)
        if all(np.linalg.norm(((p - q) + L / 2) % L - L / 2) >= 2.001 for q in pts):
            pts.append(p)
    box = sd.Box(L, L, 12.0) if periodic else None
    system = sd.System(spheres=[sd.Sphere(center=tuple(p)) for p in pts], box=box,
                       monolayer=False)
    x = system.sphere_positions()
    n = len(x)
    assert np.array_equal(sd.bodies.rigid.active_index(n, False), np.arange(11 * n))
    bl = None if box is None else np.asarray(box.lengths, dtype=float)
    R_in = unmirrored_resistance(x, bl, system.lubrication_cutoff, system.lubrication_floor)
    assert _rel_asym(R_in) < 1e-11
    sla.cholesky(0.5 * (R_in + R_in.T))  # positive definite (raises otherwise)
    R_sd = grand_resistance(system, x, lubrication=True)
    assert np.abs(R_sd - R_in).max() < 5e-8 * np.abs(R_in).max()
