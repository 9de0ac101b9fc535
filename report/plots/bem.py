"""Report figures and prose for the 3D boundary-integral reference (``bem_*`` cases).

The "SD against BEM" section is the text and figures of the ``bem_sd_chains`` case: the
relative error of SD (far-field only and lubricated) in the rotation period and in Ω(θ=0)
against BEM, as a function of the gap s − 2 and of the number of spheres N.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np

from report.figures import figure_for, save_figure, section_text_for
from report.style import legend, panels


@figure_for("bem_sphere")
def sphere_convergence(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """|relative error| of the sphere quantities against the number of unknowns."""
    rows = case["data"]["table"]
    fig, axes = panels(1, 1, width=6.4, height=4.0)
    ax = axes[0][0]
    for q in dict.fromkeys(r["quantity"] for r in rows):
        s = [r for r in rows if r["quantity"] == q]
        n = np.array([r["n_unknowns"] for r in s], float)
        e = np.abs([r["rel_error"] for r in s])
        ax.loglog(n, e, "o-", label=q)
    n = np.array([300.0, 2500.0])
    ax.loglog(n, 4e-4 * (n / 300.0) ** -2.0, "k--", lw=0.8, label="∝ N⁻² = h⁴")
    ax.set_xlabel("unknowns (z-symmetric half) [–]")
    ax.set_ylabel("|relative error| [–]")
    legend(ax)
    ax.set_title("BEM sphere: mesh convergence")
    return [(save_figure(fig, outdir, "bem_sphere_convergence.png"),
             "Relative error of the BEM sphere (drag, torque, free spin, stresslet) against "
             "the number of unknowns: O(h⁴).")]


def _sd_rows(case: dict[str, Any]) -> list[dict[str, Any]]:
    return case["data"]["rows"]


@figure_for("bem_sd_chains")
def sd_vs_bem(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """SD period and Ω(0) errors against the gap, one line per N."""
    rows = _sd_rows(case)
    Ns = sorted({r["N"] for r in rows})
    out = []
    for key, title, fname in (("T", "period γ̇T", "bem_sd_period_error.png"),
                              ("om0", "Ω(θ = 0)", "bem_sd_omega0_error.png")):
        fig, axes = panels(2, 1, width=10.0, height=3.6, sharey=True)
        for i, n in enumerate(Ns):
            s = sorted((r for r in rows if r["N"] == n), key=lambda r: r["gap"])
            gap = np.array([r["gap"] for r in s])
            if key == "T":
                ref = np.array([r["T_bem"] for r in s])
                lub = np.array([r["T_sd_lub"] for r in s]) / ref - 1
                ff = np.array([r["T_sd_ff"] for r in s]) / ref - 1
            else:
                ref = np.array([r["bem"][0] for r in s])
                lub = np.array([r["sd_lub"][0] for r in s]) / ref - 1
                ff = np.array([r["sd_ff"][0] for r in s]) / ref - 1
            c = plt.get_cmap("viridis")(i / max(1, len(Ns) - 1) * 0.9)
            axes[0][0].semilogx(gap, 100 * lub, "o-", color=c, label=f"N = {n}")
            axes[0][1].semilogx(gap, 100 * ff, "s--", color=c, label=f"N = {n}")
        for ax, what in zip(axes[0], ("with lubrication", "far field only"), strict=True):
            ax.axhline(0.0, color="k", lw=0.6)
            ax.set_xlabel("gap s − 2 [a]")
            ax.set_title(f"SD {what} against BEM: {title}")
        axes[0][0].set_ylabel(f"SD error in {title} vs BEM [%]")
        legend(axes[0][1])
        out.append((save_figure(fig, outdir, fname),
                    f"Signed relative error of SD in {title} against the extrapolated BEM "
                    "reference for straight rigid chains in unbounded shear, against the gap; "
                    "solid: with lubrication, dashed: far-field FTS only."))
    return out


@section_text_for("bem_sd_chains")
def sd_vs_bem_text(case: dict[str, Any]) -> str:
    """The SD-against-BEM table (period and Ω(0) errors, percent)."""
    rows = sorted(_sd_rows(case), key=lambda r: (r["N"], r["s"]))
    lines = ["| N | s | BEM Ω(0) | BEM Ω(π/4) | BEM Ω(π/2) | BEM γ̇T | SD lub ΔT | "
             "SD far ΔT | SD lub ΔΩ(0) | SD far ΔΩ(0) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        b = r["bem"]
        lines.append(
            f"| {r['N']} | {r['s']:g} | {b[0]:.6f} | {b[1]:.6f} | {b[2]:.6f} | "
            f"{r['T_bem']:.4f} | {100 * (r['T_sd_lub'] / r['T_bem'] - 1):+.2f}% | "
            f"{100 * (r['T_sd_ff'] / r['T_bem'] - 1):+.2f}% | "
            f"{100 * (r['sd_lub'][0] / b[0] - 1):+.2f}% | "
            f"{100 * (r['sd_ff'][0] / b[0] - 1):+.2f}% |")
    return (
        "**SD against BEM.**  Rigid straight chains in unbounded shear: the BEM reference "
        "(single-layer boundary integrals, quadratic meshes graded into the gaps, Richardson-"
        "extrapolated over three mesh levels; accuracy ≤ 1e-3, checked by Ω(π/4) = −1/2 and "
        "by the exact doublet for N = 2) against SD far-field-only and SD with lubrication. "
        "Period γ̇T = 2π/√|Ω(0) Ω(π/2)| (Jeffery form, exact for a body of revolution).\n\n"
        + "\n".join(lines)
    )
