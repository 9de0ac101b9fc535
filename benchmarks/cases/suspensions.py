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
import os
from collections.abc import Callable
from dataclasses import replace

import numpy as np

import sd
from benchmarks.cases.suspension_common import (
    BODIES,
    CELLS,
    ETA_SIGMA_FLOOR,
    REPULSION,
    _common_params,
    _label,
    _rise_metric,
    build_system,
    fraction_claims,
    study,
    time_claims,
)
from benchmarks.registry import CaseResult, Metric, RunContext, best_time, info_metric, register
from benchmarks.stats import difference_check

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
        metrics.append(info_metric(
            f"{tag}: mean η_r", r["eta_mean"], 1.0,
            reason=f"± {r['eta_sem']:.2g} (block), variance {r['eta_var']:.3g}, "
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
        metrics.append(info_metric(
            f"{_label(p['a_r'])} φ={p['phi']:g}: η_r", p["eta"], 1.0,
            reason=f"± {p['eta_err']:.2g} ({len(p['seeds'])} seed(s)); "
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
            metrics.append(info_metric(
                f"{_label(a)}: fitted exponent of step time vs N{what}", p, 3.0,
                reason="dense factorisations are O(N³), the Ewald sums and "
                "pair terms O(N²); small N is overhead-dominated"))
    # the one-body correction's cost (issue: ≤ 10 % per step at 300 spheres of a_r = 4
    # fibers): the same system with and without it, timed alternately in this process
    s4 = _perf_system(300, 4)
    s4_none = replace(s4, body_correction="none")
    sd.solve(s4)
    sd.solve(s4_none)
    t_bc = min(best_time(lambda: sd.solve(s4), 1) for _ in range(3))
    t_no = min(best_time(lambda: sd.solve(s4_none), 1) for _ in range(3))
    metrics.append(Metric(
        "a_r=4, ~300 spheres: solve with / without the one-body correction", t_bc / t_no,
        1.10, 0.0, bound=True, timing=True,
        reason=f"issue target ≤ 1.10 (timing: checked in the perf suite only); {t_bc:.3f} s "
        f"vs {t_no:.3f} s, best of 3, alternated"))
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
