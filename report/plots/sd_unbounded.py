"""Figures for the unbounded-shear SD cases (jeffery_unbounded, timestep_convergence)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from report.figures import figure_for
from report.style import legend, panels, save_figure


@figure_for("jeffery_unbounded", paper="Fig 3")
def theta_vs_time(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """θ(t) of SD chains against Jeffery with the Harris–Pitman r_e (Fig 3's far limit)."""
    th = case["data"]["theta"]
    fig, axes = panels(len(th), 1, sharey=True, height=3.4)
    axes = axes[0]
    for ax, (ar, d) in zip(axes, th.items(), strict=False):
        ax.plot(d["t"], d["sd"], "k-", label="SD (lubrication)")
        if "sd_far" in d:
            ax.plot(d["t"], d["sd_far"], "g:", label="SD (far field)")
        ax.plot(d["t"], d["jeffery_hp"], "r--", label="Jeffery + HP")
        ax.set_title(f"$a_r$ = {ar}")
        ax.set_xlabel(r"$\dot\gamma t$ [–]")
    axes[0].set_ylabel(r"$\theta$ [rad]")
    legend(axes[-1])
    name = save_figure(fig, outdir, "jeffery_theta.png")
    return [(name, "Far-field limit of the paper's Fig 3: θ(t) of rigid sphere chains in "
             "unbounded shear (SD) against Jeffery's orbit with r_e = 1.14 a_r^0.844")]


@figure_for("jeffery_unbounded", paper="Fig 4")
def period_vs_ar(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Unbounded period against a_r: SD, Jeffery + Harris–Pitman, Jeffery + Cox."""
    d = case["data"]
    fig, axes = panels(1, 1, width=6.4, height=3.4)
    ax = axes[0][0]
    ax.plot(d["a_r"], d["T_sd"], "go:", label="SD (far-field FTS)")
    if "T_sd_lub" in d:
        ax.plot(d["a_r"], d["T_sd_lub"], "ko-", label="SD (with lubrication)")
    ax.plot(d["a_r"], d["T_hp"], "r--s", label="Jeffery + Harris–Pitman")
    ax.plot(d["a_r"], d["T_cox"], "b:^", label="Jeffery + Cox")
    ax.set_xlabel("aspect ratio $a_r$ [–]")
    ax.set_ylabel(r"period $\dot\gamma T$ [–]")
    legend(ax)
    name2 = save_figure(fig, outdir, "jeffery_period.png")
    return [(name2, "Far-field limit of the paper's Fig 4: rotation period against aspect "
             "ratio in unbounded shear — SD, Jeffery + Harris–Pitman, Jeffery + Cox")]


@figure_for("timestep_convergence")
def convergence(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Period error against Δt with fitted slopes."""
    d = case["data"]
    fig, axes = panels(1, 1, width=6.4, height=3.4)
    ax = axes[0][0]
    for method, style in (("rk4", "ko-"), ("euler", "bs-")):
        if method not in d:
            continue
        dt = np.asarray(d[method]["dt"])
        ax.loglog(dt, d[method]["phase_error"], style,
                  label=f"{method}, θ(t*): slope {d[method]['order']:.2f}")
        ax.loglog(dt, d[method]["rel_error"], style[0] + style[1] + ":", mfc="none",
                  label=f"{method}, period: slope {d[method]['period_order']:.2f}")
    ax.set_xlabel(r"time step $\dot\gamma\,\Delta t$ [–]")
    ax.set_ylabel("error (θ [rad] abs.; period rel.) [–]")
    legend(ax)
    name = save_figure(fig, outdir, "timestep_convergence.png")
    caption = ("Error of θ at a fixed time and of the period against time step (a_r = 4), "
               "with least-squares slopes")
    return [(name, caption)]


@figure_for("lubrication_floor")
def floor_convergence(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """|T(ε) − T(ε_next)| against ε."""
    d = case["data"]
    fl = np.asarray(d["floor"])
    fig, axes = panels(1, 1, width=6.4, height=3.4)
    ax = axes[0][0]
    for n, st in (("2", "ko-"), ("4", "bs-")):
        T = np.asarray(d[n]["T"])
        ax.loglog(fl[:-1], np.abs(np.diff(T)) / T[-1], st,
                  label=f"a_r = {n}: order {d[n]['order']:.2f}")
    ax.set_xlabel("intra-fiber gap floor ε [a]")
    ax.set_ylabel("|T(ε) − T(next ε)|/T [–]")
    legend(ax)
    name = save_figure(fig, outdir, "lubrication_floor.png")
    return [(name, "Convergence of the fiber period as the intra-fiber lubrication floor ε → 0")]
