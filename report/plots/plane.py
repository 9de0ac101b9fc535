"""Figures and prose for the smooth plane-wall cases (plane_sphere_wall, plane_two_walls,
plane_fiber_wall, plane_fiber_bem, plane_spd) and the row-against-plane study (wall_models)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from report.figures import figure_for, section_text_for
from report.style import fig_legend, legend, panels, save_figure


@figure_for("plane_sphere_wall")
def sphere_wall(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Relative error against the exact solutions, with and without the near field."""
    rows = case["data"]["rows"]
    h = np.array([r["h"] for r in rows])
    fig, axes = panels(2, 1, width=10.0, height=3.6, sharey=True)
    for ax, who in ((axes[0][0], "SD: RPB + exact near field"),
                    (axes[0][1], "RPB far field only")):
        ax.set_title(who)
        ax.axhline(0.01, color="k", lw=0.5)
        ax.set_xlabel(r"gap $\delta = h/a - 1$ [–]")
    for key, lab in (("lambda", r"$\lambda$ (normal)"), ("U_F", "$U$ under $F_x$"),
                     ("U_shear", r"$U/\dot\gamma h$ free"),
                     ("Omega_shear", r"$\Omega/\dot\gamma$ free")):
        ex = np.array([r["exact"][key] for r in rows])
        for ax, src in ((axes[0][0], "sd"), (axes[0][1], "rpb")):
            v = np.array([r[src][key] for r in rows])
            err = np.maximum(np.abs(v / ex - 1.0), 1e-12)
            ax.loglog(h - 1.0, err, "o-", ms=3, label=lab)
    axes[0][0].set_ylabel("|sd / exact − 1| [–]")
    legend(axes[0][1])
    return [(save_figure(fig, outdir, "plane_sphere_wall.png"),
             "One sphere above a smooth plane: relative error of sd against the exact "
             "bispherical solutions (Brenner; Goldman, Cox & Brenner), with the exact "
             "sphere–plane near field (solid) and with the RPB far field alone (dashed). "
             "Line: the issue's 1 %.")]


@section_text_for("plane_two_walls")
def two_walls_text(case: dict[str, Any]) -> str:
    """Faxén comparison as a table."""
    rows = case["data"]["rows"]
    lines = ["**Sphere between two smooth planes: parallel drag factor F/(6πμaU).**", "",
             "| H/a | position | sd | Faxén | deviation |", "|---|---|---|---|---|"]
    lines += [f"| {r['H']:g} | {r['where']} | {r['sd']:.5f} | {r['faxen']:.5f} | "
              f"{r['sd'] / r['faxen'] - 1:+.2%} |" for r in rows]
    if "superposition" in rows[0]:
        lines += ["", "Superposition of the two single-wall corrections alone (no slab "
                  "residual): " + ", ".join(f"H={r['H']:g} {r['where']}: "
                                           f"{r['superposition'] / r['faxen'] - 1:+.2%}"
                                           for r in rows)]
    return "\n".join(lines)


@figure_for("plane_fiber_wall")
def fiber_wall(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Period ratio and normal velocity against L/2l and θ."""
    rows = case["data"]["rows"]
    fig, axes = panels(3, 1, width=12.0, height=3.6)
    axes = axes[0]
    for a in sorted({r["a_r"] for r in rows}):
        rr = sorted((r for r in rows if r["a_r"] == a), key=lambda r: r["L2l"])
        L = np.array([r["L2l"] for r in rr])
        axes[0].plot(L, [r["ratio"] for r in rr], "o-", label=f"$a_r$ = {a}")
        axes[1].loglog(L, [abs(r["ratio"] - 1.0) for r in rr], "o-", label=f"$a_r$ = {a}")
        axes[1].loglog(L, [abs(r["v_max"]) for r in rr], "s--", label=f"max|V|, $a_r$ = {a}")
        r75 = min(rr, key=lambda r: abs(r["L2l"] - 0.75))
        axes[2].plot(np.degrees(r75["theta"]), r75["v"], "o-", ms=3, label=f"$a_r$ = {a}")
    axes[0].axhline(1.0, color="k", lw=0.5)
    axes[0].set_xlabel("centroid distance $L/2l$ [–]")
    axes[0].set_ylabel(r"$T/T_{unbounded}$ [–]")
    axes[1].set_xlabel("centroid distance $L/2l$ [–]")
    axes[1].set_ylabel(r"$|T/T_u - 1|$ (o), max$|V|/\dot\gamma a$ (s) [–]")
    axes[2].set_xlabel(r"$\theta$ [deg]")
    axes[2].set_ylabel(r"$V/\dot\gamma a$ at L/2l = 0.75 [–]")
    fig_legend(fig, axes, ncol=4)
    return [(save_figure(fig, outdir, "plane_fiber_wall.png"),
             "A fiber held at its centroid height L above one smooth plane in shear: period "
             "(∫dθ/|Ω|) over the unbounded SD period, the decay of the wall effect and of the "
             "largest normal velocity with L/2l (log–log), and V(θ) at L/2l = 0.75.")]


@section_text_for("plane_fiber_bem")
def fiber_bem_text(case: dict[str, Any]) -> str:
    """Plane model against BEM, as a table."""
    rows = case["data"]["rows"]
    lines = ["**Chain near a smooth plane: sd plane model against the 3D BEM (Blake).**", "",
             "| spheres | L/2l | θ | Ω/γ̇ sd | Ω/γ̇ BEM | V/γ̇ sd | V/γ̇ BEM |",
             "|---|---|---|---|---|---|---|"]
    lines += [f"| {r['n']} | {r['L2l']:g} | {np.degrees(r['theta']):.0f}° | "
              f"{r['omega_sd']:.4f} | {r['omega_bem']:.4f} | {r['v_sd']:.4f} | "
              f"{r['v_bem']:.4f} |" for r in rows]
    return "\n".join(lines)


@figure_for("wall_models", paper="Fig 4")
def wall_models_figures(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Rows against planes: period and amplitude against L/2l, traces at the nearest L/2l."""
    table = case["data"]["table"]
    runs = case["data"]["runs"]
    fig, axes = panels(3, 1, width=12.0, height=3.6)
    axes = axes[0]
    for a in sorted({r["a_r"] for r in table}):
        rr = sorted((r for r in table if r["a_r"] == a), key=lambda r: r["L2l"])
        L = [r["L2l"] for r in rr]
        axes[0].plot(L, [r["T_rows"] for r in rr], "o-", label=f"rows, $a_r$={a}")
        axes[0].plot(L, [r["T_plane"] for r in rr], "s--", label=f"plane, $a_r$={a}")
        axes[1].plot(L, [r["amp_rows"] for r in rr], "o-", label=f"rows, $a_r$={a}")
        axes[1].plot(L, [r["amp_plane"] for r in rr], "s--", label=f"plane, $a_r$={a}")
    near = min(r["L2l"] for r in runs)
    for r in runs:
        if r["L2l"] == near:
            tr = r["trace"]
            axes[2].plot(tr["t"], np.asarray(tr["y"]) / (2 * r["a_r"]),
                         "-" if r["model"] == "spheres" else "--",
                         label=f"{r['model']}, $a_r$={r['a_r']}")
    axes[0].axhline(1.0, color="k", lw=0.5)
    axes[0].set_ylabel(r"$T\dot\gamma_{cell}/T_{unbounded}$ [–]")
    axes[1].set_ylabel("pole-vault amplitude of $y_c$ [a]")
    axes[2].set_ylabel(f"$y_c/2l$ at L/2l = {near:g} [–]")
    axes[2].set_xlabel(r"$\dot\gamma t$ [–]")
    for ax in axes[:2]:
        ax.set_xlabel("centroid distance $L/2l$ [–]")
    fig_legend(fig, axes, ncol=4)
    return [(save_figure(fig, outdir, "wall_models.png"),
             "The paper's row walls against smooth planes (same H = 40, same fiber started "
             "upright): period over the unbounded SD period at each cell's shear rate, the "
             "pole-vault amplitude, and the centroid trace at the nearest position.")]


@section_text_for("wall_models")
def wall_models_text(case: dict[str, Any]) -> str:
    """The comparison table and which findings survive a smooth wall."""
    table = case["data"]["table"]
    lines = ["**Row walls (paper) against smooth planes.**", "",
             "| a_r | L/2l | T/T_unb rows | T/T_unb plane | amplitude rows [a] | "
             "amplitude plane [a] | mean η_r rows | mean η_r plane | θ(max η_r) rows | "
             "θ(max η_r) plane |", "|---|---|---|---|---|---|---|---|---|---|"]
    lines += [f"| {r['a_r']} | {r['L2l']:g} | {r['T_rows']:.4f} | {r['T_plane']:.4f} | "
              f"{r['amp_rows']:.3g} | {r['amp_plane']:.3g} | {r['eta_rows']:.5f} | "
              f"{r['eta_plane']:.5f} | {r['eta_angle_rows']:.0f}° | {r['eta_angle_plane']:.0f}° |"
              for r in table]
    if table and "T_periodic" in table[0]:
        lines += ["", "**The near-wall period in three cells** (T γ̇_cell/T_unbounded; a "
                  "Lees–Edwards bulk cell has no wall: 1 by construction, the fiber's "
                  "unbounded SD period).", "",
                  "| a_r | L/2l | paper's rows | periodic no-slip planes (80 × 8) | isolated "
                  "planes | Lees–Edwards bulk | amplitude periodic [a] | mean η_r periodic |",
                  "|---|---|---|---|---|---|---|---|"]
        lines += [f"| {r['a_r']} | {r['L2l']:g} | {r['T_rows']:.4f} | {r['T_periodic']:.4f} | "
                  f"{r['T_plane']:.4f} | 1 | {r['amp_periodic']:.3g} | {r['eta_periodic']:.5f} |"
                  for r in table]
    claims = case["data"].get("claims")
    if claims:
        cells = [k for k in ("spheres", "plane", "periodic") if k in claims]
        found = {k: {(c["claim_id"], c["a_r"]): c["found"] for c in claims[k]} for k in cells}
        keys = sorted({key for k in cells for key in found[k]})
        head = {"spheres": "rows", "plane": "smooth planes", "periodic": "periodic planes"}
        lines += ["", "**The paper's claims in each cell.**", "",
                  "| claim | a_r | " + " | ".join(head[k] for k in cells) + " |",
                  "|---|---|" + "---|" * len(cells)]
        for cid, a in keys:
            lines.append(f"| `{cid}` | {a or 'all'} | "
                         + " | ".join(found[k].get((cid, a), "—") for k in cells) + " |")
    near = [r for r in table if r["L2l"] < 1.0]
    if near:
        slows = "slows" if all(r["T_plane"] > 1.0 for r in near) else "does not uniformly slow"
        rows_do = ("turns the fiber faster" if any(r["T_rows"] < 1.0 for r in near)
                   else "also slows it")
        lines += ["", f"Near the wall (L/2l < 1) the smooth plane {slows} the rotation "
                  f"(T/T_unb > 1: the paper's Fig 4 trend), while the row cell {rows_do}. "
                  "Lift and torque on an infinite smooth plane are not defined from the "
                  "bodies' multipoles (a single plane feels zero net force from a force-free "
                  "body, by momentum balance), so the paper's F_y and T_z are properties of its "
                  "finite periodic rows. η_r uses the same nominal area Lx·Lz in both."]
    return "\n".join(lines)
