r"""What the suspension cases share: building and integrating the runs, the study grid per
suite, the statistics of η_r(t) and the decisions on the paper's claims.

The cases are :mod:`benchmarks.cases.suspensions` (Figs 9–10 and the cost per step) and
:mod:`benchmarks.cases.suspension_dilute` (dilute limits and consistency); the method
(runs, statistics, time stepping) is described in :mod:`benchmarks.cases.suspensions`.
"""

from __future__ import annotations

import json
import math
import multiprocessing
import os
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from typing import Any

import numpy as np

import sd
from benchmarks.registry import Metric, RunContext
from benchmarks.stats import difference_check, z_score
from sd.bodies.suspension import areal_fraction
from sd.runs.timeseries import block_average, combine, mser_truncation

#: the paper's repulsion (Fig 8: F0 = 0.01, τ = 100), also against the planes
REPULSION = {"F0": 0.01, "tau": 100.0, "walls": True}
#: AB2 time step in the paper's time unit a/U.  Set by the repulsion, not by the shear:
#: under lubrication two spheres at gap ε pushed apart by eq 7 open the gap at
#: dε/dt = 4 U F0 g(τε), g(s) = s e^{−s}/(1 − e^{−s}), whose linear rate is up to
#: 4 F0 τ/2 = 2 U/a; AB2 is stable for rate·Δt < 1, so Δt = 0.5 a/U (Δt γ̇ = 0.025 at
#: H = 40, 0.05 at H = 20).  At Δt = 1 a/U the dense runs overlap every few strain units.
DT = 0.5
#: strain units per integration chunk
CHUNK_GAMMA = 5.0
#: after an overlap, Δt stays reduced for this many strain units, then doubles back
RETRY_WINDOW_GAMMA = 0.5
#: bodies: 1 = free spheres, else fibers of that many touching spheres
BODIES = (1, 2, 4)
#: cells (sd.Walls arguments): the default cell, and a half-size one for the quick suite
#: with the same H : fluid-layer ratio (the dilution of the wall force, see the report)
CELLS = {
    "full": {"gap": 40.0, "length": 80.0, "spacing": 2.0, "depth": 8.0, "fluid_layer": 40.0},
    "quick": {"gap": 20.0, "length": 40.0, "spacing": 2.0, "depth": 8.0, "fluid_layer": 20.0},
}
#: the "mid" grid (the periodic-plane study of the standard suite) runs in the quick cell
CELLS["mid"] = CELLS["quick"]
#: the same cells with smooth no-slip planes periodic in x and z (sd.boundaries.periodic_planes)
PERIODIC_CELLS = {k: {"gap": c["gap"], "length": c["length"], "depth": c["depth"],
                      "model": "plane"} for k, c in CELLS.items()}
#: the cells of each kind a study can run in
CELL_KINDS = {"rows": CELLS, "periodic planes": PERIODIC_CELLS}
#: the study grid per suite: areal fractions, strain units per run, seeds per fraction
STUDY = {
    "quick": {"phis": (0.1, 0.3), "strain": 20.0, "seeds": {0.1: (1,), 0.3: (1,)}},
    "full": {"phis": (0.05, 0.1, 0.2, 0.3), "strain": 25.0,
             "seeds": {0.05: (1, 2), 0.1: (1, 2), 0.2: (1,), 0.3: (1,)}},
    # the full study's fractions in the quick cell (its runs at 0.1, 0.3 are the quick grid's)
    "mid": {"phis": (0.05, 0.1, 0.2, 0.3), "strain": 20.0,
            "seeds": {0.05: (1, 2), 0.1: (1,), 0.2: (1,), 0.3: (1,)}},
}
#: samples kept per trace in results.json (the statistics use every sample)
TRACE_POINTS = 400


def _label(a_r: int) -> str:
    return "spheres" if a_r == 1 else f"a_r={a_r}"


# ---------------------------------------------------------------------------------------
# One run
# ---------------------------------------------------------------------------------------


def build_system(cell: dict[str, float], a_r: int, phi: float, seed: int,
                 band: tuple[float, float] | None = None, repulsion: bool = True,
                 body_correction: str | None = None) -> sd.System:
    """A random suspension in the cell; ``band`` = (y_lo, y_hi) confines it to that slab.

    The band suspension is placed by :func:`sd.random_suspension` in a cell of gap
    y_hi − y_lo and shifted up by y_lo, so its bodies keep ≥ y_lo + 1 from the lower
    plane; φ is still counted over the whole cell (H·Lx).  ``repulsion``: the paper's
    eq 7 (:data:`REPULSION`) or none.  ``body_correction``: ``System.body_correction``
    (None: its default).
    """
    walls = sd.Walls(**cell)
    rep = sd.Repulsion(**REPULSION) if repulsion else None
    if band is None:
        kw = {} if body_correction is None else {"body_correction": body_correction}
        return sd.random_suspension(walls=walls, aspect_ratio=a_r, areal_fraction=phi,
                                    seed=seed, repulsion=rep, **kw)
    lo, hi = band
    n_target = phi * walls.gap * walls.length / math.pi
    inner = sd.Walls(**dict(cell, gap=hi - lo))
    if a_r == 1:
        s0 = sd.random_suspension(walls=inner, aspect_ratio=1,
                                  n_spheres=max(1, round(n_target)), seed=seed)
    else:
        s0 = sd.random_suspension(walls=inner, aspect_ratio=a_r,
                                  n_fibers=max(1, round(n_target / a_r)), seed=seed)
    fibers = [replace(f, center=(f.center[0], f.center[1] + lo)) for f in s0.fibers]
    spheres = [replace(s, center=(s.center[0], s.center[1] + lo)) for s in s0.spheres]
    return sd.System(fibers=fibers, spheres=spheres, walls=walls, repulsion=rep)


def integrate(system: sd.System, t_end: float, dt: float, chunk: float, window: float,
              max_halvings: int = 4) -> tuple[list[sd.Trajectory], int, float]:
    """AB2 from t = 0 to ``t_end`` in chunks of ``chunk``, with an overlap fallback.

    A step that makes two bodies overlap (:class:`sd.SimulationError`) is retried from the
    last good state with Δt halved for ``window`` of time, after which Δt doubles back
    towards ``dt`` (at most ``max_halvings`` halvings in a row; then the run fails).
    Every restart begins with one RK4 step (AB2's start).  Returns the trajectory pieces,
    the number of retries and the smallest Δt used.
    """
    t = 0.0
    c, a = system.body_centers(), system.body_angles()
    pieces: list[sd.Trajectory] = []
    retries, h_min, h = 0, dt, dt
    while t < t_end * (1.0 - 1e-12):
        end = min(t + (chunk if h >= dt else window), t_end)
        try:
            tr = sd.simulate(system, t_end=end, dt=min(h, end - t), method="ab2",
                             t_start=t, initial=(c, a))
            ok = True
        except sd.SimulationError as exc:
            tr, ok = exc.trajectory, False
            retries += 1
            h *= 0.5
            h_min = min(h_min, h)
            if h < dt / 2**max_halvings:
                raise RuntimeError(f"overlaps persist at Δt = {h:.3g} near t = {t:.4g}: "
                                   f"{exc}") from exc
        if tr.t.size:
            pieces.append(tr)
        t, c, a = float(tr.state.t), tr.state.centers.copy(), tr.state.angles.copy()
        if ok and h < dt:
            h = min(dt, 2.0 * h)
    return pieces, retries, h_min


def _series(system: sd.System, pieces: list[sd.Trajectory]) -> dict[str, np.ndarray]:
    """The observables of the joined pieces at their saved times (duplicates dropped)."""
    from sd.boundaries.walls import WALL_CUTOFF

    walls = system.walls
    rows: dict[str, list] = {k: [] for k in ("t", "eta", "eta_s", "net", "order", "near")}
    last = -math.inf
    nf = len(system.fibers)
    for tr in pieces:
        for i, t in enumerate(tr.t):
            if t <= last:
                continue
            last = float(t)
            x = system.sphere_positions(tr.body_center[i], tr.body_angle[i])
            delta = np.minimum(x[:, 1] - 1.0, walls.gap - 1.0 - x[:, 1])
            rows["t"].append(last)
            rows["eta"].append(float(tr.viscosity[i]))
            rows["eta_s"].append(float(tr.viscosity_stresslet[i]))
            rows["net"].append(float(0.5 * (tr.wall_force[i, 0, 0] + tr.wall_force[i, 1, 0])))
            rows["order"].append(float(np.mean(np.cos(2.0 * tr.body_angle[i, :nf])))
                                 if nf else math.nan)
            rows["near"].append(float(np.mean(delta < WALL_CUTOFF)))
    return {k: np.asarray(v) for k, v in rows.items()}


def _stats(x: np.ndarray, cut: int) -> dict[str, Any]:
    b = block_average(x[cut:])
    return {"mean": b.mean, "sem": b.sem, "var": float(np.var(x[cut:], ddof=1)),
            "plateau": b.plateau, "tau": b.tau, "n_blocks": int(b.n_blocks)}


def run_suspension(spec: dict[str, Any]) -> dict[str, Any]:
    """Simulate one suspension and reduce it (module docstring).

    ``spec``: cell (sd.Walls arguments), a_r, phi, seed, strain, optional band,
    ``average`` ("mser": cut the transient; "all": no cut, for runs that start steady) and
    ``body_correction`` (``System.body_correction``; default the System's).
    """
    from sd.boundaries.rows import empty_cell_stress

    t0 = time.perf_counter()
    cell = spec["cell"]
    system = build_system(cell, spec["a_r"], spec["phi"], spec["seed"], spec.get("band"),
                          body_correction=spec.get("body_correction"))
    walls = system.walls
    g = walls.shear_rate
    dt = spec.get("dt", DT)
    pieces, retries, h_min = integrate(system, spec["strain"] / g, dt, CHUNK_GAMMA / g,
                                       RETRY_WINDOW_GAMMA / g)
    raw = _series(system, pieces)
    # uniform grid of the nominal step (the retried stretches are saved at finer steps)
    n = int(round(spec["strain"] / (dt * g))) + 1
    tg = np.linspace(0.0, spec["strain"] / g, n)
    s = {k: np.interp(tg, raw["t"], v) for k, v in raw.items() if k != "t"}
    strain = tg * g
    cut = 0
    if spec.get("average", "mser") == "mser":
        cut = max(mser_truncation(s["eta"]), mser_truncation(s["eta_s"]))
    st, sts = _stats(s["eta"], cut), _stats(s["eta_s"], cut)
    if walls.model == "plane":  # smooth planes: the particle-free stress is μγ̇ exactly
        sigma_e = walls.shear_rate * walls.area
    else:
        sigma_e = empty_cell_stress(walls, 0.0, system.ewald_tolerance) * walls.area
    excess = float(np.mean(s["eta"][cut:]) - 1.0) * sigma_e
    early = strain <= min(2.0, 0.25 * strain[-1])
    stride = max(1, n // TRACE_POINTS)
    return {
        "a_r": spec["a_r"], "phi": spec["phi"], "seed": spec["seed"],
        "band": spec.get("band"), "depth": cell["depth"], "gap": cell["gap"],
        "phi_actual": areal_fraction(system), "n_spheres": system.n_spheres,
        "n_bodies": system.n_bodies, "strain": spec["strain"], "dt_gamma": dt * g,
        "retries": retries, "dt_min_gamma": h_min * g, "wall_s": time.perf_counter() - t0,
        "cut_strain": float(strain[cut]), "n_samples": int(n - cut),
        "eta_mean": st["mean"], "eta_sem": st["sem"], "eta_var": st["var"],
        "eta_n_blocks": st["n_blocks"], "eta_s_n_blocks": sts["n_blocks"],
        "eta_plateau": st["plateau"], "eta_tau_strain": st["tau"] * dt * g,
        "eta_s_mean": sts["mean"], "eta_s_sem": sts["sem"], "eta_s_var": sts["var"],
        "eta_s_plateau": sts["plateau"],
        "eta_early": float(np.mean(s["eta"][early])),
        # momentum the walls do not balance, per unit of the excess wall shear force
        "leak": float(np.mean(s["net"][cut:]) / excess) if excess != 0 else math.nan,
        "near_wall_fraction": float(np.mean(s["near"][cut:])),
        "order": float(np.mean(s["order"][cut:])) if spec["a_r"] > 1 else None,
        "order_start": float(s["order"][0]) if spec["a_r"] > 1 else None,
        "trace": {"strain": strain[::stride].tolist(), "eta": s["eta"][::stride].tolist(),
                  "eta_s": s["eta_s"][::stride].tolist(),
                  "order": s["order"][::stride].tolist() if spec["a_r"] > 1 else []},
    }


# ---------------------------------------------------------------------------------------
# Parallel runs
# ---------------------------------------------------------------------------------------


def pool_map(fn: Callable[[Any], Any], jobs: list[Any], workers: int,
             cost: Callable[[Any], float] | None = None) -> list[Any]:
    """``[fn(j) for j in jobs]`` on ``workers`` spawned processes, results in job order.

    As in ``wall_study``: spawned (numba's and BLAS's thread pools are not fork-safe), one
    numba/BLAS thread per worker so the workers share the cores without contention; the
    most expensive jobs (``cost``) are submitted first so the last one does not run alone.
    """
    if workers <= 1 or len(jobs) <= 1:
        return [fn(j) for j in jobs]
    order = sorted(range(len(jobs)), key=lambda i: -cost(jobs[i])) if cost else list(
        range(len(jobs)))
    keys = ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")
    saved = {k: os.environ.get(k) for k in keys}
    os.environ.update({k: "1" for k in keys})
    try:
        ctx = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as ex:
            futs = {i: ex.submit(fn, jobs[i]) for i in order}
            return [futs[i].result() for i in range(len(jobs))]
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def _cost(spec: dict[str, Any]) -> float:
    """Rough cost of a run: steps × (spheres + wall spheres)^2."""
    n = spec["phi"] * spec["cell"]["gap"] * spec["cell"]["length"] / math.pi
    return spec["strain"] * (n + spec["cell"]["length"]) ** 2


def _workers() -> int:
    return min(2, os.cpu_count() or 1)


# ---------------------------------------------------------------------------------------
# The study (shared by the time and fraction cases; computed once per suite)
# ---------------------------------------------------------------------------------------

_STUDY_CACHE: dict[str, dict[str, Any]] = {}
#: every suspension run of this process, by its job (shared between grids)
_RUN_CACHE: dict[str, dict[str, Any]] = {}


def size(suite: str) -> str:
    """The study size a suite runs: ``"full"`` in the full suite, else ``"quick"``."""
    return "full" if suite == "full" else "quick"


def study_jobs(suite: str, cell_kind: str = "rows", grid: str | None = None
               ) -> list[dict[str, Any]]:
    """The runs of the study for ``suite``: every body × fraction × seed, in the cell of
    ``cell_kind`` (:data:`CELL_KINDS`); ``grid`` a :data:`STUDY` key instead of the
    suite's size."""
    suite = size(suite) if grid is None else grid
    p = STUDY[suite]
    cell = CELL_KINDS[cell_kind][suite]
    return [{"cell": cell, "a_r": a, "phi": phi, "seed": seed, "strain": p["strain"]}
            for a in BODIES for phi in p["phis"] for seed in p["seeds"][phi]]


def _job_key(job: dict[str, Any]) -> str:
    return json.dumps(job, sort_keys=True, default=str)


def study(suite: str, ctx: RunContext | None = None, cell_kind: str = "rows",
          grid: str | None = None) -> dict[str, Any]:
    """Run (once per process, suite and cell kind) and summarise the study: runs and
    per-point means; ``grid`` a :data:`STUDY` key instead of the suite's size.  A run
    already made for another grid (same cell, body, fraction, seed, strain) is reused."""
    suite = size(suite) if grid is None else grid
    key = suite if cell_kind == "rows" else f"{suite}/{cell_kind}"
    if key in _STUDY_CACHE:
        return _STUDY_CACHE[key]
    jobs = study_jobs(suite, cell_kind, suite)
    todo = [j for j in jobs if _job_key(j) not in _RUN_CACHE]
    t0 = time.perf_counter()
    if ctx is not None:
        ctx.progress(f"study ({suite}): {len(todo)} runs on {_workers()} worker(s), "
                     f"{len(jobs) - len(todo)} reused")
    for j, r in zip(todo, pool_map(run_suspension, todo, _workers(), _cost), strict=True):
        _RUN_CACHE[_job_key(j)] = r
    runs = [_RUN_CACHE[_job_key(j)] for j in jobs]
    points = []
    for a in BODIES:
        for phi in STUDY[suite]["phis"]:
            rr = [r for r in runs if r["a_r"] == a and r["phi"] == phi]
            m, e = combine([r["eta_mean"] for r in rr], [r["eta_sem"] for r in rr])
            ms, es = combine([r["eta_s_mean"] for r in rr], [r["eta_s_sem"] for r in rr])
            points.append({
                "a_r": a, "phi": phi, "phi_actual": float(np.mean([r["phi_actual"] for r in rr])),
                "seeds": [r["seed"] for r in rr], "eta": m, "eta_err": e, "eta_s": ms,
                "n_independent": int(sum(r["eta_n_blocks"] for r in rr)),
                "eta_s_err": es, "eta_var": float(np.mean([r["eta_var"] for r in rr])),
                "cut_strain": float(np.mean([r["cut_strain"] for r in rr])),
                "plateau": all(r["eta_plateau"] for r in rr),
                "retries": int(sum(r["retries"] for r in rr)),
                "leak": float(np.mean([r["leak"] for r in rr])),
                "near_wall_fraction": float(np.mean([r["near_wall_fraction"] for r in rr])),
                "order": None if a == 1 else float(np.mean([r["order"] for r in rr])),
                "eta_early": float(np.mean([r["eta_early"] for r in rr])),
            })
    out = {"runs": runs, "points": points, "wall_s": time.perf_counter() - t0, "size": suite,
           "cell": CELL_KINDS[cell_kind][suite], "cell_kind": cell_kind,
           **{k: v for k, v in STUDY[suite].items() if k != "seeds"},
           "seeds": {str(k): list(v) for k, v in STUDY[suite]["seeds"].items()}}
    _STUDY_CACHE[key] = out
    return out


def _common_params(suite: str) -> dict[str, Any]:
    suite = size(suite)
    cell = CELLS[suite]
    w = sd.Walls(**cell)
    return {
        "cell": (f"H = {cell['gap']:g}, Lx = {cell['length']:g}, wall spacing "
                 f"{cell['spacing']:g}, Lz = {cell['depth']:g}, fluid layer "
                 f"{cell['fluid_layer']:g} (Ly = {w.cell[1]:g})"),
        "shear rate": f"γ̇ = 2U/H = {w.shear_rate:g} (U = 1)",
        "time step": f"AB2, Δt = {DT:g} a/U (Δt γ̇ = {DT * w.shear_rate:g}; set by the "
                     "repulsion's stiffness 2U/a), halved for 0.5 strain after an overlap",
        "run length": f"{STUDY[suite]['strain']:g} strain units",
        "repulsion": f"F0 = {REPULSION['F0']:g}, τ = {REPULSION['tau']:g} (paper eq 7, Fig 8), "
                     "also sphere–plane",
        "lubrication": "on (pair + exact sphere–plane)",
        "transient": "MSER-5 cut (≤ half the run) on η_r and η_r(stresslet), the later of the two",
        "error bars": "block averaging (Flyvbjerg–Petersen, Jonsson's level test, one "
                      "Richardson step); with several seeds the larger of scatter/√n and "
                      "the combined block errors",
        "volume fraction": "a monolayer's areal fraction fixes no volume fraction: the "
                           f"spheres fill Φ = (4/3)φ/Lz = {4.0 / 3.0 / cell['depth']:.3f} φ "
                           "of the slab H·Lx·Lz, and η_r − 1 scales with 1/Lz",
    }


# ---------------------------------------------------------------------------------------
# The paper's suspension claims (Figs 9-10) as checks of their recorded outcome
# ---------------------------------------------------------------------------------------

#: Decision rules, fixed before any run from the paper's words (section 3.3):
#: "rises" / "above" — the difference is positive at z ≥ 2 (difference_check's rule) at
#: every pair of neighbouring fractions / every fraction; "φ first, a_r second" — the rise
#: of η_r from the lowest to the highest φ exceeds the largest spread between bodies at
#: one φ; "a_r effect diminishes" — the spread between bodies, relative to η_r − 1, is
#: smaller at the highest φ than at the lowest; "starts higher" — the fibers' η_r over
#: the first 2 strain units (or the first quarter of the run) exceeds the steady mean by
#: more than 2 σ at the highest φ; "variance grows" — var(η_r) at the highest φ over the
#: lowest > 1 for every body, and a_r = 4 above a_r = 2 at the highest φ.
CLAIM_Z = 2.0

#: (claim id, suite size) → (recorded outcome, why): measured by the runs of the named
#: suite size (``size(suite)``); a change of outcome fails the run and is re-argued in
#: the commit that changes it.
RECORDED: dict[tuple[str, ...], tuple[str, str]] = {
    # the quick-size study (half-size cell H = 20, φ = 0.1, 0.3, 20 strain units, one seed;
    # run by the standard suite), recorded 2026-12-20
    ("eta-rises-phi", "quick"): (
        "reproduced", "η_r(0.3) − η_r(0.1) = 0.24-0.35 for every body, z > 20"),
    ("fibers-above-spheres", "quick"): (
        "reproduced", "a_r = 2, 4 above spheres at φ = 0.1 and 0.3 (z ≥ 6)"),
    ("phi-primary", "quick"): (
        "reproduced", "the rise from φ = 0.1 to 0.3 (≥ 0.24) exceeds the spread between "
        "bodies at one φ (≤ 0.14)"),
    ("ar-fades", "quick"): (
        "not reproduced", "the spread between bodies relative to η_r − 1 stays ~0.3 from "
        "φ = 0.1 to 0.3 (0.29–0.31 ± 0.02–0.05 at both φ, pairwise and exact-body fibers "
        "alike: no significant fading): in this whole-gap cell η_r − 1 is dominated by "
        "bodies inside the exact sphere-plane correction (gap < 4a; "
        "suspension_consistency), and at φ ≤ 0.3 the fibers have not aligned enough to "
        "close the gap"),
    ("start-high", "quick"): (
        "partly reproduced", "a_r = 4 starts higher at φ = 0.3 (1.498 vs steady 1.470 ± "
        "0.010); a_r = 2 does not (1.393 vs 1.389 ± 0.005): its random start relaxes within "
        "the first 2 strain units"),
    ("variance-phi", "quick"): (
        "reproduced", "var(η_r) grows 5-16× from φ = 0.1 to 0.3 for every body and is 5× "
        "larger for a_r = 4 than a_r = 2 at φ = 0.3"),
    ("periodicity-lost", "quick"): (
        "not tested", "20-strain runs hold fewer than two half-periods of the a_r = 4 orbit "
        "(12.4 strain): a spectrum cannot tell periodic from random there"),
    # the same study between smooth planes periodic in x and z (periodic_plane_suspensions:
    # the "mid" grid, H = 20, L_x = 40, L_z = 8, φ = 0.05 … 0.3), recorded 2026-12-20
    ("eta-rises-phi", "mid", "periodic planes"): (
        "reproduced", "η_r rises at every step φ = 0.05 → 0.1 → 0.2 → 0.3 for every body "
        "(spheres 1.023, 1.049, 1.129, 1.224; a_r = 4: 1.040, 1.100, 1.253, 1.394)"),
    ("fibers-above-spheres", "mid", "periodic planes"): (
        "reproduced", "a_r = 2, 4 above spheres at every φ (φ = 0.05: 1.032, 1.040 vs 1.023; "
        "φ = 0.3: 1.317, 1.394 vs 1.224)"),
    ("phi-primary", "mid", "periodic planes"): (
        "reproduced", "the smallest rise from φ = 0.05 to 0.3 (0.200, spheres) exceeds the "
        "largest spread between bodies (0.170, φ = 0.3) — a bare comparison, as in the row "
        "cell"),
    ("ar-fades", "mid", "periodic planes"): (
        "not reproduced", "spread / (η_r − 1) = 0.42 ± 0.08, 0.51 ± 0.05, 0.49 ± 0.03, "
        "0.43 ± 0.04 at φ = 0.05, 0.1, 0.2, 0.3: no significant fading (z < 2)"),
    ("start-high", "mid", "periodic planes"): (
        "partly reproduced", "a_r = 4 starts higher at φ = 0.3 (1.467 vs steady 1.394 ± "
        "0.013); a_r = 2 starts lower (1.269 vs 1.317 ± 0.014)"),
    ("variance-phi", "mid", "periodic planes"): (
        "partly reproduced", "var(η_r) grows 15-250× from φ = 0.05 to 0.3 for every body "
        "(spheres 4.9e-7 → 1.2e-4, a_r = 4 1.4e-4 → 1.9e-3), but a_r = 4 is not above "
        "a_r = 2 at φ = 0.3 (1.9e-3 vs 2.5e-3)"),
    ("periodicity-lost", "mid", "periodic planes"): (
        "not tested", "20-strain runs hold fewer than two half-periods of the a_r = 4 orbit "
        "(12.4 strain)"),
}


def _significant(d: float, sigma: float, n: int) -> bool | None:
    """d > 0 at z ≥ CLAIM_Z (:func:`benchmarks.stats.z_score`); None when the error bar is
    unusable."""
    z = z_score(d, sigma, n, ETA_SIGMA_FLOOR)
    return None if math.isnan(z) else z >= CLAIM_Z


def _claim(claim_id: str, st: dict[str, Any], found: str, detail: str) -> Metric:
    from benchmarks.registry import claim_metric

    cell = st.get("cell_kind", "rows")
    key = (claim_id, st["size"]) if cell == "rows" else (claim_id, st["size"], cell)
    if key not in RECORDED:
        return claim_metric(claim_id, cell, found, None,
                            "no outcome recorded for this suite size and cell yet "
                            "(information)", detail=detail, label=f"{st['size']} study")
    recorded, why = RECORDED[key]
    return claim_metric(claim_id, cell, found, recorded, why, detail=detail,
                        label=f"{st['size']} study")


def _outcome(flags: list[bool | None]) -> str:
    if any(f is None for f in flags):
        return "not tested"
    if all(flags):
        return "reproduced"
    return "partly reproduced" if any(flags) else "not reproduced"


def fraction_claims(st: dict[str, Any]) -> list[Metric]:
    """eta-rises-phi, fibers-above-spheres, phi-primary, ar-fades on the study's points."""
    pts = {(p["a_r"], p["phi"]): p for p in st["points"]}
    phis = sorted(st["phis"])

    def diff(a: dict[str, Any], b: dict[str, Any]) -> bool | None:
        return _significant(a["eta"] - b["eta"], math.hypot(a["eta_err"], b["eta_err"]),
                            min(a["n_independent"], b["n_independent"]))

    rises = [diff(pts[(a, hi)], pts[(a, lo)]) for a in BODIES
             for lo, hi in zip(phis[:-1], phis[1:], strict=True)]
    above = [diff(pts[(a, phi)], pts[(1, phi)]) for a in BODIES[1:] for phi in phis]
    spread = {phi: max(pts[(a, phi)]["eta"] for a in BODIES)
              - min(pts[(a, phi)]["eta"] for a in BODIES) for phi in phis}
    rise = min(pts[(a, phis[-1])]["eta"] - pts[(a, phis[0])]["eta"] for a in BODIES)
    excess = {phi: max(abs(pts[(a, phi)]["eta"] - 1.0) for a in BODIES) for phi in phis}
    rel = {phi: spread[phi] / excess[phi] if excess[phi] > 0 else math.nan for phi in phis}

    def rel_err(phi: float) -> float:
        # first-order error of spread/excess from the points' error bars (the spread's two
        # ends and the largest excess are independent runs)
        e = {a: pts[(a, phi)]["eta"] for a in BODIES}
        hi, lo = max(e, key=e.get), min(e, key=e.get)
        big = max(BODIES, key=lambda a: abs(e[a] - 1.0))
        s_sp = math.hypot(pts[(hi, phi)]["eta_err"], pts[(lo, phi)]["eta_err"])
        s_ex = pts[(big, phi)]["eta_err"]
        return abs(rel[phi]) * math.hypot(s_sp / spread[phi], s_ex / excess[phi])

    # the fading must be significant (z ≥ CLAIM_Z, as every other claim here), not a bare
    # comparison of two noisy ratios
    lo_phi, hi_phi = phis[0], phis[-1]
    fades = _significant(rel[lo_phi] - rel[hi_phi], math.hypot(rel_err(lo_phi),
                                                                 rel_err(hi_phi)),
                         min(pts[(a, phi)]["n_independent"] for a in BODIES for phi in phis))
    table = "; ".join(f"φ={phi:g}: " + ", ".join(
        f"{_label(a)} {pts[(a, phi)]['eta']:.4f}±{pts[(a, phi)]['eta_err']:.2g}"
        for a in BODIES) for phi in phis)
    return [
        _claim("eta-rises-phi", st, _outcome(rises), f"{table}"),
        _claim("fibers-above-spheres", st, _outcome(above), f"{table}"),
        _claim("phi-primary", st, "reproduced" if rise > max(spread.values())
               else "not reproduced",
               f"smallest rise {rise:.4f} vs largest spread between bodies "
               f"{max(spread.values()):.4f}"),
        _claim("ar-fades", st, _outcome([fades]),
               "spread / (η_r − 1): " + ", ".join(f"φ={phi:g} {rel[phi]:.3f} ± "
                                                   f"{rel_err(phi):.3f}" for phi in phis)
               + " (a fading must be significant at z ≥ 2)"),
    ]


def time_claims(st: dict[str, Any]) -> list[Metric]:
    """start-high, variance-phi, periodicity-lost on the study's runs."""
    pts = {(p["a_r"], p["phi"]): p for p in st["points"]}
    phis = sorted(st["phis"])
    hi = phis[-1]
    start = [_significant(pts[(a, hi)]["eta_early"] - pts[(a, hi)]["eta"],
                          pts[(a, hi)]["eta_err"], pts[(a, hi)]["n_independent"])
             for a in BODIES[1:]]
    var = {k: p["eta_var"] for k, p in pts.items()}
    grows = [var[(a, hi)] > var[(a, phis[0])] for a in BODIES] + [var[(4, hi)] > var[(2, hi)]]
    half = {a: 0.5 * jhp_strain_period(a) for a in BODIES[1:]}
    return [
        _claim("start-high", st, _outcome(start), ", ".join(
            f"{_label(a)} φ={hi:g}: early {pts[(a, hi)]['eta_early']:.4f} vs steady "
            f"{pts[(a, hi)]['eta']:.4f} ± {pts[(a, hi)]['eta_err']:.2g}" for a in BODIES[1:])),
        _claim("variance-phi", st, _outcome(grows), ", ".join(
            f"{k[0] if k[0] > 1 else 'sph'}/{k[1]:g}: {v:.3g}" for k, v in sorted(var.items()))),
        _claim("periodicity-lost", st, "not tested",
               f"runs of {st['strain']:g} strain hold fewer than two half-periods of the "
               "fibers' orbit (" + ", ".join(f"{_label(a)} {v:.1f}" for a, v in half.items())
               + " strain units), too few to tell a periodic η_r(t) from a random one"),
    ]


def jhp_strain_period(a_r: int) -> float:
    """γ̇T of Jeffery's orbit with Harris & Pitman's r_e = 1.14 a_r^0.844 (reference)."""
    from reference import jeffery

    return float(jeffery.period(jeffery.harris_pitman(a_r), 1.0))


#: smallest credible error bar of a run-averaged η_r (absolute), fixed in advance: block
#: averaging of ≤ 25 strain units of a signal with a correlation time ~1 strain rests on a
#: few dozen blocks and underestimates σ for short runs; below 1e-3 a quoted σ is not
#: believed (the Ewald and lubrication errors of one solve are ~1e-6 and do not set it)
ETA_SIGMA_FLOOR = 1e-3


def _rise_metric(label: str, lo: dict[str, Any], hi: dict[str, Any]) -> Metric:
    return difference_check(
        f"{label}: η_r(φ={hi['phi']:g}) − η_r(φ={lo['phi']:g})", hi["eta"] - lo["eta"],
        math.hypot(hi["eta_err"], lo["eta_err"]),
        min(hi["n_independent"], lo["n_independent"]), floor=ETA_SIGMA_FLOOR,
        reason="the paper (Fig 10) and every model of a suspension: more rigid bodies, "
        "more dissipation (each added body adds a rigidity constraint: minimum "
        "dissipation); a flat or falling η_r, or an unusable error bar, fails.")
