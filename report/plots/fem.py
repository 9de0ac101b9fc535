"""Report figures and prose for the 2D finite-element reference cases (``fem_*``)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from report.figures import figure_for, save_figure, section_text_for
from report.style import legend, panels

_save = save_figure


def _lab(th: float) -> str:
    return "θ=0" if th == 0 else "θ=π/2"


@figure_for("fem_jeffery_ellipse")
def jeffery_confinement(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """|Ω/Ω_J − 1| against b/H (log–log) with the (b/H)² guide."""
    rows = case["data"]["table"]
    fig, axes = panels(1, 1, width=6.4, height=4.0)
    ax = axes[0][0]
    for r in sorted({t["r"] for t in rows}):
        for th in sorted({t["theta"] for t in rows}):
            s = [t for t in rows if t["r"] == r and t["theta"] == th]
            h = np.array([1.0 / t["H_over_b"] for t in s])
            e = np.array([abs(t["rel_error"]) for t in s])
            ax.loglog(h, e, "o-", label=f"r={r:g}, {_lab(th)}")
    h = np.array([1 / 160, 1 / 10])
    ax.loglog(h, 8 * h**2, "k--", lw=0.8, label="∝ (b/H)²")
    ax.set_xlabel("confinement b/H (b = half-length) [–]")
    ax.set_ylabel("|Ω/Ω_Jeffery − 1| [–]")
    legend(ax)
    ax.set_title("Ellipse at mid-channel: confinement error")
    return [(_save(fig, outdir, "fem_jeffery_confinement.png"),
             "Relative deviation of the FEM ellipse's Ω from 2D Jeffery at mid-channel "
             "against b/H: the confinement error falls as (b/H)².")]


@figure_for("fem_mesh_convergence")
def mesh_convergence(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Ω error against the number of DOFs."""
    rows = case["data"]["table"]
    fig, axes = panels(1, 1, width=6.4, height=4.0)
    ax = axes[0][0]
    for r in sorted({t["r"] for t in rows}):
        for th in sorted({t["theta"] for t in rows}):
            s = [t for t in rows if t["r"] == r and t["theta"] == th][:-1]
            n = np.array([t["n_dofs"] for t in s], dtype=float)
            e = np.array([abs(t["err_vs_richardson"]) for t in s])
            ax.loglog(n, e, "o-", label=f"r={r:g}, {_lab(th)}")
    n = np.array([3e3, 1e5])
    ax.loglog(n, 3e-4 * (n / 3e3) ** -2.0, "k--", lw=0.8, label="∝ N⁻² = h⁴")
    ax.set_xlabel("unknowns N [–]")
    ax.set_ylabel("|Ω − Ω_Richardson| [γ̇]")
    legend(ax)
    ax.set_title("Mesh convergence of the reaction torque")
    return [(_save(fig, outdir, "fem_mesh_convergence.png"),
             "Error of Ω against the number of unknowns (levels √2 apart in h): O(h⁴).")]


@figure_for("fem_long_vs_periodic")
def long_vs_periodic(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Periodic-minus-long differences against the cell length."""
    d = case["data"]
    L = np.array(d["L"])
    fig, axes = panels(1, 1, width=6.4, height=4.0)
    ax = axes[0][0]
    for k, lab in (("dOmega", "ΔΩ"), ("dU", "ΔU"), ("dV", "ΔV")):
        ax.loglog(L, np.abs(d[k]), "o-", label=f"|{lab}|")
    ax.loglog(L, np.abs(d["dOmega"][0]) * L[0] / L, "k--", lw=0.8, label="∝ 1/L")
    ax.set_xlabel("periodic cell length L [half-lengths]")
    ax.set_ylabel("|periodic − long channel| [γ̇ or γ̇b]")
    legend(ax)
    ax.set_title("Far-field models: ellipse r=4, y=2, H=10, θ=π/4")
    return [(_save(fig, outdir, "fem_long_vs_periodic.png"),
             "Difference between the periodic cell and the long channel decays as 1/L.")]


@figure_for("fem_period_table")
def period_table(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Ω(θ) tables at mid-channel against the Jeffery law of each body's r_e."""
    fig, axes = panels(1, 1, width=6.4, height=4.0)
    ax = axes[0][0]
    th = np.linspace(0, math.pi, 200)
    for sh, d in case["data"].items():
        ax.plot(np.degrees(d["theta"]), d["Omega"], "o", ms=3,
                label=f"{sh} (r_e={d['r_e']:.3f})")
        r2 = d["r_e"] ** 2
        ax.plot(np.degrees(th), -(r2 * np.sin(th) ** 2 + np.cos(th) ** 2) / (r2 + 1), "k-",
                lw=0.6)
    ax.set_xlabel("θ [deg]")
    ax.set_ylabel("Ω = dθ/dt [γ̇]")
    legend(ax)
    ax.set_title("36-angle tables, H = 160 half-lengths")
    return [(_save(fig, outdir, "fem_period_table.png"),
             "FEM Ω(θ) (dots) and the Jeffery law with the fitted r_e (lines).")]


@figure_for("fem_near_wall")
def near_wall(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """2D analogues of paper Figs 4, 5 (oscillation), 6 and 7."""
    rows = case["data"]["rows"]
    out = []
    fig, axes = panels(1, 1, width=6.4, height=4.0)
    ax = axes[0][0]
    for ar in sorted({r["a_r"] for r in rows}):
        s = [r for r in rows if r["a_r"] == ar]
        ax.plot([r["L_over_2l"] for r in s], [r["period"] for r in s], "o-", label=f"a_r={ar}")
    ax.set_xlabel("L/2l (centroid height/body length) [–]")
    ax.set_ylabel("period γ̇T (fixed centroid height) [–]")
    legend(ax)
    ax.set_title("Disc chains near a wall (H = 40 disc radii)")
    out.append((_save(fig, outdir, "fem_near_wall_period.png"),
                "Period against L/2l (2D analogue of paper Fig 4)."))
    for key, ylab, name, cap in (
        ("lift_bottom", "lift on the lower wall F_y [μγ̇b]", "fem_near_wall_lift.png",
         "Body-induced lift on the lower wall against θ (2D analogue of Fig 6)."),
        ("torque_bottom", "torque on the lower wall (local) [μγ̇b²]",
         "fem_near_wall_torque.png",
         "Moment about the centroid of the body-induced lower-wall traction, without the "
         "far-field pressure plateau ±Δp/2 (2D analogue of Fig 7)."),
        ("V", "centroid drift velocity V [γ̇b]", "fem_near_wall_V.png",
         "Drift velocity V(θ) normal to the wall (pole vaulting, Fig 5)."),
    ):
        fig, axes = panels(1, 1, width=6.4, height=4.0)
        ax = axes[0][0]
        for r in rows:
            if r["L_over_2l"] == min(x["L_over_2l"] for x in rows if x["a_r"] == r["a_r"]):
                ax.plot(np.degrees(r["theta"]), r[key], "o-", ms=3,
                        label=f"a_r={r['a_r']}, L/2l={r['L_over_2l']}")
        ax.set_xlabel("θ [deg]")
        ax.set_ylabel(ylab)
        legend(ax)
        out.append((_save(fig, outdir, name), cap))
    return out


@figure_for("fem_sd_comparison")
def sd_comparison(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Equivalent aspect ratios of the FEM bodies and the SD chains against a_r."""
    d = case["data"]
    fig, axes = panels(1, 1, width=6.4, height=4.0)
    ax = axes[0][0]
    for sh in ("ellipse", "stadium", "disc_chain"):
        s = [r for r in d["fem"] if r["shape"] == sh]
        ax.plot([r["a_r"] for r in s], [r["r_e"] for r in s], "o-", label=f"FEM 2D {sh}")
    if d.get("sd"):
        ax.plot([r["a_r"] for r in d["sd"]], [r["r_e"] for r in d["sd"]], "s-",
                label="SD 3D sphere chain")
        ax.plot([r["a_r"] for r in d["sd"]], [r["r_e_harris_pitman"] for r in d["sd"]],
                "k--", label="Harris-Pitman 1.14 a_r^0.844")
    ax.set_xlabel("aspect ratio a_r [–]")
    ax.set_ylabel("equivalent Jeffery r_e [–]")
    legend(ax)
    return [(_save(fig, outdir, "fem_sd_comparison.png"),
             "Equivalent aspect ratio from the period, far from walls: 2D FEM bodies "
             "(H → ∞) and 3D SD chains (unbounded).")]


@section_text_for("fem_sd_comparison")
def sd_comparison_text(case: dict[str, Any]) -> str:
    """What a 2D body can and cannot tell about a 3D monolayer."""
    d = case["data"]
    lines = ["| body | a_r | r_e | period γ̇T |", "|---|---|---|---|"]
    for r in d["fem"]:
        lines.append(f"| FEM 2D {r['shape']} | {r['a_r']} | {r['r_e']:.4f} | "
                     f"{r['period']:.4f} |")
    for r in d.get("sd", []):
        lines.append(f"| SD 3D chain | {r['a_r']} | {r['r_e']:.4f} | {r['period']:.4f} "
                     f"(HP: {r['period_harris_pitman']:.4f}) |")
    if d.get("sd_status") and d["sd_status"] != "ok":
        lines.append(f"\n_SD side: {d['sd_status']}_")
    return (
        "**2D FEM reference vs 3D SD.**  Both solvers meet their analytic limits far from "
        "walls: the FEM ellipse reproduces 2D Jeffery (r_e = r), the SD chains are compared "
        "with 3D Jeffery using Harris–Pitman r_e.  Stadium and disc chain follow the "
        "Jeffery form exactly in 2D (Bretherton) with the r_e shown.\n\n"
        + "\n".join(lines)
        + "\n\n*What a 2D body can tell about a 3D monolayer:* the symmetry structure "
        "(Ω(π−θ) = Ω(θ), V(π−θ) = −V(θ)), the sign and θ-dependence of the wall effects "
        "(slower rotation and a longer period near the wall, pole-vaulting drift V(θ), the "
        "θ of the extreme lift and torque), and convergence trends against L/2l and H.  "
        "*What it cannot tell:* the magnitudes.  A 2D body is an infinite cylinder along z: "
        "its disturbance decays as 1/r (stresslet) instead of 1/r², so wall and "
        "confinement effects are much stronger and longer-ranged ((b/H)² corrections with "
        "large coefficients), the 2D r_e of a disc chain is not the 3D r_e of a sphere "
        "chain (no flow around the body in z, and a 2D disc chain has no gaps between "
        "spheres), and (Stokes paradox) the 2D translational resistance depends only "
        "logarithmically on the distance to the walls, so the wall-induced coupling of "
        "translation and rotation is far stronger than for a sphere chain.  The FEM "
        "numbers are therefore a validated qualitative reference for the SD wall study, "
        "and a quantitative check only of each solver against its own analytic limit.\n"
    )


@section_text_for("fem_long_vs_periodic")
def long_vs_periodic_text(case: dict[str, Any]) -> str:
    """Explain the far-field difference."""
    m = {x["name"]: x["value"] for x in case["metrics"]}
    return (
        "The long channel (Couette profile on the ends: no net disturbance flux, the body "
        "raises a pressure difference Δp between the ends) and the periodic cell (zero "
        "mean pressure gradient: the jump Δp is returned by a back-flow along the cell) "
        "differ at O(H/L): the measured slope is "
        f"{m.get('slope d log|ΔΩ| / d log L', float('nan')):.3f}, and at the default "
        f"length L = 2(1+3H) the relative Ω difference is "
        f"{m.get('ΔΩ at L = 2(1+3H) = 62 (rel.)', float('nan')):.2e}.  Wall torques "
        "about the centroid include the moment of the far-field pressure plateau "
        "(∝ Δp L²); the long channel's ``*_local`` torques remove it.\n"
    )
