"""The paper's suspension study in the periodic no-slip plane cell (issue 19), beside the
paper's row cell and a Lees–Edwards bulk cell.

``periodic_plane_suspensions`` (standard): the runs of the suspension study
(:func:`benchmarks.cases.suspension_common.study`: spheres, a_r = 2, 4 at the study's areal
fractions, AB2, the paper's repulsion, MSER cut and block-averaged error bars) in the same
cell with smooth planes periodic in x and z, the paper's claims decided on them, and one
table of η_r(φ) in three cells: the paper's rows (wall force), the periodic planes (wall
force = particle stress there, exactly) and a sheared Lees–Edwards bulk cell of the same
L_x × H × L_z holding the same bodies (particle stress, Batchelor), integrated alike.
"""

from __future__ import annotations

from typing import Any

import numpy as np

import sd
from benchmarks.cases.suspension_common import (
    BODIES,
    CHUNK_GAMMA,
    DT,
    REPULSION,
    RETRY_WINDOW_GAMMA,
    STUDY,
    _label,
    build_system,
    fraction_claims,
    integrate,
    pool_map,
    size,
    study,
    study_jobs,
    time_claims,
)
from benchmarks.registry import CaseResult, Metric, RunContext, info_metric, register
from sd.runs.timeseries import block_average


def bulk_run(spec: dict[str, Any]) -> dict[str, Any]:
    """The bodies of one study run placed in a sheared Lees–Edwards cell of the same
    L_x × H × L_z (no walls), integrated as the study's runs (AB2, Δt = DT, the overlap
    fallback of :func:`benchmarks.cases.suspension_common.integrate`); η_r from the
    particle stress, block-averaged over the second half."""
    cell = spec["cell"]
    s0 = build_system(cell, spec["a_r"], spec["phi"], spec["seed"])
    H, Lx, Lz = cell["gap"], cell["length"], cell["depth"]
    g = 2.0 / H  # the walls' γ̇ = 2U/H with U = 1
    rep = sd.Repulsion(F0=REPULSION["F0"], tau=REPULSION["tau"])
    # L_z = 8 needs a pair cut-off below L_z/2; 3.95 keeps fibers' second neighbours (at 4)
    # out for every pair alike (as suspension_bulk_vs_walls)
    system = sd.System(fibers=s0.fibers, spheres=s0.spheres, box=sd.Box(Lx, H, Lz),
                       flow=sd.SimpleShear(g), repulsion=rep, lubrication_cutoff=3.95)
    pieces, retries, _ = integrate(system, spec["strain"] / g, DT, CHUNK_GAMMA / g,
                                   RETRY_WINDOW_GAMMA / g)
    t = np.concatenate([p.t for p in pieces])
    eta = np.concatenate([np.asarray(p.viscosity_stresslet) for p in pieces])
    t, idx = np.unique(t, return_index=True)
    eta = eta[idx]
    half = t >= 0.5 * t[-1]
    b = block_average(eta[half])
    return {"a_r": spec["a_r"], "phi": spec["phi"], "seed": spec["seed"],
            "eta_s_mean": float(b.mean), "eta_s_sem": float(b.sem), "retries": retries,
            "trace": {"strain": (t * g)[::4].tolist(), "eta_s": eta[::4].tolist()}}


def _cost(spec: dict[str, Any]) -> float:
    return spec["phi"] * spec["a_r"] ** 0.5


@register(
    "periodic_plane_suspensions",
    suite="standard",
    solver="sd between smooth no-slip planes periodic in x and z (the study's cell: "
    "sd.Walls(model='plane', length, depth)), random monolayers, AB2, paper eq 7 repulsion; "
    "the same bodies in a Lees-Edwards cell",
    reference="exact: wall-force η_r = particle-stress η_r between smooth planes (reciprocal "
    "theorem); the paper's claims (Figs 9-10) decided on the runs; otherwise the three "
    "cells side by side (information)",
    description="Figs 9-10 in the periodic no-slip cell: η_r(t), η_r(φ) with error bars, "
    "the claims, and η_r(φ) in the rows / periodic planes / Lees-Edwards cells.",
)
def periodic_plane_suspensions(ctx: RunContext) -> CaseResult:
    """The study's fractions (the "mid" grid in the standard suite: the quick cell H = 20,
    L_x = 40, L_z = 8, φ = 0.05, 0.1, 0.2, 0.3, 20 strain units) in the periodic plane cell,
    the row cell and the bulk."""
    grid = "mid" if size(ctx.suite) == "quick" else "full"
    st = study(ctx.suite, ctx, "periodic planes", grid)
    rows_st = study(ctx.suite, ctx, "rows", grid)  # runs shared with suspension_viscosity_*
    jobs = study_jobs(ctx.suite, "periodic planes", grid)
    ctx.progress(f"Lees-Edwards: {len(jobs)} runs")
    bulk = pool_map(bulk_run, jobs, min(2, len(jobs)), _cost)
    metrics: list[Metric] = []
    for r in st["runs"]:
        tag = f"{_label(r['a_r'])} φ={r['phi']:g} seed {r['seed']}"
        metrics.append(Metric(
            f"{tag}: wall-force η_r − stresslet η_r (run mean)",
            r["eta_mean"] - r["eta_s_mean"], 0.0, 1e-9, absolute=True, kind="consistency",
            reason="between smooth planes the wall shear force of force- and torque-free "
            "bodies is their stresslet sum (reciprocal theorem, exact; the repulsion's "
            "virial is in the particle stress): round-off, accumulated over the run"))
    pts = {(p["a_r"], p["phi"]): p for p in st["points"]}
    rpts = {(p["a_r"], p["phi"]): p for p in rows_st["points"]}
    bpts = {(b["a_r"], b["phi"]): b for b in bulk}
    table = []
    for a in BODIES:
        for phi in STUDY[grid]["phis"]:
            p, q, b = pts[(a, phi)], rpts[(a, phi)], bpts[(a, phi)]
            table.append({"bodies": _label(a), "phi": phi, "phi_actual": p["phi_actual"],
                          "eta_rows": q["eta"], "eta_rows_err": q["eta_err"],
                          "eta_rows_stresslet": q["eta_s"],
                          "eta_periodic": p["eta"], "eta_periodic_err": p["eta_err"],
                          "eta_bulk": b["eta_s_mean"], "eta_bulk_err": b["eta_s_sem"],
                          "near_wall_fraction": p["near_wall_fraction"]})
            metrics.append(info_metric(
                f"{_label(a)} φ={phi:g}: η_r periodic planes", p["eta"], 1.0,
                reason=f"± {p['eta_err']:.2g}; rows cell {q['eta']:.4f} ± {q['eta_err']:.2g} "
                f"(wall force), Lees-Edwards {b['eta_s_mean']:.4f} ± {b['eta_s_sem']:.2g}"))
    metrics += fraction_claims(st) + time_claims(st)
    return CaseResult(
        metrics=metrics,
        params={"cell": st["cell"], "areal fractions": list(st["phis"]),
                "strain": st["strain"], "study wall time [s]": round(st["wall_s"], 1)},
        data={"runs": st["runs"], "points": st["points"], "three_cell": table,
              "bulk": bulk, "suite": ctx.suite},
    )


# ------------------------------------------------------------------ the wall study (Figs 3–8a)
#: aspect ratios of the wall study in the periodic cell (the issue's a_r = 2 … 8)
WALL_ARS = (2, 4, 8)


@register(
    "periodic_wall_study",
    suite="standard",
    solver="sd, one lubricated fiber between smooth no-slip planes periodic in x and z "
    "(H = 40, L_x = 80, L_z = 8: the paper's cell with correct walls) and, beside it, "
    "between the paper's row walls (H = 40, default L_z and fluid layer), RK4, one period",
    reference="unbounded SD period far from the walls (consistency); Jeffery + "
    "Harris-Pitman (paper eq 11) and the paper's claims (information)",
    description="Figs 3-8a analogues in the periodic no-slip cell beside the paper's row "
    "cell: period against L/2l for a_r = 2, 4, 8, pole vaulting, η_r; the paper's claims "
    "decided on them.",
)
def periodic_wall_study(ctx: RunContext) -> CaseResult:
    """a_r = 2, 4, 8 at the paper's seven centroid positions, one period after the first
    half turn (``benchmarks.cases.wall_study.run_fiber`` with ``model="periodic"``), and the
    same runs in the row cell (``model="spheres"``)."""
    import os

    from benchmarks.cases.wall_claims import evaluate
    from benchmarks.cases.wall_study import POSITIONS, centroid_height, period_metric, run_many

    # both cells, each distinct run once: positions capped at mid-gap coincide for long
    # fibers (a_r = 4: L/2l = 2.5, 5; a_r = 8: 1.667, 2.5, 5)
    wanted = [(m, a, p) for m in ("periodic", "spheres") for a in WALL_ARS for p in POSITIONS]
    jobs, job_of = [], {}
    for m, a, p in wanted:
        key = (m, a, centroid_height(a, p))
        if key not in job_of:
            job_of[key] = len(jobs)
            jobs.append((a, p, 0.1, 2.0, 1.0, m))
    workers = min(2, os.cpu_count() or 1)
    ctx.progress(f"{len(jobs)} runs ({len(wanted)} positions, two cells) on {workers} "
                 "worker(s)")
    done = run_many(jobs, workers)

    def run_at(m: str, a: int, p: float) -> dict[str, Any]:
        r = dict(done[job_of[(m, a, centroid_height(a, p))]])
        r["L2l"] = p
        r["trace"] = dict(r["trace"])  # a coinciding position's run is shared
        return r

    rows = [run_at("periodic", a, p) for a in WALL_ARS for p in POSITIONS]
    rows_cell = [run_at("spheres", a, p) for a in WALL_ARS for p in POSITIONS]
    metrics: list[Metric] = []
    for r in rows:
        tr = r["trace"]  # kept for the centroid figure, every second sample
        tr.pop("eta_s")
        for k in ("t", "theta", "x", "y", "eta"):
            tr[k] = tr[k][::2]
        tag = f"a_r={r['a_r']} L/2l={r['L2l']:g}"
        metrics.append(period_metric(
            f"{tag}: T·γ̇/T_unbounded", r,
            "consistency check (sd against sd): ≥ 2.5 fiber lengths from both planes the "
            "fiber turns as in unbounded shear (2 %, as in wall_study; the cell's z-images "
            "of an 8-long fiber at L_z = 8 act at ~1-2 %)",
            "information: the wall effect on the period (paper Fig 4)"))
        metrics.append(info_metric(f"{tag}: T/T_JHP", r["T_over_jhp"], 1.0,
                                   reason="against Jeffery + Harris-Pitman (paper eq 11)"))
        metrics.append(Metric(f"{tag}: pole-vault amplitude [a]", r["amplitude"], 0.0, None,
                              absolute=True, reason="information (paper Fig 5)"))
        metrics.append(info_metric(f"{tag}: period-mean η_r", r["eta_mean"], 1.0,
                                   reason="information (paper Fig 8a), one fiber per "
                                   "L_x L_z = 80 × 8"))
    # the paper's row cell beside it: the same fibers, positions and period window
    for r, q in zip(rows, rows_cell, strict=True):
        tag = f"a_r={r['a_r']} L/2l={r['L2l']:g}"
        metrics.append(period_metric(
            f"{tag}: row cell T·γ̇_cell/T_unbounded", q,
            "consistency check (sd against sd), as in wall_study: far from the row walls "
            "the fiber turns as in unbounded shear at the cell's measured shear rate (2 %)",
            "information: the row walls' effect on the period"))
        metrics.append(info_metric(f"{tag}: rows/periodic period",
                                   q["T_over_unbounded"] / r["T_over_unbounded"], 1.0,
                                   reason="the paper's row walls against the periodic no-slip "
                                   "planes, each at its own cell shear rate"))
    claims = [{"claim_id": cid, "cell": "periodic planes", "a_r": a, "found": found,
               "detail": detail} for cid, a, found, detail in evaluate(rows, "periodic planes")]
    for c in claims:
        metrics.append(Metric(
            f"claim {c['claim_id']} ({'a_r=' + str(c['a_r']) if c['a_r'] else 'all a_r'}, "
            "7 positions): " + c["found"], 1.0, 1.0, None,
            reason="information: the claim decided on this case's runs (the checked, "
            f"recorded outcomes are wall_models'); {c['detail']}"))
    table = [{"a_r": r["a_r"], "L2l": r["L2l"], "L2l_actual": r["L2l_actual"],
              "T_over_unbounded": r["T_over_unbounded"], "T_over_jhp": r["T_over_jhp"],
              "amplitude": r["amplitude"], "eta_mean": r["eta_mean"],
              "eta_angle": r["eta_angle"],
              "T_rows_over_unbounded": q["T_over_unbounded"], "T_rows_over_jhp": q["T_over_jhp"],
              "amplitude_rows": q["amplitude"], "eta_mean_rows": q["eta_mean"],
              "gamma_cell_ratio_rows": q["gamma_cell_ratio"]}
             for r, q in zip(rows, rows_cell, strict=True)]
    for q in rows_cell:  # the row cell's traces are not plotted: keep the reductions only
        q.pop("trace", None)
    return CaseResult(
        metrics=metrics,
        params={"gap": 40.0, "Lx": 80.0, "Lz": 8.0, "a_r": list(WALL_ARS),
                "positions": list(POSITIONS), "dt_gamma": 0.1, "periods": 1.0},
        data={"runs": rows, "rows_cell_runs": rows_cell, "table": table, "claims": claims},
    )
