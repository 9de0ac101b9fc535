r"""Suspension studies (issue 12): the paper's Figs 9–10 analogues in the SD wall cell.

Random monolayers of free spheres and of rigid fibers (a_r = 2, 4) between the walls
(:func:`sd.random_suspension`, areal fraction φ = N_I π a²/(H L_x), paper eq 12), with the
paper's repulsion (eq 7, F0 = 0.01, τ = 100; here also against the wall planes, so no
sphere can step through a plane), sheared by the walls for a few tens of strain units.
From each run, the relative viscosity η_r(t) from the wall shear force (paper eq 9,
``State.viscosity``) and, beside it, from the particle stress (``State.viscosity_stresslet``).

Statistics (:mod:`sd.runs.timeseries`): the start-up transient is cut by the MSER-5 rule (the
cut that minimises the squared standard error estimate of what is left, searched over
the first half of the run), the mean of the rest gets a block-averaged error bar
(Flyvbjerg–Petersen blocking, level by Jonsson's test), and independent seeds, where
there are several, are combined with the larger of their scatter and their block errors.

Time stepping: AB2 at Δt = 0.5 a/U (the repulsion's stiffness sets it, see :data:`DT`;
Δt γ̇ = 0.025 in the default cell).  A step that would make two bodies overlap is retried
from the last good state with Δt halved for half a strain unit, then Δt doubles back; the
runs record how often that happened.  Samples are put on the uniform grid of the nominal
Δt.

Cases: ``suspension_viscosity_time`` (Fig 9), ``suspension_viscosity_fraction`` (Fig 10),
``suspension_consistency`` (dilute limits and the paper's findings, checked),
``suspension_performance`` (one step against the number of spheres).  The dilute single
fiber (Fig 8) is the ``wall_study`` case: η_r against θ and its period mean there; the
report adds its η_r(t) trace.
"""

from __future__ import annotations

import math
import multiprocessing
import os
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from typing import Any

import numpy as np
from scipy.integrate import trapezoid

import sd
from benchmarks.registry import CaseResult, Metric, RunContext, best_time, register
from benchmarks.stats import MIN_INDEPENDENT, difference_check, error_bar_problem, z_score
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
#: the study grid per suite: areal fractions, strain units per run, seeds per fraction
STUDY = {
    "quick": {"phis": (0.1, 0.3), "strain": 20.0, "seeds": {0.1: (1,), 0.3: (1,)}},
    "full": {"phis": (0.05, 0.1, 0.2, 0.3), "strain": 25.0,
             "seeds": {0.05: (1, 2), 0.1: (1, 2), 0.2: (1,), 0.3: (1,)}},
}
#: samples kept per trace in results.json (the statistics use every sample)
TRACE_POINTS = 400


def _label(a_r: int) -> str:
    return "spheres" if a_r == 1 else f"a_r={a_r}"


# ---------------------------------------------------------------------------------------
# One run
# ---------------------------------------------------------------------------------------


def build_system(cell: dict[str, float], a_r: int, phi: float, seed: int,
                 band: tuple[float, float] | None = None, repulsion: bool = True) -> sd.System:
    """A random suspension in the cell; ``band`` = (y_lo, y_hi) confines it to that slab.

    The band suspension is placed by :func:`sd.random_suspension` in a cell of gap
    y_hi − y_lo and shifted up by y_lo, so its bodies keep ≥ y_lo + 1 from the lower
    plane; φ is still counted over the whole cell (H·Lx).  ``repulsion``: the paper's
    eq 7 (:data:`REPULSION`) or none.
    """
    walls = sd.Walls(**cell)
    rep = sd.Repulsion(**REPULSION) if repulsion else None
    if band is None:
        return sd.random_suspension(walls=walls, aspect_ratio=a_r, areal_fraction=phi,
                                    seed=seed, repulsion=rep)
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

    ``spec``: cell (sd.Walls arguments), a_r, phi, seed, strain, optional band and
    ``average`` ("mser": cut the transient; "all": no cut, for runs that start steady).
    """
    from sd.boundaries.rows import empty_cell_stress

    t0 = time.perf_counter()
    cell = spec["cell"]
    system = build_system(cell, spec["a_r"], spec["phi"], spec["seed"], spec.get("band"))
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


def size(suite: str) -> str:
    """The study size a suite runs: ``"full"`` in the full suite, else ``"quick"``."""
    return "full" if suite == "full" else "quick"


def study_jobs(suite: str) -> list[dict[str, Any]]:
    """The runs of the study for ``suite``: every body × fraction × seed."""
    suite = size(suite)
    p = STUDY[suite]
    return [{"cell": CELLS[suite], "a_r": a, "phi": phi, "seed": seed, "strain": p["strain"]}
            for a in BODIES for phi in p["phis"] for seed in p["seeds"][phi]]


def study(suite: str, ctx: RunContext | None = None) -> dict[str, Any]:
    """Run (once per process and suite) and summarise the study: runs and per-point means."""
    suite = size(suite)
    if suite in _STUDY_CACHE:
        return _STUDY_CACHE[suite]
    jobs = study_jobs(suite)
    t0 = time.perf_counter()
    if ctx is not None:
        ctx.progress(f"study ({suite}): {len(jobs)} runs on {_workers()} worker(s)")
    runs = pool_map(run_suspension, jobs, _workers(), _cost)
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
           "cell": CELLS[suite], **{k: v for k, v in STUDY[suite].items() if k != "seeds"},
           "seeds": {str(k): list(v) for k, v in STUDY[suite]["seeds"].items()}}
    _STUDY_CACHE[suite] = out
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
RECORDED: dict[tuple[str, str], tuple[str, str]] = {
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
        "φ = 0.1 to 0.3: in this whole-gap cell η_r − 1 is dominated by bodies inside the "
        "exact sphere-plane correction (gap < 4a; suspension_consistency), and at φ ≤ 0.3 "
        "the fibers have not aligned enough to close the gap"),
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
}


def _significant(d: float, sigma: float, n: int) -> bool | None:
    """d > 0 at z ≥ CLAIM_Z (:func:`benchmarks.stats.z_score`); None when the error bar is
    unusable."""
    z = z_score(d, sigma, n, ETA_SIGMA_FLOOR)
    return None if math.isnan(z) else z >= CLAIM_Z


def _claim(claim_id: str, st: dict[str, Any], found: str, detail: str) -> Metric:
    from benchmarks.registry import claim_metric

    key = (claim_id, st["size"])
    if key not in RECORDED:
        return claim_metric(claim_id, "rows", found, None,
                            "no outcome recorded for this suite size yet (information)",
                            detail=detail, label=f"{st['size']} study")
    recorded, why = RECORDED[key]
    return claim_metric(claim_id, "rows", found, recorded, why, detail=detail,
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
        _claim("ar-fades", st, "reproduced" if rel[phis[-1]] < rel[phis[0]]
               else "not reproduced",
               "spread / (η_r − 1): " + ", ".join(f"φ={phi:g} {rel[phi]:.3f}" for phi in phis)),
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


# ---------------------------------------------------------------------------------------
# Cases
# ---------------------------------------------------------------------------------------


@register(
    "suspension_viscosity_time",
    suite="standard",
    solver="sd wall cell, random monolayers (spheres, fibers a_r = 2, 4), lubricated, AB2, "
    "paper eq 7 repulsion",
    reference="the paper's Fig 9 (η_r(t) traces); statistics: MSER-5 transient cut, "
    "block-averaged error bars",
    description="η_r(t) from the wall shear force (and from the particle stress) at several "
    "areal fractions: transient, mean, variance, correlation time.",
)
def suspension_viscosity_time(ctx: RunContext) -> CaseResult:
    """Quick: the half-size cell, φ = 0.1, 0.3, 20 strain units, one seed; full: the
    default cell, φ = 0.05–0.3, 25 strain units, two seeds at φ ≤ 0.1."""
    st = study(ctx.suite, ctx)
    metrics = []
    for r in st["runs"]:
        tag = f"{_label(r['a_r'])} φ={r['phi']:g} seed {r['seed']}"
        metrics.append(Metric(
            f"{tag}: mean η_r", r["eta_mean"], 1.0, None,
            reason=f"information: ± {r['eta_sem']:.2g} (block), variance {r['eta_var']:.3g}, "
            f"transient cut at γ̇t = {r['cut_strain']:.3g}, correlation time "
            f"{r['eta_tau_strain']:.2g} strain; stresslet estimate {r['eta_s_mean']:.4f} ± "
            f"{r['eta_s_sem']:.2g}; {r['retries']} step retries"))
        metrics.append(difference_check(
            f"{tag}: η_r − 1 (wall force)", r["eta_mean"] - 1.0, r["eta_sem"],
            r["eta_n_blocks"], floor=ETA_SIGMA_FLOOR,
            reason="minimum dissipation: with the wall velocities prescribed, force-free "
            "rigid bodies can only raise the power the walls put in (the rigidity "
            "constraint subtracts M_wS M_SS⁻¹ M_Sw from the walls' mobility and lubrication "
            "adds a positive semi-definite resistance), and the conservative repulsion "
            "(eq 7) does no net work over a steady run, so the time-averaged η_r exceeds "
            "1 (Helmholtz–Korteweg minimum dissipation); a sign or normalisation error "
            "of the wall force fails."))
    metrics += time_claims(st)
    no_plateau = [f"{_label(r['a_r'])} φ={r['phi']:g}" for r in st["runs"]
                  if not (r["eta_plateau"] and r["eta_s_plateau"])]
    full = ctx.suite == "full"
    metrics.append(Metric(
        "runs whose error bar found no blocking plateau", float(len(no_plateau)), 0.0,
        0.0 if full else None, absolute=True,
        reason=("checked in the full suite: " if full else "information in the quick suite "
                "(its runs are short by design): ") + "an error bar is only trustworthy when "
        "the block means test as uncorrelated (Jonsson's χ² test at 1 %); otherwise it is a "
        "lower bound" + (f" ({', '.join(no_plateau)})" if no_plateau else "")))
    return CaseResult(
        metrics=metrics,
        params={**_common_params(ctx.suite), "areal fractions": list(st["phis"]),
                "bodies": "spheres, a_r = 2, a_r = 4", "seeds": st["seeds"],
                "study wall time [s]": round(st["wall_s"], 1)},
        data={"runs": st["runs"], "points": st["points"], "suite": ctx.suite},
    )


@register(
    "suspension_viscosity_fraction",
    suite="standard",
    solver="sd wall cell, random monolayers (spheres, fibers a_r = 2, 4), lubricated, AB2, "
    "paper eq 7 repulsion (the runs of suspension_viscosity_time)",
    reference="the paper's Fig 10 (η_r against φ for spheres and a_r = 2, 4)",
    description="Steady η_r against the areal fraction per body, with error bars, from the "
    "wall shear force and from the particle stress.",
)
def suspension_viscosity_fraction(ctx: RunContext) -> CaseResult:
    """The points of the study (see suspension_viscosity_time for the runs)."""
    st = study(ctx.suite, ctx)
    metrics = []
    for p in st["points"]:
        metrics.append(Metric(
            f"{_label(p['a_r'])} φ={p['phi']:g}: η_r", p["eta"], 1.0, None,
            reason=f"information: ± {p['eta_err']:.2g} ({len(p['seeds'])} seed(s)); "
            f"(η_r − 1)/φ = {(p['eta'] - 1) / p['phi_actual']:.3f}; stresslet estimate "
            f"{p['eta_s']:.4f} ± {p['eta_s_err']:.2g}; {100 * p['near_wall_fraction']:.0f} % "
            "of the spheres within the exact sphere–plane correction (gap < 4a)"))
    pts_by = {(p["a_r"], p["phi"]): p for p in st["points"]}
    phis = sorted(st["phis"])
    for a in BODIES:
        for lo, hi in zip(phis[:-1], phis[1:], strict=True):
            metrics.append(_rise_metric(_label(a), pts_by[(a, lo)], pts_by[(a, hi)]))
    metrics += fraction_claims(st)
    return CaseResult(
        metrics=metrics,
        params={**_common_params(ctx.suite), "areal fractions": list(st["phis"]),
                "seeds": st["seeds"]},
        data={"points": st["points"], "suite": ctx.suite},
    )


# -- consistency -------------------------------------------------------------------------


def single_sphere_profile(cell: dict[str, float], ys: np.ndarray) -> dict[str, Any]:
    """(η_r − 1)/φ₁ of one free sphere against its height y (wall force and stresslet),
    φ₁ = π/(H Lx) the areal fraction of one sphere."""
    walls = sd.Walls(**cell)
    phi1 = math.pi / (walls.gap * walls.length)
    k, ks = [], []
    for y in ys:
        s = sd.solve(sd.System(spheres=[sd.Sphere((0.5 * walls.length, float(y)))],
                               walls=walls))
        k.append((s.viscosity - 1.0) / phi1)
        ks.append((s.viscosity_stresslet - 1.0) / phi1)
    return {"y": np.asarray(ys).tolist(), "k": k, "k_s": ks}


def single_fiber_coefficient(cell: dict[str, float], a_r: int, n_angles: int = 48
                             ) -> dict[str, Any]:
    """(η_r − 1)/φ₁ of one fiber at mid-gap, averaged over θ two ways.

    ``k``: over its Jeffery orbit, ∫ η dt / T = ∫ η dθ/|Ω| / ∫ dθ/|Ω| — in a monolayer
    every fiber turns in the same in-plane orbit, so this is the time average of a dilute
    suspension; ``k_uniform``: over uniformly random θ, the value of a freshly placed
    random suspension.  η and Ω from solves at ``n_angles`` angles on [0, π) (midpoint
    rule, spectrally accurate for these periodic integrands); φ₁ = a_r π/(H Lx).
    """
    walls = sd.Walls(**cell)
    th = (np.arange(n_angles) + 0.5) * math.pi / n_angles
    om, eta, eta_s = [], [], []
    for t in th:
        s = sd.solve(sd.System(fibers=[sd.Fiber(a_r, (0.5 * walls.length, 0.5 * walls.gap),
                                                float(t))], walls=walls))
        om.append(abs(float(s.fiber_omega[0])))
        eta.append(s.viscosity)
        eta_s.append(s.viscosity_stresslet)
    w = 1.0 / np.asarray(om)
    e, es = np.asarray(eta), np.asarray(eta_s)
    phi1 = a_r * math.pi / (walls.gap * walls.length)
    return {"k": float((np.sum(w * e) / w.sum() - 1.0) / phi1),
            "k_s": float((np.sum(w * es) / w.sum() - 1.0) / phi1),
            "k_uniform": float((e.mean() - 1.0) / phi1),
            "half_period_strain": float(w.sum() * math.pi / n_angles * walls.shear_rate),
            "theta": th.tolist(), "eta": eta}


#: dilute bodies sit in the middle half of the default cell, ≥ 10a from the planes
BAND = (0.25 * CELLS["full"]["gap"], 0.75 * CELLS["full"]["gap"])
#: areal fractions (over the whole cell) of the dilute band suspensions
BAND_PHIS = (0.005, 0.01, 0.02)


def line_intercept(phis: list[float], ks: list[float], errs: list[float]
                   ) -> tuple[float, float]:
    """Weighted straight-line fit k = k0 + c φ; returns k0 and its standard error."""
    X = np.column_stack([np.ones(len(phis)), np.asarray(phis)])
    W = np.diag(1.0 / np.asarray(errs) ** 2)
    cov = np.linalg.inv(X.T @ W @ X)
    k0 = float((cov @ X.T @ W @ np.asarray(ks))[0])
    return k0, float(math.sqrt(cov[0, 0]))


def static_band(a_r: int, seeds: tuple[int, ...]) -> dict[str, Any]:
    """(η_r − 1)/φ of freshly placed band suspensions (one solve each, no repulsion).

    Per φ the mean over seeds and its standard error (scatter/√n); then the weighted
    line's intercept at φ → 0.  No repulsion: the O(φ) term is a sum of single bodies,
    and the line removes the pairs' O(φ²)."""
    pts = []
    for phi in BAND_PHIS:
        ks = []
        for seed in seeds:
            s = build_system(CELLS["full"], a_r, phi, seed, BAND, repulsion=False)
            ks.append((sd.solve(s).viscosity - 1.0) / areal_fraction(s))
        pts.append({"phi": phi, "k": float(np.mean(ks)),
                    "err": float(np.std(ks, ddof=1) / math.sqrt(len(ks))), "ks": ks})
    k0, e0 = line_intercept([p["phi"] for p in pts], [p["k"] for p in pts],
                            [p["err"] for p in pts])
    return {"points": pts, "k0": k0, "k0_err": e0}


def _dynamic_band_jobs(suite: str, coeffs: dict[int, dict[str, Any]]) -> list[dict[str, Any]]:
    """Dilute band suspensions sheared over whole orbits (fibers; spheres in full only).

    Dilute runs rarely bring bodies into contact, so Δt = 1 a/U (with the fallback)."""
    seeds = (1, 2) if size(suite) == "quick" else (1, 2, 3, 4)
    bodies = (2,) if size(suite) == "quick" else (1, 2, 4)
    jobs = []
    for a in bodies:
        # fibers: two half-orbits at mid-gap, so that the run averages every fiber over
        # whole orbits whatever its starting angle; spheres: 10 strain units
        strain = 10.0 if a == 1 else 2.0 * coeffs[a]["half_period_strain"]
        for phi in BAND_PHIS[1:]:
            for seed in seeds:
                jobs.append({"cell": CELLS["full"], "a_r": a, "phi": phi, "seed": seed,
                             "strain": round(strain, 2), "band": BAND, "average": "all",
                             "dt": 1.0})
    return jobs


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


def _above_metric(label: str, fib: dict[str, Any], sph: dict[str, Any], check: bool,
                  why: str) -> Metric:
    return difference_check(
        f"{label} φ={fib['phi']:g}: η_r(fiber) − η_r(spheres)", fib["eta"] - sph["eta"],
        math.hypot(fib["eta_err"], sph["eta_err"]),
        min(fib["n_independent"], sph["n_independent"]), floor=ETA_SIGMA_FLOOR,
        reason=f"{why} The paper: fibers above spheres (Fig 10).", check=check)


#: relative tolerance of a dilute limit against the single body, fixed in advance: the
#: weighted line through φ ≤ 0.02 removes the O(φ²) pair term to first order; the pair
#: coefficient (~ the single-body one, Batchelor & Green 1972) times φ ≤ 0.02 leaves at
#: most ~2 % of curvature, and the z-images of a body at mid-gap change it by < 1 %
DILUTE_REL_TOL = 0.03


def _dilute_metric(name: str, k0: float, err: float, n_independent: int, ref: float,
                   reason: str) -> Metric:
    """A dilute-limit intercept against the single body: within max(2σ, 3 %), and only
    with a usable error bar (:func:`benchmarks.stats.error_bar_problem`)."""
    problem = error_bar_problem(err, n_independent)
    if not problem and 2.0 * err / abs(ref) > 0.2:
        problem = "error bar too large to decide (2σ > 20 % of the reference)"
    tol = max(2.0 * err / abs(ref), DILUTE_REL_TOL) if not problem else 0.0
    return Metric(name, math.nan if problem else k0, ref, tol,
                  reason=f"{reason} Tolerance max(2σ, {DILUTE_REL_TOL:.0%}): the σ of the "
                  f"intercept with a floor fixed in advance (DILUTE_REL_TOL); σ = {err:.2g} "
                  f"from {n_independent} independent samples (≥ {MIN_INDEPENDENT} needed)"
                  + (f"; UNUSABLE: {problem}" if problem else ""))


def _uniform_gap_average(prof: dict[str, Any], gap: float) -> float:
    """A profile k(y) on the lower half of the gap, averaged uniformly over the gap."""
    yy = np.linspace(1.05, gap - 1.05, 400)
    k = np.interp(np.minimum(yy, gap - yy), prof["y"], prof["k"])
    return float(trapezoid(k, yy) / (yy[-1] - yy[0]))


def whole_gap_coefficient(cell: dict[str, float], a_r: int, n_y: int = 10, n_theta: int = 12
                          ) -> float:
    """(η_r − 1)/φ₁ of one body averaged as random placement samples it over the gap.

    θ uniform on [0, π) (midpoints), and for each θ the centroid height uniform over the
    range where the body keeps the placement margin from both planes (midpoints): the
    dilute limit of a whole-gap random suspension, near-wall bodies included."""
    walls = sd.Walls(**cell)
    H = walls.gap
    phi1 = a_r * math.pi / (H * walls.length)
    thetas = (np.arange(n_theta) + 0.5) * math.pi / n_theta if a_r > 1 else np.zeros(1)
    vals = []
    for th in thetas:
        ext = (a_r - 1) * abs(math.sin(th))
        lo, hi = 1.05 + ext, H - 1.05 - ext
        ks = []
        for y in lo + (np.arange(n_y) + 0.5) / n_y * (hi - lo):
            body = ({"fibers": [sd.Fiber(a_r, (0.5 * walls.length, float(y)), float(th))]}
                    if a_r > 1 else {"spheres": [sd.Sphere((0.5 * walls.length, float(y)))]})
            ks.append((sd.solve(sd.System(walls=walls, **body)).viscosity - 1.0) / phi1)
        vals.append(float(np.mean(ks)))
    return float(np.mean(vals))


@register(
    "suspension_consistency",
    suite="standard",
    solver="sd wall cell: single bodies and dilute band suspensions (instantaneous solves "
    "and AB2 runs), the study's runs",
    reference="single-body coefficients (η_r − 1)/φ in the same cell; the paper's findings "
    "(η_r rises with φ; fibers above spheres at low and moderate φ)",
    description="Dilute limits against single bodies, the wall force's dilution by the "
    "fluid layer, the near-wall excess, and the paper's findings with error-bar tolerances.",
)
def suspension_consistency(ctx: RunContext) -> CaseResult:
    """See the module docstring; every check states its tolerance in its reason."""
    full = ctx.suite == "full"
    cell = CELLS["full"]
    H = cell["gap"]
    metrics: list[Metric] = []
    # -- single bodies in the default cell
    prof = single_sphere_profile(cell, np.concatenate([np.linspace(1.05, 5.0, 9),
                                                       np.linspace(5.5, 0.5 * H, 8)]))
    k_mid = prof["k"][-1]
    coeffs: dict[int, dict[str, Any]] = {a: single_fiber_coefficient(cell, a) for a in (2, 4)}
    coeffs[1] = {"k": k_mid, "k_s": prof["k_s"][-1], "k_uniform": k_mid,
                 "half_period_strain": 0.0}
    ctx.progress("single bodies: k = " + ", ".join(f"{_label(a)} {coeffs[a]['k']:.4f}"
                                                   for a in BODIES))
    # -- Einstein's monolayer coefficient at the cell's own shear rate (the walls slip)
    from benchmarks.cases.walls import profile_fit

    g_ratio = profile_fit(sd.Walls(**cell), np.linspace(8.0, H - 8.0, 7))["gamma_ratio"]
    k_einstein = 2.5 * (4.0 / 3.0) / cell["depth"] * g_ratio
    metrics.append(Metric(
        "one sphere at mid-gap: (η_r − 1)/φ₁ from the particle stress", prof["k_s"][-1],
        k_einstein, 0.01,
        reason=f"Einstein's (5/2)Φ with Φ = (4/3)φ/Lz at the cell's measured shear rate "
        f"({g_ratio:.3f} × 2U/H, probe fit): the monolayer coefficient of an ideal slab "
        f"({2.5 * 4.0 / 3.0 / cell['depth']:.4f}) × the slip. 1 %: the walls and z-images "
        "change a mid-gap sphere's stresslet by less (test_walls), so a wrong stresslet sign, "
        f"volume or normalisation fails; the wall-force value {k_mid:.4f} is half of it (the "
        "fluid layer, below)"))
    # -- the wall force's dilution by the pure-fluid layer, one sphere at mid-gap
    dilution = []
    for layer in (20.0, 40.0, 80.0):
        p2 = single_sphere_profile(dict(cell, fluid_layer=layer), np.array([0.5 * H]))
        dilution.append({"fluid_layer": layer, "k": p2["k"][0], "k_s": p2["k_s"][0],
                         "ratio": p2["k_s"][0] / p2["k"][0], "model": (H + layer) / layer})
    # -- static dilute limit: fresh band configurations
    seeds = tuple(range(1, 13)) if not full else tuple(range(1, 25))
    static = {a: static_band(a, seeds) for a in BODIES}
    for a in BODIES:
        sb = static[a]
        ref = coeffs[a]["k_uniform"]
        pts = ", ".join(f"{p['k']:.4f} ± {p['err']:.2g}" for p in sb["points"])
        metrics.append(_dilute_metric(
            f"{_label(a)}, fresh band configurations: (η_r − 1)/φ at φ → 0", sb["k0"],
            sb["k0_err"], len(seeds), ref,
            f"the dilute limit is a sum of single bodies: one "
            f"{'sphere at mid-gap' if a == 1 else 'fiber at mid-gap averaged over uniform θ'}"
            f" in this cell gives {ref:.4f}. Weighted line through φ = "
            f"{', '.join(f'{p:g}' for p in BAND_PHIS)} ({pts}; {len(seeds)} seeds each, "
            "bodies ≥ 10a from the planes, no repulsion)."))
    # -- sheared dilute band suspensions
    jobs = _dynamic_band_jobs(ctx.suite, coeffs)
    if full:  # the 1/Lz scaling: the study's φ = 0.1 spheres at twice the depth
        jobs += [{"cell": dict(cell, depth=16.0), "a_r": 1, "phi": 0.1, "seed": s,
                  "strain": STUDY["full"]["strain"]} for s in STUDY["full"]["seeds"][0.1]]
    ctx.progress(f"{len(jobs)} sheared dilute/depth runs on {_workers()} worker(s)")
    runs = pool_map(run_suspension, jobs, _workers(), _cost)
    band = [r for r in runs if r["band"] is not None]
    dynamic = []
    for a in sorted({r["a_r"] for r in band}):
        pts = []
        for phi in BAND_PHIS[1:]:
            rr = [r for r in band if r["a_r"] == a and r["phi"] == phi]
            k, e = combine([(r["eta_mean"] - 1.0) / r["phi_actual"] for r in rr],
                           [r["eta_sem"] / r["phi_actual"] for r in rr])
            pts.append({"phi": phi, "k": k, "err": e, "n": len(rr)})
        k0, e0 = line_intercept([p["phi"] for p in pts], [p["k"] for p in pts],
                                [p["err"] for p in pts])
        ref = coeffs[a]["k"]
        dynamic.append({"a_r": a, "points": pts, "k0": k0, "k0_err": e0, "k_single": ref})
        txt = (f"{pts[0]['k']:.4f} ± {pts[0]['err']:.2g} at φ = {pts[0]['phi']:g}, "
               f"{pts[1]['k']:.4f} ± {pts[1]['err']:.2g} at {pts[1]['phi']:g}, "
               f"{pts[0]['n']} seeds")
        if a == 1:
            metrics.append(Metric(
                "spheres, sheared band: (η_r − 1)/φ at φ → 0", k0, ref, None,
                reason=f"information: {txt}; sheared spheres build up close pairs at a rate "
                "∝ φ γ̇, so after a fixed strain the pair term is further along at the larger "
                "φ and the line is not the dilute slope — the checked dilute limit is the "
                "fresh-configuration one above"))
        else:
            metrics.append(_dilute_metric(
                f"{_label(a)}, sheared band over whole orbits: (η_r − 1)/φ at φ → 0", k0, e0,
                int(sum(r["eta_n_blocks"] for r in band if r["a_r"] == a)), ref,
                f"a dilute monolayer's fibers all follow the single fiber's Jeffery "
                f"orbit, so the time average over whole orbits is its orbit average "
                f"({ref:.4f}, mid-gap). {txt}, runs of two half-orbits, no transient cut."))
    # -- the whole-gap study at its lowest φ against the uniform-in-y single sphere
    st = study(ctx.suite, ctx)
    pts_by = {(p["a_r"], p["phi"]): p for p in st["points"]}
    phis = sorted(st["phis"])
    scell = CELLS[size(ctx.suite)]
    prof_s = single_sphere_profile(scell, np.concatenate([
        np.linspace(1.05, 5.0, 9), np.linspace(5.5, 0.5 * scell["gap"], 6)]))
    k_avg_s = _uniform_gap_average(prof_s, scell["gap"])
    sph_lo = pts_by[(1, phis[0])]
    metrics.append(Metric(
        f"spheres over the whole gap, φ={phis[0]:g}: (η_r − 1)/φ",
        (sph_lo["eta"] - 1.0) / sph_lo["phi_actual"], k_avg_s, None,
        reason=f"information: against one sphere's coefficient averaged uniformly over the "
        f"study cell's gap ({k_avg_s:.3f}; {prof_s['k'][-1]:.3f} at mid-gap): a sphere "
        "within the exact sphere–plane correction (gap < 4a) adds 10–17× the mid-gap value "
        "to the wall force, so η_r − 1 of a whole-gap suspension is mostly theirs"))
    for d in dilution:
        metrics.append(Metric(
            f"one sphere: stresslet/wall-force (η_r − 1), fluid layer {d['fluid_layer']:g}",
            d["ratio"], d["model"], None,
            reason="information: the wall force also carries the drag of the pure-fluid "
            "layer, which the particles do not change, so η_r − 1 from it is the particle "
            "stress's × layer/(H + layer) (that model is the reference)"))
    for a in (2, 4):
        metrics.append(Metric(
            f"one a_r={a} fiber at mid-gap: k_fiber/k_sphere", coeffs[a]["k"] / k_mid, 1.0,
            None,
            reason=f"information: per sphere, the orbit-averaged fiber raises η_r more than "
            f"a free sphere (k = {coeffs[a]['k']:.4f} vs {k_mid:.4f}; over uniform θ "
            f"{coeffs[a]['k_uniform']:.4f}): the dilute limit of 'fibers above spheres'"))
    # -- the paper's findings on the study's points (η_r rising with φ: checked in
    # suspension_viscosity_fraction)
    # fibers above spheres: checked where this model predicts it (the dilute limit away
    # from the walls), information over the whole gap, where it does not
    for a in (2, 4):
        f, sp = static[a], static[1]
        metrics.append(difference_check(
            f"a_r={a}, dilute, ≥ 10a from the walls: k(fiber) − k(spheres)",
            f["k0"] - sp["k0"], math.hypot(f["k0_err"], sp["k0_err"]), len(seeds),
            floor=DILUTE_REL_TOL * abs(sp["k0"]),
            reason=f"the paper's 'fibers above spheres at low φ', where this model predicts "
            f"it: one fiber at mid-gap raises η_r by {coeffs[a]['k'] / k_mid:.2f}× (orbit) / "
            f"{coeffs[a]['k_uniform'] / k_mid:.2f}× (uniform θ) a sphere's per sphere "
            f"volume; compared on the fresh band suspensions' dilute limits (above); σ floor "
            f"{DILUTE_REL_TOL:.0%} of the sphere coefficient (the line's residual pair term)."))
    # the paper's Fig 8b: dilute η_r(t) periodic with the rotation and close to 1.  The
    # "close to 1, as one body predicts" half is the sheared-band dilute limit above; the
    # periodicity half needs more than the band runs' two half-orbits (not tested)
    from benchmarks.registry import claim_metric

    dil = [m for m in metrics if "sheared band over whole orbits" in m.name]
    ok = bool(dil) and all(m.passed for m in dil)
    metrics.append(claim_metric(
        "dilute-periodic", "rows", "partly reproduced" if ok else "not reproduced",
        "partly reproduced",
        "the dilute fibers' η_r − 1 over whole orbits equals one fiber's orbit average "
        "(the sheared-band dilute limits above pass); its periodicity is not tested: the "
        "band runs span two half-orbits, too few for a spectrum",
        detail=", ".join(f"{m.name}: {m.value:.4f} vs {m.reference_value:.4f}" for m in dil)))
    k_gap = {a: whole_gap_coefficient(scell, a) for a in BODIES}
    gap_txt = ", ".join(f"{_label(a)} {k_gap[a]:.3f}" for a in BODIES)
    for a in (2, 4):
        for phi in phis:
            why = ("information: over the whole gap this model makes no prediction of the "
                   "order — one body's coefficient averaged as random placement samples the "
                   f"gap is nearly the same for every body ({gap_txt}; the near-wall excess "
                   "of the exact sphere–plane terms dominates), so the order comes from "
                   "orientation dynamics and interactions, and a disagreement is a result, not "
                   "a failure.")
            metrics.append(_above_metric(f"a_r={a}", pts_by[(a, phi)], pts_by[(1, phi)],
                                         False, why))
    var = {(p["a_r"], p["phi"]): p["eta_var"] for p in st["points"]}
    for a in BODIES:
        metrics.append(Metric(
            f"{_label(a)}: variance of η_r(t), φ={phis[-1]:g} over φ={phis[0]:g}",
            var[(a, phis[-1])] / var[(a, phis[0])], 1.0, None,
            reason="information: the paper finds the variance rising with φ (> 1 agrees)"))
    metrics.append(Metric(
        f"variance of η_r(t), a_r=4 over a_r=2, φ={phis[-1]:g}",
        var[(4, phis[-1])] / var[(2, phis[-1])], 1.0, None,
        reason="information: the paper finds a_r = 4 fluctuating more than a_r = 2 (> 1 agrees)"))
    depth = [r for r in runs if r["band"] is None]
    depth_out = None
    if depth:
        p8 = pts_by[(1, 0.1)]
        d16 = combine([r["eta_mean"] for r in depth], [r["eta_sem"] for r in depth])
        s16 = combine([r["eta_s_mean"] for r in depth], [r["eta_s_sem"] for r in depth])
        probe = np.array([3.0, 0.5 * H])  # in the exact correction, and at mid-gap
        one = {d: single_sphere_profile(dict(cell, depth=d), probe) for d in (8.0, 16.0)}

        def ratio(a: tuple[float, float], b: tuple[float, float]) -> tuple[float, float]:
            r = (a[0] - 1.0) / (b[0] - 1.0)
            return r, abs(r) * math.hypot(a[1] / (a[0] - 1.0), b[1] / (b[0] - 1.0))

        rw, ew = ratio(d16, (p8["eta"], p8["eta_err"]))
        rs, es = ratio(s16, (p8["eta_s"], p8["eta_s_err"]))
        depth_out = {"eta_16": d16[0], "eta_16_err": d16[1], "eta_8": p8["eta"],
                     "eta_8_err": p8["eta_err"], "ratio": rw, "ratio_err": ew,
                     "ratio_stresslet": rs, "ratio_stresslet_err": es,
                     "single_mid": one[16.0]["k"][1] / one[8.0]["k"][1],
                     "single_near": one[16.0]["k"][0] / one[8.0]["k"][0],
                     "single_mid_stresslet": one[16.0]["k_s"][1] / one[8.0]["k_s"][1]}
        metrics.append(Metric(
            "spheres φ=0.1: (η_r − 1) at Lz = 16 over Lz = 8, wall force", rw, 0.5, None,
            reason=f"information: ± {ew:.2g}; at the same areal fraction twice the depth is "
            f"half the volume fraction (reference 1/2, the 1/Lz scaling). One sphere: "
            f"{depth_out['single_mid']:.3f} at mid-gap but {depth_out['single_near']:.3f} at "
            "y = 3 (inside the exact sphere–plane correction, whose excess grows as the wall "
            "rows leak more), so the whole-gap suspension need not follow 1/Lz"))
        metrics.append(Metric(
            "spheres φ=0.1: (η_r − 1) at Lz = 16 over Lz = 8, particle stress", rs, 0.5, None,
            reason=f"information: ± {es:.2g}; one sphere at mid-gap "
            f"{depth_out['single_mid_stresslet']:.3f} (1/2 less the wider rows' extra slip)"))
    return CaseResult(
        metrics=metrics,
        params={**_common_params(ctx.suite),
                "dilute bodies": f"default cell, {BAND[0]:g} ≤ y ≤ {BAND[1]:g}, φ = "
                f"{', '.join(f'{p:g}' for p in BAND_PHIS)} over the whole cell; sheared "
                "runs at Δt = 1 a/U, no transient cut (a dilute monolayer starts steady)"},
        data={"profile": prof, "profile_study": prof_s, "k_avg_study": k_avg_s,
              "gamma_ratio": g_ratio, "k_einstein": k_einstein,
              "k_whole_gap_study": {str(a): v for a, v in k_gap.items()},
              "k_avg": _uniform_gap_average(prof, H),
              "coefficients": {str(a): c for a, c in coeffs.items()}, "dilution": dilution,
              "static": {str(a): v for a, v in static.items()}, "dynamic": dynamic,
              "band_runs": band, "depth": depth_out, "points": st["points"], "phis": phis,
              "suite": ctx.suite},
    )


# -- performance -------------------------------------------------------------------------


def _perf_system(n_total: int, a_r: int, phi: float = 0.3, seed: int = 7) -> sd.System:
    """A suspension at φ in a cell H = 40 whose length gives about n_total spheres with the
    wall rows: N = Lx (walls, spacing 2) + φ H Lx/π."""
    H = 40.0
    L = 2.0 * max(2, round(n_total / (1.0 + phi * H / math.pi) / 2.0))
    return build_system(dict(CELLS["full"], length=L), a_r, phi, seed)


@register(
    "suspension_performance",
    perf=True,
    suite="full",
    solver="sd.solve in the wall cell (H = 40, Lx scaled), random suspension at φ = 0.3, "
    "lubrication, exact wall terms and repulsion",
    reference="issue target: one solve of the default cell with 300 free spheres ≤ 0.5 s "
    "(2 cores)",
    description="Wall time of one step (one lubricated solve) against the total number of "
    "spheres, walls included, with the fitted exponent.",
)
def suspension_performance(ctx: RunContext) -> CaseResult:
    """Best of 3 (best of 1 above 600 spheres) per size; quick N ≤ 300, full to 1000.

    Each size is timed twice: with sd's BLAS threading (one thread below 2000 matrix rows,
    the library's own above, :mod:`sd.dynamics.linalg`) and with BLAS held to one thread
    (``SDFIBER_BLAS_THREADS=1``): on a loaded 2-core machine the threaded BLAS above the
    threshold was measured 10–15× slower, which the second column shows.
    """
    sizes = (100, 200, 300) + ((500, 1000) if ctx.suite == "full" else ())
    settings = {"default": None, "1 BLAS thread": "1"}

    def timed(fn: Callable[[], object], repeat: int, setting: str | None) -> float:
        old = os.environ.get("SDFIBER_BLAS_THREADS")
        if setting is not None:
            os.environ["SDFIBER_BLAS_THREADS"] = setting
        try:
            return best_time(fn, repeat)
        finally:
            if old is None:
                os.environ.pop("SDFIBER_BLAS_THREADS", None)
            else:
                os.environ["SDFIBER_BLAS_THREADS"] = old

    rows = []
    for a in (1, 4):
        for n in sizes:
            s = _perf_system(n, a)
            nt = s.n_spheres + 2 * s.walls.n_per_wall
            sd.solve(s)
            t = {k: timed(lambda s=s: sd.solve(s), 3 if nt < 600 else 1, v)
                 for k, v in settings.items()}
            rows.append({"a_r": a, "n_total": nt, "n_mobile": s.n_spheres,
                         "length": s.walls.length, "time_s": t["default"],
                         "time_1thread_s": t["1 BLAS thread"]})
            ctx.progress(f"{_label(a)}: N = {nt}: {t['default']:.3f} s "
                         f"(1 BLAS thread: {t['1 BLAS thread']:.3f} s)")
    metrics = []
    for a in (1, 4):
        rr = [r for r in rows if r["a_r"] == a]
        for key, what in (("time_s", ""), ("time_1thread_s", ", 1 BLAS thread")):
            p = float(np.polyfit(np.log([r["n_total"] for r in rr]),
                                 np.log([r[key] for r in rr]), 1)[0])
            metrics.append(Metric(
                f"{_label(a)}: fitted exponent of step time vs N{what}", p, 3.0, None,
                reason="information: dense factorisations are O(N³), the Ewald sums and "
                "pair terms O(N²); small N is overhead-dominated"))
    # the target: the default cell with 300 free spheres (+ 80 wall spheres)
    s300 = build_system(CELLS["full"], 1, 300 * math.pi / (40.0 * 80.0), 7)
    sd.solve(s300)
    t300 = timed(lambda: sd.solve(s300), 3, None)
    t300_1 = timed(lambda: sd.solve(s300), 3, "1")
    metrics.append(Metric(
        "default cell, 300 free spheres + 80 wall spheres: one step [s]", t300, 0.5, 0.0,
        bound=True, unit="s", timing=True,
        reason="issue target on this 2-core machine, sd's default threading (an upper "
        f"bound; timings vary with the machine's load). With BLAS held to one thread: "
        f"{t300_1:.3f} s (the cell's 2280 rows are above sd.dynamics.linalg's 2000-row threshold)"))
    return CaseResult(metrics=metrics,
                      params={"phi": 0.3, "gap": 40.0, "sizes": list(sizes),
                              "repulsion": REPULSION,
                              "threads": "numba default; BLAS: sd's rule and one thread"},
                      data={"rows": rows, "t300": t300, "t300_1thread": t300_1,
                            "n300": s300.n_spheres})
