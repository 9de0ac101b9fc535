r"""Shipped BEM tables: rigid sphere chains in shear, computed once and stored as JSON.

The SD-against-BEM benchmarks of the quick suite cannot afford boundary-element solves, so
the BEM values are computed here once, written with their provenance (git commit, date,
machine, mesh levels, error estimates and observed orders, wall time per row) to
``reference/data/bem_chains.json``, and read back with :func:`load`.  A slow test
(``tests/test_bem_tables.py``) regenerates rows and compares.  Never imports :mod:`sd`.

Rows (``kind``):

* ``"free"`` — a force- and torque-free straight chain of N unit spheres at centre
  spacing s in unbounded shear u∞ = γ̇ y e_x (γ̇ = 1): Ω at θ = 0 and θ = π/2.
  Both come from *one* factorisation per mesh level: the chain is meshed at θ = 0
  (exactly the mesh of :func:`reference.bem.chain_in_shear` at θ = 0) and θ = π/2 is
  obtained from the rotation invariance of Stokes flow — the chain at θ = π/2 in y e_x,
  seen in axes rotated by −π/2 about z, is the chain at θ = 0 in the ambient flow
  −x e_y (z-rotations leave Ω_z unchanged).  That is an extra right-hand side of the same
  LU, half the cost of a second mesh; the slow test checks it against a direct θ = π/2
  solve (:func:`reference.bem.chain_in_shear_extrapolated`).  The two ambient flows sum
  to the rigid rotation y e_x − x e_y, so Ω(0) + Ω(π/2) = −γ̇ exactly (to round-off, one
  LU): Ω(π/2) is stored for convenience, it holds no independent information, and its
  absolute error estimate is that of Ω(0).  Each value is Richardson-extrapolated over
  levels 1, 2, 3 (:data:`FREE_LEVELS`; rows computed with 0, 1, 2 where 1-3 was not
  afforded say so in ``levels``) (:func:`reference.bem.richardson`).
* ``"symmetry"`` — one chain solved directly at θ = π/4 with
  :func:`reference.bem.chain_in_shear_extrapolated`: a straight chain is a fore-aft
  symmetric body of revolution, so Ω(θ) = −γ̇/2 (1 − B cos 2θ) (Bretherton 1962) and
  Ω(π/4) = −1/2 exactly — a check of the BEM on a mesh not aligned with the axes.
* ``"plane"`` — chains of N = 2 and 4 at s = 2.05 with their centroid at height
  y_c = (L/2l)·2l (2l = (N − 1)s + 2 the chain length) above the no-slip plane y = 0
  (Blake's tensor), at θ = 0, π/4, π/2 where every sphere clears the wall by ≥ 0.05
  (the geometry of ``plane_fiber_bem`` in benchmarks/cases/plane.py): Ω and the centroid
  velocities U, V, by :func:`reference.bem.chain_in_shear_extrapolated` (or, with fewer
  levels, the finest level with the last level-to-level change as the error estimate).

Every quantity is stored as ``{"value", "error_estimate", "order", "level_values",
"extrapolated"}`` (``order`` ``None`` when not defined).  ``error_estimate`` is
|Richardson step|, or |q₂ − q₁| when the level sequence is not monotone with an order in
[2, 8] (then the finest value is kept) — see :func:`reference.bem.richardson`.

Provenance: the header (schema, generator, units, levels, bounds, the rows of the grid not
shipped and why) and every row (``provenance``: git commit — ``+dirty`` when reference/bem
had uncommitted changes —, UTC date, machine and thread settings; ``levels``,
``n_unknowns``, ``wall_time_s``).

Run ``python -m reference.bem.tables --out reference/data/bem_chains.json [--only ...]``
(single-threaded BLAS/numba for reproducible timings); rows already in the output file are
kept (so a long generation may be run in pieces), missing ones are computed in the priority
order of :func:`jobs`.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
import os
import platform
import subprocess
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import chain_in_shear_extrapolated
from .problems import LEVELS, Extrapolated, chain_centers, chain_level, richardson, sphere_meshes
from .solve import BemSolver, Quadrature

SCHEMA = "sdfiber.bem_chains/1"
#: default location of the shipped table
DEFAULT_PATH = Path(__file__).resolve().parents[1] / "data" / "bem_chains.json"
#: accuracy the BEM is claimed to (issue 11): relative error of Ω ≤ 1e-3
OMEGA_BOUND = 1e-3
#: level-independent accuracy floor of the BEM (relative, on Ω): the quadrature, which mesh
#: refinement does not see.  The doublet rows against the exact doublet
#: (reference.two_sphere): off by 1.3e-5 (s = 2.05), 9e-6 (2.5), 1.0e-5 (3) where the mesh
#: estimates are 1.2e-6, 7e-6, 9e-6 (levels 1-3); bem_sphere: finest level within
#: 2e-5 … 5e-5 of the exact sphere values.  Users of the table add it to error_estimate
ACCURACY_FLOOR = 5e-5
#: absolute bound claimed for the centroid velocities U, V (γ̇ a units): 1e-3 of the
#: ambient speed difference across a sphere (2 γ̇ a), i.e. 1e-3 · 2 = 2e-3; V is a small
#: difference (zero far from the wall) so only an absolute bound makes sense
VELOCITY_BOUND = 2e-3
#: mesh levels of the free rows.  Levels 0-2 are not in the asymptotic range for chains:
#: at s = 3 the meshes graded to a gap of 1 are coarse at level 0 (398 unknowns for the
#: pair against 754 at s = 2.05; N = 4: level changes −1.3e-5 then −1.6e-5, observed
#: order −0.6), at s = 2.05 the sequence is not monotone (N = 2: +2.5e-4 then −4.4e-5, so
#: no extrapolation and the estimate |q₂ − q₁| is 16× the actual error against the exact
#: doublet).  Levels 1-3 give orders 5.0-5.6 at s = 2.5, 3 (N = 2, 4, 8) at about 3-8×
#: the cost of 0-2 (one LU of the finest level dominates: ~N³).  Rows computed with other
#: levels (``--free-levels``) record them (``levels``).
FREE_LEVELS = (1, 2, 3)
#: the grid of free chains
FREE_N = (2, 3, 4, 6, 8)
FREE_S = (2.05, 2.1, 2.5, 3.0)
#: the plane set
PLANE_N = (2, 4)
PLANE_S = 2.05
PLANE_L2L = (0.75, 2.5)
PLANE_THETA = (0.0, 0.25 * math.pi, 0.5 * math.pi)
#: the minimum clearance of the lowest sphere above the wall
PLANE_CLEARANCE = 0.05
#: the symmetry row (θ = π/4)
SYMMETRY = (3, 2.05)


# ---------------------------------------------------------------------------------------
def _q(e: Extrapolated) -> dict[str, Any]:
    """JSON record of one extrapolated quantity (NaN order -> None)."""
    return {"value": float(e.value), "error_estimate": float(e.error_estimate),
            "order": None if not math.isfinite(e.order) else float(e.order),
            "level_values": [float(v) for v in e.values], "extrapolated": bool(e.extrapolated)}


def combine(values: list[float]) -> Extrapolated:
    """Richardson over three levels; with two, the finest value and |q₁ − q₀|; one: no
    estimate (NaN)."""
    if len(values) >= 3:
        return richardson(values)
    if len(values) == 2:
        return Extrapolated(float(values[1]), float("nan"), tuple(map(float, values)),
                            abs(float(values[1]) - float(values[0])))
    return Extrapolated(float(values[0]), float("nan"), (float(values[0]),), float("nan"))


def free_chain_level(n_spheres: int, spacing: float, level: int,
                     quad: Quadrature | None = None) -> dict[str, float]:
    """Ω(θ = 0) and Ω(θ = π/2) of the free chain in y e_x at one mesh level, one LU.

    The chain is meshed along x (θ = 0).  Ω(0): ambient y e_x.  Ω(π/2): ambient −x e_y
    (the θ = π/2 problem in axes rotated by −π/2; see the module docstring).  Also returns
    the centroid velocities (zero by symmetry: a check of the mesh).
    """
    cen = chain_centers(n_spheres, spacing, 0.0)
    meshes = sphere_meshes(cen, level, False)
    solver = BemSolver(meshes, [0] * len(meshes), cen.mean(axis=0)[None], wall=False,
                       parity="even", quad=quad or Quadrature())
    u0 = np.zeros_like(solver.X)
    u0[:, 0] = solver.X[:, 1]
    u90 = np.zeros_like(solver.X)
    u90[:, 1] = -solver.X[:, 0]
    m0 = solver.mobility(u0)["V"]
    m90 = solver.mobility(u90)["V"]
    return {"omega_0": float(m0[2]), "omega_90": float(m90[2]),
            "U_0": float(m0[0]), "V_0": float(m0[1]), "U_90": float(m90[0]),
            "V_90": float(m90[1]), "n_unknowns": int(solver.n_red)}


def free_chain_row(n_spheres: int, spacing: float,
                   levels: tuple[int, ...] = FREE_LEVELS) -> dict[str, Any]:
    """Table row ``kind="free"``: Ω(0), Ω(π/2) extrapolated over ``levels``."""
    t0 = time.perf_counter()
    lv = [free_chain_level(n_spheres, spacing, lev) for lev in levels]
    row: dict[str, Any] = {"kind": "free", "N": int(n_spheres), "s": float(spacing),
                           "levels": list(levels),
                           "n_unknowns": [d["n_unknowns"] for d in lv]}
    for key in ("omega_0", "omega_90", "U_0", "V_0", "U_90", "V_90"):
        row[key] = _q(combine([d[key] for d in lv]))
    row["wall_time_s"] = time.perf_counter() - t0
    return row


def symmetry_row(n_spheres: int, spacing: float,
                 levels: tuple[int, int, int] = LEVELS) -> dict[str, Any]:
    """Table row ``kind="symmetry"``: Ω(π/4) by a direct solve (exactly −1/2)."""
    t0 = time.perf_counter()
    U, V, W = chain_in_shear_extrapolated(n_spheres, spacing, 0.25 * math.pi, levels=levels)
    return {"kind": "symmetry", "N": int(n_spheres), "s": float(spacing),
            "theta": 0.25 * math.pi, "levels": list(levels), "omega": _q(W), "U": _q(U),
            "V": _q(V), "exact_omega": -0.5, "wall_time_s": time.perf_counter() - t0}


def plane_height(n_spheres: int, spacing: float, l2l: float) -> float:
    """Centroid height y_c = (L/2l)·2l, 2l = (N − 1)s + 2."""
    return float(l2l * ((n_spheres - 1) * spacing + 2.0))


def plane_clears(n_spheres: int, spacing: float, l2l: float, theta: float) -> bool:
    """Whether every sphere clears the wall by ≥ :data:`PLANE_CLEARANCE`."""
    low = plane_height(n_spheres, spacing, l2l) - 0.5 * (n_spheres - 1) * spacing * abs(
        math.sin(theta))
    return low - 1.0 >= PLANE_CLEARANCE - 1e-12


def plane_row(n_spheres: int, spacing: float, l2l: float, theta: float,
              levels: tuple[int, ...] = LEVELS) -> dict[str, Any]:
    """Table row ``kind="plane"``: U, V, Ω of the chain above the plane y = 0."""
    t0 = time.perf_counter()
    yc = plane_height(n_spheres, spacing, l2l)
    if len(levels) == 3:
        U, V, W = chain_in_shear_extrapolated(n_spheres, spacing, theta, height=yc,
                                              levels=tuple(levels))  # type: ignore[arg-type]
    else:
        vals = [chain_level(n_spheres, spacing, theta, yc, 1.0, lev) for lev in levels]
        U, V, W = (combine([v[k] for v in vals]) for k in range(3))
    return {"kind": "plane", "N": int(n_spheres), "s": float(spacing), "L2l": float(l2l),
            "height": yc, "theta": float(theta), "levels": list(levels), "omega": _q(W),
            "U": _q(U), "V": _q(V), "wall_time_s": time.perf_counter() - t0}


# ---------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Job:
    """One row to compute: a key (for ``--only`` and resuming) and the call."""

    key: str
    run: Callable[[], dict[str, Any]]
    kind: str = "free"
    args: dict[str, Any] = field(default_factory=dict)


def row_key(row: dict[str, Any]) -> str:
    """Unique key of a row: ``free:N=4,s=2.05``, ``plane:N=2,L2l=0.75,theta=45``, …"""
    k = row["kind"]
    base = f"{k}:N={row['N']},s={row['s']:g}"
    if k == "plane":
        return base + f",L2l={row['L2l']:g},theta={round(math.degrees(row['theta']))}"
    if k == "symmetry":
        return base + f",theta={round(math.degrees(row['theta']))}"
    return base


def jobs(plane_levels: tuple[int, ...] = LEVELS,
         free_levels: tuple[int, ...] = FREE_LEVELS) -> list[Job]:
    """All rows, in the priority order of the compute budget: (1) every N at s = 2.05
    (the lubricated chains); (2) N = 2, 4, 8 at s = 3 and s = 2.5 (far field); (3) the
    plane set; then the symmetry row and the rest of the grid (N = 3, 6 elsewhere,
    s = 2.1)."""
    out: list[Job] = []

    def free(n: int, s: float) -> None:
        lv = tuple(free_levels)
        out.append(Job(row_key({"kind": "free", "N": n, "s": s}),
                       lambda n=n, s=s, lv=lv: free_chain_row(n, s, lv), "free",
                       {"N": n, "s": s, "levels": lv}))

    for n in FREE_N:
        free(n, 2.05)
    for s in (3.0, 2.5):
        for n in (2, 4, 8):
            free(n, s)
    for n in PLANE_N:
        for l2l in PLANE_L2L:
            for th in PLANE_THETA:
                if not plane_clears(n, PLANE_S, l2l, th):
                    continue
                key = row_key({"kind": "plane", "N": n, "s": PLANE_S, "L2l": l2l,
                               "theta": th})
                out.append(Job(key, lambda n=n, l2l=l2l, th=th: plane_row(
                    n, PLANE_S, l2l, th, plane_levels), "plane",
                    {"N": n, "L2l": l2l, "theta": th}))
    ns, ss = SYMMETRY
    out.append(Job(row_key({"kind": "symmetry", "N": ns, "s": ss, "theta": 0.25 * math.pi}),
                   lambda: symmetry_row(ns, ss), "symmetry", {"N": ns, "s": ss}))
    for s in (3.0, 2.5, 2.1):
        free(3, s)
        free(6, s)
    for n in (2, 4, 8):
        free(n, 2.1)
    return out




def _git(*args: str) -> str:
    try:
        return subprocess.run(["git", *args], capture_output=True, text=True, check=True,
                              cwd=Path(__file__).resolve().parent).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _git_commit() -> str:
    """HEAD of the checkout that computes the table, with ``+dirty`` when reference/bem
    has uncommitted changes (the values then come from code no commit holds)."""
    head = _git("rev-parse", "HEAD")
    dirty = _git("status", "--porcelain", "--", str(Path(__file__).resolve().parent))
    return head + ("+dirty" if dirty and dirty != "unknown" else "")


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def machine() -> dict[str, Any]:
    """The machine and thread settings of a generation run (wall times depend on them)."""
    return {"cpu": _cpu_model(), "cores": os.cpu_count(), "platform": platform.platform(),
            "python": platform.python_version(), "numpy": np.__version__,
            "threads": {k: os.environ.get(k, "default") for k in (
                "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                "NUMBA_NUM_THREADS")}}


def provenance() -> dict[str, Any]:
    """Per-row provenance: commit, date (UTC), machine."""
    return {"git_commit": _git_commit(),
            "date": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
            "machine": machine()}


def header(plane_levels: tuple[int, ...] = LEVELS) -> dict[str, Any]:
    """Provenance of a generation run."""
    return {
        "schema": SCHEMA,
        "generator": "reference.bem.tables (python -m reference.bem.tables)",
        "functions": {
            "free": "reference.bem.tables.free_chain_row (one LU per level at θ = 0; "
                    "θ = π/2 as the ambient flow −x e_y by rotation invariance), "
                    "reference.bem.richardson over the row's levels",
            "symmetry": "reference.bem.chain_in_shear_extrapolated(N, s, π/4)",
            "plane": "reference.bem.chain_in_shear_extrapolated(N, s, θ, height=y_c)"
                     if len(plane_levels) == 3 else
                     f"reference.bem.problems.chain_level at levels {list(plane_levels)}, "
                     "finest value, error estimate = last level change",
        },
        **provenance(),
        "units": "a = μ = 1, γ̇ = 1, u∞ = γ̇ y e_x, θ from +x counter-clockwise, "
                 "Ω < 0 tumbling (CONVENTIONS.md); wall: no-slip plane y = 0",
        "levels": {"free (default)": list(FREE_LEVELS), "symmetry": list(LEVELS),
                   "plane": list(plane_levels),
                   "note": "each row lists its own levels"},
        "omega_bound": OMEGA_BOUND, "velocity_bound": VELOCITY_BOUND,
        "error_estimate": "|Richardson step| with the observed order (or |q2 - q1| when "
                          "the level sequence is not monotone / the order is outside [2, 8])"
                          "; two levels: |q1 - q0|.  A mesh-refinement estimate only: add "
                          "the accuracy floor",
        "accuracy_floor": {
            "relative": ACCURACY_FLOOR,
            "why": "level-independent quadrature error: the N = 2 rows are 1.3e-5 "
                   "(s = 2.05), 9e-6 (2.5), 1.0e-5 (3) off the exact doublet "
                   "(reference.two_sphere) with mesh estimates 1.2e-6 ... 9e-6; "
                   "bem_sphere: finest level within 2e-5 ... 5e-5 of exact"},
    }


def _brief(row: dict[str, Any]) -> dict[str, Any]:
    """What a recomputed row keeps of the row it replaces."""
    qs = ("omega_0", "omega_90") if row["kind"] == "free" else ("omega", "U", "V")
    return {"levels": row.get("levels"), "provenance": row.get("provenance"),
            **{q: {k: row[q][k] for k in ("value", "error_estimate", "order")} for q in qs}}


def _summarise(data: dict[str, Any], plane_levels: tuple[int, ...]) -> None:
    """Total wall time and the rows of the grid that are not (yet) in the table."""
    have = {row_key(r) for r in data["rows"]}
    data["header"]["total_wall_time_s"] = sum(r["wall_time_s"] for r in data["rows"])
    data["header"]["not_shipped"] = [j.key for j in jobs(plane_levels) if j.key not in have]
    data["header"]["not_shipped_reason"] = (
        "not computed within the generation budget (about 75 min of one core for the "
        "whole table); regenerate with python -m reference.bem.tables --only KEY"
        if data["header"]["not_shipped"] else "none: every row of jobs() is shipped")


def generate(out: Path, only: Iterable[str] | None = None,
             plane_levels: tuple[int, ...] = LEVELS, budget_s: float | None = None,
             log: Callable[[str], None] = print, free_levels: tuple[int, ...] = FREE_LEVELS,
             redo: bool = False) -> dict[str, Any]:
    """Compute the missing rows (in priority order) and write ``out`` after each row.

    ``only``: substrings of row keys (``"free:N=4"``, ``"plane"``…) to restrict to.
    ``budget_s``: stop starting new rows once this much wall time has passed.
    Rows already in ``out`` are kept and not recomputed, unless ``redo`` (with ``only``):
    then the selected rows are recomputed and replace the old ones, whose levels, values
    and error estimates are kept in the new row's ``supersedes``.
    """
    if redo and not only:
        raise ValueError("redo needs only= (the rows to recompute)")
    data: dict[str, Any] = {"header": header(plane_levels), "rows": []}
    if out.exists():
        old = json.loads(out.read_text())
        data["rows"] = old.get("rows", [])
        data["header"]["previous_runs"] = old["header"].get("previous_runs", []) + [
            {k: old["header"].get(k) for k in ("git_commit", "date", "machine",
                                                "plane_levels")}]
    done = {row_key(r) for r in data["rows"]}
    t0 = time.perf_counter()
    sel = list(only) if only else None
    for job in jobs(plane_levels, free_levels):
        if sel and not any(s in job.key for s in sel):
            continue
        if job.key in done and not redo:
            continue
        if budget_s is not None and time.perf_counter() - t0 > budget_s:
            log(f"budget of {budget_s:.0f} s spent: stopping before {job.key}")
            break
        log(f"{job.key} ...")
        row = job.run()
        row["provenance"] = provenance()
        old_rows = [r for r in data["rows"] if row_key(r) == job.key]
        if old_rows:
            row["supersedes"] = [_brief(r) for r in old_rows]
            data["rows"] = [r for r in data["rows"] if row_key(r) != job.key]
        data["rows"].append(row)
        _summarise(data, plane_levels)
        out.parent.mkdir(parents=True, exist_ok=True)
        tmp = out.with_suffix(".tmp")
        tmp.write_text(json.dumps(data, indent=1, ensure_ascii=False) + "\n")
        tmp.replace(out)
        log(f"{job.key}: {row['wall_time_s']:.0f} s ({time.perf_counter() - t0:.0f} s total)")
    return data


# ---------------------------------------------------------------------------------------
@dataclass
class Tables:
    """The loaded table: the header and the rows, with look-ups."""

    header: dict[str, Any]
    rows: list[dict[str, Any]]

    def free(self) -> list[dict[str, Any]]:
        """The free-chain rows, sorted by (N, s)."""
        return sorted((r for r in self.rows if r["kind"] == "free"),
                      key=lambda r: (r["N"], r["s"]))

    def free_row(self, n_spheres: int, spacing: float) -> dict[str, Any] | None:
        """The free row of (N, s), or None if not shipped."""
        for r in self.rows:
            if r["kind"] == "free" and r["N"] == n_spheres and abs(r["s"] - spacing) < 1e-9:
                return r
        return None

    def plane(self) -> list[dict[str, Any]]:
        """The plane rows, sorted by (N, L/2l, θ)."""
        return sorted((r for r in self.rows if r["kind"] == "plane"),
                      key=lambda r: (r["N"], r["L2l"], r["theta"]))

    def symmetry(self) -> list[dict[str, Any]]:
        """The θ = π/4 symmetry rows."""
        return [r for r in self.rows if r["kind"] == "symmetry"]


def load(path: str | Path | None = None) -> Tables:
    """Read the shipped table (default ``reference/data/bem_chains.json``)."""
    p = Path(path) if path is not None else DEFAULT_PATH
    data = json.loads(p.read_text())
    if data.get("header", {}).get("schema") != SCHEMA:
        raise ValueError(f"{p}: not a {SCHEMA} table")
    return Tables(data["header"], data["rows"])


def period(omega_0: float, omega_90: float) -> float:
    """Jeffery-like period 2π/√|Ω(0) Ω(π/2)| (for Ω = −γ̇/2 (1 − B cos 2θ) it is exact)."""
    return 2.0 * math.pi / math.sqrt(abs(omega_0 * omega_90))


def period_error(row: dict[str, Any]) -> float:
    """Relative error estimate of the period of a free row: ½(δΩ₀/|Ω₀| + δΩ₉₀/|Ω₉₀|)."""
    a, b = row["omega_0"], row["omega_90"]
    return 0.5 * (a["error_estimate"] / abs(a["value"]) + b["error_estimate"] / abs(b["value"]))


def refresh_header(out: Path, plane_levels: tuple[int, ...] = LEVELS) -> None:
    """Rewrite the header of ``out`` with the current code's (rows untouched; the old
    header's provenance goes to ``previous_runs``)."""
    old = json.loads(out.read_text())
    data = {"header": header(plane_levels), "rows": old["rows"]}
    data["header"]["previous_runs"] = old["header"].get("previous_runs", []) + [
        {k: old["header"].get(k) for k in ("git_commit", "date", "machine")}]
    _summarise(data, plane_levels)
    out.write_text(json.dumps(data, indent=1, ensure_ascii=False) + "\n")


def main(argv: list[str] | None = None) -> None:
    """Command line: ``python -m reference.bem.tables --out PATH [--only KEY ...]``."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=DEFAULT_PATH)
    ap.add_argument("--only", nargs="*", default=None,
                    help="substrings of row keys, e.g. 'free:N=4,s=2.05' or 'plane'")
    ap.add_argument("--plane-levels", type=int, nargs="+", default=list(LEVELS))
    ap.add_argument("--free-levels", type=int, nargs=3, default=list(FREE_LEVELS))
    ap.add_argument("--redo", action="store_true",
                    help="recompute the --only rows even if present (replacing them)")
    ap.add_argument("--budget", type=float, default=None, help="wall-time budget (s)")
    ap.add_argument("--list", action="store_true", help="list the row keys and exit")
    ap.add_argument("--header-only", action="store_true",
                    help="rewrite the header of --out with the current code and exit")
    a = ap.parse_args(argv)
    if a.header_only:
        refresh_header(a.out, tuple(a.plane_levels))
        return
    if a.list:
        for j in jobs(tuple(a.plane_levels), tuple(a.free_levels)):
            print(j.key)
        return
    generate(a.out, a.only, tuple(a.plane_levels), a.budget,
             log=lambda m: print(f"[{time.strftime('%H:%M:%S')}] {m}", flush=True),
             free_levels=tuple(a.free_levels), redo=a.redo)


if __name__ == "__main__":
    main()
