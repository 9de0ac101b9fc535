"""Figures, tables and prose for the suspension cases (suspension_viscosity_time,
suspension_viscosity_fraction, suspension_consistency, suspension_performance), and the
η_r(t) trace of the dilute fiber (the paper's Fig 8b) for the wall_study case."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np

from report.figures import figure_for, section_text_for
from report.style import fig_legend, legend, panels, save_figure

_BODIES = (1, 2, 4)
_MARK = {1: "o", 2: "s", 4: "^"}


def _label(a_r: int) -> str:
    return "spheres" if a_r == 1 else f"fibers $a_r$ = {a_r}"


def _plain(a_r: int) -> str:
    return "spheres" if a_r == 1 else f"a_r = {a_r}"


@figure_for("suspension_viscosity_time", paper="Fig 9")
def viscosity_traces(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Fig 9 analogue: η_r(t) per body and φ, stresslet estimate dashed, fiber alignment."""
    runs = case["data"]["runs"]
    phis = sorted({r["phi"] for r in runs})
    colors = {p: plt.cm.viridis(i / max(1, len(phis) - 1) * 0.85) for i, p in enumerate(phis)}
    fig, axes = panels(3, 3, width=12.0, height=8.4, sharex=True,
                       gridspec_kw={"height_ratios": [2, 2, 1]})
    for j, a in enumerate(_BODIES):
        ax, axs, ax2 = axes[0][j], axes[1][j], axes[2][j]
        for r in (r for r in runs if r["a_r"] == a):
            tr = r["trace"]
            c = colors[r["phi"]]
            lab = f"φ = {r['phi']:g}" + (f" (seed {r['seed']})" if r["seed"] != 1 else "")
            ls = "-" if r["seed"] == 1 else ":"
            ax.plot(tr["strain"], tr["eta"], ls, color=c, lw=1.0, label=lab)
            axs.plot(tr["strain"], tr["eta_s"], ls, color=c, lw=1.0, label=lab)
            ax.axvline(r["cut_strain"], color=c, lw=0.5, ls=":")
            if a > 1 and tr.get("order"):
                ax2.plot(tr["strain"], tr["order"], ls, color=c, lw=1.0)
        ax.set_title(_label(a))
        ax.set_ylabel(r"$\eta_r$, wall force [–]")
        axs.set_ylabel(r"$\eta_r$, stresslet [–]")
        ax2.set_xlabel(r"strain $\dot\gamma t$ [–]")
        if a == 1:
            ax2.text(0.5, 0.5, "(no orientation)", ha="center", va="center",
                     transform=ax2.transAxes, color="0.5")
            ax2.set_yticks([])
        else:
            ax2.set_ylabel(r"$\langle\cos 2\theta\rangle$ [–]")
    fig_legend(fig, axes[0], ncol=6)
    return [(save_figure(fig, outdir, "suspension_viscosity_time.png"),
             "Paper Fig 9: relative viscosity η_r(t) from the wall shear force (top) and "
             "from the particle stress (middle) for random monolayers of spheres and of "
             "fibers a_r = 2, 4 at several areal fractions; dotted verticals: the end of the "
             "start-up transient (MSER-5). Bottom: fiber alignment ⟨cos 2θ⟩ (1: all along "
             "the flow).")]


def _table(head: list[str], rows: list[list[str]]) -> list[str]:
    return ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)] + [
        "| " + " | ".join(r) + " |" for r in rows]


@section_text_for("suspension_viscosity_time")
def viscosity_time_text(case: dict[str, Any]) -> str:
    """One row a run: the statistics behind the traces."""
    runs = case["data"]["runs"]
    rows = [[_plain(r["a_r"]), f"{r['phi']:g} ({r['phi_actual']:.3f})", str(r["seed"]),
             str(r["n_spheres"]), f"{r['strain']:g}", f"{r['cut_strain']:.3g}",
             f"{r['eta_mean']:.4f} ± {r['eta_sem']:.2g}", f"{r['eta_var']:.2e}",
             f"{r['eta_tau_strain']:.2g}", "yes" if r["eta_plateau"] else "**no**",
             f"{r['eta_s_mean']:.4f} ± {r['eta_s_sem']:.2g}", f"{r['eta_early']:.4f}",
             "–" if r["order"] is None else f"{r['order_start']:+.2f} → {r['order']:+.2f}",
             str(r["retries"]), f"{r['wall_s']:.0f}"] for r in runs]
    lines = ["**Runs.** φ requested (realised); transient cut and run length in strain units; "
             "mean η_r after the cut ± its block-averaged standard error; variance of η_r(t) "
             "after the cut; its integrated correlation time; whether the blocking found a "
             "plateau (if not, the error bar is a lower bound); the stresslet estimate; the "
             "mean over the first two strain units; fiber alignment ⟨cos 2θ⟩ at the start → "
             "after the cut; Δt retries after overlaps; wall time.", ""]
    lines += _table(["body", "φ", "seed", "N", "strain", "cut", "η_r", "var η_r", "τ [strain]",
                     "plateau", "η_r (stresslet)", "η_r (first 2)", "⟨cos 2θ⟩", "retries",
                     "wall s"], rows)
    return "\n".join(lines)


@figure_for("suspension_viscosity_fraction", paper="Fig 10")
def viscosity_fraction(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Fig 10 analogue: η_r against φ per body, with error bars; (η_r − 1)/φ beside it."""
    pts = case["data"]["points"]
    fig, axes = panels(2, 1, width=10.0, height=4.0)
    axes = axes[0]
    for a in _BODIES:
        pp = sorted((p for p in pts if p["a_r"] == a), key=lambda p: p["phi"])
        phi = np.array([p["phi_actual"] for p in pp])
        eta = np.array([p["eta"] for p in pp])
        err = np.array([p["eta_err"] for p in pp])
        eta_s = np.array([p["eta_s"] for p in pp])
        err_s = np.array([p["eta_s_err"] for p in pp])
        line = axes[0].errorbar(phi, eta, yerr=2 * err, marker=_MARK[a], capsize=3,
                                label=f"{_label(a)} (wall force)")
        axes[0].errorbar(phi, eta_s, yerr=2 * err_s, marker=_MARK[a], mfc="none", ls="--",
                         capsize=2, color=line[0].get_color(), alpha=0.7,
                         label=f"{_label(a)} (stresslet)")
        axes[1].errorbar(phi, (eta - 1) / phi, yerr=2 * err / phi, marker=_MARK[a], capsize=3,
                         label=_label(a))
    axes[0].axhline(1.0, color="k", lw=0.5)
    axes[0].set_xlabel("areal fraction φ (paper eq 12) [–]")
    axes[0].set_ylabel(r"relative viscosity $\eta_r$ [–]")
    axes[1].set_xlabel("areal fraction φ [–]")
    axes[1].set_ylabel(r"$(\eta_r - 1)/\phi$, wall force [–]")
    axes[1].set_xlim(left=0)
    fig_legend(fig, axes, ncol=3)
    return [(save_figure(fig, outdir, "suspension_viscosity_fraction.png"),
             "Paper Fig 10: steady relative viscosity against the areal fraction, from the "
             "wall shear force (filled) and the particle stress (open, dashed); bars are 2σ "
             "(block averaging, and seeds where there are several). Right: (η_r − 1)/φ.")]


@section_text_for("suspension_viscosity_fraction")
def viscosity_fraction_text(case: dict[str, Any]) -> str:
    """The numbers of Fig 10 and what they are (cell, volume fraction, dilution)."""
    pts = case["data"]["points"]
    p = case["params"]
    rows = [[_plain(q["a_r"]), f"{q['phi']:g} ({q['phi_actual']:.3f})",
             ", ".join(str(s) for s in q["seeds"]),
             f"{q['eta']:.4f} ± {q['eta_err']:.2g}",
             f"{(q['eta'] - 1) / q['phi_actual']:.3f}",
             f"{q['eta_s']:.4f} ± {q['eta_s_err']:.2g}", f"{q['eta_var']:.2e}",
             f"{q['cut_strain']:.3g}", f"{100 * q['near_wall_fraction']:.0f} %",
             "–" if q["order"] is None else f"{q['order']:+.2f}",
             f"{q['leak']:+.2f}"] for q in sorted(pts, key=lambda q: (q["a_r"], q["phi"]))]
    lines = ["**η_r against φ** (± one standard error; the figure's bars are 2σ).", ""]
    lines += _table(["body", "φ (realised)", "seeds", "η_r (wall force)", "(η_r − 1)/φ",
                     "η_r (stresslet)", "var η_r(t)", "cut [strain]", "near walls",
                     "⟨cos 2θ⟩", "unbalanced wall force"], rows)
    lines += ["", f"Cell: {p.get('cell', '?')}; {p.get('shear rate', '')}; "
              f"{p.get('time step', '')}; {p.get('run length', '')}; repulsion "
              f"{p.get('repulsion', '')}.", "",
              "**What the numbers are.** The areal fraction of a monolayer fixes no volume "
              "fraction: the spheres fill Φ = (4/3)φ/Lz of the slab between the walls "
              "(Φ = φ/6 at Lz = 8), and η_r − 1 scales with 1/Lz (measured with Lz = 16 at "
              "φ = 0.1 in the full suite, `suspension_consistency`). The wall force of this "
              "cell also carries the drag of the pure-fluid layer below the lower wall, which "
              "the particles do not change, so η_r − 1 from the wall force is the particle "
              "stress's × layer/(H + layer) = 1/2 (one sphere: 2.000 exactly); the stresslet "
              "estimate has no such factor. 'Near walls' is the fraction of spheres within "
              "the exact sphere–plane correction (gap < 4a): one such sphere adds 10–17× "
              "the wall-force excess of a sphere at mid-gap, far above the physical "
              "near-wall rise of its stresslet (≈ 1.2×), so at these fractions the "
              "wall-force η_r − 1 is mostly that near-wall excess. 'Unbalanced wall force' "
              "is ½(F_x,lower + F_x,upper) over the excess wall shear force: zero for a "
              "force-free suspension between true walls; here the Ewald cell (k = 0 "
              "omitted) lets momentum pass to the mean pressure gradient."]
    return "\n".join(lines)


@figure_for("suspension_consistency")
def consistency_figures(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Single sphere against height; the dilute limits; the paper's Fig 10 ordering."""
    d = case["data"]
    fig, axes = panels(3, 1, width=13.0, height=4.2)
    axes = axes[0]
    prof = d["profile"]
    y = np.asarray(prof["y"])
    axes[0].plot(y, prof["k"], "o-", ms=3, label="wall force")
    axes[0].plot(y, prof["k_s"], "s--", ms=3, label="particle stress")
    axes[0].axvspan(3.0, 5.0, color="0.92", label="correction tapered")
    axes[0].axvspan(1.0, 3.0, color="0.85", label="exact sphere–plane terms")
    axes[0].set_yscale("log")
    axes[0].set_xlabel("sphere centre height $y/a$, default cell [–]")
    axes[0].set_ylabel(r"one sphere $(\eta_r - 1)/\phi_1$ [–]")
    legend(axes[0], ncol=1)
    for a in _BODIES:
        sb = d["static"][str(a)]
        ph = np.array([p["phi"] for p in sb["points"]])
        k = np.array([p["k"] for p in sb["points"]])
        e = np.array([p["err"] for p in sb["points"]])
        line = axes[1].errorbar(ph, k, yerr=2 * e, marker=_MARK[a], ls="none", capsize=3,
                                label=_label(a))
        col = line[0].get_color()
        axes[1].errorbar([0.0], [sb["k0"]], yerr=[2 * sb["k0_err"]], marker=_MARK[a],
                         mfc="none", color=col, capsize=3)
        axes[1].axhline(d["coefficients"][str(a)]["k_uniform"], color=col, lw=0.8, ls=":")
    for dy in d["dynamic"]:
        ph = [p["phi"] for p in dy["points"]]
        axes[1].errorbar(ph, [p["k"] for p in dy["points"]],
                         yerr=[2 * p["err"] for p in dy["points"]], marker="x", ls="--",
                         capsize=2, label=f"{_plain(dy['a_r'])} sheared (orbit avg. dotted)"
                         if dy["a_r"] > 1 else "spheres sheared")
        if dy["a_r"] > 1:
            axes[1].axhline(dy["k_single"], color="0.4", lw=0.6, ls="-.")
    axes[1].set_xlabel("areal fraction φ, mid-gap band [–]")
    axes[1].set_ylabel(r"$(\eta_r - 1)/\phi$ [–]")
    axes[1].set_xlim(left=-0.002)
    legend(axes[1])
    pts = d["points"]
    for a in _BODIES:
        pp = sorted((p for p in pts if p["a_r"] == a), key=lambda p: p["phi"])
        axes[2].errorbar([p["phi_actual"] for p in pp], [p["eta"] for p in pp],
                         yerr=[2 * p["eta_err"] for p in pp], marker=_MARK[a], capsize=3,
                         label=_label(a))
    axes[2].set_xlabel("areal fraction φ, study [–]")
    axes[2].set_ylabel(r"$\eta_r$, wall force [–]")
    legend(axes[2])
    return [(save_figure(fig, outdir, "suspension_consistency.png"),
             "Left: one free sphere's contribution (η_r − 1)/φ₁ against its height, from the "
             "wall force and from the particle stress (shaded: where the exact sphere–plane "
             "terms act). Middle: dilute band suspensions (bodies ≥ 10a from the planes): "
             "fresh configurations (markers, 2σ bars) with the weighted line's intercept at "
             "φ = 0 (open) against the single body in the same cell (dotted: uniform θ for "
             "fibers); sheared runs (crosses) against the orbit average (dash-dotted). Right: "
             "the study's η_r(φ) per body (the paper's ordering).")]


@section_text_for("suspension_consistency")
def consistency_text(case: dict[str, Any]) -> str:
    """The checks in words and the paper's findings point by point."""
    d = case["data"]
    c = d["coefficients"]
    lines = ["**Single bodies in the default cell** (coefficient (η_r − 1)/φ₁ of one body, "
             "wall force; particle stress in brackets): sphere at mid-gap "
             f"{c['1']['k']:.4f} ({c['1']['k_s']:.4f}); fiber a_r = 2 orbit average "
             f"{c['2']['k']:.4f} ({c['2']['k_s']:.4f}), uniform θ {c['2']['k_uniform']:.4f}; "
             f"a_r = 4 orbit average {c['4']['k']:.4f} ({c['4']['k_s']:.4f}), uniform θ "
             f"{c['4']['k_uniform']:.4f}. A sphere averaged uniformly over the gap: "
             f"{d['k_avg']:.3f} — the near-wall spheres' excess (left panel). Einstein's "
             "coefficient of a monolayer, (5/2)(4/3)/Lz, at the cell's measured shear rate "
             f"({d.get('gamma_ratio', float('nan')):.3f} × 2U/H) is "
             f"{d.get('k_einstein', float('nan')):.4f}: the particle stress of one sphere "
             "at mid-gap matches it, and the wall force gives half (the fluid layer).", ""]
    rows = [[f"{x['fluid_layer']:g}", f"{x['k']:.4f}", f"{x['k_s']:.4f}", f"{x['ratio']:.3f}",
             f"{x['model']:.3f}"] for x in d["dilution"]]
    lines += ["**The wall force is diluted by the fluid layer** (one sphere at mid-gap).", ""]
    lines += _table(["fluid layer", "k (wall force)", "k (stresslet)", "ratio",
                     "(H + layer)/layer"], rows)
    if d.get("depth"):
        dp = d["depth"]
        lines += ["", f"**Depth.** Spheres at φ = 0.1: η_r = {dp['eta_8']:.4f} ± "
                  f"{dp['eta_8_err']:.2g} at Lz = 8, {dp['eta_16']:.4f} ± {dp['eta_16_err']:.2g} "
                  f"at Lz = 16: (η_r − 1) ratio {dp['ratio']:.3f} ± {dp['ratio_err']:.2g} from "
                  f"the wall force, {dp['ratio_stresslet']:.3f} ± {dp['ratio_stresslet_err']:.2g} "
                  "from the particle stress (1/Lz scaling: 0.5). One sphere: "
                  f"{dp['single_mid']:.3f} at mid-gap, {dp['single_near']:.3f} at y = 3 (wall "
                  f"force), {dp['single_mid_stresslet']:.3f} at mid-gap (particle stress)."]
    rows = []
    for m in case["metrics"]:
        if "−z" in m["name"]:
            z = -m["value"]
            kind = "checked" if m["tolerance"] is not None else "information"
            ok = {True: "pass", False: "**FAIL**", None: "–"}[m["passed"]]
            rows.append([m["name"].replace("−z of ", ""), f"{z:+.1f}σ",
                         "yes" if z >= 2 else ("**no**" if z <= -2 else "undecided"), kind, ok])
    if d.get("k_whole_gap_study"):
        kg = d["k_whole_gap_study"]
        lines += ["", "**One body over the whole gap of the study's cell** (θ and height as "
                  "random placement samples them, wall force): " + ", ".join(
                      f"{_plain(int(a))} {v:.3f}" for a, v in kg.items()) + " — against "
                  f"{c['1']['k']:.3f} / {c['2']['k']:.3f} / {c['4']['k']:.3f} at mid-gap in the "
                  "default cell: near the walls every body's excess is the same artifact, so "
                  "the whole-gap order of spheres and fibers is not predicted by the dilute "
                  "limit."]
    lines += ["", "**The paper's findings against the study** (difference in units of its "
              "error bar; agreement needs ≥ +2σ).", ""]
    lines += _table(["comparison", "difference", "agrees with the paper", "kind", "verdict"],
                    rows)
    return "\n".join(lines)


@figure_for("suspension_performance")
def performance_figure(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Step time against the total number of spheres."""
    rows = case["data"]["rows"]
    fig, axes = panels(1, 1, width=7.0, height=3.8)
    ax = axes[0][0]
    for a in (1, 4):
        rr = [r for r in rows if r["a_r"] == a]
        n = np.array([r["n_total"] for r in rr])
        t = np.array([r["time_s"] for r in rr])
        p = np.polyfit(np.log(n), np.log(t), 1)
        line = ax.loglog(n, t, _MARK[a] + "-", label=f"{_label(a)} (slope {p[0]:.2f})")
        if "time_1thread_s" in rr[0]:
            t1 = np.array([r["time_1thread_s"] for r in rr])
            p1 = np.polyfit(np.log(n), np.log(t1), 1)
            ax.loglog(n, t1, _MARK[a] + "--", mfc="none", color=line[0].get_color(),
                      label=f"{_label(a)}, 1 BLAS thread (slope {p1[0]:.2f})")
    ax.axhline(0.5, color="r", lw=0.6, ls="--", label="0.5 s")
    ax.plot([case["data"]["n300"] + 80], [case["data"]["t300"]], "k*", ms=9,
            label="default cell, 300 spheres")
    ax.set_xlabel("spheres in the cell N, walls included [–]")
    ax.set_ylabel("one step (one solve) [s]")
    legend(ax)
    return [(save_figure(fig, outdir, "suspension_performance.png"),
             "Wall time of one lubricated solve (= one AB2 step) of a φ = 0.3 suspension in "
             "wall cells of H = 40 and growing length, against the total number of spheres "
             "(walls included): sd's threading (solid) and BLAS held to one thread (dashed), "
             "with fitted power-law slopes.")]


@section_text_for("suspension_performance")
def performance_text(case: dict[str, Any]) -> str:
    """The timings as a table."""
    rows = [[_plain(r["a_r"]), str(r["n_total"]), str(r["n_mobile"]), f"{r['length']:g}",
             f"{r['time_s']:.3f}", f"{r.get('time_1thread_s', float('nan')):.3f}"]
            for r in case["data"]["rows"]]
    return "\n".join(_table(["body", "N (walls included)", "mobile spheres", "Lx",
                             "one step [s]", "one step, 1 BLAS thread [s]"], rows))


@figure_for("wall_study", paper="Fig 8b")
def dilute_fiber_trace(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Fig 8b analogue: η_r(t) of the single a_r = 4 fiber (the dilute suspension)."""
    runs = [r for r in case["data"]["runs"] if r["a_r"] == 4]
    if not runs:
        return []
    fig, axes = panels(2, 1, width=10.0, height=3.6, sharey=False)
    seen = set()
    for r in runs:
        key = round(r["L2l_actual"], 3)
        if key in seen or len(seen) >= 8:
            continue
        seen.add(key)
        tr = r["trace"]
        lab = f"L/2l = {r['L2l_actual']:.3g}"
        axes[0][0].plot(tr["t"], tr["eta"], label=lab)
        axes[0][1].plot(tr["t"], tr["eta_s"], label=lab)
    axes[0][0].set_title("from the wall shear force")
    axes[0][1].set_title("from the particle stresslet")
    for ax in axes[0]:
        ax.set_xlabel(r"$\dot\gamma t$, nominal $2U/H$ [–]")
        ax.set_ylabel(r"relative viscosity $\eta_r$ [–]")
    legend(axes[0][1])
    return [(save_figure(fig, outdir, "wall_study_eta_trace.png"),
             "Paper Fig 8b: η_r(t) of one a_r = 4 fiber in the cell (φ = 4π/(H·Lx) = "
             "0.004, a perfectly ordered dilute suspension); η_r against θ is in the figure "
             "above (Fig 8a). The paper's Fig 8 used F0 = 0.01, τ = 100, which do not act on a "
             "lone fiber.")]


@section_text_for("suspension_bulk_vs_walls")
def bulk_vs_walls_text(case: dict[str, Any]) -> str:
    """The same suspension in four cells, as a table."""
    lines = ["**What the cell calls the viscosity: one random monolayer, four cells.**", "",
             "| bodies | φ | row cell, wall force | row cell, stresslets | row cell, fluid "
             "layer ×2, wall force | smooth planes | Lees–Edwards bulk |",
             "|---|---|---|---|---|---|---|"]
    for r in case["data"]["rows"]:
        lines.append(f"| {r['bodies']} | {r['phi']:.3f} | {r['rows']['eta_wall']:.4f} | "
                     f"{r['rows']['eta_stresslet']:.4f} | "
                     f"{r['rows_thick_layer']['eta_wall']:.4f} | {r['plane']['eta_wall']:.4f} | "
                     f"{r['bulk']['eta_stresslet']:.4f} |")
    lines += ["", "Between smooth planes the wall-force and stresslet values are one number "
              "(checked). The row cell's wall-force value moves with its pure-fluid layer, "
              "which a property of the suspension cannot do: the leaky rows share the stress "
              "with the layer, and near-wall spheres add the unbalanced momentum of the exact "
              "sphere–plane terms."]
    return "\n".join(lines)
