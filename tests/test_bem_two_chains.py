r"""The shipped two-chain BEM table ``reference/data/bem_two_chains.json``
(:mod:`reference.bem.two_chains`): two free parallel chains (N = 3, s = 2.05) side by side
in unbounded shear u∞ = y e_x, centroids ±(d/2) n̂, d = 2 + gap.

Fast tests: the loader and the header; the provenance and error estimates of every row;
the symmetries of the shipped rows (point inversion: Ω₀ = Ω₁, U₀ = −U₁, V₀ = −V₁;
reflections: V = 0 at θ = 0, U = 0 at θ = π/2), which the non-symmetric meshes satisfy only
to their discretisation error; the exact identity of the rotation trick (Ω(0) + Ω(π/2) = −1
and the rigid-rotation velocities, per level); the large-gap limit against the one-chain
table ``reference/data/bem_chains.json`` with the point-stresslet bound.  Slow
(``-m slow``): the cheapest row recomputed at its lowest level, and the rotation trick
against a direct θ = π/2 solve.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from reference.bem import tables as bt
from reference.bem import two_chains as tc
from reference.bem.problems import chain_centers

PI = math.pi
#: mesh-asymmetry bound on the symmetry residuals of the extrapolated values: the one-chain
#: table's bound on its (zero by symmetry) centroid velocities, tests/test_bem_tables.py
SYMMETRY_BOUND = 1e-4


@pytest.fixture(scope="module")
def table() -> tc.TwoChainTable:
    return tc.load()


def _rows(table: tc.TwoChainTable) -> list[dict[str, Any]]:
    assert table.rows, "no rows shipped"
    return table.rows


def test_loader_and_header(table: tc.TwoChainTable, tmp_path: Any) -> None:
    # The header says where the numbers come from: schema, generator, commit, date,
    # machine, units, levels, accuracy floor, error-estimate definition, far-field block.
    h = table.header
    assert h["schema"] == tc.SCHEMA
    for key in ("generator", "git_commit", "date", "machine", "units", "geometry", "levels",
                "accuracy_floor", "error_estimate", "symmetry", "far_field"):
        assert key in h, key
    assert h["accuracy_floor"]["relative"] == bt.ACCURACY_FLOOR
    assert set(h["not_shipped"]).isdisjoint(tc.row_key(r) for r in table.rows)
    # the loader refuses another schema (the one-chain table)
    with pytest.raises(ValueError):
        tc.load(bt.DEFAULT_PATH)
    assert table.row(4.0, 0.0) is table.row(4.0, 1e-12)


def test_rows_provenance_and_estimates(table: tc.TwoChainTable) -> None:
    # Every row: provenance, levels, unknowns, wall time; every quantity finite with an
    # error estimate, one level value per level; Ω within the 1e-3 the BEM claims.
    keys = [tc.row_key(r) for r in _rows(table)]
    assert len(keys) == len(set(keys)), "duplicate rows"
    for r in table.rows:
        assert {"git_commit", "date", "machine"} <= set(r["provenance"])
        assert r["wall_time_s"] > 0 and r["levels"]
        assert len(r["n_unknowns"]) == len(r["levels"])
        assert r["d"] == pytest.approx(2.0 + r["gap"])
        assert len(r["bodies"]) == 2
        for body in r["bodies"]:
            for q in tc.QUANTITIES:
                rec = body[q]
                assert math.isfinite(rec["value"]) and rec["error_estimate"] >= 0, (r, q)
                assert len(rec["level_values"]) == len(r["levels"])
            om = body["omega"]
            assert om["error_estimate"] <= bt.OMEGA_BOUND * abs(om["value"]), tc.row_key(r)


def test_geometry_gap() -> None:
    # The facing spheres of the two chains are `gap` apart, surface to surface, at any θ.
    for theta in (0.0, 0.5 * PI, 0.3):
        for gap in (0.25, 4.0):
            cc = tc.centroids(gap, theta)
            a = chain_centers(3, 2.05, theta, (cc[0, 0], cc[0, 1]))
            b = chain_centers(3, 2.05, theta, (cc[1, 0], cc[1, 1]))
            dist = np.linalg.norm(a[:, None] - b[None], axis=2)
            assert dist.min() - 2.0 == pytest.approx(gap, abs=1e-12)


def test_symmetry_of_shipped_rows(table: tc.TwoChainTable) -> None:
    # Point inversion x → −x swaps the bodies and leaves y e_x invariant: Ω₀ = Ω₁,
    # U₀ = −U₁, V₀ = −V₁.  Reflection (+ reversibility): V = 0 at θ = 0, U = 0 at θ = π/2.
    # The gmsh meshes have neither symmetry, so these hold to the mesh error: within
    # SYMMETRY_BOUND, and Ω₀ − Ω₁ within the two error estimates plus the accuracy floor.
    for r in _rows(table):
        b0, b1 = r["bodies"]
        res = r["symmetry_residual"]["extrapolated"]
        assert res["omega_0_minus_omega_1"] == pytest.approx(
            abs(b0["omega"]["value"] - b1["omega"]["value"]), abs=1e-15)
        for v in res.values():
            assert v < SYMMETRY_BOUND, (tc.row_key(r), res)
        tol = (b0["omega"]["error_estimate"] + b1["omega"]["error_estimate"]
               + bt.ACCURACY_FLOOR * abs(b0["omega"]["value"]))
        assert abs(b0["omega"]["value"] - b1["omega"]["value"]) <= tol, tc.row_key(r)
        zero = "V" if abs(r["theta"]) < 1e-12 else "U"
        assert abs(b0[zero]["value"]) < SYMMETRY_BOUND and abs(b1[zero]["value"]) < 1e-4
        # the residual shrinks with the mesh: finest level below the coarsest
        per = r["symmetry_residual"]["per_level"]
        if len(per) >= 2:
            assert per[-1]["omega_0_minus_omega_1"] <= per[0]["omega_0_minus_omega_1"]


def test_rotation_identity(table: tc.TwoChainTable) -> None:
    # θ = π/2 comes from the θ = 0 LU with the ambient −x e_y; the two ambient flows sum to
    # the rigid rotation y e_x − x e_y (Ω = −1 about the origin), so per body and per
    # level, to round-off: Ω(0) + Ω(π/2) = −1 and, with c(0) = ±(d/2) e_y the θ = 0
    # centroid, U(0) + V(π/2) = ±d/2, V(0) − U(π/2) = 0.
    for r0 in _rows(table):
        if abs(r0["theta"]) > 1e-12:
            continue
        r90 = table.row(r0["gap"], 0.5 * PI)
        if r90 is None or "rotated" not in r0["method"]:
            continue
        for b, sign in ((0, 1.0), (1, -1.0)):
            p, q = r0["bodies"][b], r90["bodies"][b]
            for k in range(len(r0["levels"])):
                w = p["omega"]["level_values"][k] + q["omega"]["level_values"][k]
                assert abs(w + 1.0) < 1e-9
                u = p["U"]["level_values"][k] + q["V"]["level_values"][k]
                assert abs(u - sign * 0.5 * r0["d"]) < 1e-9
                assert abs(p["V"]["level_values"][k] - q["U"]["level_values"][k]) < 1e-9


def _point_stresslet_field(s_xy: float, b: float, x: float, y: float) -> float:
    r"""Ω_z response ½ω′_z + B E′_xy of an axis-x rod at (x, y) from a point stresslet
    S = s_xy (e_x e_y + e_y e_x) at the origin: u′_i = −(3/8π) x_i (x·S·x)/r⁵
    (Kim & Karrila 1991 §2.2; the BEM's stresslet on the body), Bretherton's rotation
    Ω_z = ½ω_z + B (p × E·p)_z with p = e_x."""
    X = np.array([x, y, 0.0])
    r = float(np.linalg.norm(X))
    Sm = np.zeros((3, 3))
    Sm[0, 1] = Sm[1, 0] = s_xy
    xsx = float(X @ Sm @ X)
    g = -(3.0 / (8.0 * PI)) * (np.eye(3) * xsx / r**5 + 2.0 * np.outer(X, Sm @ X) / r**5
                               - 5.0 * np.outer(X, X) * xsx / r**7)   # g[i, l] = ∂_l u′_i
    return 0.5 * (g[1, 0] - g[0, 1]) + b * 0.5 * (g[1, 0] + g[0, 1])


def test_large_gap_limit_against_one_chain(table: tc.TwoChainTable) -> None:
    # At gap 4 (d = 6) each chain's Ω against the free one-chain row (N = 3, s = 2.05) of
    # reference/data/bem_chains.json.  The difference ΔΩ is the hydrodynamic interaction,
    # at leading order in 1/d the other chain's stresslet (module docstring of
    # reference.bem.two_chains): ΔΩ_pt = −3(1 + B) S_xy/(8π d³) = −0.036 at d = 6, with
    # S_xy from the header (one free chain, level 1) and B = 1 + 2Ω₁(0).
    # The bounds and their reasons:
    # (1) sign(ΔΩ(0)) = sign(ΔΩ_pt) (the neighbour's stresslet speeds the rotation at
    #     θ = 0) and ΔΩ(π/2) = −ΔΩ(0) (the rotation identity, both tables);
    # (2) |ΔΩ| ≤ |ΔΩ_pt|: the point value is the leading multipole term, and the finite
    #     length (half-length l = 3.05 ≈ d/2) only lowers it — the kernel ∂u′_y/∂x ∝
    #     (1 − 5x²/r²)/r⁵ falls off and changes sign at |x| = r/2 along the axis;
    # (3) the sphere-resolved leading term (S/3 on each sphere of the source, the response
    #     averaged over the three spheres of the receiver) within 30 %: the partition of S
    #     among the spheres is not known from the one-chain table (uniform vs. all on the
    #     end spheres differ by 14 % at d = 6), the mutual reflections are O(|∇u′|/γ̇) ≈ 2 %
    #     and the spheres' own higher moments O((a/d)²) ≈ 3 %; 30 % ≈ twice their sum.
    one = bt.load().free_row(3, 2.05)
    assert one is not None
    ff = table.header["far_field"]
    assert ff["N"] == 3 and ff["s"] == pytest.approx(2.05)
    b = 1.0 + 2.0 * one["omega_0"]["value"]
    r0, r90 = table.row(4.0, 0.0), table.row(4.0, 0.5 * PI)
    if r0 is None:
        pytest.skip("gap 4 row not shipped")
    d = r0["d"]
    d_pt = -3.0 * (1.0 + b) * ff["S_xy"] / (8.0 * PI * d**3)
    xs = (np.arange(3) - 1.0) * 2.05
    d_res = sum(_point_stresslet_field(ff["S_xy"] / 3.0, b, xr - xq, d)
                for xr in xs for xq in xs) / 3.0
    for body in r0["bodies"]:
        dw = body["omega"]["value"] - one["omega_0"]["value"]
        assert np.sign(dw) == np.sign(d_pt) == -1.0, (dw, d_pt)
        assert abs(dw) <= abs(d_pt), (dw, d_pt)
        assert abs(dw - d_res) <= 0.3 * abs(d_res), (dw, d_res)
    if r90 is not None:
        for body in r90["bodies"]:
            dw90 = body["omega"]["value"] - one["omega_90"]["value"]
            dw0 = r0["bodies"][0]["omega"]["value"] - one["omega_0"]["value"]
            # both tables satisfy Ω(0) + Ω(π/2) = −1, so this holds to their estimates
            tol = (body["omega"]["error_estimate"] + one["omega_90"]["error_estimate"]
                   + bt.ACCURACY_FLOOR)
            assert abs(dw90 + dw0) <= tol + 1e-9, (dw90, dw0)


def test_interaction_grows_as_gap_closes(table: tc.TwoChainTable) -> None:
    # |Ω(0) − Ω₁(0)| grows monotonically as the gap closes (the interaction strengthens);
    # a sign error or a swapped body would break it.
    one = bt.load().free_row(3, 2.05)
    assert one is not None
    rows = sorted((r for r in _rows(table) if abs(r["theta"]) < 1e-12),
                  key=lambda r: -r["gap"])
    dws = [abs(r["bodies"][0]["omega"]["value"] - one["omega_0"]["value"]) for r in rows]
    assert all(b > a for a, b in zip(dws, dws[1:], strict=False)), dws


# ---------------------------------------------------------------------------------------
def _cheapest(table: tc.TwoChainTable) -> tuple[dict[str, Any], dict[str, Any]]:
    r0 = max((r for r in _rows(table) if abs(r["theta"]) < 1e-12), key=lambda r: r["gap"])
    r90 = table.row(r0["gap"], 0.5 * PI)
    assert r90 is not None
    return r0, r90


def _close_at_level(new: float, old: dict[str, Any], k: int, scale: float) -> bool:
    """|new − shipped level value k| within the level-k discretisation error (its distance
    to the extrapolated value), the shipped estimate and the accuracy floor: the same
    code on the same machine reproduces it to round-off, another gmsh may mesh level k
    differently, which moves it by about its own discretisation error."""
    lvk = old["level_values"][k]
    tol = abs(lvk - old["value"]) + old["error_estimate"] + bt.ACCURACY_FLOOR * scale
    return abs(new - lvk) <= tol


@pytest.mark.slow
def test_recompute_cheapest_row_lowest_level(table: tc.TwoChainTable) -> None:
    # The largest gap at its lowest level (~15 s): U, V, Ω of both bodies, θ = 0 and π/2.
    r0, r90 = _cheapest(table)
    lev = r0["levels"][0]
    new = tc.two_chain_level_0_90(r0["N"], r0["s"], r0["gap"], lev)
    for th, row in ((0.0, r0), (0.5 * PI, r90)):
        assert new[th]["n_unknowns"] == row["n_unknowns"][0]
        for b in range(2):
            om = row["bodies"][b]["omega"]["value"]
            scale = max(abs(om) * (row["s"] + 1.0), 1.0)   # velocity scale of the chain
            for q in tc.QUANTITIES:
                old = row["bodies"][b][q]
                sc = abs(old["value"]) if q == "omega" else scale
                assert _close_at_level(new[th]["bodies"][b][q], old, 0, sc), (th, b, q)


@pytest.mark.slow
def test_rotation_trick_against_direct_solve(table: tc.TwoChainTable) -> None:
    # θ = π/2 on its own (rotated) mesh at the lowest level against the shipped row (made
    # with the rotation trick on the θ = 0 mesh): equal within the level's discretisation
    # error (the meshes differ).
    _, r90 = _cheapest(table)
    lev = r90["levels"][0]
    new = tc.two_chain_level(r90["N"], r90["s"], r90["gap"], 0.5 * PI, lev)
    for b in range(2):
        old = r90["bodies"][b]["omega"]
        assert _close_at_level(new["bodies"][b]["omega"], old, 0, abs(old["value"]))
        oldv = r90["bodies"][b]["V"]
        assert _close_at_level(new["bodies"][b]["V"], oldv, 0, 1.0)
