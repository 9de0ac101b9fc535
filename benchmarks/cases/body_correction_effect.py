r"""What the one-body correction changes in the paper's fiber results: "SD pairwise"
(``body_correction="none"``, the model before) beside "SD + exact body" (``"exact"``, the
default) — a study (tables and figures; the correction itself is checked against the BEM in
``body_correction_bem``).

* The Jeffery table: the period of free touching chains a_r = 2 … 8 in unbounded shear
  (paper Fig 3's far-field limit) and the equivalent aspect ratio r_e = period-inverted
  Jeffery, beside Harris–Pitman's r_e = 1.14 a_r^0.844 (the paper's reference).
* Near a wall: the period of a chain held at centroid height y_c = (L/2l)·2l, ∫dθ/|Ω(θ)|
  over θ ∈ [0, π] (paper Fig 4's quantity at fixed height), next to one smooth plane
  (``sd.PlaneWall``) and in the paper's row cell (``sd.Walls``, H = 40), a_r = 2, 4, 8.
* The intrinsic viscosity of a dilute monolayer of free chains in unbounded shear: the
  orbit average of the body stresslet S_xy over one Jeffery period, in units of 1 (so the
  sphere's value is 20π/3 ≈ 20.94).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.integrate import trapezoid

from benchmarks.cases.plane import fixed_height_period
from benchmarks.registry import CaseResult, Metric, RunContext, info_metric, register
from reference import jeffery

MODES = ("none", "exact")
LABEL = {"none": "SD pairwise", "exact": "SD + exact body"}
L2L = (0.75, 1.0, 2.5)


def _free(n: int, mode: str, n_theta: int = 33) -> dict[str, float]:
    """Period and orbit-averaged S_xy of the free touching chain in unbounded shear."""
    import sd

    th = np.linspace(0.0, math.pi, n_theta)
    om, sxy = [], []
    for t in th:
        st = sd.solve(sd.System(fibers=[sd.Fiber(n, angle=float(t))],
                                flow=sd.SimpleShear(1.0), body_correction=mode))
        om.append(float(st.fiber_omega[0]))
        sxy.append(float(st.body_stresslet[0][0, 1]))
    om, sxy = np.array(om), np.array(sxy)
    T = 2.0 * trapezoid(1.0 / np.abs(om), th)
    # time average over the orbit: dt = dθ/|Ω|
    s_mean = float(trapezoid(sxy / np.abs(om), th) / trapezoid(1.0 / np.abs(om), th))
    return {"T": float(T), "S_xy": s_mean}


def _r_e(T: float) -> float:
    """Jeffery's r_e from the period γ̇T = 2π (r_e + 1/r_e) (r_e ≥ 1)."""
    q = T / (2.0 * math.pi)
    return 0.5 * (q + math.sqrt(q * q - 4.0))


@register(
    "body_correction_effect",
    suite="standard",
    study=True,
    solver="sd.solve, body_correction = none (SD pairwise) and exact (SD + exact body)",
    reference="none (a study: the correction is checked in body_correction_bem); "
    "Harris–Pitman r_e = 1.14 a_r^0.844 shown beside",
    description="Before/after tables of the paper's fiber results: the Jeffery table, "
    "the near-wall period at fixed height (plane and rows), the dilute intrinsic viscosity.",
)
def body_correction_effect(ctx: RunContext) -> CaseResult:
    """The three before/after tables (module docstring)."""
    import sd

    metrics: list[Metric] = []
    jeff = []
    ars = (2, 3, 4, 6, 8)
    for n in ars:
        rec: dict[str, Any] = {"a_r": n, "T_harris_pitman": jeffery.period(
            jeffery.harris_pitman(n))}
        for mode in MODES:
            rec[mode] = _free(n, mode)
            rec[mode]["r_e"] = _r_e(rec[mode]["T"])
        jeff.append(rec)
        metrics.append(info_metric(f"a_r={n}: T exact body / T pairwise", rec["exact"]["T"],
                                   rec["none"]["T"],
                                   reason="the correction's effect on the period"))
        ctx.progress(f"a_r={n}: T pairwise {rec['none']['T']:.3f}, exact body "
                     f"{rec['exact']['T']:.3f}, Harris–Pitman {rec['T_harris_pitman']:.3f}")
    near = []
    cells = {"plane": sd.PlaneWall(1.0), "rows": sd.Walls(gap=40.0, speed=1.0)}
    nth = 13 if ctx.suite != "full" else 25
    for cell, walls in cells.items():
        for n in (2, 4, 8):
            for l2l in L2L:
                yc = l2l * 2.0 * n
                if cell == "rows" and yc > 0.5 * walls.gap:
                    continue  # the lower half of the cell: one wall's effect
                rec = {"cell": cell, "a_r": n, "L2l": l2l}
                for mode in MODES:
                    x0 = 0.0 if cell == "plane" else 0.5 * walls.length  # inside the cell
                    # γ̇T: the row cell's time unit is a/U (γ̇ = 2U/H), the plane's 1/γ̇
                    rec[mode] = walls.shear_rate * fixed_height_period(
                        walls, n, yc, nth, mode, x0)["T"]
                near.append(rec)
                metrics.append(info_metric(
                    f"{cell} a_r={n} L/2l={l2l:g}: T exact body / T pairwise", rec["exact"],
                    rec["none"], reason="the correction near a wall"))
    # the suspensions of the paper's Figs 9–10 (the study's grid, fibers a_r = 2, 4): the
    # study itself runs with the default ("exact"); the same runs again pairwise
    from benchmarks.cases.suspension_common import (
        _cost,
        _workers,
        pool_map,
        run_suspension,
        study,
        study_jobs,
    )

    st = study(ctx.suite, ctx)
    jobs = [dict(j, body_correction="none") for j in study_jobs(ctx.suite) if j["a_r"] != 1]
    ctx.progress(f"suspensions pairwise: {len(jobs)} runs")
    pair = pool_map(run_suspension, jobs, _workers(), _cost)
    susp = []
    for r in pair:
        ex = [p for p in st["runs"] if (p["a_r"], p["phi"], p["seed"]) ==
              (r["a_r"], r["phi"], r["seed"])][0]
        rec = {"a_r": r["a_r"], "phi": r["phi"], "seed": r["seed"],
               "none": {"eta": r["eta_mean"], "eta_err": r["eta_sem"],
                        "eta_s": r["eta_s_mean"], "eta_s_err": r["eta_s_sem"]},
               "exact": {"eta": ex["eta_mean"], "eta_err": ex["eta_sem"],
                         "eta_s": ex["eta_s_mean"], "eta_s_err": ex["eta_s_sem"]}}
        susp.append(rec)
        metrics.append(info_metric(
            f"suspension a_r={r['a_r']} φ={r['phi']:g}: η_r exact body vs pairwise",
            ex["eta_mean"], r["eta_mean"], absolute=True,
            reason=f"the correction's effect on the wall-force η_r (error bars "
            f"{ex['eta_sem']:.2g}, {r['eta_sem']:.2g})"))
    return CaseResult(metrics=metrics, params={"modes": list(MODES), "n_theta_wall": nth},
                      data={"jeffery": jeff, "near_wall": near, "suspensions": susp,
                            "suspension_size": st["size"]})
