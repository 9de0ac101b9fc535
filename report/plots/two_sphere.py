"""Figures for the two-sphere cases (errors of the resistance functions, doublet Omega)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from report.figures import figure_for  # noqa: E402


@figure_for("two_sphere_resistance")
def resistance_errors(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Floored relative error of each function against tables A and B vs s - 2 (log-log)."""
    d = case["data"]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, key, skey, title in (
        (axes[0], "err_A", "s_A", "table A"),
        (axes[1], "err_B", "s_B", "table B"),
    ):
        s = np.asarray(d[skey])
        status = d.get("status" + key[3:], {})
        for name, err in d[key].items():
            e = np.maximum(np.asarray(err, dtype=float), 1e-12)
            (line,) = ax.loglog(s - 2.0, e, ".-", lw=0.7, ms=3, label=name)
            st = np.asarray(status.get(name, ["checked"] * len(s)))
            off = st != "checked"
            if off.any():  # set aside by the exact solution, or unverified: open circles
                ax.loglog(s[off] - 2.0, e[off], "o", mfc="none", ms=5, color=line.get_color())
        ax.axhline(1e-3, color="k", ls="--", lw=1)
        ax.set_xlabel("s - 2")
        ax.set_title(title)
    axes[0].set_ylabel("|F - F_ref| / max(|F_ref|, 0.1)")
    axes[1].legend(fontsize=6, ncol=2, loc="lower left")
    fig.tight_layout()
    name = "two_sphere_resistance_errors.png"
    fig.savefig(outdir / name, dpi=130)
    plt.close(fig)
    return [
        (
            name,
            "Error of sd's 22 two-sphere resistance functions (solver path) against the "
            "shared tables A and B. Open circles: entries not used as a check (A, B, C "
            "functions: the table is off the exact bispherical solution by > 1e-3; G, H, M: "
            "the two tables do not confirm each other to 1e-4). Dashed: tolerance 1e-3.",
        )
    ]


@figure_for("rigid_doublet")
def doublet_omega(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """SD doublet rotation rate vs the table-based reference."""
    d = case["data"]
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    ax.plot(d["theta_ref"], d["omega_ref"], "-", label="reference (tables)")
    ax.plot(d["theta"], d["omega_sd"], "o", label="SD with lubrication")
    ax.set_xlabel("theta")
    ax.set_ylabel("dtheta/dt / gamma_dot")
    ax.legend()
    fig.tight_layout()
    name = "rigid_doublet_omega.png"
    fig.savefig(outdir / name, dpi=130)
    plt.close(fig)
    return [(name, "Rotation rate of two touching spheres in simple shear.")]


@figure_for("free_pair_shear")
def pair_trajectory(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """SD relative trajectory vs Batchelor & Green."""
    d = case["data"]
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(d["x_ref"], d["y_ref"], "-", label="Batchelor & Green (tables)")
    ax.plot(d["x_sd"], d["y_sd"], "--", label="SD with lubrication")
    ax.set_xlabel("x2 - x1")
    ax.set_ylabel("y2 - y1")
    ax.set_aspect("equal")
    ax.legend(fontsize=8)
    fig.tight_layout()
    name = "free_pair_trajectory.png"
    fig.savefig(outdir / name, dpi=130)
    plt.close(fig)
    return [(name, "Relative trajectory of two free spheres in simple shear.")]


@figure_for("bispherical_two_sphere")
def bispherical_errors(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """sd vs the exact bispherical functions; sphere-plane functions; truncation study."""
    d = case["data"]
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    s = np.asarray(d["s"])
    ax = axes[0]
    for name, err in d["block_err"].items():
        ax.loglog(s - 2.0, np.maximum(np.asarray(err, dtype=float), 1e-17), ".-", lw=0.7, ms=3,
                  label=name)  # fmt: skip
    ax.axhline(case["params"].get("tol", 1e-5), color="k", ls="--", lw=1)
    ax.set_xlabel("s - 2")
    ax.set_ylabel("|F_sd - F_exact| / max(|F11|, |F12|)")
    ax.set_title("sd vs exact (bispherical)")
    ax.legend(fontsize=6, ncol=2, loc="lower left")
    ax = axes[1]
    delta = np.asarray(d["plane_delta"])
    for name in ("Ft", "Tt", "Fr", "Tr", "Fs", "Ts", "Tn"):
        ax.semilogx(delta, d["plane"][name], "-", lw=1, label=name)
    alpha = np.asarray(d.get("plane_table_alpha", []), dtype=float)
    if alpha.size:
        for x in np.cosh(alpha) - 1.0:
            ax.axvline(x, color="0.85", lw=0.6, zorder=0)
    ax.set_xlabel("gap delta / a")
    ax.set_title("sphere-plane (GCB conventions); grey: table rows")
    ax.legend(fontsize=7, ncol=2)
    ax = axes[2]
    for kind, st in d["truncation"].items():
        ax.loglog(st["gap"], np.maximum(np.asarray(st["max_rel_change"], dtype=float), 1e-17),
                  "o-", label=f"{kind} (N vs 2N)")  # fmt: skip
    ax.axhline(1e-8, color="k", ls="--", lw=1)
    ax.set_xlabel("gap / a")
    ax.set_ylabel("max relative change")
    ax.set_title("truncation study")
    ax.legend(fontsize=7)
    fig.tight_layout()
    name = "bispherical_two_sphere.png"
    fig.savefig(outdir / name, dpi=130)
    plt.close(fig)
    return [
        (
            name,
            "Left: error of sd's ten A, B, C two-sphere functions against the exact bispherical "
            "solution (dashed: tolerance 1e-5). Middle: sphere-plane resistance functions "
            "(Goldman, Cox & Brenner 1967 conventions; Tn: rotation about the normal). Right: "
            "change of every function when the truncation N is doubled (dashed: 1e-8).",
        )
    ]
