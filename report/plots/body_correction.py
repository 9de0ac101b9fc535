"""Report tables and figures of the one-body correction (``body_correction_bem``,
``body_correction_effect``): "SD pairwise" beside "SD + exact body"."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from report.figures import figure_for, save_figure, section_text_for
from report.style import legend, panels

_LABEL = {"exact": "SD + exact body", "none": "SD pairwise", "no_intra": "no intra-body pairs",
          "nearest": "adjacent pairs only"}


@figure_for("body_correction_bem")
def correction_vs_bem(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """|ε_T| against N at s = 2.05 for each mode."""
    rows = [r for r in case["data"]["rows"] if abs(r["s"] - 2.05) < 1e-9]
    fig, axes = panels(1, 1, width=6.4, height=4.0)
    ax = axes[0][0]
    n = np.array([r["N"] for r in rows])
    for mode in ("none", "nearest", "no_intra", "exact"):
        e = np.abs([r[mode]["eps_T"] for r in rows])
        ax.semilogy(n, np.maximum(e, 1e-7), "o-", label=_LABEL[mode])
    ax.axhline(2e-3, color="k", ls="--", lw=0.8, label="issue bound 0.2 %")
    ax.set_xlabel("spheres in the chain N [–]")
    ax.set_ylabel("|T_SD / T_BEM − 1| [–]")
    ax.set_title("Free chains at s = 2.05 against the BEM")
    legend(ax)
    return [(save_figure(fig, outdir, "body_correction_bem.png"),
             "Period error of free rigid chains (s = 2.05) against the 3D BEM for each "
             "`body_correction` mode: the exact-body correction sits at the BEM's own "
             "accuracy (~1e-5); pairwise SD over-counts by up to 3.2 %.")]


@section_text_for("body_correction_effect")
def before_after(case: dict[str, Any]) -> str:
    """The before/after tables in Markdown."""
    d = case["data"]
    out = ["**The Jeffery table (free touching chains, unbounded shear).** Period γ̇T and "
           "equivalent aspect ratio r_e, SD pairwise vs SD + exact body, beside "
           "Harris–Pitman (the paper's r_e = 1.14 a_r^0.844):", "",
           "| a_r | γ̇T pairwise | γ̇T exact body | change | r_e pairwise | r_e exact body "
           "| γ̇T Harris–Pitman | ⟨S_xy⟩ pairwise | ⟨S_xy⟩ exact body |",
           "|---|---|---|---|---|---|---|---|---|"]
    for r in d["jeffery"]:
        a, b = r["none"], r["exact"]
        out.append(f"| {r['a_r']} | {a['T']:.3f} | {b['T']:.3f} | {b['T'] / a['T'] - 1:+.2%} "
                   f"| {a['r_e']:.3f} | {b['r_e']:.3f} | {r['T_harris_pitman']:.3f} "
                   f"| {a['S_xy']:.2f} | {b['S_xy']:.2f} |")
    out += ["", "⟨S_xy⟩ is the orbit-averaged particle stresslet of the free chain "
            "(γ̇ = 1): the dilute monolayer's intrinsic-viscosity numerator (a sphere: "
            "20π/3 = 20.94).", "",
            "**Near a wall, chain held at centroid height (L/2l)·2l** (period over θ ∈ [0, π] "
            "at fixed height; one smooth plane, and the paper's row cell with H = 40):", "",
            "| cell | a_r | L/2l | γ̇T pairwise | γ̇T exact body | change |",
            "|---|---|---|---|---|---|"]
    for r in d["near_wall"]:
        out.append(f"| {r['cell']} | {r['a_r']} | {r['L2l']:g} | {r['none']:.3f} | "
                   f"{r['exact']:.3f} | {r['exact'] / r['none'] - 1:+.2%} |")
    if d.get("suspensions"):
        out += ["", f"**Suspensions between the paper's row walls** (the study's "
                f"{d.get('suspension_size', '')} grid, one run per row; η_r from the wall "
                "shear force and from the particle stress, ± the blocking error bar):", "",
                "| a_r | φ | seed | η_r pairwise | η_r exact body | η_S pairwise "
                "| η_S exact body |", "|---|---|---|---|---|---|---|"]
        for r in d["suspensions"]:
            a, b = r["none"], r["exact"]
            out.append(f"| {r['a_r']} | {r['phi']:g} | {r['seed']} | {a['eta']:.4f} ± "
                       f"{a['eta_err']:.4f} | {b['eta']:.4f} ± {b['eta_err']:.4f} | "
                       f"{a['eta_s']:.4f} ± {a['eta_s_err']:.4f} | {b['eta_s']:.4f} ± "
                       f"{b['eta_s_err']:.4f} |")
    return "\n".join(out)


@section_text_for("two_fibers_bem")
def two_fibers_table(case: dict[str, Any]) -> str:
    """Two fibers side by side: SD pairwise and SD + exact body against the BEM."""
    d = case["data"]
    out = ["**Two fibers side by side (N = 3, s = 2.05) against the BEM**: relative errors "
           "of body 0's Ω and of its centroid velocity (U along the flow at θ = 0, V across it "
           "at θ = π/2):", "",
           "| gap | θ | Ω BEM | ε_Ω pairwise | ε_Ω exact body | velocity | ε pairwise "
           "| ε exact body |", "|---|---|---|---|---|---|---|---|"]
    for r in d["rows"]:
        q = "U" if "U" in r else "V"
        th = "0" if r["theta"] < 0.1 else "π/2"
        out.append(f"| {r['gap']:g} | {th} | {r['omega']['bem']:.6f} | "
                   f"{r['omega']['eps_none']:+.3%} | {r['omega']['eps_exact']:+.3%} | {q} = "
                   f"{r[q]['bem']:.5f} | {r[q]['eps_none']:+.3%} | {r[q]['eps_exact']:+.3%} |")
    worse = d.get("not_smaller") or []
    out += ["", "The corrected error is smaller than the pairwise one everywhere." if not worse
            else "Not smaller with the correction: " + ", ".join(worse) + "."]
    return "\n".join(out)
