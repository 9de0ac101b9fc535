"""Figure and prose for ``rigidity_scheme``: the paper's rigidity scheme vs the exact one."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from report.figures import figure_for, section_text_for
from report.style import legend, panels, save_figure

_STYLE = {"hold": "r", "internal": "b", "none": "g", "drag": "m"}


@figure_for("rigidity_scheme")
def rigidity_figure(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """θ(t) and S_xy(θ) at a_r = 4; period deviation against Δt for every reading."""
    d = case["data"]
    fig, axes = panels(2, 2, width=11.0, height=7.0)
    axes = axes.ravel()
    d4 = d["4"]
    ex = d4["exact"]
    for tq, rows in d4["paper"].items():
        if "trace" not in rows:
            continue
        tr = rows["trace"]
        axes[0].plot(tr["t"], tr["theta"], _STYLE[tq] + "-", label=f"paper, torque {tq}")
        axes[1].plot(np.mod(tr["theta"], math.pi), tr["S"], _STYLE[tq] + ".", ms=2,
                     label=f"paper, {tq}")
    th = np.asarray(ex["theta"])
    et = d4["exact_trace"]
    axes[0].plot(et["t"], et["theta"], "k--", label="exact constraint")
    axes[0].set_xlabel(r"$\dot\gamma t$ [–]")
    axes[0].set_ylabel(r"$\theta$ [rad]")
    axes[0].set_title("$a_r$ = 4, started upright, finest Δt")
    legend(axes[0])
    axes[1].plot(th, ex["S"], "k-", label="exact constraint")
    axes[1].set_xlabel(r"$\theta$ mod π [rad]")
    axes[1].set_ylabel(r"fiber stresslet $S_{xy}$ [$\mu a^3\dot\gamma$]")
    legend(axes[1])
    dts = np.asarray(d["dt"])
    for n in d["aspect_ratios"]:
        dn = d[str(n)]
        for tq, rows in dn["paper"].items():
            T_p = rows["T"]
            if any(v is None for v in T_p):
                continue
            dev = (np.asarray(T_p, dtype=float) - dn["exact"]["T"]) / dn["exact"]["T"]
            axes[2].semilogx(dts, 100 * dev, _STYLE[tq] + ("o-" if n == 4 else "s:"),
                             label=f"$a_r$={n}, {tq}")
    axes[2].axhline(0.0, color="k", lw=0.5)
    axes[2].set_xlabel(r"Euler step $\dot\gamma\,\Delta t$ [–]")
    axes[2].set_ylabel("period (paper − exact)/exact [%]")
    legend(axes[2])
    for n in d["aspect_ratios"]:
        fl = d[str(n)].get("floor")
        if fl is None:
            continue
        x = 1.0 / np.log(1.0 / np.asarray(fl["floor"]))
        dev = (np.asarray(fl["T"]) - d[str(n)]["exact"]["T"]) / d[str(n)]["exact"]["T"]
        axes[3].plot(x, 100 * dev, "o-", label=f"$a_r$={n}, internal, Δt = 0.05")
    axes[3].set_xlim(left=0.0)
    axes[3].set_ylim(bottom=0.0)
    axes[3].set_xlabel(r"$1/\ln(1/\varepsilon)$, ε = lubrication floor [–]")
    axes[3].set_ylabel("period (paper − exact)/exact [%]")
    legend(axes[3])
    name = save_figure(fig, outdir, "rigidity_scheme.png")
    return [(name, "The paper's rigidity scheme against the exact constraint: θ(t) (\"hold\" "
             "stalls), the fiber stresslet against θ, the period deviation against Δt (flat: "
             "a model error, not a step error) and against the touching spheres' lubrication "
             "floor ε (→ 0 only as 1/ln(1/ε); the exact constraint is independent of ε)")]


@section_text_for("rigidity_scheme")
def rigidity_text(case: dict[str, Any]) -> str:
    """The finding in words, with this run's numbers."""
    d = case["data"]
    parts = []
    for n in d["aspect_ratios"]:
        dn = d[str(n)]
        ex = dn["exact"]
        for tq in ("internal", "none"):
            rows = dn["paper"].get(tq)
            if rows is None or rows["T"][-1] is None:
                continue
            parts.append(f"a_r = {n}, {tq}: period {100 * (rows['T'][-1] / ex['T'] - 1):+.1f} %, "
                         f"⟨S_xy⟩ {100 * (rows['S_mean'][-1] / ex['S_mean'] - 1):+.1f} %")
    floor_txt = ""
    if "floor" in d["2"]:
        fl = d["2"]["floor"]
        devs = ", ".join(f"ε = {e:g}: {100 * (T / d['2']['exact']['T'] - 1):+.1f} %"
                         for e, T in zip(fl["floor"], fl["T"], strict=True))
        floor_txt = (
            "The deviation depends on the lubrication floor ε at which the touching spheres "
            "are evaluated (a_r = 2, internal: " + devs + "), about as 1/ln(1/ε): only the "
            "tangential lubrication, whose resistance grows as ln(1/ε), opposes the sliding "
            "of the spheres that a rigid fiber's transverse constraint force would forbid. ")
    stall = [f"{dn['paper']['hold']['theta_end'][-1]:.2f}" for dn in
             (d[str(n)] for n in d["aspect_ratios"]) if "hold" in dn["paper"]]
    cost = d["step_cost"]
    return (
        "**The paper's rigidity scheme (sd.dynamics.penalty).** Every sphere moves freely, held by "
        "the "
        "eq-7 forces (sign from the previous step's relative velocity), restoring torques and a "
        "straight-line re-placement from the first sphere after each step. With the paper's "
        "aim for the torques (spheres do not spin, the default \"hold\" reading) the torques "
        "add a net external torque to the fiber, which stops tumbling: the fiber stalls near "
        f"θ = {', '.join(stall)} rad (a_r = {', '.join(map(str, d['aspect_ratios']))}). "
        "With torques that sum to zero (\"internal\") or none, the fiber tumbles "
        "but too slowly, and the deviation does not shrink with Δt (a model error: free "
        "spheres carry no transverse constraint force): " + "; ".join(parts) + ". "
        + floor_txt +
        f"Per step (a_r = 4): exact RK4 {1e3 * cost['exact_rk4']:.2f} ms, paper Euler "
        f"{1e3 * cost['paper_euler']:.2f} ms, paper RK4 {1e3 * cost['paper_rk4']:.2f} ms."
    )
