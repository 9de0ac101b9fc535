"""Benchmark cases of the independent 2D finite-element reference (``reference.fem``).

Validation against exact 2D results (Jeffery's ellipse, the free disc), convergence
(observed mesh order, confinement (b/H)²), symmetry and force-balance residuals, the
long-channel vs periodic far field, 36-angle period tables, the near-wall study (2D
analogues of paper Figs 3–7) and the side-by-side comparison with the SD chains.
Lengths in body units: half-length of ellipse/stadium, disc radius of the chain.
"""

from __future__ import annotations

import math
import time

import numpy as np

from benchmarks.registry import CaseResult, Metric, RunContext, register
from reference import jeffery
from reference.fem import make_body, rotation_period, solve_many, trig_interp


def _fit_confinement(H: np.ndarray, om: np.ndarray, b: float = 1.0) -> tuple[float, float, float]:
    """Least-squares Ω(H) = Ω∞ + c2 (b/H)² + c4 (b/H)⁴; returns (Ω∞, c2, c4)."""
    h = b / np.asarray(H, dtype=float)
    A = np.stack([np.ones_like(h), h**2, h**4], axis=1)
    coef, *_ = np.linalg.lstsq(A, np.asarray(om, dtype=float), rcond=None)
    return float(coef[0]), float(coef[1]), float(coef[2])


# ---------------------------------------------------------------------------------------
@register(
    "fem_jeffery_ellipse",
    suite="standard",
    solver="reference.fem (P2-P1 Taylor-Hood, long channel, ellipse at mid-channel)",
    reference="2D Jeffery (1922): dθ/dt = -γ̇(r² sin²θ + cos²θ)/(r²+1) for an ellipse",
    description="ellipse r = 2, 4 at the channel centre: Ω(θ=0, π/2) against H/b, "
    "extrapolated to H → ∞ with Ω = Ω∞ + c2 (b/H)² + c4 (b/H)⁴",
)
def fem_jeffery_ellipse(ctx: RunContext) -> CaseResult:
    full = ctx.suite == "full"
    Hs = [10.0, 20.0, 40.0, 80.0, 160.0] if full else [10.0, 20.0, 40.0]
    level = 5 if full else 4
    tasks, keys = [], []
    for r in (2.0, 4.0):
        for th in (0.0, 0.5 * math.pi):
            for H in Hs:
                tasks.append(dict(shape="ellipse", aspect_ratio=r, center=(0.0, H / 2),
                                  angle=th, gap=H, mesh_level=level))
                keys.append((r, th, H))
    ctx.progress(f"{len(tasks)} configurations at mesh level {level}")
    t0 = time.perf_counter()
    res = solve_many(tasks)
    wall = time.perf_counter() - t0
    metrics, table = [], []
    for r in (2.0, 4.0):
        for th in (0.0, 0.5 * math.pi):
            om = np.array([m["Omega"] for (rr, tt, _), m in zip(keys, res, strict=True)
                           if rr == r and tt == th])
            J = float(jeffery.angular_velocity(th, r))
            w_inf, c2, c4 = _fit_confinement(np.array(Hs), om)
            lab = f"r={r:g},θ={'0' if th == 0 else 'π/2'}"
            metrics.append(Metric(
                f"Omega_inf({lab})", w_inf, J, tolerance=1e-4,
                reason="issue 4 bound: extrapolated H→∞ error ≤ 1e-4 (mesh error at this "
                "level ≤ 5e-5 relative from fem_mesh_convergence; the (b/H)⁴ term of the "
                "fit absorbs the next confinement order)"))
            metrics.append(Metric(f"c2({lab}) [rel. confinement coeff]", c2 / J, 0.0,
                                  tolerance=None))
            for H, w in zip(Hs, om, strict=True):
                table.append({"r": r, "theta": th, "H_over_b": H, "Omega": float(w),
                              "Omega_jeffery": J, "rel_error": float(w / J - 1.0)})
    return CaseResult(
        metrics=metrics,
        params={"H_over_b": Hs, "mesh_level": level, "channel": "long",
                "length": "2(1 + 3H)", "wall_time_s": wall},
        data={"table": table},
    )


# ---------------------------------------------------------------------------------------
@register(
    "fem_mesh_convergence",
    suite="standard",
    solver="reference.fem (P2-P1, isoparametric quadratic gmsh meshes, reaction forces)",
    reference="observed order of Ω against mesh level; theory O(h⁴) (energy error squared)",
    description="Ω of the ellipse (r = 2; full: also r = 4) at θ = 0 and π/2, H = 20, "
    "mesh levels 0.. (h ∝ 2^(-level/2))",
)
def fem_mesh_convergence(ctx: RunContext) -> CaseResult:
    full = ctx.suite == "full"
    levels = list(range(0, 7 if full else 5))
    rs = (2.0, 4.0) if full else (2.0,)
    H = 20.0
    tasks, keys = [], []
    for r in rs:
        for th in (0.0, 0.5 * math.pi):
            for lv in levels:
                tasks.append(dict(shape="ellipse", aspect_ratio=r, center=(0.0, H / 2),
                                  angle=th, gap=H, mesh_level=lv))
                keys.append((r, th, lv))
    ctx.progress(f"{len(tasks)} solves, levels {levels}")
    res = solve_many(tasks)
    metrics, table = [], []
    for r in rs:
        for th in (0.0, 0.5 * math.pi):
            rows = [(lv, m) for (rr, tt, lv), m in zip(keys, res, strict=True)
                    if rr == r and tt == th]
            om = np.array([m["Omega"] for _, m in rows])
            d = np.abs(np.diff(om))
            p = 2.0 * np.log2(d[:-1] / d[1:])  # h halves every two levels
            # Richardson estimate of the limit with the observed last ratio
            q = d[-2] / d[-1]
            w_lim = om[-1] + (om[-1] - om[-2]) / (q - 1.0)
            lab = f"r={r:g},θ={'0' if th == 0 else 'π/2'}"
            p_obs = float(np.mean(p[-2:]))
            metrics.append(Metric(
                f"observed order({lab})", p_obs, 4.0, tolerance=0.25,
                reason="the reaction torque is a superconvergent functional, O(h^4) for "
                "P2-P1 with O(h^3) isoparametric boundaries; non-nested unstructured meshes "
                "scatter the per-level ratio by about ±20%"))
            for (lv, m), w in zip(rows, om, strict=True):
                table.append({"r": r, "theta": th, "level": lv, "Omega": float(w),
                              "n_dofs": m["n_dofs"], "time_s": m["timings"]["total"],
                              "err_vs_richardson": float(w - w_lim)})
            metrics.append(Metric(f"level-2 error({lab})",
                                  float(abs(om[2] - w_lim) / abs(w_lim)), 0.0,
                                  tolerance=None))
    return CaseResult(metrics=metrics, params={"H": H, "levels": levels},
                      data={"table": table})


# ---------------------------------------------------------------------------------------
@register(
    "fem_disc_confinement",
    suite="quick",
    solver="reference.fem (circular disc, long channel)",
    reference="a free circular cylinder in unbounded 2D shear spins at -γ̇/2",
    description="disc of radius 1 at mid-channel, H/a = 5..80: Ω/(-γ̇/2) - 1 against "
    "(a/H)², extrapolated to H → ∞",
)
def fem_disc_confinement(ctx: RunContext) -> CaseResult:
    Hs = [5.0, 10.0, 20.0, 40.0, 80.0]
    level = 4 if ctx.suite == "full" else 3
    tasks = [dict(shape="ellipse", aspect_ratio=1.0, center=(0.0, H / 2), angle=0.0, gap=H,
                  mesh_level=level) for H in Hs]
    res = solve_many(tasks)
    om = np.array([m["Omega"] for m in res])
    w_inf, c2, c4 = _fit_confinement(np.array(Hs[1:]), om[1:])
    metrics = [
        Metric("Omega_inf(disc)", w_inf, -0.5, tolerance=1e-4,
               reason="exact -γ̇/2 in unbounded 2D shear; mesh error at level 3 for the "
               "disc ≤ 2e-5 (smooth boundary, fem_mesh_convergence), fit error ≤ 1e-5"),
        Metric("c2(disc) [Ω = -γ̇/2 (1 + c (a/H)²)]", -2.0 * c2, 0.0, tolerance=None),
    ]
    table = [{"H_over_a": H, "Omega": float(w), "rel_correction": float(w / -0.5 - 1.0)}
             for H, w in zip(Hs, om, strict=True)]
    return CaseResult(metrics=metrics, params={"mesh_level": level},
                      data={"table": table})


# ---------------------------------------------------------------------------------------
@register(
    "fem_symmetry_balance",
    suite="quick",
    solver="reference.fem (ellipse r = 4 near the lower wall, y = 1.3, H = 10)",
    reference="mirror symmetry x → -x with flow reversal; point symmetry about the channel "
    "centre; momentum balance of the fluid",
    description="Ω(π-θ) = Ω(θ), V(π-θ) = -V(θ), U(π-θ) = U(θ); Ω(H-y) = Ω(y), "
    "V(H-y) = -V(y); wall + end + body forces",
)
def fem_symmetry_balance(ctx: RunContext) -> CaseResult:
    H, y, th = 10.0, 1.3, 0.3
    base = dict(shape="ellipse", aspect_ratio=4.0, gap=H, mesh_level=2)
    tasks = [
        dict(base, center=(0.0, y), angle=th),
        dict(base, center=(0.0, y), angle=math.pi - th),
        dict(base, center=(0.0, H - y), angle=th),
        dict(base, center=(0.0, y), angle=0.5 * math.pi),
        dict(base, center=(0.0, y), angle=th, channel="periodic"),
    ]
    a, b, c, d, e = solve_many(tasks)
    M = []
    why_m = ("mirror-image configurations get mirror-image meshes (build_mesh symmetric=True),"
             " so the discrete problems are exact mirrors: residual = round-off; 1e-6 is "
             "the issue's bound (a boundary condition that breaks the mirror, e.g. a wrong "
             "sign in the rotation or Couette column, fails it)")
    M.append(Metric("|Ω(π-θ) - Ω(θ)|", abs(b["Omega"] - a["Omega"]), 0.0, 1e-6, why_m,
                    absolute=True))
    M.append(Metric("|V(π-θ) + V(θ)|", abs(b["V"] + a["V"]), 0.0, 1e-6, why_m, absolute=True))
    M.append(Metric("|U(π-θ) - U(θ)|", abs(b["U"] - a["U"]), 0.0, 1e-6, why_m, absolute=True))
    why_p = ("independent (non-symmetric) meshes: the residual is the level-2 discretisation "
             "error, ≤ 5e-5 for Ω and V (fem_mesh_convergence)")
    M.append(Metric("|Ω(H-y) - Ω(y)|", abs(c["Omega"] - a["Omega"]), 0.0, 5e-5, why_p,
                    absolute=True))
    M.append(Metric("|V(H-y) + V(y)|", abs(c["V"] + a["V"]), 0.0, 5e-5, why_p, absolute=True))
    M.append(Metric("|U(H-y) + U(y)|", abs(c["U"] + a["U"]), 0.0, 5e-5, why_p, absolute=True))
    M.append(Metric("|V(θ=π/2)| (self-mirror, unsymmetric mesh)", abs(d["V"]), 0.0, 5e-5,
                    why_p, absolute=True))
    # force balance.  Only the first line can fail: it sets the walls' reaction forces
    # against the pressure drop read off the end sections (facet means of P1 pressure), a
    # different quantity; a wrong move of the corner DOFs' end share, a sign or scale error
    # of Δp, or an end too close to the body fails it.  The others are identities of the
    # discrete weak form (Σ of all reactions = 0 for the constant test function once the
    # interior rows are solved; the free body's reaction is zeroed by the 3×3
    # superposition solve itself): information, not checks.
    bx = a["bottom_dist"][0] + a["top_dist"][0]
    dpH = a["pressure_drop"] * H
    M.append(Metric("long: walls' Fx_dist vs Δp·H", bx, dpH, 1e-6,
                    "fluid momentum balance: body force-free, end sections carry -Δp·H "
                    "(their viscous normal stress decays as exp(-4.2·3)); measured 3e-9. "
                    "Reactions (walls) against facet-mean pressure (ends): not an identity"))
    ident = ("informational: an identity of the discrete weak form (Σ reactions over all "
             "boundaries = 0 for the constant test function), round-off by construction")
    M.append(Metric("long: Σ loads on all boundaries (rel.)", a["balance_residual"], 0.0,
                    None, ident, absolute=True))
    M.append(Metric("periodic: |Fx_bottom + Fx_top| (rel.)",
                    abs(e["bottom"][0] + e["top"][0]) / (H * abs(e["bottom"][0])), 0.0, None,
                    ident + "; the tied end faces cancel and the body's reaction is zero",
                    absolute=True))
    M.append(Metric("periodic: |Fy_bottom + Fy_top|", abs(e["bottom"][1] + e["top"][1]), 0.0,
                    None, ident + " (lift)", absolute=True))
    M.append(Metric("free body |F|,|T| (rel.)", a["body_force_residual"], 0.0, None,
                    "informational: the 3x3 superposition solve sets the body's reaction to "
                    "zero, so this is that solve's round-off", absolute=True))
    return CaseResult(metrics=M, params={"H": H, "y": y, "theta": th, "mesh_level": 2},
                      data={"runs": [a, b, c, d, e]})


# ---------------------------------------------------------------------------------------
@register(
    "fem_long_vs_periodic",
    suite="standard",
    solver="reference.fem, long channel (Couette ends) vs periodic cell (zero mean ∇p)",
    reference="the two far-field models converge as the cell length L → ∞",
    description="ellipse r = 4 at y = 2, H = 10, θ = π/4: U, V, Ω of the periodic cell "
    "against L, and the long channel",
)
def fem_long_vs_periodic(ctx: RunContext) -> CaseResult:
    H, y, th = 10.0, 2.0, 0.25 * math.pi
    Ls = [15.0, 31.0, 62.0, 124.0, 248.0]
    base = dict(shape="ellipse", aspect_ratio=4.0, gap=H, center=(0.0, y), angle=th,
                mesh_level=2)
    tasks = [dict(base, channel="long", length=62.0)]
    tasks += [dict(base, channel="periodic", length=L) for L in Ls]
    res = solve_many(tasks)
    lo, per = res[0], res[1:]
    dW = np.array([p["Omega"] - lo["Omega"] for p in per])
    dV = np.array([p["V"] - lo["V"] for p in per])
    dU = np.array([p["U"] - lo["U"] for p in per])
    # slope of log|ΔΩ| against log L over the longer cells
    sl = float(np.polyfit(np.log(Ls[1:]), np.log(np.abs(dW[1:])), 1)[0])
    M = [
        Metric("slope d log|ΔΩ| / d log L", sl, -1.0, tolerance=0.15,
               reason="periodic cell: the body's pressure jump Δp drives a back-flow with "
               "mean gradient Δp/L, so the periodic-minus-long difference is O(H/L); "
               "exponentially small image terms at the shorter cells bend the slope "
               "by up to ~10%"),
        Metric("ΔΩ at L = 2(1+3H) = 62 (rel.)", float(dW[2] / lo["Omega"]), 0.0, None),
        Metric("ΔU at L = 62", float(dU[2]), 0.0, None),
        Metric("ΔV at L = 62", float(dV[2]), 0.0, None),
    ]
    return CaseResult(
        metrics=M, params={"H": H, "y": y, "theta": th, "L": Ls},
        data={"L": Ls, "dOmega": dW.tolist(), "dU": dU.tolist(), "dV": dV.tolist(),
              "long": {k: lo[k] for k in ("U", "V", "Omega", "pressure_drop")}},
    )


# ---------------------------------------------------------------------------------------
@register(
    "fem_period_table",
    suite="standard",
    solver="reference.fem rotation_period (36 angles, fixed centroid, parallel workers)",
    reference="2D Jeffery period T = 2π(r + 1/r)/γ̇ (ellipse); Bretherton equivalent r_e "
    "for the stadium and the disc chain",
    description="period tables at mid-channel, H = 160 half-lengths (ellipse, stadium "
    "a_r = 4; full: also the 4-disc chain)",
)
def fem_period_table(ctx: RunContext) -> CaseResult:
    full = ctx.suite == "full"
    shapes = [("ellipse", 4.0), ("stadium", 4.0)] + ([("disc_chain", 4.0)] if full else [])
    M, data = [], {}
    for sh, ar in shapes:
        body = make_body(sh, ar)
        H = 160.0 * body.half_length
        ctx.progress(f"{sh} a_r={ar:g}: 36-angle table")
        t0 = time.perf_counter()
        T, tab = rotation_period(sh, ar, (0.0, H / 2), H, n_angles=36, return_table=True)
        wall = time.perf_counter() - t0
        om = np.array(tab["Omega"])
        r_e = math.sqrt(om[18] / om[0])
        data[sh] = {"theta": tab["theta"], "Omega": tab["Omega"], "V": tab["V"],
                    "period": T, "r_e": r_e, "H": H, "wall_time": wall}
        if sh == "ellipse":
            M.append(Metric("T(ellipse r=4, H/b=160)", T, jeffery.period(ar), tolerance=1e-3,
                            reason="confinement: Ω(0) is low by c2 (b/H)² ≈ 14/160² = 5.5e-4 "
                            "(fem_jeffery_ellipse) and T is dominated by θ ≈ 0; plus level-2 "
                            "mesh error ≤ 3e-4"))
            M.append(Metric("Jeffery form residual max|Ω - Ω_J(r_e)|",
                            float(np.max(np.abs(om - jeffery.angular_velocity(
                                np.array(tab["theta"]), r_e)))), 0.0, tolerance=1e-4,
                            reason="at H/b = 160 the confinement perturbs the cos 2θ shape "
                            "at the 1e-4 level only", absolute=True))
        else:
            M.append(Metric(f"T({sh} a_r={ar:g})", T, jeffery.period(r_e), tolerance=None))
            M.append(Metric(f"r_e({sh} a_r={ar:g})", r_e, ar, tolerance=None))
        M.append(Metric(f"36-angle table wall time ({sh})", wall, 60.0, tolerance=None,
                        unit="s"))
    return CaseResult(metrics=M, params={"n_angles": 36, "mesh_level": 2}, data=data)


# ---------------------------------------------------------------------------------------
NEAR_WALL_AR = (2, 4, 6, 8)
NEAR_WALL_L2L = (0.625, 0.75, 1.0, 1.5, 2.5)


def _near_wall_tables(shape: str, ctx: RunContext, gap: float = 40.0, level: float = 2,
                      ars=NEAR_WALL_AR, l2ls=NEAR_WALL_L2L) -> list[dict]:
    """FEM period tables at heights L/2l above the lower wall (L = centroid height)."""
    out = []
    for ar in ars:
        body = make_body(shape, ar)
        two_l = 2.0 * body.half_length
        for q in l2ls:
            y = q * two_l
            # keep the lower wall the nearer one (the paper's single-wall study)
            if y - body.half_length < 0.05 or y > 0.5 * gap:
                continue
            ctx.progress(f"{shape} a_r={ar} L/2l={q}")
            T, tab = rotation_period(shape, ar, (0.0, y), gap, n_angles=36,
                                     mesh_level=level, return_table=True)
            th = np.array(tab["theta"])
            om = np.array(tab["Omega"])
            V = np.array(tab["V"])
            # centroid oscillation at fixed height: y(t) - y0 = ∫ V dt = ∫ V/Ω dθ
            n = 2048
            thf = np.arange(n) * np.pi / n
            dy = np.cumsum(trig_interp(V, np.pi, thf) / np.abs(trig_interp(om, np.pi, thf)))
            dy *= np.pi / n
            out.append({"a_r": ar, "L_over_2l": q, "y": y, "gap": gap, "period": T,
                        "period_jeffery_center": None, "theta": th.tolist(),
                        "Omega": om.tolist(), "V": V.tolist(), "U": tab["U"],
                        "lift_bottom": [f[1] for f in tab["bottom_dist"]],
                        "shear_bottom": [f[0] for f in tab["bottom_dist"]],
                        "torque_bottom": [f[2] for f in tab["bottom_local"]],
                        "torque_bottom_centroid": [f[2] for f in tab["bottom_dist"]],
                        "centroid_oscillation": float(dy.max() - dy.min())})
    return out


@register(
    "fem_near_wall",
    suite="full",
    solver="reference.fem disc_chain (5% overlap), long channel H = 40 disc radii",
    reference="2D analogues of paper Figs 3-7 (no exact reference; qualitative: the wall "
    "lengthens the period)",
    description="period against L/2l, centroid oscillation, wall lift and torque against θ "
    "for disc chains a_r = 2, 4, 6, 8",
)
def fem_near_wall(ctx: RunContext) -> CaseResult:
    rows = _near_wall_tables("disc_chain", ctx)
    M = []
    for ar in NEAR_WALL_AR:
        rr = [r for r in rows if r["a_r"] == ar]
        if len(rr) >= 2:
            M.append(Metric(f"T(nearest)/T(farthest), a_r={ar}",
                            rr[0]["period"] / rr[-1]["period"], 1.0, tolerance=None))
    return CaseResult(metrics=M, params={"gap": 40.0, "L_over_2l": list(NEAR_WALL_L2L)},
                      data={"rows": rows})


# ---------------------------------------------------------------------------------------
@register(
    "fem_sd_comparison",
    suite="full",
    solver="reference.fem (2D bodies, H → ∞ extrapolated) beside sd (3D sphere chains)",
    reference="2D Jeffery (FEM) and 3D Jeffery + Harris-Pitman r_e (SD)",
    description="periods of FEM ellipse / stadium / disc chain and SD sphere chains, "
    "a_r = 2, 4, 6, 8, far from walls; equivalent aspect ratios side by side",
)
def fem_sd_comparison(ctx: RunContext) -> CaseResult:
    ars = (2, 4, 6, 8)
    Hs = (10.0, 20.0, 40.0)
    tasks, keys = [], []
    for sh in ("ellipse", "stadium", "disc_chain"):
        for ar in ars:
            hl = make_body(sh, ar).half_length
            for th in (0.0, 0.5 * math.pi):
                for q in Hs:
                    H = q * hl
                    tasks.append(dict(shape=sh, aspect_ratio=float(ar), center=(0.0, H / 2),
                                      angle=th, gap=H, mesh_level=3))
                    keys.append((sh, ar, th, q))
    ctx.progress(f"FEM: {len(tasks)} solves")
    res = solve_many(tasks)
    M, fem_rows = [], []
    for sh in ("ellipse", "stadium", "disc_chain"):
        for ar in ars:
            w = {}
            for th in (0.0, 0.5 * math.pi):
                om = [m["Omega"] for (s, a, t, _), m in zip(keys, res, strict=True)
                      if s == sh and a == ar and t == th]
                w[th] = _fit_confinement(np.array(Hs), np.array(om))[0]
            r_e = math.sqrt(w[0.5 * math.pi] / w[0.0])
            T = jeffery.period(r_e)
            fem_rows.append({"shape": sh, "a_r": ar, "r_e": r_e, "period": T,
                             "period_jeffery_2d_nominal": jeffery.period(float(ar))})
            if sh == "ellipse":
                M.append(Metric(f"FEM ellipse T(r={ar})", T, jeffery.period(float(ar)),
                                tolerance=2e-4, reason="period from the extrapolated "
                                "Ω(0), Ω(π/2) (each ≤ 1e-4, fem_jeffery_ellipse)"))
            else:
                M.append(Metric(f"FEM {sh} r_e(a_r={ar})", r_e, float(ar), tolerance=None))
    data: dict = {"fem": fem_rows, "sd": [], "sd_status": "ok"}
    import sd

    for ar in ars:
        fiber = sd.Fiber(n_spheres=ar, center=(0.0, 0.0), angle=np.pi / 2)
        system = sd.System(fibers=[fiber], flow=sd.SimpleShear(rate=1.0))
        r_hp = jeffery.harris_pitman(float(ar))
        T_ref = jeffery.period(r_hp)
        traj = sd.simulate(system, t_end=1.3 * T_ref, dt=T_ref / 400.0, lubrication=True)
        T_sd = float(sd.rotation_period(traj))
        r_sd = jeffery.aspect_ratio_from_period(T_sd)
        data["sd"].append({"a_r": ar, "period": T_sd, "r_e": r_sd,
                           "r_e_harris_pitman": r_hp, "period_harris_pitman": T_ref})
        M.append(Metric(f"SD chain (lubricated) T(a_r={ar}) vs Jeffery(Harris-Pitman)", T_sd,
                        T_ref, tolerance=0.05, reason="as in jeffery_unbounded: Harris-Pitman "
                        "is an empirical fit for blunt cylinders; sphere chains have rounded, "
                        "necked ends (paper §3.1 reports small discrepancies)"))
    # near-wall extension: FEM side ready; SD side once the wall cell exists
    data["near_wall"] = {"fem": None, "sd": None,
                         "note": "run fem_near_wall for the FEM side; the SD wall cell "
                                 "is compared here once sd supports walls"}
    return CaseResult(metrics=M, params={"H_over_half_length": list(Hs), "mesh_level": 3},
                      data=data)
