"""Figures and prose for the wall-cell cases (wall_cell_z, wall_cell_empty, free_sphere_wall,
wall_fiber_far, wall_convergence)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from report.figures import figure_for, section_text_for
from report.style import FORCE_NOTE, PAPER_TIME, fig_legend, legend, panels, save_figure


@figure_for("wall_cell_z")
def z_model(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Wall slip and fiber isolation against Lz."""
    d = case["data"]
    scan = d["profile_scan"]
    fig, axes = panels(2, 1, width=9.0, height=3.4)
    a0, a1 = axes[0]
    for layer in sorted({r["fluid_layer"] for r in scan}):
        rows = [r for r in scan if r["fluid_layer"] == layer]
        a0.plot([r["depth"] for r in rows], [r["gamma_ratio"] for r in rows], "o-",
                label=f"fluid layer {layer:g}a")
    a0.axhline(1.0, color="k", lw=0.5)
    a0.set_xscale("log")
    a0.set_xlabel("z period $L_z/a$ [–]")
    a0.set_ylabel(r"$\dot\gamma_{eff}/(2U/H)$ [–]")
    a0.set_title("empty cell, H = 40: wall slip")
    fib = d["fiber_scan"]
    for (n, H) in sorted({(f["n"], f["gap"]) for f in fib}):
        rows = [f for f in fib if f["n"] == n and f["gap"] == H]
        a1.plot([f["depth"] for f in rows], [f["ratio"] for f in rows], "s-",
                label=f"$a_r$ = {n}, H = {H:g}")
    a1.axhspan(0.99, 1.01, color="0.9")
    a1.axhline(1.0, color="k", lw=0.5)
    a1.set_xscale("log")
    a1.set_xlabel("z period $L_z/a$ [–]")
    a1.set_ylabel(r"$T\dot\gamma_{loc}/T_{unbounded}$ [–]")
    a1.set_title("mid-gap fiber: z-images")
    depths = sorted({r["depth"] for r in scan})
    for ax in (a0, a1):
        ax.set_xticks(depths)
        ax.set_xticks([], minor=True)
        ax.set_xticklabels([f"{v:g}" for v in depths])
        legend(ax)
    return [(save_figure(fig, outdir, "wall_cell_z.png"),
             "Left: effective shear rate of the particle-free cell (probe spheres, straight-line "
             "fit over 8 ≤ y ≤ 32) against Lz and the fluid-layer thickness. Right: period of a "
             "mid-gap fiber times the measured local shear rate, over the unbounded SD period "
             "(grey: ±1 %).")]


@section_text_for("wall_cell_z")
def z_model_text(case: dict[str, Any]) -> str:
    """The z-model decision in words, with the numbers of this run."""
    p = case["params"]
    scan = case["data"]["profile_scan"]
    fib = case["data"]["fiber_scan"]
    dflt = next(r for r in scan if r["depth"] == p["default_depth"]
                and r["fluid_layer"] == p["default_fluid_layer"])
    iso = [f for f in fib if f["n"] == 4 and f["gap"] == 160.0]
    iso_txt = ", ".join(f"Lz = {f['depth']:g}: {f['ratio']:.4f}" for f in iso)
    return (
        "**The z direction (decided by measurement).** In the triply periodic Ewald cell the "
        "monolayer and the two rows of wall spheres are replicated in z with period Lz. Small "
        "Lz makes each wall a nearly closed sheet (the empty cell shears at close to 2U/H) but "
        "stacks copies of the fiber at Lz; large Lz isolates the fiber but each wall becomes a "
        "single, leaky line of spheres: the flow slips through it (left panel). No Lz gives "
        "both a plane-like wall and an isolated fiber. Period ratios of an a_r = 4 fiber far "
        f"from the walls (H = 160): {iso_txt}. The default is Lz = {p['default_depth']:g} with a "
        f"fluid layer of {p['default_fluid_layer']:g}: the empty-cell profile is linear to "
        f"{dflt['residual']:.1e} U, its shear rate is {dflt['gamma_ratio']:.3f} × 2U/H "
        f"(apparent wall at y = {dflt['y0']:.2f}, i.e. the walls slip), and the fiber is "
        "isolated to within 1 % once the period is measured against the local shear rate. "
        "Fibers longer than Lz (a_r = 8) see their z-images: use depth ≥ 2 × their length. "
        "Periods are therefore reported as T·γ̇_loc (measured with probe spheres), not against "
        "the nominal 2U/H."
    )


@figure_for("wall_cell_empty")
def empty_profile(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Probe velocity against y in the empty cell, beside the Couette profile."""
    d = case["data"]
    y = np.asarray(d["y"])
    fig, axes = panels(1, 1, width=6.4, height=3.4)
    ax = axes[0][0]
    ax.plot(d["u_couette"], y, "k--", label="Couette $U(2y/H-1)$")
    ax.plot(d["u_probe"], y, "o", color="C1", label="probe sphere (SD cell)")
    ax.set_xlabel("$u_x/U$ [–]")
    ax.set_ylabel("height $y/a$ [–]")
    legend(ax)
    return [(save_figure(fig, outdir, "wall_cell_empty.png"),
             "Velocity of a force- and torque-free probe sphere across the particle-free cell "
             "(default Lz, fluid layer) against the Couette flow of two plane walls.")]


@figure_for("free_sphere_wall")
def free_sphere(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """U/(γh) and Ω/γ of a free sphere near the wall against GCB."""
    d = case["data"]
    h = np.asarray(d["h"])
    fig, axes = panels(2, 1, width=9.0, height=3.4)
    for ax, key, ref, lab in ((axes[0][0], "U", "gcb_U", r"$U/(\dot\gamma h)$ [–]"),
                              (axes[0][1], "Omega", "gcb_Omega", r"$\Omega_z/\dot\gamma$ [–]")):
        ax.semilogx(h - 1.0, d[ref], "k-", lw=2, label="Goldman, Cox & Brenner 1967")
        for name, res in list(d["sd"].items())[:6]:
            ax.semilogx(h - 1.0, res[key], "o--", label=f"SD cell ({name})")
        ax.axvspan(2.0, 4.0, color="0.92")
        ax.set_xlabel(r"gap $\delta/a = h/a - 1$ [–]")
        ax.set_ylabel(lab)
    fig_legend(fig, axes, ncol=4)
    return [(save_figure(fig, outdir, "free_sphere_wall.png"),
             "Free sphere near the lower wall in the Couette flow (velocity relative to the "
             "wall over the nominal shear 2U/H times h). Inside δ = 2 the exact sphere–plane "
             "correction makes a lone sphere see a plane wall; it is tapered off in the grey "
             "band; beyond it the bumpy wall's far field decides (wall slip).")]


@figure_for("wall_fiber_far")
def fiber_far(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Period ratio against H for mid-gap fibers."""
    rows = case["data"]["rows"]
    fig, axes = panels(1, 1, width=6.4, height=3.4)
    ax = axes[0][0]
    for n in sorted({r["n"] for r in rows}):
        rr = [r for r in rows if r["n"] == n]
        ax.plot([r["gap"] for r in rr], [r["ratio"] for r in rr], "o-", label=f"$a_r$ = {n}")
    ax.axhspan(0.99, 1.01, color="0.9")
    ax.axhline(1.0, color="k", lw=0.5)
    ax.set_xlabel("gap $H/a$ [–]")
    ax.set_ylabel(r"$T\dot\gamma_{loc}/T_{unbounded}$ [–]")
    legend(ax)
    return [(save_figure(fig, outdir, "wall_fiber_far.png"),
             "Fiber at mid-gap: period times the local shear rate over the unbounded SD period, "
             "against the gap (grey: ±1 %).")]


#: units and labels of the cell parameters of wall_convergence
_PARAM = {"dt": r"time step $\dot\gamma\Delta t$ [–]", "spacing": "wall-sphere spacing [a]",
          "length": "cell length $L_x$ [a]", "depth": "z period $L_z$ [a]",
          "fluid_layer": "fluid layer [a]", "ewald_tol": "Ewald tolerance [–]"}


@figure_for("wall_convergence")
def convergence(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Period against each cell parameter, every parameter of the study (3 × 2 panels)."""
    studies = case["data"]["studies"]
    n = len(studies)
    ncol = min(3, n)
    nrow = int(math.ceil(n / ncol))
    fig, axes = panels(ncol, nrow, width=11.0, height=2.9 * nrow + 0.6)
    flat = list(axes.ravel())
    for ax, (name, st) in zip(flat, studies.items(), strict=False):
        for L2l, vals in st["T"].items():
            ax.plot(st["values"], vals, "o-", label=f"L/2l = {L2l}")
        ax.set_xlabel(_PARAM.get(name, f"{name} [–]"))
        ax.set_ylabel(r"period $\dot\gamma T$ [–]")
        if name in ("dt", "ewald_tol"):
            ax.set_xscale("log")
    for ax in flat[n:]:
        ax.set_visible(False)
    fig_legend(fig, flat[:n], ncol=4)
    return [(save_figure(fig, outdir, "wall_convergence.png"),
             f"Rotation period of an a_r = 4 fiber near the wall against each of the {n} cell "
             "parameters (the others at their defaults).")]


# ------------------------------------------------------------------ the paper's Figs 3–8a

def _runs(case: dict[str, Any]) -> list[dict[str, Any]]:
    """The case's runs, one per (a_r, actual L/2l) (capped far positions coincide)."""
    seen: dict[tuple[int, float], dict[str, Any]] = {}
    for r in case["data"]["runs"]:
        seen.setdefault((r["a_r"], round(r["L2l_actual"], 3)), r)
    return sorted(seen.values(), key=lambda r: (r["a_r"], r["L2l_actual"]))


def _pos(r: dict[str, Any]) -> str:
    lab = f"L/2l = {r['L2l_actual']:.3g}"
    if abs(r["L2l_actual"] - r["L2l"]) > 1e-6:
        lab += " (mid-gap)"
    return lab


def _grid(n: int) -> tuple[int, int]:
    return (n, 1) if n <= 2 else (2, int(math.ceil(n / 2)))


def _paper_time(ax: Any) -> None:
    """A top axis in the paper's time unit tU/a = 20 γ̇t (H = 40)."""
    sec = ax.secondary_xaxis("top", functions=(lambda t: 20.0 * t, lambda u: u / 20.0))
    sec.set_xlabel("paper's time $tU/a$ [–]")


def jeffery_theta(t: np.ndarray, a_r: float) -> np.ndarray:
    """Jeffery's θ(γ̇t) (unwrapped, θ̇ < 0) from upright, Harris–Pitman r_e."""
    r_e = 1.14 * a_r ** 0.844
    u = t * r_e / (r_e ** 2 + 1.0)
    phi = np.unwrap(np.arctan2(r_e * np.sin(u), np.cos(u)))
    return math.pi / 2 - phi


def _window(r: dict[str, Any], key: str) -> tuple[np.ndarray, np.ndarray]:
    """(θ in degrees in [0, 180), quantity) over the run's period window, sorted by θ."""
    tr = r["trace"]
    t = np.asarray(tr["t"])
    w0, w1 = tr["period_window"]
    m = (t >= w0) & (t <= w1)
    th = np.degrees(np.mod(np.asarray(tr["theta"]), np.pi))[m]
    q = np.asarray(tr[key])[m]
    o = np.argsort(th)
    return th[o], q[o]


@figure_for("wall_study", paper="Fig 3")
def fig3_theta(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """θ(t) per a_r (one panel each) at every L/2l, with Jeffery's orbit."""
    runs = _runs(case)
    ars = sorted({r["a_r"] for r in runs})
    nc, nr = _grid(len(ars))
    fig, axes = panels(nc, nr, width=10.0, height=3.3 * nr + 0.8)
    for ax, a in zip(axes.ravel(), ars, strict=False):
        rr = [r for r in runs if r["a_r"] == a][:7]
        t_end = max(max(r["trace"]["t"]) for r in rr)
        for r in rr:
            ax.plot(r["trace"]["t"], r["trace"]["theta"], label=_pos(r))
        t = np.linspace(0.0, t_end, 400)
        ax.plot(t, jeffery_theta(t, a), "k--", lw=1.0, label="Jeffery + Harris–Pitman")
        ax.set_title(f"$a_r$ = {a}")
        ax.set_xlabel(r"$\dot\gamma t$, nominal $\dot\gamma = 2U/H$ [–]")
        ax.set_ylabel(r"$\theta$ [rad]")
        _paper_time(ax)
    for ax in axes.ravel()[len(ars):]:
        ax.set_visible(False)
    fig_legend(fig, axes.ravel()[: len(ars)], ncol=4)
    return [(save_figure(fig, outdir, "wall_study_theta.png"),
             "Paper Fig 3: θ(t) of one fiber started upright at each L/2l (H = 40, the paper's "
             "row walls), one panel per a_r, with Jeffery's orbit (Harris–Pitman r_e, nominal "
             f"shear rate). Top axis: the paper's time unit, {PAPER_TIME}.")]


@figure_for("wall_study", paper="Fig 4")
def fig4_period(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Period against Jeffery (nominal γ̇) and against unbounded SD (cell γ̇), vs L/2l and a_r."""
    runs = _runs(case)
    ars = sorted({r["a_r"] for r in runs})
    fig, axes = panels(3 if len(ars) > 1 else 2, 1, width=12.0 if len(ars) > 1 else 9.0,
                       height=3.6)
    a0, a1 = axes[0][0], axes[0][1]
    for a in ars[:8]:
        rr = [r for r in runs if r["a_r"] == a]
        x = [r["L2l_actual"] for r in rr]
        a0.plot(x, [r["T_over_jhp"] for r in rr], "o-", label=f"$a_r$ = {a}")
        a1.plot(x, [r["T_over_unbounded"] for r in rr], "o-", label=f"$a_r$ = {a}")
    a0.set_ylabel(r"$T/T_{Jeffery+HP}$, nominal $\dot\gamma$ [–]")
    a1.set_ylabel(r"$T\dot\gamma_{cell}/T_{unbounded\ SD}$ [–]")
    for ax in (a0, a1):
        ax.axhline(1.0, color="k", lw=0.5)
        ax.set_xlabel("centroid distance $L/2l$ [–]")
    if len(ars) > 1:
        a2 = axes[0][2]
        for p in sorted({r["L2l"] for r in runs})[:8]:
            rr = sorted((r for r in case["data"]["runs"] if r["L2l"] == p),
                        key=lambda r: r["a_r"])
            a2.plot([r["a_r"] for r in rr], [r["T_over_jhp"] for r in rr], "o-",
                    label=f"L/2l = {p:g}")
        a2.axhline(1.0, color="k", lw=0.5)
        a2.set_xlabel("aspect ratio $a_r$ [–]")
        a2.set_ylabel(r"$T/T_{Jeffery+HP}$ [–]")
        a2.set_title("the paper's layout")
        legend(a2)
    legend(a1)
    return [(save_figure(fig, outdir, "wall_study_period.png"),
             "Paper Fig 4: rotation period against the centroid distance L/2l — over Jeffery + "
             "Harris–Pitman at the nominal shear rate 2U/H (the paper's comparison), and over "
             "the unbounded SD fiber at the cell's measured shear rate (the rows slip, so the "
             "cell shears slower than 2U/H)" + ("; right: against a_r per requested L/2l "
                                               "(the paper's layout)." if len(ars) > 1 else "."))]


@figure_for("wall_study", paper="Fig 5")
def fig5_centroid(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Centroid excursion y_c(t) − y_c(0) per a_r at every L/2l (pole vaulting)."""
    runs = _runs(case)
    ars = sorted({r["a_r"] for r in runs})
    nc, nr = _grid(len(ars))
    fig, axes = panels(nc, nr, width=10.0, height=3.3 * nr + 0.8)
    for ax, a in zip(axes.ravel(), ars, strict=False):
        for r in [r for r in runs if r["a_r"] == a][:8]:
            y = np.asarray(r["trace"]["y"])
            ax.plot(r["trace"]["t"], y - y[0], label=_pos(r))
        ax.set_title(f"$a_r$ = {a}")
        ax.set_xlabel(r"$\dot\gamma t$ [–]")
        ax.set_ylabel("$y_c - y_c(0)$ [a]")
        _paper_time(ax)
    for ax in axes.ravel()[len(ars):]:
        ax.set_visible(False)
    fig_legend(fig, axes.ravel()[: len(ars)], ncol=4)
    return [(save_figure(fig, outdir, "wall_study_centroid.png"),
             "Paper Fig 5: the centroid's height relative to its start, y_c(t) − y_c(0), "
             "one panel per a_r (the y range is the excursion, so pole vaulting shows at its "
             "true size; continuous through the periodic x boundary).")]


def _against_theta(case: dict[str, Any], key: str, ylabel: str) -> Any:
    """Two panels: the nearest position at every a_r; every position at the middle a_r."""
    runs = [r for r in _runs(case) if key in r["trace"]]
    ars = sorted({r["a_r"] for r in runs})
    fig, axes = panels(2, 1, width=10.0, height=3.6)
    a0, a1 = axes[0]
    for a in ars[:8]:
        near = min((r for r in runs if r["a_r"] == a), key=lambda r: r["L2l_actual"])
        th, q = _window(near, key)
        a0.plot(th, q, "-", label=f"$a_r$ = {a}, {_pos(near)}")
    mid = ars[len(ars) // 2] if ars else 4
    for r in [r for r in runs if r["a_r"] == mid][:8]:
        th, q = _window(r, key)
        a1.plot(th, q, "-", label=_pos(r))
    a0.set_title("nearest position, every $a_r$")
    a1.set_title(f"$a_r$ = {mid}, every position")
    for ax in (a0, a1):
        ax.set_xlabel(r"$\theta$ [deg]")
        ax.set_ylabel(ylabel)
        ax.set_xticks([0, 30, 60, 90, 120, 150, 180])
        legend(ax)
    return fig


@figure_for("wall_study", paper="Fig 6")
def fig6_lift(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Lift F_y on the lower wall against θ."""
    if not any("fy" in r["trace"] for r in case["data"]["runs"]):
        return []
    fig = _against_theta(case, "fy", "lift on the lower wall $F_y$ [μaU]")
    return [(save_figure(fig, outdir, "wall_study_lift.png"),
             "Paper Fig 6: lift F_y on the lower wall against the fiber angle over one period "
             f"({FORCE_NOTE}).")]


@figure_for("wall_study", paper="Fig 7")
def fig7_torque(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Torque T_z on the lower wall (minus the empty cell's) against θ."""
    if not any("tz" in r["trace"] for r in case["data"]["runs"]):
        return []
    fig = _against_theta(case, "tz", "torque on the lower wall $T_z$ [μa²U]")
    return [(save_figure(fig, outdir, "wall_study_torque.png"),
             "Paper Fig 7: torque T_z on the lower wall minus the particle-free cell's, against "
             f"the fiber angle over one period ({FORCE_NOTE}).")]


@figure_for("wall_study", paper="Fig 8a")
def fig8a_viscosity(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """η_r against θ from the wall force and from the stresslet, a_r = 4 (or the first)."""
    runs = _runs(case)
    ars = sorted({r["a_r"] for r in runs})
    a = 4 if 4 in ars else ars[0]
    fig, axes = panels(2, 1, width=10.0, height=3.6)
    for r in [r for r in runs if r["a_r"] == a][:8]:
        for ax, key in zip(axes[0], ("eta", "eta_s"), strict=True):
            th, q = _window(r, key)
            ax.plot(th, q, "-", label=_pos(r))
    axes[0][0].set_title("from the wall shear force")
    axes[0][1].set_title("from the particle stresslet")
    for ax in axes[0]:
        ax.set_xlabel(r"$\theta$ [deg]")
        ax.set_ylabel(r"relative viscosity $\eta_r$ [–]")
        ax.set_xticks([0, 45, 90, 135, 180])
    legend(axes[0][1])
    return [(save_figure(fig, outdir, "wall_study_eta_theta.png"),
             f"Paper Fig 8a: η_r against θ over one period, one a_r = {a} fiber (a perfectly "
             "ordered dilute suspension), from the wall force (left) and the stresslet "
             "(right).")]


@section_text_for("wall_study")
def wall_study_claims(case: dict[str, Any]) -> str:
    """The runs' numbers (the claims are in the report's claims table) and the caveats."""
    rows = case["data"].get("claims", [])
    runs = case["data"]["runs"]
    lines = ["**Data (one row a run; far positions are capped at mid-gap).**", "",
             "| a_r | L/2l | T/T_JHP | T·γ̇_cell/T_unb | y amplitude [a] | θ(max F_y) | "
             "max F_y | θ(max |T_z|) | mean η_r | mean η_r (stresslets) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    lines += [f"| {r['a_r']} | {r['L2l_actual']:.3g} | {r['T_over_jhp']:.4f} | "
              f"{r['T_over_unbounded']:.4f} | {r['amplitude']:.3g} | {r['fy_angle']:.0f}° | "
              f"{r['fy_max']:.3g} | {r['tz_angle']:.0f}° | {r['eta_mean']:.5f} | "
              f"{r['eta_stresslet_mean']:.5f} |" for r in runs]
    if rows and isinstance(rows, list) and "claim_id" in rows[0]:
        lines += ["", "**The numbers behind the claim verdicts** (verdicts: the claims table "
                  "of section 2).", "", "| claim | a_r | found | detail |", "|---|---|---|---|"]
        lines += [f"| `{c['claim_id']}` | {c.get('a_r') or 'all'} | {c['found']} | "
                  f"{c.get('detail', '')} |" for c in rows]
    lines.append("")
    lines.append(
        "Where we disagree the causes are the model, not noise: our walls slip (the bumpy, "
        "leaky row of spheres of `wall_cell_z`), our fibers are exactly rigid (no penalty "
        "scheme), and near a plane we use the exact sphere–plane resistance where the paper "
        "used its lubrication asymptotes. **Caveat:** against a true plane wall (3D BEM, "
        "`wall_fiber_bem`, full suite) the default cell (Lz = 8) turns a near-wall chain "
        "too fast where its spheres sit in the taper of the exact correction (δ = 2–4): the "
        "correction pulls them toward the plane wall's no-slip Couette flow while the bumpy "
        "wall's own background slips. A nearly closed wall (Lz = 2.5) with the correction "
        "at full weight over the fiber agrees with BEM to 1–3 % in Ω; the near-wall rows "
        "of this table are therefore a property of the paper's bumpy-wall model at the "
        "default cell, not of a plane wall (smooth planes: `wall_models`). The mean η_r "
        "from the wall force is about half the stresslet estimate at mid-gap: the periodic "
        "cell shares the particles' stress between the gap and the pure-fluid layer, "
        "η_r − 1 (wall) = η_r − 1 (stress) × layer/(H + layer) (`suspension_consistency`); "
        "near the wall the wall-force value is inflated by the exact sphere–plane terms, "
        "whose momentum the leaky rows do not balance.")
    return "\n".join(lines)


@section_text_for("wall_fiber_bem")
def wall_fiber_bem_text(case: dict[str, Any]) -> str:
    """SD row walls against the BEM plane wall, as a table."""
    rows = case["data"]["rows"]
    lines = ["**Near-wall chain: the paper's row walls (SD) against a plane wall (BEM).**",
             "", "| L/2l | θ | Ω/γ̇ SD | Ω/γ̇ SD (local γ̇) | Ω/γ̇ BEM | V/γ̇ SD | V/γ̇ BEM |",
             "|---|---|---|---|---|---|---|"]
    lines += [f"| {r['L2l']:g} | {np.degrees(r['theta']):.0f}° | {r['omega_sd']:.4f} | "
              f"{r['omega_sd_local']:.4f} | {r['omega_bem']:.4f} | {r['v_sd']:.4f} | "
              f"{r['v_bem']:.4f} |" for r in rows]
    return "\n".join(lines)
