"""The single-fiber wall study (issue 9): the paper's Figs 3–8a in the SD wall cell.

One rigid fiber of a_r touching spheres between the walls (H = 40, the default cell of
``wall_cell_z``), started upright (θ = π/2) with its centroid at L/2l (L the centroid's
distance from the lower plane, 2l = 2 a_r the fiber length), run for two full periods
after the first half turn.  From each run:

* the period T (from the upright crossings after the first half turn) against Jeffery's
  with the Harris–Pitman r_e (paper eq 11) and against the unbounded SD period at the
  cell's measured shear rate (probe fit of the empty cell, ``wall_cell_z``);
* the centroid trace: the pole-vault amplitude of y_c and the drift per period;
* the lift F_y and torque T_z on the lower wall against θ (torque minus the particle-free
  background) and the angles of their extrema;
* η_r(θ) from the wall shear force and its period average, beside the stresslet estimate.

Time is in units of the nominal 1/γ̇ = H/(2U) unless a ratio says otherwise.
"""

from __future__ import annotations

import math
import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor
from typing import Any

import numpy as np
from scipy.integrate import trapezoid

import sd
from benchmarks.cases.wall_claims import claim_metrics, evaluate
from benchmarks.cases.walls import dt_convergence_checks
from benchmarks.registry import CaseResult, Metric, RunContext, info_metric, register
from reference import jeffery

GAP = 40.0
#: the paper's centroid positions L/2l, and a far one
POSITIONS = (0.625, 0.667, 0.75, 1.0, 1.667, 2.5, 5.0)


#: Far from both walls (centroid ≥ 2.5 fiber lengths away) a fiber must turn as in
#: unbounded shear at its cell's shear rate to 2 %: the consistency check of the wall cases
FAR_L2L, FAR_TOL = 2.5, 0.02


def period_metric(name: str, run: dict[str, Any], far_reason: str, near_reason: str
                  ) -> Metric:
    """T·γ̇_cell/T_unbounded of a run: a consistency check (FAR_TOL) when it is far from
    both walls (``L2l_actual`` ≥ FAR_L2L), information otherwise."""
    far = run["L2l_actual"] >= FAR_L2L
    return Metric(name, run["T_over_unbounded"], 1.0, FAR_TOL if far else None,
                  kind="consistency" if far else "value",
                  reason=far_reason if far else near_reason)


def centroid_height(a_r: int, L2l: float) -> float:
    """The starting centroid height L of a fiber of a_r spheres at L/2l: at most mid-gap
    (long fibers: several L/2l coincide there)."""
    return min(L2l * 2.0 * a_r, 0.5 * GAP)


def run_fiber(a_r: int, L2l: float, dt_gamma: float = 0.1, spacing: float = 2.0,
              periods: float = 2.0, model: str = "spheres") -> dict[str, Any]:
    """Simulate one fiber and reduce its trajectory (see the module docstring).

    ``model="plane"``: the same run between smooth no-slip planes (sd.Walls(model=
    "plane")): no slip, so the cell's shear rate is the nominal 2U/H; the wall lift and
    torque are not defined for infinite planes (NaN, see sd.boundaries.planes) and left out.
    ``model="periodic"``: between smooth planes periodic in x and z (L_x = 80, L_z = 8,
    sd.boundaries.periodic_planes); lift and torque per wall are not defined there either.
    """
    from benchmarks.cases.walls import profile_fit, unbounded_period
    from sd.boundaries.rows import empty_cell_torque

    if model == "periodic":  # smooth planes periodic in x and z (the default 80 × 8 cell)
        walls = sd.Walls(gap=GAP, model="plane", length=80.0, depth=8.0)
    else:
        walls = sd.Walls(gap=GAP, spacing=spacing, model=model)
    plane = model in ("plane", "periodic")
    g = walls.shear_rate
    fit = {"gamma_ratio": 1.0} if plane else profile_fit(walls, np.linspace(8.0, GAP - 8.0, 7))
    g_cell = fit["gamma_ratio"] * g
    Tu = unbounded_period(a_r)  # γ̇T in unbounded shear
    yc = centroid_height(a_r, L2l)
    system = sd.System(fibers=[sd.Fiber(a_r, (0.5 * walls.length, yc), math.pi / 2)],
                       walls=walls)
    # long enough for the first half turn and `periods` periods even if 1.5 times slower
    t_end = (0.5 + periods) * 1.5 * Tu / g_cell
    traj = sd.simulate(system, t_end=t_end, dt=dt_gamma / g, save_every=1)
    tc = sd.half_turn_times(traj)
    after = tc[1:]
    if after.size < 3:
        raise RuntimeError(f"a_r={a_r} L/2l={L2l}: only {tc.size} upright crossings")
    n_half = min(after.size - 1, int(round(2 * periods)))
    T = 2.0 * (after[n_half] - after[0]) / n_half
    t = traj.t
    sel = (t >= after[0]) & (t <= after[0] + T)  # one period after the first half turn
    y = traj.fiber_center[:, 0, 1]
    x = traj.fiber_center[:, 0, 0]
    th = np.mod(traj.fiber_angle[:, 0], math.pi)  # θ in [0, π)
    bg = np.zeros(t.size) if plane else np.array([empty_cell_torque(walls, tt)[0] for tt in t])
    fy = np.zeros(t.size) if plane else traj.wall_force[:, 0, 1]
    tz = np.zeros(t.size) if plane else traj.wall_torque[:, 0] - bg
    eta = traj.viscosity
    jhp = jeffery.period(jeffery.harris_pitman(a_r))

    def angle_of(i: int) -> float:
        return float(np.degrees(th[sel][i]))

    def extremum_angle(q: np.ndarray) -> float:
        return angle_of(int(np.argmax(np.abs(q[sel]))))

    out = {
        "a_r": a_r, "L2l": L2l, "L2l_actual": yc / (2.0 * a_r), "yc0": yc,
        "dt_gamma": dt_gamma, "spacing": spacing, "model": model,
        "T": T * g, "T_cell": T * g_cell, "T_over_jhp": T * g / jhp,
        "T_over_unbounded": T * g_cell / Tu, "gamma_cell_ratio": fit["gamma_ratio"],
        "amplitude": float(y[sel].max() - y[sel].min()),
        "y_drift_per_period": float(y[sel][-1] - y[sel][0]),
        "x_advance_per_period": float(x[sel][-1] - x[sel][0]),
        "fy_max": float(fy[sel].max()), "fy_angle": angle_of(int(np.argmax(fy[sel]))),
        "fy_min": float(fy[sel].min()), "fy_min_angle": angle_of(int(np.argmin(fy[sel]))),
        "fy_at_0_90": [float(np.interp(a, np.degrees(th[sel])[np.argsort(th[sel])],
                                       fy[sel][np.argsort(th[sel])])) for a in (0.0, 90.0)],
        "tz_max": float(tz[sel][np.argmax(np.abs(tz[sel]))]), "tz_angle": extremum_angle(tz),
        "eta_mean": float(trapezoid(eta[sel], t[sel]) / (t[sel][-1] - t[sel][0])),
        "eta_angle": angle_of(int(np.argmax(eta[sel]))),
        "eta_min_angle": angle_of(int(np.argmin(eta[sel]))),
        "eta_stresslet_mean": float(trapezoid(traj.viscosity_stresslet[sel], t[sel])
                                    / (t[sel][-1] - t[sel][0])),
        "trace": {"t": (t * g).tolist(), "theta": traj.fiber_angle[:, 0].tolist(),
                  "x": x.tolist(), "y": y.tolist(), "fy": fy.tolist(), "tz": tz.tolist(),
                  "eta": eta.tolist(), "eta_s": traj.viscosity_stresslet.tolist(),
                  "period_window": [float(after[0] * g), float((after[0] + T) * g)]},
    }
    if plane:  # lift and torque per wall are not defined on infinite planes (NaN in State)
        for k in ("fy_max", "fy_angle", "fy_min", "fy_min_angle", "fy_at_0_90", "tz_max",
                  "tz_angle"):
            out[k] = None
        out["trace"].pop("fy")
        out["trace"].pop("tz")
    return out


def _claims_table(rows: list[dict[str, Any]], cell: str) -> list[dict[str, Any]]:
    """The decided claims as rows for the report (the checks are the claim metrics)."""
    return [{"claim_id": cid, "cell": cell, "a_r": a, "found": found, "detail": detail}
            for cid, a, found, detail in evaluate(rows, cell)]


def _run_one(args: tuple) -> dict[str, Any]:
    return run_fiber(*args)


def run_many(jobs: list[tuple], workers: int) -> list[dict[str, Any]]:
    """Independent runs on ``workers`` processes (both cores), in the order of ``jobs``.

    Workers are spawned (not forked: numba's and BLAS's thread pools are not fork-safe)
    with one numba/BLAS thread each, so two runs share the two cores without contention.
    """
    if workers <= 1 or len(jobs) == 1:
        return [run_fiber(*j) for j in jobs]
    keys = ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS")
    saved = {k: os.environ.get(k) for k in keys}
    os.environ.update({k: "1" for k in keys})
    try:
        ctx = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as ex:
            return list(ex.map(_run_one, jobs))
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


@register(
    "wall_study",
    suite="standard",
    solver="sd wall cell (H = 40, default Lz and fluid layer), one lubricated fiber, RK4",
    reference="Jeffery + Harris-Pitman (paper eq 11); unbounded SD at the cell's measured "
    "shear rate; the paper's claims (Figs 3-8a)",
    description="Single fiber near the wall: period, pole vaulting, wall lift and torque, "
    "viscosity against θ.",
)
def wall_study(ctx: RunContext) -> CaseResult:
    """Quick: a_r = 4 at L/2l = 0.75 and far (mid-gap), one period after the first half
    turn; full: a_r = 2, 4, 6, 8 at all positions, two periods (the issue's)."""
    full = ctx.suite == "full"
    ars = (2, 4, 6, 8) if full else (4,)
    pos = POSITIONS if full else (0.75, 5.0)
    periods = 2.0 if full else 1.0
    jobs = [(a, p, 0.1, 2.0, periods) for a in ars for p in pos]
    workers = min(2, os.cpu_count() or 1)
    ctx.progress(f"{len(jobs)} runs on {workers} worker(s)")
    rows = run_many(jobs, workers)
    metrics = []
    for r in rows:
        tag = f"a_r={r['a_r']} L/2l={r['L2l']:g}"
        metrics += [
            info_metric(f"{tag}: T/T_JHP", r["T_over_jhp"], 1.0,
                   reason="against Jeffery + Harris-Pitman at the nominal 2U/H "
                   "(the bumpy wall slips; see T·γ̇_cell)"),
            period_metric(f"{tag}: T·γ̇_cell/T_unbounded", r,
                          "consistency check (sd against sd's unbounded period): far from "
                          "the walls (≥ 2.5 fiber lengths) the fiber turns as in unbounded "
                          "shear at the cell's shear rate; 2 % = the wall effect allowed at "
                          "H = 40 (wall_fiber_far: ≤ 1 %) plus the shear rate's variation "
                          "across the fiber", "information: the wall effect (paper Fig 4)"),
            Metric(f"{tag}: pole-vault amplitude [a]", r["amplitude"], 0.0, None,
                   absolute=True, reason="information (paper Fig 5)"),
            Metric(f"{tag}: θ of max F_y [deg]", r["fy_angle"], 60.0, None, absolute=True,
                   reason="information: the paper reports ≈ 60° (Fig 6); the minimum "
                   f"{r['fy_min']:.3g} sits at {r['fy_min_angle']:.0f}°"),
            Metric(f"{tag}: θ of max |T_z| [deg]", r["tz_angle"], 45.0, None, absolute=True,
                   reason="information: the paper reports 45° (Fig 7)"),
            Metric(f"{tag}: period-mean η_r", r["eta_mean"], 1.0, None,
                   reason="information (paper Fig 8a); stresslet estimate "
                   f"{r['eta_stresslet_mean']:.5f}"),
        ]
    metrics += claim_metrics(rows, "rows")
    return CaseResult(
        metrics=metrics,
        params={"gap": GAP, "a_r": list(ars), "positions": list(pos), "dt_gamma": 0.1,
                "periods": periods, "far": "L/2l = 5 is capped at mid-gap (L = H/2)"},
        data={"runs": rows, "claims": _claims_table(rows, "rows")},
    )


@register(
    "wall_study_convergence",
    suite="full",
    solver="sd wall cell, a_r = 4 at L/2l = 0.75 (as wall_study)",
    reference="the same run at the finest Δt / the paper's touching wall spheres",
    description="Period, pole-vault amplitude and F_y extremum against Δt and the "
    "wall-sphere spacing.",
)
def wall_study_convergence(ctx: RunContext) -> CaseResult:
    """Δt γ̇ = 0.2, 0.1, 0.05 (spacing 2) and spacing 2, 2.5, 4 (Δt γ̇ = 0.1)."""
    dts = (0.2, 0.1, 0.05)
    spacings = (4.0, 2.5, 2.0)
    jobs = [(4, 0.75, dt, 2.0, 2.0) for dt in dts] + [(4, 0.75, 0.1, sp, 2.0)
                                                      for sp in spacings[:2]]
    rows = run_many(jobs, min(2, os.cpu_count() or 1))
    by_dt = rows[:3]
    by_sp = rows[3:] + [rows[1]]
    metrics = []
    for q in ("T", "amplitude", "fy_max"):
        v = [r[q] for r in by_dt]
        d1, d2 = abs(v[0] - v[1]), abs(v[1] - v[2])
        order = math.log(d1 / d2) / math.log(2.0) if d1 > 0 and d2 > 0 else float("nan")
        metrics.append(info_metric(f"Δt: {q} at Δtγ̇ = 0.1 vs 0.05", v[1], v[2],
                              reason=f"observed order {order:.2f}"))
        s = [r[q] for r in by_sp]
        metrics.append(info_metric(f"spacing: {q} at 2.5 vs 2", s[1], s[2],
                              reason=f"spacing 4: {s[0]:.5g}"))
    # the period's crossings come from the Hermite spline through (θ, Ω), O(Δt⁴), so the
    # RK4 rule applies to T (the amplitude and F_y extremum are sampled maxima, O(Δt²)
    # from the sampling alone: information above)
    metrics += dt_convergence_checks([r["T"] for r in by_dt], list(dts), "a_r=4, L/2l=0.75")
    return CaseResult(metrics=metrics, params={"dt_gamma": list(dts), "spacing": list(spacings)},
                      data={"by_dt": [{k: r[k] for k in ("T", "amplitude", "fy_max", "fy_angle")}
                                      for r in by_dt],
                            "by_spacing": [{k: r[k] for k in ("T", "amplitude", "fy_max",
                                                              "fy_angle")} for r in by_sp]})


@register(
    "wall_study_fem",
    suite="full",
    solver="sd wall cell, a_r = 4 chain held at its centroid height (Ω(θ) quadrature)",
    reference="reference.fem disc chain a_r = 4 in a 2D channel H = 40 disc radii (long "
    "channel), same L/2l: the features a 2D body should share with the 3D monolayer",
    description="Side by side with the 2D FEM: T(L/2l)/T(far) and the angle of the lift "
    "extremum.",
)
def wall_study_fem(ctx: RunContext) -> CaseResult:
    """Fixed-height comparison at L/2l = 0.75 against 2.5 (SD) and the FEM analogue.

    2D is not 3D: magnitudes (the 2D period, the lift) are not comparable; what should
    carry over is the direction of the wall effect on the period (longer near the wall for
    a plane wall) and the angle of the lift extremum (a property of the geometry of the
    near-wall gap), so those are checked; magnitudes are information.
    """
    from benchmarks.cases.walls import cell_period
    from reference.fem import make_body, rotation_period

    a_r, near, far = 4, 0.75, 2.5
    w = sd.Walls(gap=GAP)
    sd_T = {q: cell_period(w, a_r, q * 2.0 * a_r) for q in (near, far)}
    wp = sd.Walls(gap=GAP, model="plane")
    pl_T = {q: cell_period(wp, a_r, q * 2.0 * a_r) for q in (near, far)}
    th = np.linspace(0.0, math.pi, 37)[:-1]
    yc = near * 2.0 * a_r
    fy_sd = np.array([sd.solve(sd.System(fibers=[sd.Fiber(a_r, (0.5 * w.length, yc), t)],
                                         walls=w)).wall_force[0, 1] for t in th])
    body = make_body("disc_chain", a_r)
    two_l = 2.0 * body.half_length
    fem = {}
    for q in (near, far):
        T, tab = rotation_period("disc_chain", a_r, (0.0, q * two_l), GAP, n_angles=36,
                                 return_table=True)
        fem[q] = {"T": T, "theta": tab["theta"], "lift": [f[1] for f in tab["bottom_dist"]]}
        ctx.progress(f"FEM L/2l = {q}: T = {T:.4g}")
    ang_sd = float(np.degrees(th[int(np.argmax(fy_sd))]))
    lift = np.asarray(fem[near]["lift"])
    # the force ON the bottom wall: the FEM's bottom_dist is the load on the wall boundary
    ang_fem = float(np.degrees(np.asarray(fem[near]["theta"])[int(np.argmax(lift))]))
    r_sd = sd_T[near] / sd_T[far]
    r_pl = pl_T[near] / pl_T[far]
    r_fem = fem[near]["T"] / fem[far]["T"]
    metrics = [
        Metric("SD plane walls T(0.75)/T(2.5) > 1 (1 = yes)", float(r_pl > 1.0), 1.0, 0.0,
               reason="direction of the wall effect on the period: longer near a no-slip "
               f"wall in the 2D FEM ({r_fem:.3f}) and in the paper (Fig 4); SD between "
               f"smooth planes: {r_pl:.4f}"),
        info_metric("SD row walls T(0.75)/T(2.5) > 1 (1 = yes)", float(r_sd > 1.0), 1.0,
               reason=f"{r_sd:.4f} — the paper's bumpy, leaky rows with the exact "
               "plane correction tapered off at δ = 2–4 turn a near-wall fiber faster "
               "(wall_fiber_bem, wall_models): a property of that wall model, not a check"),
        info_metric("SD T(0.75)/T(2.5) rows, plane vs FEM", r_sd, r_fem,
               reason=f"2D and 3D magnitudes differ; plane walls {r_pl:.4f}"),
        Metric("θ of max lift [deg], SD vs FEM", ang_sd, ang_fem, 15.0, absolute=True,
               reason="the lift extremum is set by the near-wall gap geometry; 15° covers the "
               "36-angle resolution (5°) and the 2D/3D difference seen in fem_near_wall"),
    ]
    return CaseResult(metrics=metrics, params={"a_r": a_r, "near": near, "far": far},
                      data={"sd_T": {str(k): v for k, v in sd_T.items()},
                            "plane_T": {str(k): v for k, v in pl_T.items()},
                            "fem": {str(k): v for k, v in fem.items()},
                            "theta": th.tolist(), "fy_sd": fy_sd.tolist()})


@register(
    "wall_models",
    suite="standard",
    solver="sd, one lubricated fiber between the paper's row walls, between smooth planes "
    "(sd.Walls(model='plane'): RPB far field + exact sphere-plane near field) and between "
    "smooth planes periodic in x and z (length=80, depth=8)",
    reference="unbounded SD period at the cell's shear rate (far from the walls); otherwise "
    "the two wall models against each other",
    description="Row walls against plane walls: period against L/2l, pole vaulting, "
    "viscosity — which of the paper's findings survive a smooth wall.",
)
def wall_models(ctx: RunContext) -> CaseResult:
    """Quick: a_r = 4 at L/2l = 0.75 and far, one period; full: a_r = 2, 4, 8 at all
    positions, two periods, both models."""
    full = ctx.suite == "full"
    ars = (2, 4, 8) if full else (4,)
    pos = POSITIONS if full else (0.75, 5.0)
    periods = 2.0 if full else 1.0
    jobs = [(a, p, 0.1, 2.0, periods, m) for m in ("spheres", "plane", "periodic")
            for a in ars for p in pos]
    workers = min(2, os.cpu_count() or 1)
    ctx.progress(f"{len(jobs)} runs on {workers} worker(s)")
    rows = run_many(jobs, workers)
    by = {(r["model"], r["a_r"], r["L2l"]): r for r in rows}
    metrics, table = [], []
    for a in ars:
        for p in pos:
            rs, rp = by[("spheres", a, p)], by[("plane", a, p)]
            rq = by[("periodic", a, p)]
            tag = f"a_r={a} L/2l={p:g}"
            table.append({"a_r": a, "L2l": p,
                          "T_rows": rs["T_over_unbounded"], "T_plane": rp["T_over_unbounded"],
                          "T_periodic": rq["T_over_unbounded"],
                          "amp_periodic": rq["amplitude"], "eta_periodic": rq["eta_mean"],
                          "amp_rows": rs["amplitude"], "amp_plane": rp["amplitude"],
                          "drift_rows": rs["y_drift_per_period"],
                          "drift_plane": rp["y_drift_per_period"],
                          "eta_rows": rs["eta_mean"], "eta_plane": rp["eta_mean"],
                          "eta_angle_rows": rs["eta_angle"], "eta_angle_plane": rp["eta_angle"]})
            # far: the centroid ≥ 2.5 fiber lengths from both planes (L/2l = 5 is capped
            # at mid-gap, so a_r = 6, 8 there are not far: 1.67, 1.25)
            metrics.append(period_metric(
                f"{tag}: plane T·γ̇/T_unbounded", rp,
                "consistency check (sd against sd): far from the planes (≥ 2.5 fiber "
                "lengths from each) the fiber turns as in unbounded shear: 2 %, as for the "
                "row walls (wall_study)", "information: the smooth-wall effect on the period"))
            metrics.append(info_metric(
                f"{tag}: rows/plane period", rs["T_over_unbounded"] / rp["T_over_unbounded"],
                1.0, reason="the two wall models' periods (each at its "
                "own cell shear rate)"))
            metrics.append(Metric(
                f"{tag}: pole-vault amplitude rows − plane [a]", rs["amplitude"] - rp["amplitude"],
                0.0, None, absolute=True,
                reason=f"information: rows {rs['amplitude']:.3f}a, plane {rp['amplitude']:.3f}a"))
            metrics.append(Metric(
                f"{tag}: period-mean η_r rows − plane", rs["eta_mean"] - rp["eta_mean"], 0.0,
                None, absolute=True,
                reason=f"information: rows {rs['eta_mean']:.5f}, plane {rp['eta_mean']:.5f} "
                "(nominal area Lx·Lz = 80·8 per fiber in both)"))
    metrics += claim_metrics([r for r in rows if r["model"] == "plane"], "planes")
    metrics += claim_metrics([r for r in rows if r["model"] == "periodic"], "periodic planes")
    for a in ars:
        for p in pos:
            rp, rq = by[("plane", a, p)], by[("periodic", a, p)]
            metrics.append(info_metric(
                f"a_r={a} L/2l={p:g}: periodic/isolated planes period",
                rq["T_over_unbounded"] / rp["T_over_unbounded"], 1.0,
                reason="what the cell's periodic images (L_x = 80, L_z = 8) do to one fiber"))
    claims = {m: _claims_table([r for r in rows if r["model"] == m], c)
              for m, c in (("spheres", "rows"), ("plane", "planes"),
                           ("periodic", "periodic planes"))}
    return CaseResult(
        metrics=metrics,
        params={"gap": GAP, "a_r": list(ars), "positions": list(pos), "dt_gamma": 0.1,
                "periods": periods},
        data={"runs": rows, "table": table, "claims": claims},
    )
