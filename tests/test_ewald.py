"""Tests of the Ewald-summed periodic far-field mobility (sd.farfield.ewald).

References used (independent of sd.farfield.ewald's own output):
* sd.farfield.mobility's unbounded pair blocks (ξ → 0 and L → ∞ limits);
* Hasimoto (1959): one sphere per cubic cell, 6πU/F = 1 − 2.837297 a/L + (4π/3)(a/L)³;
* the k = 0-omitted lattice sums of the degree-0 Fourier symbols of ΩT and tr ES (derived
  in sd.farfield.ewald's docstring): 8πΩ/T = 1 − φ, (20π/3)⟨E/S⟩ = 1 − φ for a simple cubic array;
* direct numerical quadrature of the Fourier self-constants; sympy re-derivation of the
  screened real-space scalars.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from sd.bodies.rigid import component_index
from sd.farfield.ewald import (
    EwaldOperator,
    ewald_mobility,
    real_space_block,
    real_space_coefficients,
    self_constants,
)
from sd.farfield.mobility import grand_mobility, pair_block

HASIMOTO_C1 = 2.837297479  # Hasimoto (1959) simple-cubic constant (2.837297 in Beenakker 1986)


def _config(n: int, L: np.ndarray, seed: int, dmin: float = 2.05) -> np.ndarray:
    """Random non-overlapping periodic configuration (sequential addition)."""
    rng = np.random.default_rng(seed)
    L = np.asarray(L, dtype=float)
    x = np.empty((0, 3))
    while x.shape[0] < n:
        p = rng.uniform(0, 1, 3) * L
        if x.shape[0]:
            d = x - p
            d -= L * np.round(d / L)
            if np.min(np.einsum("ij,ij->i", d, d)) < dmin**2:
                continue
        x = np.vstack([x, p])
    return x


# ---------------------------------------------------------------------------------------
# building blocks
# ---------------------------------------------------------------------------------------


def test_unscreened_real_space_is_rp_pair_block():
    # ξ = 0 removes the screening (erfc → 1, Gaussian terms ∝ ξ → 0): the real-space block
    # must be sd.farfield.mobility's pair block to round-off.
    rng = np.random.default_rng(0)
    for _ in range(5):
        r = rng.normal(size=3) * 3.0
        r *= max(1.0, 2.1 / np.linalg.norm(r))
        ref = pair_block(r)
        assert np.abs(real_space_block(r, 0.0) - ref).max() <= 1e-14 * np.abs(ref).max()


def test_screened_coefficients_match_sympy_derivation():
    # Re-derive the eleven screened scalars from dχ_real/dr = erfc(ξr) with the D = r⁻¹d/dr
    # calculus of the module docstring; round-off tolerance (closed forms, no truncation).
    sp = pytest.importorskip("sympy")
    r, xi = sp.symbols("r xi", positive=True)

    def D(f):
        return sp.diff(f, r) / r

    def lap(f):
        return sp.diff(f, r, 2) + 2 * sp.diff(f, r) / r

    chi1 = sp.erfc(xi * r) / r
    lapchi = 3 * chi1 + r**2 * D(chi1)
    lap2 = lap(lapchi)
    dpsi = chi1 + D(lapchi) / 3 + D(lap2) / 36
    w1 = D(lapchi)
    dpsi2 = chi1 + sp.Rational(4, 15) * D(lapchi) + D(lap2) / 60
    dpsi4 = chi1 + D(lapchi) / 5 + D(lap2) / 100
    A = 2 * D(dpsi4) - D(lapchi + lap2 / 5 + lap(lap2) / 100)
    B = D(D(dpsi4))
    exprs = [
        2 * dpsi + r**2 * D(dpsi),
        2 * dpsi,
        -r * D(lapchi + lap2 / 6) / 2,
        -(2 * w1 + r**2 * D(w1)) / 4,
        -w1 / 2,
        3 * r * D(dpsi2),
        sp.Rational(3, 2) * r * D(dpsi2) + r**3 * D(D(dpsi2)) / 2,
        -(r**2) * D(D(lapchi + lap2 / 10)) / 4,
        A - 2 * r**2 * B,
        A + r**2 * (D(A) / 2 + B),
        A,
    ]
    fns = [sp.lambdify((r, xi), e / (8 * sp.pi), "math") for e in exprs]
    for R, x in [(2.0, 0.3), (3.7, 0.8), (6.1, 0.45), (2.5, 1.3)]:
        ours = real_space_coefficients(R, x)
        ref = np.array([f(R, x) for f in fns])
        assert np.allclose(ours, ref, rtol=1e-11, atol=1e-15)


def test_self_constants_by_quadrature():
    # M_recip(0) = ∫d³k/(2π)³ (φ/k²) c†Pc: radial quadrature of the angular averages
    # (2/3)(1−k²/6)², k²/6, k²(1−k²/10)²/5; quad accuracy ~1e-12.
    from scipy.integrate import quad

    def phi(k: float, xi: float) -> float:
        return (1 + k * k / (4 * xi * xi)) * math.exp(-k * k / (4 * xi * xi))

    symbols = (
        lambda k: (2 / 3) * (1 - k * k / 6) ** 2,
        lambda k: k * k / 6,
        lambda k: k * k * (1 - k * k / 10) ** 2 / 5,
    )
    for xi in (0.2, 0.7, 1.5):
        ref = np.array(
            [quad(lambda k, f=f, xi=xi: f(k) * phi(k, xi), 0, np.inf)[0] for f in symbols]
        ) / (2 * math.pi**2)
        assert np.allclose(self_constants(xi), ref, rtol=1e-10)


# ---------------------------------------------------------------------------------------
# (1) simple cubic array: Hasimoto
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("L", [2.2, 3.0, 5.0, 10.0, 40.0])
def test_hasimoto_simple_cubic(L):
    # Hasimoto (1959): at RPY level the k=0-omitted image sum is exact through (a/L)³ and has
    # no higher terms (∇⁴J vanishes away from r = 0), so the sum must match to the requested
    # accuracy tol = 1e-6 (relative to the self mobility); constant known to 10 digits.
    M = ewald_mobility(np.zeros((1, 3)), [L, L, L], tol=1e-6)
    ref = 1 - HASIMOTO_C1 / L + (4 * math.pi / 3) / L**3
    assert abs(6 * math.pi * M[0, 0] - ref) <= 1e-6
    # cubic symmetry: UF isotropic, no F–T, F–S, T–S coupling for a lone sphere
    assert np.abs(6 * math.pi * M[:3, :3] - ref * np.eye(3)).max() <= 1e-6
    assert np.abs(M[:6, 6:]).max() <= 1e-6 / (6 * math.pi)
    assert np.abs(M[:3, 3:6]).max() <= 1e-6 / (6 * math.pi)


@pytest.mark.parametrize("L", [2.2, 3.0, 5.0, 10.0])
def test_rotational_and_strain_self_mobility_cubic(L):
    # The Fourier symbols of ΩT, ¼(I − k̂k̂), and of tr ES, (1 − k²/10)² (trace over the
    # 5 strain modes of (b_m k)·P·(b_m k)/k² is 1), have direction-independent traces, so
    # their real-space kernels are δ-functions (plus derivatives) away from the
    # angular-traceless r⁻³ parts; with k = 0 omitted the image sum of a δ is −1/V.  With
    # cubic symmetry this gives exactly (all orders, RPY level; see sd.farfield.ewald docstring)
    #   8π Ω/T = 1 − φ,   (20π/3)·(1/5) tr E/S = 1 − φ,   φ = (4π/3)/L³.
    # Same accuracy argument as Hasimoto: tol = 1e-6.
    M = ewald_mobility(np.zeros((1, 3)), [L, L, L], tol=1e-6)
    phi = (4 * math.pi / 3) / L**3
    assert np.abs(8 * math.pi * M[3:6, 3:6] - (1 - phi) * np.eye(3)).max() <= 1e-6
    assert abs((20 * math.pi / 3) * np.trace(M[6:, 6:]) / 5 - (1 - phi)) <= 1e-6
    # cubic symmetry: E-block diagonal with the e_g pair (b1, b2) and t_2g triple equal
    es = M[6:, 6:]
    assert np.abs(es - np.diag(np.diag(es))).max() <= 1e-8
    assert abs(es[0, 0] - es[1, 1]) <= 1e-8
    assert abs(es[2, 2] - es[3, 3]) <= 1e-8 and abs(es[3, 3] - es[4, 4]) <= 1e-8


# ---------------------------------------------------------------------------------------
# (2) splitting-parameter independence
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("tol", [1e-4, 1e-6, 1e-8])
def test_xi_independence(tol):
    # The exact lattice sum does not depend on ξ; with cut-offs chosen for `tol` the matrix
    # may change by at most tol (relative to max|M|) over a factor-8 range of ξ.
    L = np.array([9.0, 10.0, 11.5])
    x = _config(8, L, seed=4)
    xis = [0.15, 0.3, 0.6, 1.2]
    Ms = [EwaldOperator(L, tol=tol, xi=xi).matrix(x) for xi in xis]
    scale = np.abs(Ms[1]).max()
    dev = max(np.abs(M - Ms[1]).max() for M in Ms) / scale
    assert dev <= tol


# ---------------------------------------------------------------------------------------
# (3) symmetric positive definite
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_symmetric_positive_definite(seed):
    # The far-field mobility of non-overlapping spheres is positive definite (energy
    # dissipation) — eigenvalues > 0.  Symmetry is information, not a check: the
    # real-space pair blocks are written twice (M_ba = M_abᵀ) and the reciprocal part is
    # G Gᵀ; the mirrored columns are checked through ξ-independence (test_xi_independence,
    # tests/test_reciprocity.py).
    L = np.array([8.0, 9.0, 7.5])
    x = _config(14, L, seed=seed)
    M = ewald_mobility(x, L)
    assert np.abs(M - M.T).max() <= 1e-14 * np.abs(M).max()  # information (see above)
    assert np.linalg.eigvalsh(M).min() > 0.0
    np.linalg.cholesky(M)


def test_dense_monolayer_positive_definite():
    # periodic triangular monolayer at z = 0 with gaps 0.1 (area fraction ≈ 0.82): the
    # in-plane far-field mobility must remain SPD (it is the Gram matrix of a dissipation)
    d = 2.1
    box = [4 * d, 4 * d * math.sqrt(3) / 2, 6.0]
    x = np.array(
        [
            (d * i + 0.5 * d * (j % 2), d * math.sqrt(3) / 2 * j, 0.0)
            for i in range(4)
            for j in range(4)
        ]
    )
    M = ewald_mobility(x, box, components="monolayer")
    # information, not a check: symmetric by construction (see the test above)
    assert np.abs(M - M.T).max() <= 1e-14 * np.abs(M).max()
    assert np.linalg.eigvalsh(M).min() > 0.0


# ---------------------------------------------------------------------------------------
# (4) large-box limit
# ---------------------------------------------------------------------------------------


def test_large_box_limit():
    # For separations r ≪ L the periodic correction is the regular part of the periodic
    # Stokeslet at 0 (Hasimoto): −2.837297/(6πL) on every UF block, plus O(r²/L³).  After
    # subtracting it the difference to sd.farfield.mobility.grand_mobility must fall like L⁻³.
    x = _config(6, np.array([12.0, 12.0, 12.0]), seed=7)
    n = x.shape[0]
    M0 = grand_mobility(x)
    res = []
    for L in (500.0, 2000.0):
        D = ewald_mobility(x, [L, L, L]) - M0
        D[: 3 * n, : 3 * n] -= np.kron(np.ones((n, n)), np.eye(3)) * (
            -HASIMOTO_C1 / (6 * math.pi * L)
        )
        res.append(np.abs(D).max())
    # ratio of residuals ≈ 4³ = 64 (O(L⁻³)); allow 30 for the O(r²/L³) prefactor and the
    # tolerance floor tol/(6π) ≈ 5e-8 of the second value
    assert res[0] < 1e-6 and res[1] < max(res[0] / 30, 5e-8)


# ---------------------------------------------------------------------------------------
# invariances, components, validation
# ---------------------------------------------------------------------------------------


def test_translation_and_image_invariance():
    # A common translation, or moving one sphere by a lattice vector, leaves the periodic
    # sums unchanged (to the summation accuracy tol = 1e-6 relative).
    L = np.array([7.0, 8.0, 9.0])
    x = _config(6, L, seed=11)
    M = ewald_mobility(x, L)
    scale = np.abs(M).max()
    y = x + np.array([0.37, -1.9, 4.2])
    assert np.abs(ewald_mobility(y, L) - M).max() <= 1e-6 * scale
    z = x.copy()
    z[2] += L * np.array([1, -2, 1])
    assert np.abs(ewald_mobility(z, L) - M).max() <= 1e-6 * scale


def test_components_are_submatrix():
    # the monolayer (and any) component selection is exactly the submatrix of the full one
    L = np.array([9.0, 10.0, 8.0])
    x = _config(7, L, seed=5)
    op_full = EwaldOperator(L, xi=0.4)
    Mf = op_full.matrix(x)
    op = EwaldOperator(L, xi=0.4, components="monolayer")
    idx = np.concatenate(component_index(7, True))
    assert np.array_equal(op.index(7), idx)
    assert np.abs(op.matrix(x) - Mf[np.ix_(idx, idx)]).max() <= 1e-15
    sel = [1, 3, 4, 8, 10]
    op = EwaldOperator(L, xi=0.4, components=sel)
    i = op.index(7)
    assert np.abs(op.matrix(x) - Mf[np.ix_(i, i)]).max() <= 1e-15


def test_input_validation():
    with pytest.raises(ValueError):
        ewald_mobility(np.zeros((2, 2)), [5, 5, 5])
    with pytest.raises(ValueError):
        EwaldOperator([5, 5])
    with pytest.raises(ValueError):
        EwaldOperator([5, 5, 5], tol=0.0)
    with pytest.raises(ValueError):
        EwaldOperator([5, 5, 5], components="bogus")
    with pytest.raises(ValueError):
        EwaldOperator([5, 5, 5], components=[11])
