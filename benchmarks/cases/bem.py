"""Benchmark cases of the 3D boundary-integral reference (``reference.bem``) and SD against it.

Validation of the reference itself against exact results (sphere: Stokes drag, torque,
spin and stresslet; Jeffery's spheroid; Goldman–Cox–Brenner sphere–wall tables; exact
two-sphere functions; the exact rigid doublet), then the comparison the reference exists
for: rigid chains of N spheres at spacing s in unbounded shear, SD far-field-only and SD
with lubrication against BEM (report section "SD against BEM").
"""

from __future__ import annotations

import math
import time

import numpy as np

from benchmarks.registry import CaseResult, Metric, RunContext, register
from reference.bem import chain_in_shear, chain_in_shear_extrapolated, richardson
from reference.bem.problems import pair_resistance, sphere_resistance, spheroid_in_shear
from reference.two_sphere import doublet_coefficients, load_table, resistance_function

PI = math.pi
#: absolute floor of relative errors, as in benchmarks/cases/two_sphere.py
FLOOR = 0.1
_FLOOR_REASON = ("|value| < 0.1: 1e-3 relative with the absolute floor 0.1 of the two-sphere "
                 "cases, i.e. 1e-4 absolute (couplings such as YB11(s=4) = −0.02 or Tt(h=10) = "
                 "9e-6 are known to the mesh-asymmetry noise ~2e-5 absolute)")
_EXTRAP = ("Richardson extrapolation over three mesh levels (h ∝ 2^(-ℓ/2)) with the "
           "observed order; ")


def _sd_omega(n: int, spacing: float, theta: float, lubrication: bool,
              body_correction: str = "none") -> float:
    """Ω of the free chain in SD.  ``body_correction="none"``: plain pairwise SD — what
    these cases measure against the BEM (the one-body correction, which makes the isolated
    chain exact, is checked in ``body_correction_bem``)."""
    import sd

    system = sd.System(fibers=[sd.Fiber(n_spheres=n, center=(0.0, 0.0), angle=theta,
                                        spacing=spacing)], flow=sd.SimpleShear(rate=1.0),
                       body_correction=body_correction)
    return float(sd.solve(system, lubrication=lubrication).fiber_omega[0])


def _period(om0: float, om90: float) -> float:
    """Jeffery-like period 2π/√|Ω(0) Ω(π/2)| (θ → θ − 2π)."""
    return 2.0 * PI / math.sqrt(abs(om0 * om90))


# ---------------------------------------------------------------------------------------
@register(
    "bem_sphere",
    suite="standard",
    solver="reference.bem (single-layer BEM, quadratic gmsh triangles, dense LU)",
    reference="Stokes drag 6π, torque 8π, free spin −γ̇/2, stresslet (20/3)π E (exact)",
    description="unit sphere at mesh levels 1-3, Richardson-extrapolated; observed orders",
)
def bem_sphere(ctx: RunContext) -> CaseResult:
    levels = (1, 2, 3, 4) if ctx.suite == "full" else (1, 2, 3)
    t0 = time.perf_counter()
    res = [sphere_resistance(lv) for lv in levels]
    wall = time.perf_counter() - t0
    quantities = {
        "drag F_x/U": ([r["R"][0, 0] for r in res], -6 * PI),
        "drag F_y/U": ([r["R"][1, 1] for r in res], -6 * PI),
        "torque T_z/Ω": ([r["R"][2, 2] for r in res], -8 * PI),
        "free spin Ω/γ̇": ([-r["G"][2] / r["R"][2, 2] for r in res], -0.5),
        "stresslet S_xy/(γ̇/2)": ([2.0 * r["S_fixed"][0, 1] for r in res], 20.0 / 3.0 * PI),
    }
    metrics, table = [], []
    for name, (vals, ref) in quantities.items():
        e = richardson(vals[-3:])
        metrics.append(Metric(
            f"{name} (extrapolated)", e.value, ref, tolerance=1e-4,
            reason="issue 11 bound: ≤ 1e-4 after extrapolation; the finest level alone is "
            "within 2e-5..5e-5 (O(h⁴) convergence)"))
        metrics.append(Metric(f"{name}: observed order", e.order, 4.0, tolerance=None))
        for lv, v, r in zip(levels, vals, res, strict=True):
            table.append({"quantity": name, "level": lv, "n_unknowns": r["n_unknowns"],
                          "value": float(v), "rel_error": float(v / ref - 1.0)})
    return CaseResult(metrics=metrics, params={"levels": list(levels), "wall_time_s": wall},
                      data={"table": table})


# ---------------------------------------------------------------------------------------
@register(
    "bem_spheroid_jeffery",
    suite="full",
    solver="reference.bem (prolate spheroid, curvature-graded mesh)",
    reference="Jeffery (1922): Ω = −γ̇ (r² sin²θ + cos²θ)/(r² + 1)",
    description="free prolate spheroid a_r = 2, 4 in unbounded shear at θ = 0, π/4, π/2",
)
def bem_spheroid_jeffery(ctx: RunContext) -> CaseResult:
    metrics, table = [], []
    for r in (2.0, 4.0):
        for th, lab in ((0.0, "0"), (0.25 * PI, "π/4"), (0.5 * PI, "π/2")):
            ref = -(r * r * math.sin(th) ** 2 + math.cos(th) ** 2) / (r * r + 1.0)
            vals = [float(spheroid_in_shear(r, th, lv)["U"][2]) for lv in (0, 1, 2)]
            e = richardson(vals)
            ctx.progress(f"a_r={r:g} θ={lab}: {e.value:.8f} (Jeffery {ref:.8f})")
            metrics.append(Metric(
                f"Ω(a_r={r:g}, θ={lab})", e.value, ref, tolerance=1e-4,
                reason="issue 11 bound ≤ 1e-4 extrapolated (" + _EXTRAP + "finest level "
                "within 5e-5)"))
            table.append({"r": r, "theta": th, "values": vals, "order": e.order,
                          "omega": e.value, "jeffery": ref})
    return CaseResult(metrics=metrics, params={"levels": [0, 1, 2]}, data={"table": table})


# ---------------------------------------------------------------------------------------
@register(
    "bem_sphere_wall",
    suite="full",
    solver="reference.bem with Blake's (1971) wall tensor",
    reference="Goldman, Cox & Brenner (1967) Tables; Brenner (1961) eq 2.19 series",
    description="sphere above the no-slip plane y = 0, h/a = 1.1276 … 10.07: translation, "
    "rotation, fixed in shear, normal motion; free sphere in shear via chain_in_shear",
)
def bem_sphere_wall(ctx: RunContext) -> CaseResult:
    tab = load_table("sphere_wall_resistance_GCB1967.csv")
    metrics, table = [], []
    rel = ("issue 11 bound ≤ 1e-3; GCB tables are 5 significant digits, " + _EXTRAP
           + "levels 1-3")
    for k, h in enumerate(tab["h_over_a"]):
        h = float(h)
        if not 1.12 < h < 11.0:
            continue
        rs = [sphere_resistance(lv, h) for lv in (1, 2, 3)]
        coeffs = {
            "Ft": lambda r: r["R"][0, 0] / (6 * PI),
            "Tr": lambda r: r["R"][2, 2] / (8 * PI),
            "Tt": lambda r: -r["R"][2, 0] / (8 * PI),
            "Fr": lambda r: -r["R"][0, 2] / (6 * PI),
            "Fs": lambda r, h=h: r["G"][0] / (6 * PI * h),
            "Ts": lambda r: -r["G"][2] / (4 * PI),
            "Brenner_lambda_series_computed": lambda r: -r["R"][1, 1] / (6 * PI),
        }
        row = {"h": h}
        for name, fn in coeffs.items():
            e = richardson([fn(r) for r in rs])
            ref = float(tab[name][k])
            lab = "λ (Brenner)" if name.startswith("Brenner") else name
            small = abs(ref) < FLOOR
            metrics.append(Metric(
                f"{lab}(h/a={h:g})", e.value, ref, tolerance=1e-3 * (FLOOR if small else 1.0),
                absolute=small, reason=_FLOOR_REASON if small else rel))
            row[lab] = e.value
            row[lab + "_ref"] = ref
        table.append(row)
        ctx.progress(f"h/a = {h:g} done")
    # chain_in_shear(height=...) for a single sphere, against the GCB free-sphere motion
    for h in (1.5431, 3.7622):
        k = int(np.argmin(np.abs(tab["h_over_a"] - h)))
        Ft, Tt, Fr, Tr, Fs, Ts = (float(tab[c][k]) for c in ("Ft", "Tt", "Fr", "Tr", "Fs",
                                                             "Ts"))
        A = np.array([[6 * PI * Ft, 6 * PI * Fr], [8 * PI * Tt, 8 * PI * Tr]])
        U_ref, om_y = np.linalg.solve(A, [-6 * PI * h * Fs, -4 * PI * Ts])
        U, V, W = chain_in_shear(1, 2.5, 0.0, height=h)
        reason = ("free sphere from GCB by force and torque balance (5-digit tables, the "
                  "balance amplifies their rounding ~3×): 1e-3")
        metrics.append(Metric(f"free sphere U/(γ̇h) (h/a={h:g})", U / h, U_ref / h,
                              tolerance=1e-3, reason=reason))
        metrics.append(Metric(f"free sphere Ω/γ̇ (h/a={h:g})", W, -om_y, tolerance=1e-3,
                              reason=reason))
    return CaseResult(metrics=metrics, params={"levels": [1, 2, 3]}, data={"table": table})


# ---------------------------------------------------------------------------------------
_PAIR = {"XA11": ("even", 0, 0, -6), "XA12": ("even", 0, 3, -6), "YA11": ("even", 1, 1, -6),
         "YA12": ("even", 1, 4, -6), "YB11": ("even", 2, 1, 4), "YB12": ("even", 2, 4, 4),
         "YC11": ("even", 2, 2, -8), "YC12": ("even", 2, 5, -8), "XC11": ("odd", 1, 1, -8),
         "XC12": ("odd", 1, 4, -8)}


@register(
    "bem_two_sphere",
    suite="full",
    solver="reference.bem (two spheres, meshes graded to the gap)",
    reference="exact two-sphere resistance functions, table A (Lamb's-solution code for "
    "s ≥ 2.025; Wilson 2013 via Townsend 2023)",
    description="X/Y A, B, C functions (11 and 12) at s = 2.1, 2.5, 3, 4",
)
def bem_two_sphere(ctx: RunContext) -> CaseResult:
    metrics, table = [], []
    for s in (2.1, 2.5, 3.0, 4.0):
        R = {p: [pair_resistance(s, lv, parity=p) for lv in (0, 1, 2)] for p in ("even",
                                                                              "odd")}
        for name, (par, i, j, c) in _PAIR.items():
            e = richardson([r[i, j] / (c * PI) for r in R[par]])
            ref = float(resistance_function(name, s)[0])
            small = abs(ref) < FLOOR
            metrics.append(Metric(
                f"{name}(s={s:g})", e.value, ref, tolerance=1e-3 * (FLOOR if small else 1.0),
                absolute=small,
                reason=_FLOOR_REASON if small else "issue 11 bound ≤ 1e-3 (" + _EXTRAP
                + "level 2 within 2e-4)"))
            table.append({"s": s, "name": name, "value": e.value, "ref": ref,
                          "order": e.order})
        ctx.progress(f"s = {s:g} done")
    return CaseResult(metrics=metrics, params={"levels": [0, 1, 2]}, data={"table": table})


# ---------------------------------------------------------------------------------------
@register(
    "bem_chain_quick",
    perf=True,
    suite="standard",
    solver="reference.bem chain_in_shear; sd.solve (far field, lubricated) compared",
    reference="BEM extrapolated (levels 0-2)",
    description="4-sphere chain, s = 2.05, θ = 0, unbounded shear: BEM accuracy and time, "
    "and SD's error against it",
)
def bem_chain_quick(ctx: RunContext) -> CaseResult:
    n, s, th = 4, 2.05, 0.0
    t0 = time.perf_counter()
    U, V, W = chain_in_shear_extrapolated(n, s, th)
    wall = time.perf_counter() - t0
    ctx.progress(f"BEM Ω = {W.value:.8f} (levels {W.values}) in {wall:.1f} s")
    sd_ff = _sd_omega(n, s, th, False)
    sd_lub = _sd_omega(n, s, th, True)
    metrics = [
        Metric("BEM Ω error estimate (relative)", W.error_estimate / abs(W.value), 0.0,
               tolerance=1e-3, absolute=True,
               reason="issue 11: one 4-sphere chain to 1e-3; estimate = |Richardson step| "
               "(or the last level change when the sequence is not monotone)"),
        Metric("BEM wall time, 3 levels", wall, 60.0, tolerance=0.0, bound=True, unit="s",
               timing=True,
               reason="issue 11: ≤ 60 s on 2 cores (here: whatever the machine gives)"),
        Metric("SD lubricated Ω vs BEM", sd_lub, W.value, tolerance=None),
        Metric("SD far-field Ω vs BEM", sd_ff, W.value, tolerance=None),
        Metric("BEM centroid U (should be 0)", U.value, 0.0, tolerance=1e-3, absolute=True,
               reason="point symmetry: U = V = 0; residual = mesh asymmetry (~1e-5)"),
    ]
    return CaseResult(metrics=metrics,
                      params={"n_spheres": n, "spacing": s, "theta": th, "wall_time_s": wall},
                      data={"bem_levels": list(W.values), "order": W.order,
                            "sd_ff": sd_ff, "sd_lub": sd_lub, "bem": W.value})


# ---------------------------------------------------------------------------------------
@register(
    "bem_sd_chains",
    suite="full",
    solver="sd.solve (far-field FTS; lubricated) for rigid chains",
    reference="reference.bem chain_in_shear (extrapolated); exact doublet for N = 2",
    description="SD against BEM: chains of N = 2, 3, 4, 6, 8 spheres at s = 2.05, 2.1, "
    "2.5, 3 in unbounded shear, Ω at θ = 0, π/4, π/2 and the period",
)
def bem_sd_chains(ctx: RunContext) -> CaseResult:
    Ns = (2, 3, 4, 6, 8)
    spacings = (2.05, 2.1, 2.5, 3.0)
    angles = (0.0, 0.25 * PI, 0.5 * PI)
    metrics, rows = [], []
    t0 = time.perf_counter()
    for n in Ns:
        for s in spacings:
            bem = {}
            for th in angles:
                bem[th] = chain_in_shear_extrapolated(n, s, th)[2]
            sdv = {lub: {th: _sd_omega(n, s, th, lub) for th in angles}
                   for lub in (False, True)}
            om = {th: bem[th].value for th in angles}
            T_bem = _period(om[angles[0]], om[angles[2]])
            row = {"N": n, "s": s, "gap": s - 2.0,
                   "bem": [om[t] for t in angles],
                   "bem_err_est": [bem[t].error_estimate for t in angles],
                   "bem_order": [bem[t].order for t in angles],
                   "sd_ff": [sdv[False][t] for t in angles],
                   "sd_lub": [sdv[True][t] for t in angles],
                   "T_bem": T_bem,
                   "T_sd_ff": _period(sdv[False][angles[0]], sdv[False][angles[2]]),
                   "T_sd_lub": _period(sdv[True][angles[0]], sdv[True][angles[2]])}
            rows.append(row)
            lab = f"N={n},s={s:g}"
            metrics.append(Metric(
                f"BEM Ω(π/4) ({lab})", om[angles[1]], -0.5, tolerance=1e-3,
                reason="a straight chain is a body of revolution with fore-aft symmetry, so "
                "Ω = −γ̇/2 (1 − B cos 2θ) exactly (Bretherton 1962): Ω(π/4) = −1/2 checks "
                "the BEM to its 1e-3 accuracy bound"))
            if n == 2:
                rr, rs_ = doublet_coefficients(s)
                B = float(-rs_[0] / rr[0])
                for th, name in ((angles[0], "0"), (angles[2], "π/2")):
                    metrics.append(Metric(
                        f"BEM Ω({name}) doublet ({lab})", om[th],
                        -0.5 * (1 - B * math.cos(2 * th)), tolerance=1e-3,
                        reason="exact rigid doublet from the two-sphere functions (table A); "
                        "issue 11 accuracy bound 1e-3"))
            metrics.append(Metric(f"SD lub period ({lab})", row["T_sd_lub"], T_bem,
                                  tolerance=None))
            metrics.append(Metric(f"SD far-field period ({lab})", row["T_sd_ff"], T_bem,
                                  tolerance=None))
            metrics.append(Metric(f"SD lub Ω(0) ({lab})", sdv[True][angles[0]],
                                  om[angles[0]], tolerance=None))
            ctx.progress(f"{lab}: T_bem = {T_bem:.5f}, SD lub {row['T_sd_lub']:.5f}, "
                         f"far {row['T_sd_ff']:.5f} ({time.perf_counter() - t0:.0f} s)")
    return CaseResult(metrics=metrics,
                      params={"N": list(Ns), "spacing": list(spacings), "levels": [0, 1, 2],
                              "wall_time_s": time.perf_counter() - t0},
                      data={"rows": rows})
