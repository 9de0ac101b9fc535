r"""BEM reference: two rigid chains side by side in unbounded simple shear, shipped as JSON.

Geometry (CONVENTIONS.md: a = μ = 1, u∞ = γ̇ y e_x with γ̇ = 1, θ from +x
counter-clockwise).  Two identical straight chains of N unit spheres at centre spacing s,
both with the axis **p** = (cos θ, sin θ, 0), centroids at

.. math::  \mathbf c_\pm = \pm\tfrac d2\,\hat{\mathbf n},\qquad
           \hat{\mathbf n} = (-\sin\theta, \cos\theta, 0),\qquad d = 2 + \mathrm{gap},

so the facing spheres are ``gap`` apart (surface to surface).  Body 0 is the chain at
**c**₊, body 1 the one at **c**₋; each is a separate force- and torque-free rigid body
(:class:`reference.bem.BemSolver` with ``body_of`` = 0 for the spheres of the first chain,
1 for the second; torques and rotations about each centroid).  The solver's ``mobility``
returns, in the z-even parity, (U_x, U_y, Ω_z) of body 0, then of body 1.

*Symmetries (checks of the mesh, not imposed).*  The point inversion **x** → −**x** maps
the pair onto itself with the bodies swapped and leaves y e_x invariant, so

.. math::  \mathbf U_1 = -\mathbf U_0,\qquad \Omega_1 = \Omega_0 .

At θ = 0 the reflection x → −x maps each chain onto itself and y e_x onto −y e_x; with the
reversibility of Stokes flow, V₀ = V₁ = 0.  At θ = π/2 the reflection y → −y gives
U₀ = U₁ = 0.  The meshes (gmsh, graded towards the near contacts of every sphere,
:func:`reference.bem.problems.sphere_meshes`) have neither symmetry exactly, so the
residuals |Ω₀ − Ω₁|, |U₀ + U₁|, |V₀ + V₁| and the zero components are recorded per row.

*θ = π/2 from the θ = 0 LU (as* :mod:`reference.bem.tables` *does for one chain).*  The
configuration at θ = π/2 seen in axes rotated by −π/2 about z, (x, y) → (y, −x), is the θ = 0
configuration with the same body labels (n̂(π/2) = (−1, 0) maps to n̂(0) = (0, 1)), and the
ambient flow y e_x becomes −x e_y.  So one factorisation per level gives both angles; the
θ = π/2 velocities are rotated back, (U, V) = (−U′_y, U′_x), Ω unchanged.  The two ambient
flows sum to the rigid rotation y e_x − x e_y (Ω = −γ̇ about the origin), under which the
two bodies move rigidly with it, so exactly (to round-off)

.. math::  \Omega(0) + \Omega(\pi/2) = -\dot\gamma,\qquad
           \mathbf U(0) + \mathbf R_{-\pi/2}\mathbf U(\pi/2) = -\dot\gamma\,
           \mathbf e_z\times\mathbf c(0)

per body: the θ = π/2 row holds no information independent of the θ = 0 row of the same gap
(its absolute error estimates equal those of θ = 0).  :func:`two_chain_level` also solves
any θ directly on its own mesh (the slow test compares it with the trick).

*Mesh extrapolation* exactly as :func:`reference.bem.tables.free_chain_row`: every
quantity over the row's levels with :func:`reference.bem.tables.combine` (Richardson with
the observed order, :func:`reference.bem.richardson`; two levels: the finest value and
|q₁ − q₀|) and stored with :func:`reference.bem.tables._q` as ``{"value",
"error_estimate", "order", "level_values", "extrapolated"}``.

*Far field.*  At leading order in 1/d a free chain in shear is a point stresslet S (the
solver's stresslet on the body, Kim & Karrila's convention, +20π/3 E for a sphere); its
disturbance u′_i = −(3/8π) x_i x_j x_k S_jk / r⁵ (Kim & Karrila 1991, §2.2, μ = 1) at the
other centroid, a distance d along n̂, has at θ = 0 the vorticity ω′_z = −(3/4π) S_xy/d³
and strain E′_xy = −(3/8π) S_xy/d³.  (A single chain at θ = 0 in y e_x has only S_xy:
the reflection x → −x with reversibility flips the sign of the diagonal components.)  A
fore-aft symmetric body of revolution rotates with Ω_z = ω_z/2 + B (p × E·p)_z (Bretherton
1962; B from Ω₁(0) = −γ̇(1 − B)/2, Ω₁ the single chain), so

.. math::  \Delta\Omega(0) = \Omega(0) - \Omega_1(0) \approx
           -\frac{3 (1 + B)}{8\pi}\,\frac{S_{xy}}{d^3} = -\Delta\Omega(\pi/2),

with corrections of relative order (l/d)², l = (N − 1)s/2 + 1 the chain half-length
(at N = 3, s = 2.05, d = 6: (l/d)² = 0.26, and the measured ΔΩ is half the point value:
spreading source and receiver along the axis lowers the average of the kernel
∂u′_y/∂x ∝ (1 − 5x²/r²)/r⁵, which changes sign at |x| = r/2).  :func:`far_field` stores
S_xy of the single free chain (level 1) and this estimate in the header for the large-gap
test.

Run ``python -m reference.bem.two_chains --out reference/data/bem_two_chains.json``
(single-threaded BLAS/numba); rows already present are kept, missing ones are computed
cheapest first (large gaps first) and the file is rewritten after every gap.  Never imports
:mod:`sd`.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .problems import chain_centers, rigid_in_shear, sphere_meshes
from .solve import BemSolver, Quadrature
from .tables import ACCURACY_FLOOR, FREE_LEVELS, OMEGA_BOUND, VELOCITY_BOUND, _q, combine
from .tables import provenance as _provenance

SCHEMA = "sdfiber.bem_two_chains/1"
#: default location of the shipped table
DEFAULT_PATH = Path(__file__).resolve().parents[1] / "data" / "bem_two_chains.json"
#: the grid: N, s, surface gaps (cheapest = largest first), angles
N_SPHERES = 3
SPACING = 2.05
GAPS = (4.0, 2.0, 1.0, 0.5, 0.25)
THETAS = (0.0, 0.5 * math.pi)
#: default mesh levels: those of the one-chain free rows (reference.bem.tables.FREE_LEVELS)
LEVELS = FREE_LEVELS
#: per-body quantities stored in a row
QUANTITIES = ("U", "V", "omega")


def centroids(gap: float, theta: float) -> np.ndarray:
    """Centroids (2, 3): ±(d/2) n̂, n̂ = (−sin θ, cos θ, 0), d = 2 + gap."""
    if not gap > 0.0:
        raise ValueError(f"gap must be > 0, got {gap}")
    d = 2.0 + float(gap)
    nh = np.array([-math.sin(theta), math.cos(theta), 0.0])
    return np.array([0.5 * d * nh, -0.5 * d * nh])


def _solver(n_spheres: int, spacing: float, gap: float, theta: float, level: int,
            quad: Quadrature | None) -> BemSolver:
    """The two-body solver of the pair at θ (meshes graded towards every near contact)."""
    if n_spheres < 1:
        raise ValueError(f"n_spheres must be >= 1, got {n_spheres}")
    if n_spheres > 1 and not spacing > 2.0:
        raise ValueError(f"spacing must be > 2 (touching at 2), got {spacing}")
    cc = centroids(gap, theta)
    cen = np.vstack([chain_centers(n_spheres, spacing, theta, (c[0], c[1])) for c in cc])
    meshes = sphere_meshes(cen, level, False)
    return BemSolver(meshes, [0] * n_spheres + [1] * n_spheres, cc, wall=False,
                     parity="even", quad=quad or Quadrature())


def _bodies(V: np.ndarray) -> list[dict[str, float]]:
    """Mode vector (U₀, V₀, Ω₀, U₁, V₁, Ω₁) -> per-body dicts."""
    return [{"U": float(V[3 * b]), "V": float(V[3 * b + 1]), "omega": float(V[3 * b + 2])}
            for b in range(2)]


def two_chain_level(n_spheres: int, spacing: float, gap: float, theta: float, level: int,
                    quad: Quadrature | None = None) -> dict[str, Any]:
    """Two free parallel chains at angle θ in u∞ = y e_x at one mesh level, solved directly.

    The pair is meshed at θ (see the module docstring for the geometry).  Returns
    ``bodies`` — [{"U", "V", "omega"}] for body 0 (centroid +(d/2) n̂) and body 1 — and
    ``n_unknowns`` (size of the reduced z-even collocation system).
    """
    s = _solver(n_spheres, spacing, gap, theta, level, quad)
    u = np.zeros_like(s.X)
    u[:, 0] = s.X[:, 1]
    V = s.mobility(u)["V"]
    return {"bodies": _bodies(V), "n_unknowns": int(s.n_red), "theta": float(theta)}


def two_chain_level_0_90(n_spheres: int, spacing: float, gap: float, level: int,
                         quad: Quadrature | None = None) -> dict[float, dict[str, Any]]:
    """θ = 0 and θ = π/2 at one mesh level from one LU on the θ = 0 mesh.

    θ = 0: ambient y e_x.  θ = π/2: ambient −x e_y in the frame rotated by −π/2, velocities
    rotated back, (U, V) = (−U′_y, U′_x).  Keys of the result: 0.0 and π/2.
    """
    s = _solver(n_spheres, spacing, gap, 0.0, level, quad)
    u0 = np.zeros_like(s.X)
    u0[:, 0] = s.X[:, 1]
    u90 = np.zeros_like(s.X)
    u90[:, 1] = -s.X[:, 0]
    V0 = s.mobility(u0)["V"]
    Vr = s.mobility(u90)["V"].copy()
    V90 = Vr.copy()
    for b in range(2):
        V90[3 * b], V90[3 * b + 1] = -Vr[3 * b + 1], Vr[3 * b]
    n = int(s.n_red)
    return {0.0: {"bodies": _bodies(V0), "n_unknowns": n, "theta": 0.0},
            0.5 * math.pi: {"bodies": _bodies(V90), "n_unknowns": n, "theta": 0.5 * math.pi}}


def _is_quarter(theta: float) -> bool:
    return abs(theta - 0.5 * math.pi) < 1e-12


def _row_from_levels(n_spheres: int, spacing: float, gap: float, theta: float,
                     levels: tuple[int, ...], lv: list[dict[str, Any]], method: str,
                     wall_time_s: float) -> dict[str, Any]:
    """Assemble a table row from the per-level results (extrapolation as free_chain_row)."""
    row: dict[str, Any] = {"kind": "two_chains", "N": int(n_spheres), "s": float(spacing),
                           "gap": float(gap), "d": 2.0 + float(gap), "theta": float(theta),
                           "levels": list(levels), "method": method,
                           "n_unknowns": [d["n_unknowns"] for d in lv]}
    row["bodies"] = [{q: _q(combine([d["bodies"][b][q] for d in lv])) for q in QUANTITIES}
                     for b in range(2)]
    # symmetry residuals per level and of the extrapolated values (mesh checks)
    zero = "V" if abs(theta) < 1e-12 else ("U" if _is_quarter(theta) else None)

    def resid(get: Callable[[int, str], float]) -> dict[str, float]:
        out = {"omega_0_minus_omega_1": abs(get(0, "omega") - get(1, "omega")),
               "U_0_plus_U_1": abs(get(0, "U") + get(1, "U")),
               "V_0_plus_V_1": abs(get(0, "V") + get(1, "V"))}
        if zero is not None:
            out[f"max_abs_{zero}"] = max(abs(get(0, zero)), abs(get(1, zero)))
        return out

    row["symmetry_residual"] = {
        "extrapolated": resid(lambda b, q: row["bodies"][b][q]["value"]),
        "per_level": [resid(lambda b, q, d=d: d["bodies"][b][q]) for d in lv],
        "expected": "Ω₀ = Ω₁, U₀ = −U₁, V₀ = −V₁ (point inversion); "
                    + ("V = 0 at θ = 0 (reflection x → −x)" if zero == "V" else
                       "U = 0 at θ = π/2 (reflection y → −y)" if zero == "U" else "")}
    row["wall_time_s"] = float(wall_time_s)
    return row


def two_chain_rows(n_spheres: int, spacing: float, gap: float,
                   levels: tuple[int, ...] = LEVELS,
                   log: Callable[[str], None] | None = None) -> list[dict[str, Any]]:
    """The θ = 0 and θ = π/2 rows of one gap from one LU per level (the rotation trick).

    Both rows carry the shared wall time (``wall_time_s``, one computation for the two)."""
    t0 = time.perf_counter()
    per: dict[float, list[dict[str, Any]]] = {0.0: [], 0.5 * math.pi: []}
    for lev in levels:
        t = time.perf_counter()
        res = two_chain_level_0_90(n_spheres, spacing, gap, lev)
        for th in per:
            per[th].append(res[th])
        if log:
            log(f"  gap={gap:g} level {lev}: {res[0.0]['n_unknowns']} unknowns, "
                f"{time.perf_counter() - t:.0f} s, Ω₀(0) = {res[0.0]['bodies'][0]['omega']:.8f}")
    wall = time.perf_counter() - t0
    method = ("one LU per level on the θ = 0 mesh; θ = π/2 as the ambient −x e_y in axes "
              "rotated by −π/2 (two_chain_level_0_90); wall time shared by the θ = 0 and "
              "θ = π/2 rows")
    return [_row_from_levels(n_spheres, spacing, gap, th, levels, per[th], method, wall)
            for th in per]


def two_chain_row(n_spheres: int, spacing: float, gap: float, theta: float,
                  levels: tuple[int, ...] = LEVELS, direct: bool = False) -> dict[str, Any]:
    """One table row: U, V, Ω of both chains at (gap, θ), extrapolated over ``levels``
    exactly as :func:`reference.bem.tables.free_chain_row` (``combine``, ``_q``).

    θ ∈ {0, π/2} uses the rotation trick (:func:`two_chain_rows`, one LU per level for both
    angles) unless ``direct``; other θ, or ``direct``, mesh the pair at θ
    (:func:`two_chain_level`).
    """
    if not direct and (abs(theta) < 1e-12 or _is_quarter(theta)):
        rows = two_chain_rows(n_spheres, spacing, gap, levels)
        return rows[0] if abs(theta) < 1e-12 else rows[1]
    t0 = time.perf_counter()
    lv = [two_chain_level(n_spheres, spacing, gap, theta, lev) for lev in levels]
    return _row_from_levels(n_spheres, spacing, gap, theta, levels, lv,
                            "direct solve on the mesh of the pair at θ (two_chain_level)",
                            time.perf_counter() - t0)


# ---------------------------------------------------------------------------------------
def far_field(n_spheres: int = N_SPHERES, spacing: float = SPACING,
              level: int = 1) -> dict[str, Any]:
    """Stresslet S_xy of the single free chain at θ = 0 (one mesh level: only a far-field
    estimate is made of it) and the point-stresslet coefficient
    ΔΩ(0)·d³ = −3(1 + B) S_xy/(8π) with B = 1 + 2Ω₁(0) (module docstring).

    S is the symmetric first moment of the traction the fluid exerts on the body (the
    solver's ``S``; Kim & Karrila's stresslet, +20π/3 E for a sphere), whose disturbance
    is u′_i = −(3/8π) x_i x_j x_k S_jk / r⁵ (the Taylor expansion of the single layer
    −(1/8π)∫G·f dS)."""
    cen = chain_centers(n_spheres, spacing, 0.0)
    res = rigid_in_shear(sphere_meshes(cen, level, False), cen.mean(axis=0), False)
    s_xy = float(res["S"][0, 1])
    om = float(res["U"][2])
    b = 1.0 + 2.0 * om
    return {"N": int(n_spheres), "s": float(spacing), "level": int(level),
            "S_xy": s_xy, "omega_single_level": om, "B": b,
            "delta_omega_0_times_d3": -3.0 * (1.0 + b) * s_xy / (8.0 * math.pi),
            "half_length": 0.5 * (n_spheres - 1) * spacing + 1.0,
            "formula": "ΔΩ(0) = Ω(0) − Ω_single(0) ≈ −3(1 + B) S_xy/(8π d³) = −ΔΩ(π/2); "
                       "u′_i = −(3/8π) x_i x_j x_k S_jk/r⁵ with S the stresslet on the "
                       "body (solver convention = Kim & Karrila's); relative corrections "
                       "O((l/d)²), l the chain half-length"}


def header(levels: tuple[int, ...] = LEVELS,
           far: dict[str, Any] | None = None) -> dict[str, Any]:
    """Header of a generation run: schema, generator, provenance, units, levels, bounds."""
    return {
        "schema": SCHEMA,
        "generator": "reference.bem.two_chains (python -m reference.bem.two_chains)",
        "functions": {
            "rows": "reference.bem.two_chains.two_chain_rows (one LU per level on the θ = 0 "
                    "mesh; θ = π/2 as the ambient −x e_y by rotation invariance), "
                    "reference.bem.tables.combine over the row's levels",
            "far_field": "reference.bem.two_chains.far_field",
        },
        **_provenance(),
        "geometry": "two identical parallel straight chains of N unit spheres at centre "
                    "spacing s, axis (cos θ, sin θ, 0), centroids ±(d/2) n̂ with "
                    "n̂ = (−sin θ, cos θ, 0), d = 2 + gap (gap: surface gap of the facing "
                    "spheres); body 0 at +(d/2) n̂; each a free (force- and torque-free) "
                    "rigid body; unbounded shear",
        "units": "a = μ = 1, γ̇ = 1, u∞ = γ̇ y e_x, θ from +x counter-clockwise, "
                 "Ω < 0 tumbling (CONVENTIONS.md); U, V: centroid velocity of each body, "
                 "Ω: its angular velocity about z",
        "levels": {"default": list(levels), "one_chain_table": list(FREE_LEVELS),
                   "note": "each row lists its own levels"},
        "omega_bound": OMEGA_BOUND, "velocity_bound": VELOCITY_BOUND,
        "error_estimate": "as reference/data/bem_chains.json (reference.bem.tables.combine): "
                          "|Richardson step| with the observed order (or |q2 - q1| when the "
                          "level sequence is not monotone / the order is outside [2, 8]); "
                          "two levels: |q1 - q0|.  A mesh-refinement estimate only: add the "
                          "accuracy floor.  θ = π/2 rows: the same absolute estimates as the "
                          "θ = 0 row of the gap (same LU, Ω(0) + Ω(π/2) = −1 exactly)",
        "accuracy_floor": {
            "relative": ACCURACY_FLOOR,
            "why": "the level-independent quadrature error of the BEM, as stated for "
                   "reference/data/bem_chains.json (same code, same quadrature)"},
        "symmetry": "Ω₀ = Ω₁, U₀ = −U₁, V₀ = −V₁ (point inversion); V = 0 at θ = 0, U = 0 "
                    "at θ = π/2 (reflections + reversibility); the meshes are not "
                    "symmetric, so the residuals (row['symmetry_residual']) measure the "
                    "mesh error",
        "far_field": far,
    }


def row_key(row: dict[str, Any]) -> str:
    """``two_chains:N=3,s=2.05,gap=4,theta=0``."""
    return (f"two_chains:N={row['N']},s={row['s']:g},gap={row['gap']:g},"
            f"theta={round(math.degrees(row['theta']))}")


def _write(out: Path, data: dict[str, Any]) -> None:
    data["header"]["total_wall_time_s"] = sum(
        r["wall_time_s"] for r in data["rows"] if abs(r["theta"]) < 1e-12 or
        "shared" not in r.get("method", ""))
    have = {row_key(r) for r in data["rows"]}
    data["header"]["not_shipped"] = [
        k for k in (row_key({"N": N_SPHERES, "s": SPACING, "gap": g, "theta": t})
                    for g in GAPS for t in THETAS) if k not in have]
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".tmp")
    tmp.write_text(json.dumps(data, indent=1, ensure_ascii=False) + "\n")
    tmp.replace(out)


def generate(out: Path, gaps: Iterable[float] = GAPS, levels: tuple[int, ...] = LEVELS,
             budget_s: float | None = None,
             log: Callable[[str], None] = print) -> dict[str, Any]:
    """Compute the missing rows (gap by gap, in the order given) and rewrite ``out`` after
    each gap; rows already in ``out`` are kept.  ``budget_s``: start no new gap after it."""
    old = json.loads(out.read_text()) if out.exists() else None
    far = old["header"].get("far_field") if old else None
    if far is None or "S_xy" not in far:
        far = far_field()
    data: dict[str, Any] = {"header": header(levels, far), "rows": old["rows"] if old else []}
    if old:
        data["header"]["previous_runs"] = old["header"].get("previous_runs", []) + [
            {k: old["header"].get(k) for k in ("git_commit", "date", "machine")}]
    t0 = time.perf_counter()
    for gap in gaps:
        keys = [row_key({"N": N_SPHERES, "s": SPACING, "gap": gap, "theta": t})
                for t in THETAS]
        if all(k in {row_key(r) for r in data["rows"]} for k in keys):
            continue
        if budget_s is not None and time.perf_counter() - t0 > budget_s:
            log(f"budget of {budget_s:.0f} s spent: stopping before gap {gap:g}")
            break
        log(f"gap {gap:g} ...")
        rows = two_chain_rows(N_SPHERES, SPACING, gap, tuple(levels), log)
        prov = _provenance()
        for r in rows:
            r["provenance"] = prov
        data["rows"] = [r for r in data["rows"] if row_key(r) not in keys] + rows
        data["rows"].sort(key=lambda r: (-r["gap"], r["theta"]))
        _write(out, data)
        log(f"gap {gap:g}: {rows[0]['wall_time_s']:.0f} s "
            f"({time.perf_counter() - t0:.0f} s total)")
    return data


def refresh_header(out: Path) -> None:
    """Rewrite the header of ``out`` with the current code's (rows untouched; the far-field
    block recomputed; the old header's provenance goes to ``previous_runs``)."""
    old = json.loads(out.read_text())
    levels = tuple(old["header"]["levels"]["default"])
    data = {"header": header(levels, far_field()), "rows": old["rows"]}
    data["header"]["previous_runs"] = old["header"].get("previous_runs", []) + [
        {k: old["header"].get(k) for k in ("git_commit", "date", "machine")}]
    _write(out, data)


# ---------------------------------------------------------------------------------------
@dataclass
class TwoChainTable:
    """The loaded table: header and rows, with a look-up."""

    header: dict[str, Any]
    rows: list[dict[str, Any]]

    def row(self, gap: float, theta: float) -> dict[str, Any] | None:
        """The row of (gap, θ), or None if not shipped."""
        for r in self.rows:
            if abs(r["gap"] - gap) < 1e-9 and abs(r["theta"] - theta) < 1e-9:
                return r
        return None


def load(path: str | Path | None = None) -> TwoChainTable:
    """Read the shipped table (default ``reference/data/bem_two_chains.json``); ``.rows``
    are the rows."""
    p = Path(path) if path is not None else DEFAULT_PATH
    data = json.loads(p.read_text())
    if data.get("header", {}).get("schema") != SCHEMA:
        raise ValueError(f"{p}: not a {SCHEMA} table")
    return TwoChainTable(data["header"], data["rows"])


def main(argv: list[str] | None = None) -> None:
    """Command line: ``python -m reference.bem.two_chains --out PATH [--gaps ...]``."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=DEFAULT_PATH)
    ap.add_argument("--gaps", type=float, nargs="+", default=list(GAPS))
    ap.add_argument("--levels", type=int, nargs="+", default=list(LEVELS))
    ap.add_argument("--budget", type=float, default=None, help="wall-time budget (s)")
    ap.add_argument("--header-only", action="store_true",
                    help="rewrite the header of --out with the current code and exit")
    a = ap.parse_args(argv)
    if a.header_only:
        refresh_header(a.out)
        return
    generate(a.out, a.gaps, tuple(a.levels), a.budget,
             log=lambda m: print(f"[{time.strftime('%H:%M:%S')}] {m}", flush=True))


if __name__ == "__main__":
    main()
