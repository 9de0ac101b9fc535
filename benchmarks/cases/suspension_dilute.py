r"""The suspension studies' consistency case: the dilute limits (one sphere, one fiber,
dilute bands) against the measured suspension η_r, the two viscosity estimates against each
other, and the paper's findings as checks (:mod:`benchmarks.cases.suspensions` has the method).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.integrate import trapezoid

import sd
from benchmarks.cases.suspension_common import (
    BODIES,
    CELLS,
    ETA_SIGMA_FLOOR,
    STUDY,
    _common_params,
    _cost,
    _label,
    _workers,
    build_system,
    pool_map,
    run_suspension,
    size,
    study,
)
from benchmarks.registry import CaseResult, Metric, RunContext, info_metric, register
from benchmarks.stats import MIN_INDEPENDENT, difference_check, error_bar_problem
from sd.bodies.suspension import areal_fraction
from sd.runs.timeseries import combine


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
            metrics.append(info_metric(
                "spheres, sheared band: (η_r − 1)/φ at φ → 0", k0, ref,
                reason=f"{txt}; sheared spheres build up close pairs at a rate "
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
    metrics.append(info_metric(
        f"spheres over the whole gap, φ={phis[0]:g}: (η_r − 1)/φ",
        (sph_lo["eta"] - 1.0) / sph_lo["phi_actual"], k_avg_s,
        reason=f"against one sphere's coefficient averaged uniformly over the "
        f"study cell's gap ({k_avg_s:.3f}; {prof_s['k'][-1]:.3f} at mid-gap): a sphere "
        "within the exact sphere–plane correction (gap < 4a) adds 10–17× the mid-gap value "
        "to the wall force, so η_r − 1 of a whole-gap suspension is mostly theirs"))
    for d in dilution:
        metrics.append(info_metric(
            f"one sphere: stresslet/wall-force (η_r − 1), fluid layer {d['fluid_layer']:g}",
            d["ratio"], d["model"],
            reason="the wall force also carries the drag of the pure-fluid "
            "layer, which the particles do not change, so η_r − 1 from it is the particle "
            "stress's × layer/(H + layer) (that model is the reference)"))
    for a in (2, 4):
        metrics.append(info_metric(
            f"one a_r={a} fiber at mid-gap: k_fiber/k_sphere", coeffs[a]["k"] / k_mid, 1.0,
            reason=f"per sphere, the orbit-averaged fiber raises η_r more than "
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
        metrics.append(info_metric(
            f"{_label(a)}: variance of η_r(t), φ={phis[-1]:g} over φ={phis[0]:g}",
            var[(a, phis[-1])] / var[(a, phis[0])], 1.0,
            reason="the paper finds the variance rising with φ (> 1 agrees)"))
    metrics.append(info_metric(
        f"variance of η_r(t), a_r=4 over a_r=2, φ={phis[-1]:g}",
        var[(4, phis[-1])] / var[(2, phis[-1])], 1.0,
        reason="the paper finds a_r = 4 fluctuating more than a_r = 2 (> 1 agrees)"))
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
        metrics.append(info_metric(
            "spheres φ=0.1: (η_r − 1) at Lz = 16 over Lz = 8, wall force", rw, 0.5,
            reason=f"± {ew:.2g}; at the same areal fraction twice the depth is "
            f"half the volume fraction (reference 1/2, the 1/Lz scaling). One sphere: "
            f"{depth_out['single_mid']:.3f} at mid-gap but {depth_out['single_near']:.3f} at "
            "y = 3 (inside the exact sphere–plane correction, whose excess grows as the wall "
            "rows leak more), so the whole-gap suspension need not follow 1/Lz"))
        metrics.append(info_metric(
            "spheres φ=0.1: (η_r − 1) at Lz = 16 over Lz = 8, particle stress", rs, 0.5,
            reason=f"± {es:.2g}; one sphere at mid-gap "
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
