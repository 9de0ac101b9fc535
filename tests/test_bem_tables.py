"""The shipped BEM table ``reference/data/bem_chains.json`` (``reference.bem.tables``).

Fast tests: the file loads, every row carries its provenance and error estimates, and the
identity Ω(0) + Ω(π/2) = −γ̇ holds in every free row (the two ambient flows of one LU sum to
a rigid rotation).  Slow tests (``-m slow``): regenerate cheap rows with the current code
and compare with the shipped values within their stated error estimates, and check the
rotation trick (θ = π/2 as the ambient flow −x e_y on the θ = 0 mesh) against a direct
θ = π/2 solve.
"""

from __future__ import annotations

import math

import pytest

from reference.bem import chain_in_shear_extrapolated
from reference.bem import tables as bt

PI = math.pi


@pytest.fixture(scope="module")
def table() -> bt.Tables:
    return bt.load()


def _close(new: float, old: dict, extra: float = 0.0, scale: float | None = None) -> bool:
    """|new − shipped| within the shipped error estimate plus the table's accuracy floor
    (relative to ``scale``, default |value|), plus ``extra``.  The same code on the same
    machine reproduces the value to round-off; another gmsh or BLAS may mesh or factorise
    differently, which moves the value by the discretisation error, i.e. within that
    bound; a change of the BEM beyond it means the table must be regenerated."""
    sc = abs(old["value"]) if scale is None else scale
    return abs(new - old["value"]) <= old["error_estimate"] + bt.ACCURACY_FLOOR * sc + extra


def test_table_loads_with_provenance(table: bt.Tables) -> None:
    # The header and every row say where the numbers come from (issue 16: commit, mesh
    # levels, error estimate); a hand-edited row without them fails here.
    h = table.header
    assert h["schema"] == bt.SCHEMA
    for key in ("git_commit", "date", "machine", "levels", "error_estimate"):
        assert key in h, key
    keys = [bt.row_key(r) for r in table.rows]
    assert len(keys) == len(set(keys)), "duplicate rows"
    assert table.free_row(2, 2.05) is not None, "the doublet row is the tight check"
    for r in table.rows:
        assert {"git_commit", "date", "machine"} <= set(r["provenance"]), bt.row_key(r)
        assert r["wall_time_s"] > 0 and r["levels"]
        qs = ("omega_0", "omega_90") if r["kind"] == "free" else ("omega", "U", "V")
        for q in qs:
            rec = r[q]
            assert math.isfinite(rec["value"]) and rec["error_estimate"] >= 0, (keys, q)
            assert len(rec["level_values"]) == len(r["levels"])


def test_free_rows_rotation_identity_and_bound(table: bt.Tables) -> None:
    # Ω(0) + Ω(π/2) = −γ̇ exactly (rigid rotation = y e_x − x e_y), to round-off; and every
    # Ω within the 1e-3 the BEM claims (issue 11) by its own estimate.
    for r in table.free():
        assert abs(r["omega_0"]["value"] + r["omega_90"]["value"] + 1.0) < 1e-9, bt.row_key(r)
        for q in ("omega_0", "omega_90"):
            assert r[q]["error_estimate"] <= bt.OMEGA_BOUND * abs(r[q]["value"])
        # centroid velocity zero by point symmetry: mesh asymmetry only (~1e-5)
        assert abs(r["U_0"]["value"]) < 1e-4 and abs(r["V_0"]["value"]) < 1e-4


def test_period_helpers() -> None:
    # Jeffery: Ω = −(r² sin² + cos²)/(r² + 1) gives T = 2π (r + 1/r)
    r = 3.0
    om0, om90 = -1 / (r * r + 1), -r * r / (r * r + 1)
    assert bt.period(om0, om90) == pytest.approx(2 * PI * (r + 1 / r), rel=1e-14)


@pytest.mark.slow
def test_regenerate_doublet_row(table: bt.Tables) -> None:
    # The cheapest row (N = 2, s = 2.05, ~20 s): the current code reproduces the shipped
    # values within their stated error estimate (a change of the BEM that moves the
    # table by more than its own error bar fails here, and the table must be regenerated).
    old = table.free_row(2, 2.05)
    new = bt.free_chain_row(2, 2.05, tuple(old["levels"]))
    for q in ("omega_0", "omega_90"):
        assert _close(new[q]["value"], old[q]), (q, new[q], old[q])


@pytest.mark.slow
def test_rotation_trick_against_direct_solve(table: bt.Tables) -> None:
    # θ = π/2 obtained on the θ = 0 mesh with the ambient flow −x e_y (rotation
    # invariance) against a direct θ = π/2 solve on its own (rotated) mesh: equal within
    # the two error estimates and the floor (the meshes differ: only to the discretisation
    # error).
    old = table.free_row(2, 2.05)
    _, _, W = chain_in_shear_extrapolated(2, 2.05, 0.5 * PI, levels=tuple(old["levels"]))
    assert _close(W.value, old["omega_90"], W.error_estimate), (W, old["omega_90"])


@pytest.mark.slow
def test_regenerate_plane_row(table: bt.Tables) -> None:
    # One plane row (N = 2, far from the wall, θ = π/4: the only θ with V ≠ 0): Ω, U, V
    # reproduced within the stated error estimates.
    rows = [r for r in table.plane() if r["N"] == 2 and r["L2l"] == 2.5
            and abs(r["theta"] - 0.25 * PI) < 1e-9]
    if not rows:
        pytest.skip("plane row N=2, L/2l=2.5, θ=45° not shipped")
    old = rows[0]
    new = bt.plane_row(2, old["s"], old["L2l"], old["theta"], tuple(old["levels"]))
    for q in ("omega", "U", "V"):
        # V, U: the floor relative to the velocity scale |Ω| l of the chain, not to V
        sc = None if q == "omega" else abs(old["omega"]["value"]) * (old["s"] / 2 + 1)
        assert _close(new[q]["value"], old[q], scale=sc), (q, new[q], old[q])
