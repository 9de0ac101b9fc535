"""Figures for the two-sphere cases (errors of the resistance functions, doublet Omega)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from report.figures import figure_for
from report.style import legend, panels, save_figure


@figure_for("two_sphere_resistance")
def resistance_errors(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Floored relative error of each function against tables A and B vs s − 2 (log–log).

    The 22 functions are split by family (A/B/C: force and torque; G/H: stresslet from
    motion; M: stresslet from strain) so that no panel has more than eight series.
    """
    d = case["data"]
    groups = (("A, B", "AB"), ("C", "C"), ("G, H", "GH"), ("M", "M"))
    names = list(d["err_A"])
    fams = [[n for n in names if n[1:2] in letters] for _, letters in groups]
    rest = [n for n in names if not any(n in f for f in fams)]
    if rest:
        fams[-1] += rest
    out = []
    for key, skey, title in (("err_A", "s_A", "table A"), ("err_B", "s_B", "table B")):
        s = np.asarray(d[skey])
        status = d.get("status" + key[3:], {})
        fig, axes = panels(len(groups), 1, width=12.0, height=3.2, sharey=True)
        for ax, (gname, _), fam in zip(axes[0], groups, fams, strict=True):
            for name in fam[:8]:
                e = np.maximum(np.asarray(d[key][name], dtype=float), 1e-12)
                (line,) = ax.loglog(s - 2.0, e, ".-", lw=0.7, ms=3, label=name)
                st = np.asarray(status.get(name, ["checked"] * len(s)))
                off = st != "checked"
                if off.any():  # set aside by the exact solution, or unverified: open circles
                    ax.loglog(s[off] - 2.0, e[off], "o", mfc="none", ms=5,
                              color=line.get_color())
            ax.axhline(1e-3, color="k", ls="--", lw=1)
            ax.set_xlabel("gap s − 2 [a]")
            ax.set_title(f"{title}: {gname} functions")
            ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.25), ncol=2, fontsize=6.5)
        axes[0][0].set_ylabel("|F − F_ref|/max(|F_ref|, 0.1) [–]")
        name = f"two_sphere_resistance_errors_{key[-1]}.png"
        out.append((save_figure(fig, outdir, name),
                    f"Error of sd's two-sphere resistance functions (solver path) against "
                    f"the shared {title}, one panel per family. Open circles: entries not "
                    "used as a check (A, B, C functions: the table is off the exact "
                    "bispherical solution by > 1e-3; G, H, M: the two tables do not confirm "
                    "each other to 1e-4). Dashed: tolerance 1e-3."))
    return out


@figure_for("rigid_doublet")
def doublet_omega(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """SD doublet rotation rate vs the table-based reference."""
    d = case["data"]
    fig, axes = panels(1, 1, width=6.4, height=3.4)
    ax = axes[0][0]
    ax.plot(d["theta_ref"], d["omega_ref"], "-", label="reference (tables)")
    ax.plot(d["theta"], d["omega_sd"], "o", label="SD with lubrication")
    ax.set_xlabel("θ [rad]")
    ax.set_ylabel("dθ/dt / γ̇ [–]")
    legend(ax)
    return [(save_figure(fig, outdir, "rigid_doublet_omega.png"),
             "Rotation rate of two touching spheres in simple shear.")]


@figure_for("free_pair_shear")
def pair_trajectory(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """SD relative trajectory vs Batchelor & Green (aspect free: y is stretched)."""
    d = case["data"]
    fig, axes = panels(1, 1, width=7.0, height=3.2)
    ax = axes[0][0]
    ax.plot(d["x_ref"], d["y_ref"], "-", label="Batchelor & Green (tables)")
    ax.plot(d["x_sd"], d["y_sd"], "--", label="SD with lubrication")
    ax.set_xlabel("x₂ − x₁ [a]")
    ax.set_ylabel("y₂ − y₁ [a]")
    legend(ax)
    return [(save_figure(fig, outdir, "free_pair_trajectory.png"),
             "Relative trajectory of two free spheres in simple shear (y stretched: the "
             "axes are not to scale).")]


@figure_for("bispherical_two_sphere")
def bispherical_errors(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """sd vs the exact bispherical functions; sphere-plane functions; truncation study."""
    d = case["data"]
    fig, axes = panels(2, 2, width=10.0, height=8.0)
    axes = axes.ravel()
    s = np.asarray(d["s"])
    names = list(d["block_err"])
    for ax, fam, title in ((axes[0], "AB", "A, B"), (axes[1], "C", "C")):
        for name in (n for n in names if n[1:2] in fam):
            ax.loglog(s - 2.0, np.maximum(np.asarray(d["block_err"][name], dtype=float), 1e-17),
                      ".-", lw=0.7, ms=3, label=name)
        ax.axhline(case["params"].get("tol", 1e-5), color="k", ls="--", lw=1)
        ax.set_xlabel("gap s − 2 [a]")
        ax.set_ylabel("|F_sd − F_exact|/max(|F11|, |F12|) [–]")
        ax.set_title(f"sd vs exact (bispherical): {title} functions")
        legend(ax)
    ax = axes[2]
    delta = np.asarray(d["plane_delta"])
    for name in ("Ft", "Tt", "Fr", "Tr", "Fs", "Ts", "Tn"):
        ax.semilogx(delta, d["plane"][name], "-", lw=1, label=name)
    alpha = np.asarray(d.get("plane_table_alpha", []), dtype=float)
    if alpha.size:
        for x in np.cosh(alpha) - 1.0:
            ax.axvline(x, color="0.85", lw=0.6, zorder=0)
    ax.set_xlabel("gap δ/a [–]")
    ax.set_ylabel("resistance function (GCB normalisation) [–]")
    ax.set_title("sphere–plane; grey: table rows")
    legend(ax)
    ax = axes[3]
    for kind, st in d["truncation"].items():
        ax.loglog(st["gap"], np.maximum(np.asarray(st["max_rel_change"], dtype=float), 1e-17),
                  "o-", label=f"{kind} (N vs 2N)")
    ax.axhline(1e-8, color="k", ls="--", lw=1)
    ax.set_xlabel("gap [a]")
    ax.set_ylabel("max relative change [–]")
    ax.set_title("truncation study")
    legend(ax)
    name = save_figure(fig, outdir, "bispherical_two_sphere.png")
    return [
        (
            name,
            "Top: error of sd's ten A, B, C two-sphere functions against the exact bispherical "
            "solution (dashed: tolerance 1e-5). Bottom left: sphere-plane resistance functions "
            "(Goldman, Cox & Brenner 1967 conventions; Tn: rotation about the normal). Bottom "
            "right: change of every function when the truncation N is doubled (dashed: 1e-8).",
        )
    ]
