"""Figures for the Ewald cases (ewald_hasimoto, ewald_splitting, zick_homsy,
performance_ewald)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib.ticker
import numpy as np

from report.figures import figure_for
from report.style import legend, panels, save_figure


@figure_for("ewald_hasimoto")
def hasimoto(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Self mobilities of a simple cubic array against L, and their errors."""
    d = case["data"]
    L = np.asarray(d["L"])
    fig, axes = panels(2, 1, width=10.0, height=3.6)
    ax, ax2 = axes[0]
    ax.plot(L, d["translational"], "ko", label=r"Ewald $6\pi U/F$")
    Lf = np.geomspace(L.min(), L.max(), 200)
    ax.plot(
        Lf,
        1 - 2.837297479 / Lf + (4 * np.pi / 3) / Lf**3,
        "r-",
        label=r"Hasimoto $1-2.8373/L+4\pi/3L^3$",
    )
    ax.plot(L, d["rotational"], "bs", label=r"Ewald $8\pi\Omega/T$")
    ax.plot(Lf, 1 - (4 * np.pi / 3) / Lf**3, "b--", label=r"$1-\phi$")
    ax.set_xscale("log")
    ax.set_xlabel("cell side L/a [–]")
    ax.set_ylabel("normalised self-mobility [–]")
    legend(ax)
    err_t = np.abs(np.asarray(d["translational"]) - np.asarray(d["translational_ref"]))
    err_r = np.abs(np.asarray(d["rotational"]) - np.asarray(d["one_minus_phi"]))
    err_s = np.abs(np.asarray(d["strain_mean"]) - np.asarray(d["one_minus_phi"]))
    ax2.semilogy(L, err_t, "ko-", label="translational")
    ax2.semilogy(L, err_r, "bs-", label="rotational")
    ax2.semilogy(L, err_s, "g^-", label="strain (mean)")
    ax2.axhline(case["params"]["tol"], color="r", ls=":", label="requested tol")
    ax2.set_xscale("log")
    for a in (ax, ax2):
        a.set_xticks([2, 3, 5, 10, 20, 50])
        a.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
        a.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax2.set_xlabel("cell side L/a [–]")
    ax2.set_ylabel("|error| [–]")
    legend(ax2)
    name = save_figure(fig, outdir, "ewald_hasimoto.png")
    return [
        (
            name,
            "Simple cubic array: Ewald self-mobilities against Hasimoto (1959) and "
            "1 − φ, and their absolute errors (requested tol = 1e-6).",
        )
    ]


@figure_for("ewald_splitting")
def splitting(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Error of the Ewald sum against ξ for each requested accuracy."""
    d = case["data"]
    fig, axes = panels(1, 1, width=6.4, height=3.5)
    ax = axes[0][0]
    for tol, c in zip(d["tol"], ("C0", "C1", "C2"), strict=False):
        ax.semilogy(d["xi"], d["err_vs_ref"][str(tol)], "o-", color=c, label=f"tol = {tol:g}")
        ax.axhline(tol, color=c, ls=":")
    ax.set_xlabel(r"splitting parameter $\xi$ [1/a]")
    ax.set_ylabel(r"max $|M - M_{ref}|$ / max $|M|$ [–]")
    legend(ax)
    name = save_figure(fig, outdir, "ewald_error_vs_xi.png")
    return [
        (
            name,
            "Error of the Ewald-summed 11N×11N mobility (10 random spheres) against "
            "a tol = 1e-12 reference, as a function of ξ; dotted: requested accuracy.",
        )
    ]


@figure_for("zick_homsy")
def zick_homsy(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """K(φ) of a simple cubic array."""
    d = case["data"]
    fig, axes = panels(1, 1, width=6.4, height=3.5)
    ax = axes[0][0]
    ax.plot(d["phi"], d["K_zick_homsy"], "ks", label="Zick & Homsy (1982)")
    ax.plot(d["phi"], d["K_far_field"], "bo--", label="Ewald far field (RPY)")
    if "K_sd" in d:
        ax.plot(d["phi"], d["K_sd"], "r^-", label="SD (far field + lubrication)")
    ax.set_xlabel(r"volume fraction $\phi$ [–]")
    ax.set_ylabel("drag K = F/6πμaU [–]")
    legend(ax)
    name = save_figure(fig, outdir, "zick_homsy.png")
    return [(name, "Drag coefficient of a simple cubic array against Zick & Homsy (1982) Table 2.")]


@figure_for("performance_ewald")
def performance(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Build time against N with fitted exponents."""
    d = case["data"]
    N = np.asarray(d["N"], dtype=float)
    fig, axes = panels(1, 1, width=6.4, height=3.5)
    ax = axes[0][0]
    for label, mk in (("full", "o"), ("monolayer", "s")):
        t = np.asarray(d[label]["build_s"])
        ax.loglog(N, t, mk + "-", label=f"Ewald build, {label} (slope {d[label]['exponent']:.2f})")
        ax.loglog(N, d[label]["cholesky_s"], mk + ":", label=f"Cholesky, {label}")
    tN = [100, 200, 1000]
    ax.loglog(tN, [0.1, 0.3, 5.0], "r*", ms=10, label="step-time targets")
    ax.set_xlabel("number of spheres N [–]")
    ax.set_ylabel("wall time [s]")
    legend(ax)
    name = save_figure(fig, outdir, "ewald_build_time.png")
    return [
        (
            name,
            "Ewald mobility build time and dense Cholesky time against N at φ = 0.1 "
            "(2-core machine), with fitted exponents of the build time.",
        )
    ]
