"""Lees–Edwards (sheared periodic) cells: Ewald sums in the sheared lattice, pair search,
System / solver / integrator (issue 12, bulk counterpart of the wall cell).

Independent references used:
* the pre-Lees–Edwards orthorhombic Ewald code, loaded from git (commit 4dd11ca);
* the lattice identity a2 − a1 ∈ Λ (offset s and s + Lx tile the same lattice);
* the supercell identity: for s = Lx/q the sheared lattice is the orthorhombic lattice of
  the cell (Lx, q Ly, Lz) with q copies of each sphere at x + j a2, so the sheared
  mobility is the orthorhombic one (an independent, previously validated code path, at its
  own ξ) with each column summed over the copies;
* brute-force image enumeration for the pair search;
* the exact isolated-sphere stresslet (20/3)π E∞ and sd's unbounded solver, with the
  O(φ) = O(1/L³) finite-size effect measured by its scaling.
"""

from __future__ import annotations

import importlib.util
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

import sd
from sd.boundaries.lees_edwards import minimum_image, offset, pairs_within, unwrap, wrap
from sd.dynamics.solver import solve_configuration
from sd.farfield.ewald import EwaldOperator, ewald_mobility
from sd.nearfield.lubrication import lubrication_pairs

REPO = Path(__file__).resolve().parents[1]
#: last commit of sd/farfield/ewald.py before the Lees–Edwards offset was added
PRE_LE_COMMIT = "4dd11ca"
S_ISOLATED = 10.0 * math.pi / 3.0  # S_xy of a free sphere in unit shear: (20/3)π E_xy


def _config(n: int, L: np.ndarray, seed: int, dmin: float = 2.05) -> np.ndarray:
    """Random non-overlapping configuration (orthorhombic minimum image; the tests only
    need distinct, well-separated points)."""
    rng = np.random.default_rng(seed)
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


def _row(n: int, i: int, c: int) -> int:
    """Row of sphere i's local component c (0..10) in the 11n layout [U | Ω | E]."""
    if c < 3:
        return 3 * i + c
    if c < 6:
        return 3 * n + 3 * i + c - 3
    return 6 * n + 5 * i + c - 6


def _supercell_mobility(x: np.ndarray, L: np.ndarray, q: int, tol: float) -> np.ndarray:
    """Mobility of the sheared cell with s = Lx/q from the orthorhombic supercell.

    Copies x_β + j a2 (j = 0..q−1) carry the same generalised force as β, so
    U_α = Σ_β Σ_j M'(α, β_j) F_β: sum the supercell's columns over the copies."""
    n = x.shape[0]
    a2 = np.array([L[0] / q, L[1], 0.0])
    xs = np.vstack([x + j * a2 for j in range(q)])
    Mq = ewald_mobility(xs, [L[0], q * L[1], L[2]], tol=tol)
    cols = np.array([[_row(q * n, j * n + i, c) for i in range(n) for c in range(11)]
                     for j in range(q)])
    mine = np.array([_row(n, i, c) for i in range(n) for c in range(11)])
    out = np.zeros((11 * n, 11 * n))
    out[np.ix_(mine, mine)] = Mq[np.ix_(cols[0], cols.ravel())].reshape(11 * n, q, 11 * n).sum(1)
    return out


# ---------------------------------------------------------------------------------------
# 1. zero offset: today's orthorhombic sum
# ---------------------------------------------------------------------------------------


def _old_ewald(tmp_path: Path):
    try:
        src = subprocess.run(["git", "-C", str(REPO), "show",
                              f"{PRE_LE_COMMIT}:sd/ewald.py"],
                             capture_output=True, text=True, check=True, timeout=30).stdout
    except (OSError, subprocess.SubprocessError):
        pytest.skip("git history with the pre-Lees-Edwards sd/ewald.py is not available")
    path = tmp_path / "ewald_pre_le.py"
    path.write_text(src)
    spec = importlib.util.spec_from_file_location("ewald_pre_le", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_zero_offset_is_the_orthorhombic_sum_bit_for_bit(tmp_path: Path, monkeypatch) -> None:
    # s = 0 takes the orthorhombic code path unchanged: the matrices of the code before the
    # offset was added must come back identical (not merely close), full and monolayer
    import numba

    # compiling the fresh module re-reads numba's environment: pin the thread count numba
    # already runs with (an earlier test's worker pool may have changed the variable)
    monkeypatch.setenv("NUMBA_NUM_THREADS", str(numba.config.NUMBA_NUM_THREADS))
    old = _old_ewald(tmp_path)
    L = np.array([9.0, 11.0, 10.0])
    x = _config(7, L, seed=1)
    for comp in (None, "monolayer"):
        ref = old.ewald_mobility(x, L, components=comp)
        assert np.array_equal(ewald_mobility(x, L, components=comp), ref)
        assert np.array_equal(ewald_mobility(x, L, components=comp, strain_offset=0.0), ref)
        assert np.array_equal(ewald_mobility(x, L, components=comp, strain_offset=-0.0), ref)


def test_sheared_path_is_continuous_at_zero_offset() -> None:
    # a vanishing offset s = 1e-300 runs the sheared enumerations (widened ranges, rows-first
    # reduction) on what is numerically the orthorhombic lattice: round-off agreement (1e-14
    # of max|M|) shows the sheared path has no offset-independent error of its own
    L = np.array([9.0, 11.0, 10.0])
    x = _config(7, L, seed=1)
    ref = ewald_mobility(x, L)
    dev = np.abs(ewald_mobility(x, L, strain_offset=1e-300) - ref).max()
    assert dev <= 1e-14 * np.abs(ref).max()


# ---------------------------------------------------------------------------------------
# 2. lattice periodicity in the offset
# ---------------------------------------------------------------------------------------


def test_full_shift_is_the_unsheared_lattice() -> None:
    # s = Lx tiles exactly the lattice of s = 0 (a2 − a1 = (0, Ly, 0)), and s, s + 2Lx, s − Lx
    # one lattice: the image sets agree, so only the summation order differs — round-off
    # (1e-13 of max|M|), far below the Ewald tolerance.  Fails if the widened image or
    # k-vector ranges miss vectors at large |s|.
    L = np.array([9.0, 11.0, 10.0])
    x = _config(6, L, seed=3)
    scale = np.abs(ewald_mobility(x, L)).max()
    for comp in (None, "monolayer"):
        m0 = ewald_mobility(x, L, components=comp)
        assert np.abs(ewald_mobility(x, L, components=comp, strain_offset=L[0]) - m0).max() \
            <= 1e-13 * scale
        ma = ewald_mobility(x, L, components=comp, strain_offset=2.3)
        for s in (2.3 + 2 * L[0], 2.3 - L[0]):
            mb = ewald_mobility(x, L, components=comp, strain_offset=s)
            assert np.abs(ma - mb).max() <= 1e-13 * scale
        # and the offset does change the sum (the check is not vacuous)
        assert np.abs(ma - m0).max() > 1e-4 * scale


# ---------------------------------------------------------------------------------------
# 3. the key check: supercells
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("q", [2, 3, 5])
def test_sheared_cell_equals_orthorhombic_supercell(q: int) -> None:
    # s = Lx/q: Λ = ∪_j (Λ'+ j a2) with Λ' the orthorhombic lattice (Lx, qLy, Lz).  Both sums
    # at tol = 1e-10 (relative to 1/6π each); they use different ξ, cut-offs and k-sets, so
    # agreement within 2·tol/(6π) shows both are the exact lattice sum
    L = np.array([9.0, 8.0, 10.0])
    x = _config(5, L, seed=q)
    tol = 1e-10
    ref = _supercell_mobility(x, L, q, tol)
    M = ewald_mobility(x, L, tol=tol, strain_offset=L[0] / q)
    assert np.abs(M - ref).max() <= 2 * tol / (6 * math.pi)
    # the supercell sum itself: a copy moves as its original (rows of copy 1 = rows of 0)
    assert np.abs(M - M.T).max() <= 1e-15


def test_sheared_tolerance_is_honest_over_xi() -> None:
    # the requested accuracy holds in the sheared lattice for any ξ (the cut-offs assume the
    # orthorhombic lattice densities, which the shear leaves unchanged): every element of
    # the tol = 1e-6 sum within tol/(6π) of the supercell reference (tol 1e-12), for ξ from
    # 0.5x to 3x the cost-optimal one, in a flat cell (Lx = 2 Ly)
    L = np.array([16.0, 8.0, 9.0])
    x = _config(6, L, seed=11)
    ref = _supercell_mobility(x, L, 3, 1e-12)
    xi0 = EwaldOperator(L, tol=1e-6, n_spheres=6).xi
    for f in (0.5, 1.0, 2.0, 3.0):
        M = EwaldOperator(L, tol=1e-6, xi=f * xi0, strain_offset=L[0] / 3).matrix(x)
        assert np.abs(M - ref).max() <= 1e-6 / (6 * math.pi)


def test_monolayer_components_of_the_sheared_sum() -> None:
    # the monolayer set is the same sum restricted (rows/cols picked by EwaldOperator.index)
    L = np.array([9.0, 11.0, 10.0])
    x = _config(5, L, seed=5)
    x[:, 2] = 0.0
    full = ewald_mobility(x, L, strain_offset=3.7)
    op = EwaldOperator(L, components="monolayer", n_spheres=5)
    idx = op.index(5)
    mono = ewald_mobility(x, L, components="monolayer", strain_offset=3.7)
    assert np.abs(mono - full[np.ix_(idx, idx)]).max() <= 1e-6 / (6 * math.pi)


# ---------------------------------------------------------------------------------------
# geometry: minimum image, wrapping, pair search
# ---------------------------------------------------------------------------------------


def _brute_pairs(x: np.ndarray, cutoff: float, L: np.ndarray, s: float) -> dict:
    """All pairs with some lattice image nearer than cutoff, by direct enumeration."""
    out = {}
    n = x.shape[0]
    d3 = x.shape[1] == 3
    rng3 = range(-2, 3) if d3 else [0]
    for i in range(n):
        for j in range(i + 1, n):
            for n1 in range(-3, 4):
                for n2 in range(-2, 3):
                    for n3 in rng3:
                        v = np.array([n1 * L[0] + n2 * s, n2 * L[1], n3 * (L[2] if d3 else 0)])
                        r = x[j] - x[i] + v[: x.shape[1]]
                        if np.linalg.norm(r) < cutoff:
                            out[(i, j)] = r
    return out


@pytest.mark.parametrize("dim", [2, 3])
def test_pair_search_matches_brute_force(dim: int) -> None:
    # random points, unwrapped by a few cells, at several offsets (including ≥ Lx): the
    # ghost-based search must find exactly the brute-force pairs and their separations
    rng = np.random.default_rng(dim)
    L = np.array([12.0, 10.0, 9.5])[:dim]
    x = rng.uniform(0, 1, (60, dim)) * L + rng.integers(-2, 3, (60, dim)) * L
    for s in (0.0, 3.3, 7.9, 12.0 + 2.1):
        pairs, rvec = pairs_within(x, 4.4, L, s)
        # brute force on the points reduced to the cell (unwrapped x differs by lattice
        # vectors, which the brute force must not see)
        xw, _ = wrap(x, L, s)
        ref = _brute_pairs(xw, 4.4, L, s)
        assert {tuple(p) for p in pairs.tolist()} == set(ref)
        for p, r in zip(pairs.tolist(), rvec, strict=True):
            assert np.allclose(r, ref[tuple(p)], atol=1e-12)


def test_wrap_moves_by_lattice_vectors() -> None:
    rng = np.random.default_rng(4)
    L = np.array([12.0, 10.0, 9.5])
    s = 4.1
    x = rng.uniform(-40, 40, (200, 3))
    xw, n2 = wrap(x, L, s)
    assert np.all((xw >= 0) & (xw < L))
    d = x - xw
    assert np.allclose(d[:, 1], n2 * L[1], atol=1e-12)
    # what is left in x after the n2 rows is whole cells; z likewise
    rx = (d[:, 0] - n2 * s) / L[0]
    assert np.allclose(rx, np.round(rx), atol=1e-12)
    assert np.allclose(d[:, 2] / L[2], np.round(d[:, 2] / L[2]), atol=1e-12)
    # minimum image of a small separation across the top boundary
    r = minimum_image(np.array([0.5 - s, 0.7 - L[1], 0.0]) - np.array([0.0, 0.0, 0.0]), L, s)
    assert np.allclose(r, [0.5, 0.7, 0.0])
    assert offset(1.0, 2.5, 12.0, 10.0) == pytest.approx(25.0 - 24.0)


def test_lubrication_pairs_across_the_sheared_boundary() -> None:
    # sphere 0 just below y = Ly; sphere 1 is placed at x0 − a2 + (0.8, 2.0), just above
    # y = 0, so its image one row up (x + s, y + Ly) is at gap 0.15 from sphere 0, while its
    # orthorhombic images are ≥ 6 away: only the Lees–Edwards search finds the pair
    L = np.array([20.0, 20.0, 20.0])
    s = 7.0
    x0 = np.array([5.0, 19.0, 0.0])
    x = np.array([x0, x0 - [s, L[1], 0.0] + [0.8, 2.0, 0.0]])
    pairs, _ = lubrication_pairs(x, cutoff=4.5, box=L, shear=s)
    assert pairs.tolist() == [[0, 1]]
    _, rvec = pairs_within(x, 4.5, L, s)
    assert np.allclose(rvec[0], [0.8, 2.0, 0.0], atol=1e-12)
    pairs0, _ = lubrication_pairs(x, cutoff=4.5, box=L)
    assert len(pairs0) == 0


def test_repulsion_across_the_sheared_boundary() -> None:
    # eq 7 between two spheres 0.02 apart through the boundary equals that of the same pair
    # translated into the cell (the law depends on the separation only); an orthorhombic
    # search would give no force at all
    from sd.dynamics.forces import Repulsion, repulsion_forces

    L = np.array([20.0, 20.0])
    s = 7.0
    x0 = np.array([5.0, 19.0])
    sep = np.array([0.6, 2.02 * math.sqrt(1 - (0.6 / 2.02) ** 2)])
    across = np.array([x0, x0 - [s, L[1]] + sep])
    inside = np.array([x0 - [0, 5.0], x0 - [0, 5.0] + sep])
    rep = Repulsion(F0=0.01, tau=100.0)
    body = np.array([0, 1])
    fa = repulsion_forces(across, body, rep, 6 * math.pi, L, shear=s)
    fi = repulsion_forces(inside, body, rep, 6 * math.pi, L)
    assert np.abs(fi).max() > 1e-3
    assert np.allclose(fa, fi, rtol=1e-12, atol=0)


# ---------------------------------------------------------------------------------------
# System / solver
# ---------------------------------------------------------------------------------------


def _le(centers, L=(30.0, 30.0, 30.0), rate=1.0, **kw) -> sd.System:
    return sd.System(spheres=[sd.Sphere(tuple(c)) for c in centers], box=sd.Box(*L),
                     flow=sd.SimpleShear(rate), **kw)


def test_box_with_shear_is_a_lees_edwards_cell() -> None:
    s = _le([(1.0, 1.0)], L=(30.0, 20.0, 12.0), rate=0.5)
    assert s.lees_edwards
    assert s.strain_offset(0.0) == 0.0
    assert s.strain_offset(1.0) == pytest.approx(10.0)
    assert s.strain_offset(4.0) == pytest.approx(40.0 - 30.0)
    # the unsheared box and walls are unchanged; walls + box still exclude each other
    assert not sd.System(spheres=[sd.Sphere((1.0, 1.0))], box=sd.Box(30, 20, 12)).lees_edwards
    assert sd.System(spheres=[sd.Sphere((1.0, 1.0))], box=sd.Box(30, 20, 12)).strain_offset(3.0) \
        == 0.0
    with pytest.raises(ValueError, match="exclude"):
        sd.System(spheres=[sd.Sphere((1.0, 1.0))], box=sd.Box(30, 20, 12),
                  walls=sd.Walls(gap=10.0))


def test_disturbance_is_continuous_across_the_boundary() -> None:
    # a near-touching pair straddling y = Ly (lubrication across the sheared boundary) and
    # the same pair translated into the cell: the lattice is translation invariant, so the
    # disturbance velocities U − u∞, Ω and the stresslets agree.  Even the truncated sums are
    # (real space: the reduced pair vector and fixed image shifts; reciprocal space: phases
    # of x_α − x_β only), so to round-off: 1e-11 for O(1) values at positions O(30).
    # Without the Lees–Edwards pair search the lubrication (O(1) at gap 0.08) would be
    # missing from the straddling pair, and with a wrong image the far field would differ
    L = (24.0, 24.0, 24.0)
    t = 0.41  # s = 0.41·24 = 9.84
    above = np.array([[6.0, L[1] + 0.4], [7.2, L[1] - 1.3]])  # sphere 0 one row up
    s = 0.41 * L[1]
    a = above.copy()
    a[0] -= (s, L[1])  # its image in the cell: (x − s, y − Ly)
    moved = above - (0.0, 5.0)
    for lub in (False, True):
        res = []
        for c in (a, moved):
            sy = _le(c, L=L)
            st = solve_configuration(sy, np.asarray(sy.body_centers()), sy.body_angles(), lub,
                                     t=t)
            res.append(st)
        # disturbance velocity at each sphere: U − γ̇ y (y as solved, i.e. the wrapped one)
        dist = [st.sphere_velocity - np.column_stack([st.positions[:, 1],
                                                      np.zeros(2)]) for st in res]
        assert np.abs(dist[0] - dist[1]).max() <= 1e-11
        assert np.abs(res[0].sphere_omega - res[1].sphere_omega).max() <= 1e-11
        assert np.abs(res[0].stresslet - res[1].stresslet).max() <= 1e-10
    # lubrication mattered: the relative velocity changes by O(0.1) with it
    sy = _le(moved, L=L)
    off = solve_configuration(sy, sy.body_centers(), sy.body_angles(), False, t=t)
    on = solve_configuration(sy, sy.body_centers(), sy.body_angles(), True, t=t)
    assert np.abs(on.sphere_velocity - off.sphere_velocity).max() > 1e-2


# ---------------------------------------------------------------------------------------
# 4. dilute limit
# ---------------------------------------------------------------------------------------


def test_single_sphere_stresslet_tends_to_the_isolated_value() -> None:
    # one free sphere per sheared cubic cell: S_xy/S∞ − 1 = c(s) φ + O(φ^{5/3}), φ = (4π/3)/L³,
    # the images' strain at the sphere (the cubic s = 0 lattice has c ≈ −0.85 for this mode;
    # the ES self-mobility trace gives 1 − φ, sd.farfield.ewald).  Checked: |dev| < 1.2 φ at L = 40
    # for
    # strains 0, 0.3 Lx, 0.5 Lx, and dev ∝ L⁻³ (dev(20)/dev(40) = 8 within 10 %).  The sphere
    # translates with u∞ (U − u∞ is odd under the lattice's inversion symmetry about the
    # sphere: zero to the Ewald tolerance, 1e-6 allowed); Ω − Ω∞ (even under inversion) is
    # another O(φ) image effect, bounded by φ.
    devs = {}
    for L in (20.0, 40.0):
        sy = _le([(0.3 * L, 0.6 * L)], L=(L, L, L))
        phi = (4 * math.pi / 3) / L**3
        for frac in (0.0, 0.3, 0.5):
            st = solve_configuration(sy, sy.body_centers(), sy.body_angles(), False, t=frac)
            dev = st.stresslet[0, 0, 1] / S_ISOLATED - 1.0
            devs[(L, frac)] = dev
            if L == 40.0:
                assert abs(dev) < 1.2 * phi
            assert st.sphere_velocity[0] == pytest.approx([0.6 * L, 0.0], abs=1e-6)
            assert st.sphere_omega[0] == pytest.approx(-0.5, abs=phi)
            assert st.viscosity_stresslet == pytest.approx(
                1.0 + st.stresslet[0, 0, 1] / L**3, rel=1e-12)
    for frac in (0.0, 0.3, 0.5):
        assert devs[(20.0, frac)] / devs[(40.0, frac)] == pytest.approx(8.0, rel=0.1)
    # the lattice constant depends on the strain (c ≈ −0.85, 0.09, 0.57 at s = 0, 0.3, 0.5 Lx):
    # the offset reaches the solve (with s stuck at 0 all three would be equal)
    phi40 = (4 * math.pi / 3) / 40.0**3
    assert devs[(40.0, 0.5)] - devs[(40.0, 0.0)] > 0.5 * phi40


def test_pair_in_a_large_box_matches_unbounded_sd() -> None:
    # a free pair at separation (2.6, 1.2) (gap 0.86, lubrication on), at two strains: the
    # relative velocity and the stresslets differ from sd's unbounded solve by the images'
    # O(φ) strain, φ = 2(4π/3)/L³.  Estimate: |ΔU_rel| ≈ C/L³ with C ≈ 8–10 (measured at
    # L = 15..40), i.e. 1.5e-4 at L = 40; checked: below 2.5 φ·|r| at L = 40 and ∝ L⁻³
    # (ratio 20→40 of 8 within 25 %, the next order being O(L⁻⁵) relative to it).
    c = np.array([(0.0, 0.0), (2.6, 1.2)])
    un = sd.solve(sd.System(spheres=[sd.Sphere(tuple(p)) for p in c]), lubrication=True)
    du_un = un.sphere_velocity - np.column_stack([c[:, 1], np.zeros(2)])
    rel_un = du_un[1] - du_un[0]
    devs = {}
    for L in (20.0, 40.0):
        cc = c + 0.5 * L
        sy = _le(cc, L=(L, L, L))
        phi = 2 * (4 * math.pi / 3) / L**3
        for t in (0.0, 0.37):
            st = solve_configuration(sy, sy.body_centers(), sy.body_angles(), True, t=t)
            du = st.sphere_velocity - np.column_stack([cc[:, 1], np.zeros(2)])
            dev = np.abs((du[1] - du[0]) - rel_un).max()
            devs[(L, t)] = dev
            ds = np.abs(st.stresslet[:, 0, 1] - un.stresslet[:, 0, 1]).max() / S_ISOLATED
            if L == 40.0:
                assert dev < 2.5 * phi * np.linalg.norm(c[1] - c[0])
                assert ds < 2.5 * phi
                assert np.abs(st.sphere_omega - un.sphere_omega).max() < 2.5 * phi
    for t in (0.0, 0.37):
        assert devs[(20.0, t)] / devs[(40.0, t)] == pytest.approx(8.0, rel=0.25)


def test_fiber_body_stresslet_and_viscosity() -> None:
    # a rigid 4-sphere fiber at 45°: its stresslet is mostly the force dipole of the
    # constraint forces, Σ sym(d_i F_i); the body stresslet in a large sheared box tends to
    # the unbounded one (same O(φ) finite-size effect; 40³ box, φ_fiber = 4(4π/3)/L³ ≈ 2.6e-4,
    # checked within 5 φ relative), and is far from the sum of the sphere stresslets alone
    f = sd.Fiber(n_spheres=4, center=(0.0, 0.0), angle=math.pi / 4)
    un = sd.solve(sd.System(fibers=[f]), lubrication=True)
    L = 40.0
    sy = sd.System(fibers=[sd.Fiber(n_spheres=4, center=(20.0, 20.0), angle=math.pi / 4)],
                   box=sd.Box(L, L, L), flow=sd.SimpleShear(1.0))
    st = solve_configuration(sy, sy.body_centers(), sy.body_angles(), True, t=0.2)
    phi = 4 * (4 * math.pi / 3) / L**3
    ref = un.body_stresslet[0, 0, 1]
    assert st.body_stresslet[0, 0, 1] == pytest.approx(ref, rel=5 * phi)
    assert abs(un.stresslet[:, 0, 1].sum() - ref) > 0.3 * ref
    assert st.viscosity_stresslet == pytest.approx(1.0 + st.body_stresslet[0, 0, 1] / L**3,
                                                   rel=1e-12)


# ---------------------------------------------------------------------------------------
# 5. a free pair in shear over a few strain units
# ---------------------------------------------------------------------------------------


def _pair_run(L: float, method: str) -> tuple[np.ndarray, np.ndarray, sd.Trajectory]:
    """(unwrapped LE path, unbounded path, LE trajectory) of the boundary-crossing pair."""
    start = np.array([(10.0, L - 0.3), (13.5, L - 1.3)])
    dt, t_end = 0.05, 8.0
    le = _le(start, L=(L, L, L))
    traj = sd.simulate(le, t_end=t_end, dt=dt, method=method, lubrication=True)
    un = sd.System(spheres=[sd.Sphere(tuple(p)) for p in start])
    ref = sd.simulate(un, t_end=t_end, dt=dt, method=method, lubrication=True)
    return unwrap(traj.t, traj.sphere_center, le.box.lengths[:2], 1.0), ref.sphere_center, traj


@pytest.mark.parametrize("method", ["rk4", "ab2"])
def test_pair_trajectory_crosses_the_boundary(method: str) -> None:
    # sphere 0 starts 0.3 below y = Ly and rides over sphere 1 (closest gap ≈ 0.005 at
    # strain ≈ 3.5), crossing y = Ly mid-encounter at strain 2.6, so the two meet through the
    # sheared boundary (Ewald and lubrication across it) for the rest of the run (strain 8).
    # Unwrapped, the run must follow the unbounded one from the same start (same method and
    # dt, so the time-stepping error cancels).  Finite-size effect: the relative position
    # differs by C/L³ with C ≈ 13–16 (measured at L = 40, 80: 2.1e-4 and 3.0e-5), so 5e-4 is
    # allowed at L = 40, and rk4 checks the L⁻³ scaling (ratio 40 → 80 of 8 within 25 %;
    # 7.0 measured).  Without the re-entry shift (x − s) the crossing sphere would jump by
    # s = 2.6 Ly mod Lx, and with AB2's stored velocity left unshifted by ≈ ½ dt γ̇ Ly = 1.
    L = 40.0
    path, ref, traj = _pair_run(L, method)
    # the crossing happened, and the saved data are wrapped into the cell
    assert path[:, 0, 1].max() > L + 0.1
    assert traj.sphere_center[:, 0, 1].max() < L
    dev = np.abs(path - ref).max()
    assert dev < 5e-4
    # the pair did interact: mid-encounter the relative position is O(1) from the affine one
    r0 = ref[0, 0] - ref[0, 1]
    affine = r0 + np.outer(traj.t, [r0[1], 0.0])
    assert np.abs((ref[:, 0] - ref[:, 1]) - affine).max() > 0.3
    assert traj.viscosity_stresslet is not None and traj.viscosity_stresslet.shape == traj.t.shape
    if method == "rk4":
        path2, ref2, _ = _pair_run(2 * L, method)
        dev2 = np.abs(path2 - ref2).max()
        assert dev / dev2 == pytest.approx(8.0, rel=0.25)


# ---------------------------------------------------------------------------------------
# 6. bad input
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_offset_must_be_finite(bad: float) -> None:
    x = np.zeros((1, 3))
    L = [10.0, 10.0, 10.0]
    with pytest.raises(ValueError, match="strain_offset"):
        ewald_mobility(x, L, strain_offset=bad)
    with pytest.raises(ValueError, match="strain_offset"):
        EwaldOperator(L, strain_offset=bad)
    with pytest.raises(ValueError, match="strain_offset"):
        EwaldOperator(L).at_offset(bad)
    with pytest.raises(ValueError, match="Lees-Edwards"):
        lubrication_pairs(np.array([[0.0, 0, 0], [3.0, 0, 0]]), box=np.array(L), shear=bad)
    with pytest.raises(ValueError, match="Lees-Edwards"):
        pairs_within(np.zeros((2, 3)), 3.0, np.array(L), bad)
    sy = _le([(1.0, 1.0)], L=(20.0, 20.0, 20.0))
    with pytest.raises(ValueError, match="t must be"):
        solve_configuration(sy, sy.body_centers(), sy.body_angles(), t=bad)
    with pytest.raises(ValueError, match="t must be"):
        sy.strain_offset(bad)


def test_offset_must_be_a_number() -> None:
    with pytest.raises(ValueError, match="strain_offset"):
        ewald_mobility(np.zeros((1, 3)), [10.0, 10.0, 10.0], strain_offset=object())


def test_sheared_box_overlap_is_found_across_the_boundary() -> None:
    # two spheres overlapping only through the sheared boundary at t = 0.5 (s = 10): the
    # overlap check must use the Lees–Edwards image (the orthorhombic one is 10 away)
    sy = _le([(5.0, 19.5), (5.0 + 10.0 + 0.5, 0.6)], L=(20.0, 20.0, 20.0))
    with pytest.raises(sd.OverlapError):
        solve_configuration(sy, sy.body_centers(), sy.body_angles(), t=0.5)
    solve_configuration(sy, sy.body_centers(), sy.body_angles(), t=0.0)  # fine at s = 0
