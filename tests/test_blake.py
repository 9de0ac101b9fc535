"""sd.farfield.blake (Rotne–Prager–Blake wall mobility) against references independent of its code.

* reference/blake.py: Blake's image system differentiated symbolically (every block, every
  ordered pair, the upper wall by the signed height — no reflection, no rotation, no
  transposes), itself checked (a) exactly: no slip, Stokes, reciprocity of G; (b) against
  sd.farfield.mobility's M∞ (its free part), which pins the Faxén sign conventions; (c) against a
  derivative-free route (Faxén laws as surface moments of G, quadrature).
* Published single-sphere results: the RPB closed forms (Swan & Brady 2007), Faxén's
  parallel series, Brenner's (1961) exact normal mobility and Goldman, Cox & Brenner's (1967)
  exact resistances (reference/data/sphere_wall_resistance_GCB1967.csv).
* Structure: symmetry, positive definiteness (with a mutation check), decay far from the
  wall, parity decoupling of the monolayer set, and the two-wall superposition.
"""

from __future__ import annotations

import csv
import math
import re
from pathlib import Path

import numpy as np
import pytest

from reference import blake as rb
from sd.bodies.rigid import active_index
from sd.farfield import blake as sb
from sd.farfield.mobility import BASIS, grand_mobility, pair_block

ROOT = Path(__file__).resolve().parents[1]
CSV = ROOT / "reference" / "data" / "sphere_wall_resistance_GCB1967.csv"
SIX_PI = 6 * math.pi
#: block slices of an 11×11 block: rows U, Ω, E and columns F, T, S
SL = {"U": slice(0, 3), "W": slice(3, 6), "E": slice(6, 11)}
COLS = {"F": slice(0, 3), "T": slice(3, 6), "S": slice(6, 11)}


def wall_config(n: int, rng: np.random.Generator, planar: bool, side: int = 1,
                plane_y: float = 0.0, top: float = 6.0, touch: bool = True,
                width: float = 8.0) -> np.ndarray:
    """n non-overlapping centres at heights 1 … top on the fluid side of the plane.

    With ``touch`` about a third sit on the wall (height 1) and about a third touch an
    earlier sphere (centre distance 2).
    """
    pts: list[np.ndarray] = []
    while len(pts) < n:
        p = np.array([rng.uniform(0, width), rng.uniform(1, top), rng.uniform(0, width)])
        if touch and rng.random() < 0.35:
            p[1] = 1.0
        if touch and pts and rng.random() < 0.35:
            d = rng.normal(size=3)
            if planar:
                d[2] = 0.0
            p = pts[rng.integers(len(pts))] + 2 * d / np.linalg.norm(d)
        if planar:
            p[2] = 0.0
        if p[1] < 1.0 or p[1] > top:
            continue
        if all(np.linalg.norm(p - q) >= 2 - 1e-12 for q in pts):
            pts.append(p)
    x = np.array(pts)
    x[:, 1] = plane_y + side * x[:, 1]
    return x


def block_view(M: np.ndarray, n: int, a: int, b: int) -> np.ndarray:
    """The 11×11 block (rows of sphere a, columns of sphere b) of an 11N matrix."""
    def idx(i: int) -> np.ndarray:
        return np.r_[3 * i + np.arange(3), 3 * n + 3 * i + np.arange(3),
                     6 * n + 5 * i + np.arange(5)]
    return M[np.ix_(idx(a), idx(b))]


# ----------------------------------------------------- the reference derivation itself
def test_blake_green_function_exact():
    """No slip (both signs of h), ∇·G = 0, ∇×∇²G = 0, G(x,y) = G(y,x)ᵀ: exact (0 terms)."""
    assert rb.check_green_function() == {"no_slip": 0, "divergence": 0, "stokes": 0,
                                         "reciprocity": 0}


def test_free_part_is_sd_mobility(rng):
    """The Faxén algebra on J(r) alone gives sd.farfield.mobility's pair block.

    Pins the sign conventions (torque, stresslet, E rows) of the wall blocks.  Tolerance
    1e-13 relative: float evaluation of rational polynomials (round-off only).
    """
    for _ in range(20):
        r = rng.normal(size=3)
        r *= rng.uniform(2.0, 8.0) / np.linalg.norm(r)
        ref = rb.free_pair_reference(r)
        assert np.abs(ref - pair_block(r)).max() <= 1e-13 * np.abs(ref).max()


@pytest.mark.parametrize("side", [1, -1])
def test_reference_vs_surface_quadrature(side):
    """Symbolic derivatives vs the derivative-free surface-moment route, every block.

    Heights ≥ 1.5 keep the images ≥ 1 away from both spheres, so the 16 × 32 Gauss ×
    trapezoid rule converges like 2^-32 ≈ 2e-10 or better; observed ~1e-15.  Tolerance
    1e-10 relative to the block's largest entry.
    """
    xa = np.array([0.3, side * 2.0, 0.1])
    xb = np.array([2.9, side * 1.5, -1.2])
    for a, b in ((xa, xb), (xb, xa), (xa, xa), (xb, xb)):
        ref = rb.wall_block_reference(a, b)
        quad = rb.faxen_quadrature_block(a, b, 16, 32)
        assert np.abs(quad - ref).max() <= 1e-10 * np.abs(ref).max()
    # the full pair block (free + image) from G alone
    full = rb.faxen_quadrature_block(xa, xb, 16, 32, image_only=False)
    ref = rb.wall_block_reference(xa, xb) + pair_block(xa - xb)
    assert np.abs(full - ref).max() <= 1e-10 * np.abs(ref).max()


# ------------------------------------------------------------- sd kernel vs reference
def test_generated_text_is_current():
    """sd/farfield/blake.py carries reference.blake.kernel_source() verbatim (no hand edits)."""
    src = (ROOT / "sd" / "farfield" / "blake.py").read_text()
    m = re.search(r"# BEGIN GENERATED \(python -m reference\.blake\)\n(.*?)    # END GENERATED",
                  src, re.S)
    assert m is not None
    assert m.group(1) == rb.kernel_source()


@pytest.mark.parametrize("planar", [False, True])
@pytest.mark.parametrize("side", [1, -1])
def test_kernel_vs_reference(planar, side):
    """Every block of ΔM, random configurations, both sides, 3D and monolayer.

    Tolerance 1e-10 relative per block type (UF … ES, vs the largest reference entry of
    that type): the two sides differ only in round-off (observed ≲ 1e-15).
    """
    rng = np.random.default_rng(100 + 10 * planar + side)
    for trial in range(3):
        plane_y = [0.0, 1.7, -3.2][trial]
        x = wall_config(6, rng, planar, side, plane_y)
        ref = rb.wall_correction_reference(x, plane_y, side)
        got = sb.wall_correction(x, plane_y, side)
        n = x.shape[0]
        for a in range(n):
            for b in range(n):
                R, G = block_view(ref, n, a, b), block_view(got, n, a, b)
                for rk, rs in SL.items():
                    for ck, cs in COLS.items():
                        scale = np.abs(R[rs, cs]).max()
                        if scale == 0.0:  # parity zeros (monolayer): must be exact
                            assert np.abs(G[rs, cs]).max() <= 1e-15, (rk, ck)
                            continue
                        err = np.abs(G[rs, cs] - R[rs, cs]).max() / scale
                        assert err <= 1e-10, (rk, ck, a, b, err)
        # component subsets: the monolayer set and a random permutation of a subset
        for idx in (active_index(n, True), rng.permutation(11 * n)[: 5 * n]):
            sub = sb.wall_correction(x, plane_y, side, components=idx)
            assert np.abs(sub - ref[np.ix_(idx, idx)]).max() <= 1e-10 * np.abs(ref).max()


def test_kernel_reciprocity(rng):
    """ΔM_βα = ΔM_αβᵀ from the closed forms themselves (the grand matrix uses it).

    Tolerance 1e-13 relative: round-off of two independent evaluations.
    """
    for side in (1, -1):
        x = wall_config(2, rng, planar=False, side=side, plane_y=0.5, touch=False)
        ab = sb.wall_block(x[0], x[1], 0.5, side)
        ba = sb.wall_block(x[1], x[0], 0.5, side)
        assert np.abs(ab - ba.T).max() <= 1e-13 * np.abs(ab).max()


def test_monolayer_parity_decoupling(rng):
    """Centres at z = 0: the z-even set (Ux, Uy, Ωz, b1, b2, b3) decouples exactly."""
    x = wall_config(5, rng, planar=True)
    D = sb.wall_correction(x, 0.0, 1)
    n = x.shape[0]
    even = active_index(n, True)
    odd = np.setdiff1d(np.arange(11 * n), even)
    assert np.abs(D[np.ix_(even, odd)]).max() == 0.0


def test_reflection_of_a_channel():
    """Mirroring a channel configuration about y = H/2 maps M to D M D (D: parities).

    Lower and upper walls swap roles, so this ties side = +1 and side = −1 together.
    Tolerance 1e-13: round-off.
    """
    rng = np.random.default_rng(5)
    H = 10.0
    x = wall_config(4, rng, planar=False, top=H - 1, touch=False)
    xm = x.copy()
    xm[:, 1] = H - x[:, 1]
    planes = [(0.0, 1), (H, -1)]
    M, Mm = sb.blake_mobility(x, planes), sb.blake_mobility(xm, planes)
    n = x.shape[0]
    d = np.r_[np.tile(rb.SIGNS[:3], n), np.tile(rb.SIGNS[3:6], n), np.tile(rb.SIGNS[6:], n)]
    assert np.abs(Mm - d[:, None] * M * d[None, :]).max() <= 1e-13 * np.abs(M).max()


# ------------------------------------------------------------ published single sphere
def _one_sphere(h: float, side: int = 1) -> np.ndarray:
    """M∞ + ΔM (11×11) of one sphere at height h (wall y = 0)."""
    return sb.blake_mobility(np.array([[0.0, side * h, 0.0]]), [(0.0, side)])


@pytest.mark.parametrize("h", [1.0, 1.3, 2.0, 5.0, 17.0])
def test_rpb_self_closed_forms(h):
    """Swan & Brady (2007) RPB single-sphere mobility (ξ = a/h), exactly.

    UF ∥: 1 − 9/16 ξ + 1/8 ξ³ − 1/16 ξ⁵;  UF ⊥: 1 − 9/8 ξ + 1/2 ξ³ − 1/8 ξ⁵  (× 1/6π);
    ΩT ∥: 1 − 5/16 ξ³,  ΩT ⊥: 1 − 1/8 ξ³  (× 1/8π);  Ω_z ← F_x: −(3/32) ξ⁴/6π for a wall
    below (a force along +x turns the sphere in the rolling sense, Ω_z < 0), sign reversed
    for a wall above.  The same forms appear in Perkins & Jones (1992) and in the
    transcription used below.  Tolerance 1e-13: round-off.
    """
    xi = 1 / h
    M = _one_sphere(h) * SIX_PI
    par = 1 - 9 / 16 * xi + 1 / 8 * xi**3 - 1 / 16 * xi**5
    nor = 1 - 9 / 8 * xi + 1 / 2 * xi**3 - 1 / 8 * xi**5
    tol = 1e-13
    assert abs(M[0, 0] - par) < tol and abs(M[2, 2] - par) < tol
    assert abs(M[1, 1] - nor) < tol
    assert abs(M[3, 3] - 0.75 * (1 - 5 / 16 * xi**3)) < tol
    assert abs(M[5, 5] - 0.75 * (1 - 5 / 16 * xi**3)) < tol
    assert abs(M[4, 4] - 0.75 * (1 - 1 / 8 * xi**3)) < tol
    assert abs(M[5, 0] + 3 / 32 * xi**4) < tol and abs(M[0, 5] + 3 / 32 * xi**4) < tol
    assert abs(M[3, 2] - 3 / 32 * xi**4) < tol
    Mu = _one_sphere(h, side=-1) * SIX_PI
    assert abs(Mu[5, 0] - 3 / 32 * xi**4) < tol


def _reduced(M: np.ndarray) -> np.ndarray:
    """FT mobility of a rigid sphere in quiescent fluid (E∞ = 0 eliminates S)."""
    A, B, C = M[:6, :6], M[:6, 6:], M[6:, 6:]
    return A - B @ np.linalg.solve(C, B.T)


@pytest.mark.parametrize("h", [5.0, 10.0, 20.0, 40.0])
def test_faxen_parallel_series(h):
    """Parallel translation with the stresslet: Faxén's series to O(ξ⁵).

    Faxén (1923), as given by Happel & Brenner (1965) and Faucheux & Libchaber (1994, PRE
    49, 5158): 1 − 9/16 ξ + 1/8 ξ³ − 45/256 ξ⁴ − 1/16 ξ⁵.  The FTS model reproduces every
    coefficient (the ξ⁴ term comes from the stresslet, (9√2/32)²/0.9 = 45/256); its first
    deviation is O(ξ⁶) with coefficient ≈ 0.28, so the bound 0.5 ξ⁶ must hold.
    """
    xi = 1 / h
    m = _reduced(_one_sphere(h)) * SIX_PI
    faxen = 1 - 9 / 16 * xi + 1 / 8 * xi**3 - 45 / 256 * xi**4 - 1 / 16 * xi**5
    assert abs(m[0, 0] - faxen) <= 0.5 * xi**6
    assert abs(m[2, 2] - faxen) <= 0.5 * xi**6


def _gcb_rows() -> list[dict[str, float]]:
    with CSV.open() as f:
        lines = [ln for ln in f if not ln.startswith("#")]
    rows = list(csv.DictReader(lines))
    out = []
    for r in rows:
        d = {k: (float(v) if v not in ("", None) else math.nan) for k, v in r.items()}
        d["h"] = math.cosh(round(math.acosh(d["h_over_a"]), 2))  # printed h is rounded
        out.append(d)
    return out


@pytest.mark.parametrize("alpha", [3.0, 2.0])
def test_goldman_cox_brenner_table(alpha):
    """Inverted one-sphere RPB (FTS) vs the exact sphere–wall resistances, h = cosh α.

    Orientation: GCB's wall normal z is our y and their y axis our −z, so their rotation
    Ω_y is our −Ω_z.  On-fluid resistance R = M⁻¹ (our sign) then has
    R[Ux,Ux] = −6π Ft, R[Ux,Ωz] = 6π Fr, R[Ωz,Ux] = 8π Tt, R[Ωz,Ωz] = −8π Tr, and
    R[Uy,Uy] = 6π λ (Brenner 1961).  Fixed sphere in u = γ̇ y e_x: hydrodynamic force
    −F_x = 6π h γ̇ Fs, torque −T_z = −4π γ̇ Ts (their +Ts about their y).

    Tolerances.  Unit-order quantities (Ft, Tr, Fs, Ts, 1/λ): the model's single-sphere
    series agree with the exact ones through ξ³ at least (the UF and ΩT rows through ξ⁵),
    so the first neglected term is ≲ ξ⁴ (coefficients < 1: 0.04 for 1/λ, 0.28 ξ⁶ for Ft),
    plus half a unit in the table's last digit.  Couplings Fr, Tt (∝ ξ⁴): first neglected
    relative term ≲ ξ², plus the table's 5 digits.  At α = 2 the reversed sign of the E–F
    coupling would miss Fs by 1.3e-2 > ξ⁴ = 5e-3.
    """
    row = next(r for r in _gcb_rows() if abs(math.acosh(r["h"]) - alpha) < 1e-9)
    h = row["h"]
    xi = 1 / h
    M = _one_sphere(h)
    R = np.linalg.inv(M)
    half = {"Ft": 5e-5, "Tr": 5e-5, "Fs": 5e-5, "Ts": 5e-6}
    tol = xi**4
    assert abs(R[0, 0] / (-SIX_PI) - row["Ft"]) <= tol + half["Ft"]
    assert abs(R[5, 5] / (-8 * math.pi) - row["Tr"]) <= tol + half["Tr"]
    assert abs(1 / (R[1, 1] / SIX_PI) - 1 / row["Brenner61_table"]) <= tol + 1e-7
    rel = xi**2 + 1e-4
    assert abs(R[0, 5] / SIX_PI / row["Fr"] - 1) <= rel
    assert abs(R[5, 0] / (8 * math.pi) / row["Tt"] - 1) <= rel
    v = np.zeros(11)
    v[0], v[5], v[8] = -h, 0.5, -1 / math.sqrt(2)  # [U − u∞ | Ω − Ω∞ | −E∞], γ̇ = 1
    f = np.linalg.solve(M, v)
    assert abs(-f[0] / (SIX_PI * h) - row["Fs"]) <= tol + half["Fs"]
    assert abs(f[5] / (4 * math.pi) - row["Ts"]) <= tol + half["Ts"]


def test_swan_brady_printed_self_stresslet_terms():
    """Our self EF, ET, ES vs Swan & Brady (2007) as transcribed in a public code.

    Source: stochasticHydroTools/RigidMultiblobsWall, mobilities/
    selfMobilitySwanBradyWithStresslet.py (wall normal n, ξ = a/h, units 1/6π, tensors
    acting on full symmetric S).  Findings, asserted here:
      * EF and ET: equal to ours times −1, both (one overall sign of the E rows/S columns:
        a similarity diag(1, 1, −1) that leaves eigenvalues unchanged — a convention
        difference or a shared sign slip; in this code's convention the GCB shear data
        fix our sign, see test_goldman_cox_brenner_table);
      * ES: the m = ±1, ±2 modes (b3, b5, b4 here) agree; the axisymmetric m = 0 mode
        does not — it matches when the printed nnnn coefficient −(3/80)(20ξ³ − 24ξ⁵ + 9ξ⁷)
        is doubled.  (The transcription's a3 term reads n_j n_k where n_j n_l is meant;
        we use the latter.)
    Tolerance 1e-13: the printed forms are exact rationals.
    """
    n = np.array([0.0, 1.0, 0.0])
    I3 = np.eye(3)
    P = I3 - np.outer(n, n)
    eps = np.zeros((3, 3, 3))
    for a, b, c in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
        eps[a, b, c], eps[b, a, c] = 1.0, -1.0
    en = np.einsum("p,pij->ij", n, eps)
    for h in (1.0, 1.5, 3.0):
        B = sb.wall_block([0, h, 0], [0, h, 0]) * SIX_PI
        c1 = -(3 / 160) * (15 / h**2 - 12 / h**4 + 5 / h**6)
        c2 = (3 / 32) * (3 / h**2 - 3 / h**4 + 1 / h**6)
        c3 = -(3 / 16) * (3 / h**2 - 3 / h**4 + 1 / h**6)
        EF = (c1 * (np.einsum("ik,j->ijk", P, n) + np.einsum("jk,i->ijk", P, n))
              + c2 * np.einsum("ij,k->ijk", P, n) + c3 * np.einsum("i,j,k->ijk", n, n, n))
        assert np.abs(B[6:, 0:3] + np.einsum("mij,ijk->mk", BASIS, EF)).max() < 1e-13
        EL = -(9 / 320) * (5 / h**3 - 4 / h**5) * (np.einsum("j,ik->ijk", n, en)
                                                   + np.einsum("i,jk->ijk", n, en))
        assert np.abs(B[6:, 3:6] + np.einsum("mij,ijk->mk", BASIS, EL)).max() < 1e-13
        a1 = -(3 / 640) * (10 / h**3 - 24 / h**5 + 9 / h**7)
        a2 = -(9 / 640) * (10 / h**3 - 8 / h**5 + 3 / h**7)
        a3 = -(9 / 320) * (15 / h**3 - 16 / h**5 + 6 / h**7)
        a4 = -(3 / 80) * (20 / h**3 - 24 / h**5 + 9 / h**7)
        ein = np.einsum
        base = (a1 * ein("ij,kl->ijkl", P, P)
                + a2 * (ein("ik,jl->ijkl", P, P) + ein("il,jk->ijkl", P, P))
                + a3 * (ein("ik,j,l->ijkl", P, n, n) + ein("il,j,k->ijkl", P, n, n)
                        + ein("jk,i,l->ijkl", P, n, n) + ein("jl,i,k->ijkl", P, n, n)))
        nnnn = ein("i,j,k,l->ijkl", n, n, n, n)
        printed = ein("mij,ijkl,nkl->mn", BASIS, base + a4 * nnnn, BASIS)
        doubled = ein("mij,ijkl,nkl->mn", BASIS, base + 2 * a4 * nnnn, BASIS)
        ours = B[6:, 6:]
        for m in (2, 3, 4):  # b3 = xy, b4 = xz, b5 = yz: m = ±1, ±2 about n = y
            assert abs(ours[m, m] - printed[m, m]) < 1e-13
        assert np.abs(ours[:2, :2] - printed[:2, :2]).max() > 1e-2  # m = 0 differs
        assert np.abs(ours - doubled).max() < 1e-13


# -------------------------------------------------------------------- far from the wall
def test_decay_far_from_wall():
    """ΔM → 0 as h → ∞: self UF ∝ 1/h with the Lorentz/Faxén coefficients 9/16, 9/8.

    h ΔM_UF · 6π → −9/16 (∥), −9/8 (⊥) with relative error O(ξ²) (next term 1/8 ξ³);
    the other self blocks fall at least as ξ²; a pair at fixed separation lifted to height
    h has ΔM = O(1/h).
    """
    for h in (1e2, 1e3, 1e4):
        xi = 1 / h
        B = sb.wall_block([0, h, 0], [0, h, 0]) * SIX_PI
        assert abs(h * B[0, 0] + 9 / 16) <= xi**2
        assert abs(h * B[1, 1] + 9 / 8) <= xi**2
        rest = B.copy()
        rest[:3, :3] = 0.0
        assert np.abs(rest).max() <= xi**2
        P = sb.wall_block([0, h, 0], [2.5, h + 1.0, 1.0]) * SIX_PI
        assert np.abs(P).max() <= 2 * xi


# ---------------------------------------------------- symmetry, positive definiteness
def _min_eig(M: np.ndarray) -> float:
    return float(np.linalg.eigvalsh(0.5 * (M + M.T)).min())


@pytest.mark.parametrize("planar", [False, True])
def test_one_wall_symmetric_positive_definite(planar):
    """One wall: M∞ + ΔM symmetric and SPD, spheres touching the wall and each other.

    Symmetry to round-off (1e-15 relative; the kernel's pair formulas are checked
    independently in test_kernel_reciprocity, the reference in test_reference_symmetric).
    Smallest eigenvalue × 6π observed ≈ 0.12 (3D and monolayer, 40 configurations each);
    0.085 for the raft.
    """
    rng = np.random.default_rng(31 + planar)
    worst = np.inf
    for _ in range(40):
        x = wall_config(8, rng, planar, side=int(rng.choice([1, -1])), plane_y=0.0)
        side = 1 if x[0, 1] > 0 else -1
        idx = active_index(8, True) if planar else None
        M = sb.blake_mobility(x, [(0.0, side)], components=idx)
        assert np.abs(M - M.T).max() <= 1e-15 * np.abs(M).max()
        worst = min(worst, _min_eig(M) * SIX_PI)
    print(f"one wall, planar={planar}: smallest eigenvalue x 6pi = {worst:.4f}")
    assert worst > 0.0
    # a close-packed hexagonal raft of 19 spheres resting on the wall
    pts = [np.array([2 * i + j, 1.0, math.sqrt(3) * j]) for i in range(-2, 3)
           for j in range(-2, 3) if math.hypot(2 * i + j, math.sqrt(3) * j) <= 4 + 1e-9]
    assert _min_eig(sb.blake_mobility(np.array(pts), [(0.0, 1)])) > 0.0


def test_reference_symmetric(rng):
    """The reference (every ordered pair computed separately) is symmetric: reciprocity.

    Tolerance 1e-14 relative: round-off.
    """
    x = wall_config(5, rng, planar=False)
    D = rb.wall_correction_reference(x, 0.0, 1)
    assert np.abs(D - D.T).max() <= 1e-14 * np.abs(D).max()


def test_mutations_are_detected():
    """A sign-flipped coupling block breaks symmetry (one side) or positive definiteness.

    Four spheres resting on the wall, three of them mutually touching: the true matrix has
    smallest eigenvalue × 6π ≈ 0.127; flipping the wall Ω–F coupling (Ω←F and U←T
    together) drives it to ≈ −0.19, flipping only Ω←F makes the matrix asymmetric.
    """
    x = np.array([[0, 1, 0], [2, 1, 0], [1, 1 + math.sqrt(3), 0], [4, 1.5, 0.5]], float)
    n = x.shape[0]
    D = sb.wall_correction(x, 0.0, 1)
    Minf = grand_mobility(x)
    U, W, E = slice(0, 3 * n), slice(3 * n, 6 * n), slice(6 * n, 11 * n)
    assert _min_eig(Minf + D) > 0.0
    for r, c in ((W, U), (E, U)):
        bad = D.copy()
        bad[r, c] *= -1
        assert np.abs(bad - bad.T).max() > 1e-3 * np.abs(D).max()  # symmetry test fails
        bad[c, r] *= -1
        assert _min_eig(Minf + bad) < 0.0  # SPD test fails


# -------------------------------------------------------------------------- two walls
@pytest.mark.parametrize("H", [10.0, 40.0])
def test_two_walls_single_sphere(H):
    """Two-wall superposition (Swan & Brady 2010): one sphere anywhere in the channel.

    Symmetric, SPD (smallest eigenvalue × 6π ≈ 0.041 at H = 10, 0.117 at H = 40, both
    at a wall), mid-channel parallel mobility 1 − 2 · 9/16 ξ + O(ξ³) with ξ = 2a/H.
    """
    worst = np.inf
    for y in np.linspace(1.0, H - 1.0, 17):
        M = sb.blake_mobility(np.array([[0.0, y, 0.0]]), [(0.0, 1), (H, -1)])
        assert np.abs(M - M.T).max() <= 1e-16
        worst = min(worst, _min_eig(M) * SIX_PI)
    print(f"two walls H={H}: single sphere smallest eigenvalue x 6pi = {worst:.4f}")
    assert worst > 0.0
    xi = 2 / H
    M = sb.blake_mobility(np.array([[0.0, H / 2, 0.0]]), [(0.0, 1), (H, -1)])
    assert abs(M[0, 0] * SIX_PI - (1 - 9 / 8 * xi)) <= xi**3


def test_two_walls_few_spheres_wide_channel():
    """H = 40, up to 4 spheres (touching walls and each other): symmetric and SPD."""
    rng = np.random.default_rng(77)
    H = 40.0
    worst = np.inf
    for n in (2, 3, 4):
        for _ in range(15):
            x = wall_config(n, rng, planar=False, top=H - 1)
            flip = rng.random(n) < 0.3  # some spheres at the upper wall instead
            x[flip, 1] = H - x[flip, 1]
            M = sb.blake_mobility(x, [(0.0, 1), (H, -1)])
            assert np.abs(M - M.T).max() <= 1e-15 * np.abs(M).max()
            worst = min(worst, _min_eig(M) * SIX_PI)
    print(f"two walls H=40, n<=4: smallest eigenvalue x 6pi = {worst:.4f}")
    assert worst > 0.0


def test_two_wall_superposition_is_not_positive_definite():
    """A limitation of the superposition, documented: it loses positive definiteness.

    M∞ + ΔM_lower + ΔM_upper = G_lower + G_upper − J: for lateral separations ρ ≫ H both
    wall Green's functions decay (as ρ⁻³) and the pair mobility tends to −J/8π, a
    long-range coupling of the wrong sign.  So rows of spheres lose SPD: a chain of 10
    touching spheres resting on the lower wall has smallest eigenvalue × 6π ≈ −0.78 at
    H = 10 and ≈ −0.11 at H = 40 (one wall alone: +0.12).
    """
    H = 10.0
    x = np.array([[0.0, 5.0, 0.0], [100.0, 5.0, 0.0]])
    M = sb.blake_mobility(x, [(0.0, 1), (H, -1)])
    rho = 100.0
    assert abs(M[0, 3] * 8 * math.pi * rho + 2.0) < 0.1  # → −J_xx = −2/ρ
    assert abs(M[2, 5] * 8 * math.pi * rho + 1.0) < 0.01  # → −J_zz = −1/ρ
    n = 10
    chain = np.column_stack([2.0 * np.arange(n), np.ones(n), np.zeros(n)])
    idx = active_index(n, True)
    assert _min_eig(sb.blake_mobility(chain, [(0.0, 1)], components=idx)) > 0.0
    for H, bound in ((10.0, -0.5), (40.0, -0.05)):
        M = sb.blake_mobility(chain, [(0.0, 1), (H, -1)], components=idx)
        assert _min_eig(M) * SIX_PI < bound


# ---------------------------------------------------------------------------- inputs
def test_bad_input():
    x = np.array([[0.0, 2.0, 0.0]])
    with pytest.raises(ValueError):
        sb.wall_correction(x, 0.0, side=0)
    with pytest.raises(ValueError):
        sb.wall_correction(x, 3.0, side=1)  # centre below a lower wall
    with pytest.raises(ValueError):
        sb.wall_correction(x, 0.0, side=-1)  # centre above an upper wall
    with pytest.raises(ValueError):
        sb.wall_correction(np.zeros(3), 0.0)
