"""Report figures and tables of the periodic no-slip plane cell (issue 19):
``periodic_plane_cell``, ``periodic_plane_convergence``, ``periodic_plane_speed`` and
``periodic_plane_suspensions`` (η_r(t), η_r(φ) in three cells, and which cell to use)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from report.figures import figure_for, save_figure, section_text_for
from report.style import legend, panels

_BODY = {"spheres": 1, "a_r=2": 2, "a_r=4": 4}
_CELL = {"rows": "paper rows", "periodic": "periodic planes", "bulk": "Lees–Edwards"}


@figure_for("periodic_plane_suspensions")
def three_cells(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """η_r(φ) with error bars in the three cells, and η_r(t) in the periodic cell."""
    tab = case["data"]["three_cell"]
    fig, axes = panels(2, 1, width=11.0, height=4.2)
    ax = axes[0][0]
    for k, (lab, style) in enumerate((("rows", "s--"), ("periodic", "o-"), ("bulk", "^:"))):
        for body in sorted({r["bodies"] for r in tab}, key=lambda b: _BODY.get(b, 9)):
            rr = [r for r in tab if r["bodies"] == body]
            phi = np.array([r["phi_actual"] for r in rr]) + 0.004 * (k - 1)
            ax.errorbar(phi, [r[f"eta_{lab}"] for r in rr], [r[f"eta_{lab}_err"] for r in rr],
                        fmt=style, ms=4, capsize=2, label=f"{body}, {_CELL[lab]}")
    ax.set_xlabel("areal fraction φ [–]")
    ax.set_ylabel("η_r [–]")
    ax.set_title("η_r(φ): three cells, the same bodies")
    legend(ax, fontsize=6)
    ax = axes[0][1]
    for r in case["data"]["runs"]:
        tr = r["trace"]
        ax.plot(tr["strain"], tr["eta"], lw=0.8,
                label=f"{'spheres' if r['a_r'] == 1 else 'a_r=' + str(r['a_r'])} φ={r['phi']:g}")
    ax.set_xlabel("strain γ̇t [–]")
    ax.set_ylabel("η_r (wall force) [–]")
    ax.set_title("η_r(t) between periodic no-slip planes (Fig 9 analogue)")
    legend(ax, fontsize=6)
    return [(save_figure(fig, outdir, "periodic_plane_suspensions.png"),
             "Left: steady η_r against φ in the paper's row cell (wall force), between smooth "
             "no-slip planes periodic in x and z (wall force = particle stress) and in a "
             "Lees–Edwards bulk cell of the same size (particle stress), same bodies, same "
             "integration; error bars block-averaged. Right: η_r(t) in the periodic plane "
             "cell (the paper's Fig 9 in a correct wall cell).")]


@section_text_for("periodic_plane_suspensions")
def three_cell_table(case: dict[str, Any]) -> str:
    """The η_r(φ) table in three cells and which cell to use."""
    tab = case["data"]["three_cell"]
    lines = ["**η_r(φ) in three cells** (same random bodies, same AB2 integration and "
             "repulsion; ± block-averaged errors).", "",
             "| bodies | φ | paper's rows (wall force) | periodic no-slip planes | "
             "Lees–Edwards bulk | periodic − rows | periodic − bulk |",
             "|---|---|---|---|---|---|---|"]
    for r in tab:
        d1 = r["eta_periodic"] - r["eta_rows"]
        d2 = r["eta_periodic"] - r["eta_bulk"]
        lines.append(f"| {r['bodies']} | {r['phi_actual']:.3f} | {r['eta_rows']:.4f} ± "
                     f"{r['eta_rows_err']:.2g} | {r['eta_periodic']:.4f} ± "
                     f"{r['eta_periodic_err']:.2g} | {r['eta_bulk']:.4f} ± "
                     f"{r['eta_bulk_err']:.2g} | {d1:+.4f} | {d2:+.4f} |")
    lines += ["", recommendation(tab)]
    return "\n".join(lines)


def recommendation(tab: list[dict[str, Any]] | None = None) -> str:
    """Which cell a researcher should use for what, and why (with the run's numbers)."""
    s = ("**Which cell to use.** *Wall effects and wall-bounded rheology*: the periodic "
         "no-slip planes (`sd.Walls(model='plane', length=Lx, depth=Lz)`). Their walls do "
         "not slip (the empty cell is Couette flow exactly), the near field is the exact "
         "sphere–plane solution, a 4-chain near a wall matches the BEM to ≤ 0.2 % in Ω "
         "(`periodic_plane_cell`), the wall-force η_r equals the particle-stress η_r "
         "exactly, and the cell is a suspension at areal fraction φ, not a finite cluster. "
         "*Reproducing the paper*: the row cell (the default), which is the paper's model "
         "with its slip (γ̇_cell = 0.909·2U/H at L_z = 8) and its wall force diluted by the "
         "pure-fluid layer. *Bulk rheology without walls*: the Lees–Edwards cell. "
         "*Cost*: for a monolayer the periodic planes' far-field remainder is tabulated "
         "once per cell (`sd.farfield.periodic_table`, ~1 s), after which a solve of 300 "
         "spheres costs about half the row cell's on two cores (no wall spheres; "
         "`periodic_plane_speed`); 3-D configurations use the Ewald pair sums.")
    if tab:
        dense = [r for r in tab if r["phi"] >= 0.3]
        if dense:
            d = np.mean([r["eta_periodic"] - r["eta_rows"] for r in dense])
            s += (f" In this run the periodic planes give η_r {'above' if d > 0 else 'below'} "
                  f"the rows by {abs(d):.3f} on average at φ = 0.3.")
    return s


@section_text_for("periodic_plane_convergence")
def convergence_text(case: dict[str, Any]) -> str:
    """Error against cost of tol; image sums; cell size; Δt."""
    d = case["data"]
    lines = ["**Error control of the periodic far field** (max |M − M(tol = 1e-13)|/max|M|, "
             "a φ = 0.2 sphere suspension in the default cell; time of one "
             "mobility build on two cores).", "",
             "| tol | error | time [s] | Fourier modes | ρ_c | w |", "|---|---|---|---|---|---|"]
    lines += [f"| {r['tol']:g} | {r['error']:.2e} | {r['time_s']:.3f} | {r['modes']} | "
              f"{r['rho_c']:.1f} | {r['w']:.3f} |" for r in d.get("tol_sweep", [])]
    rows = d.get("table_sweep", [])
    if rows:
        lines += ["", "**The per-cell table of a monolayer** (`sd.farfield.periodic_table`): "
                  "max |Q_table − Q_pairsums| × 6π on the same suspension, against the grid "
                  "step h and the Lagrange degree p (error O(h^{p+1})); build once per cell, "
                  "evaluation per solve.", "",
                  "| h | p | error | build [s] | evaluation [s] | memory [MB] |",
                  "|---|---|---|---|---|---|"]
        lines += [f"| {r['step']:.3g} | {r['degree']} | {r['error']:.2e} | "
                  f"{r['build_s']:.2f} | {r['eval_s']:.3f} | {r['MB']:.0f} |" for r in rows]
    rows = d.get("image_sum_absolute", [])
    if rows:
        lines += ["", "**Against the direct image sum** (absolute, k = 0 term included; "
                  "relative max error of the 3 × 3 block).", "",
                  "| cell | R | pair block | self block |", "|---|---|---|---|"]
        lines += [f"| {r['cell']} | {r['R']:.0f} | {r['pair']:.2e} | {r['self']:.2e} |"
                  for r in rows]
    rows = d.get("cell_size", [])
    if rows:
        ref = rows[-1]
        lines += ["", "**Cell size** (a 4-chain at L/2l = 0.75, H = 40; the periodic "
                  "images' effect, against isolated planes).", "",
                  "| L_x | L_z | Ω(0)/γ̇ | Ω(90°)/γ̇ | Ω(0) rel. to isolated |",
                  "|---|---|---|---|---|"]
        def size(v: Any) -> str:  # an isolated cell's L is ∞ (null in results.json)
            return "∞" if v is None or not np.isfinite(v) else f"{v:g}"

        for r in rows:
            rel = r["omega_0"] / ref["omega_0"] - 1.0
            lines.append(f"| {size(r['Lx'])} | {size(r['Lz'])} | {r['omega_0'] * 20:.6f} | "
                         f"{r['omega_90'] * 20:.6f} | {rel:+.2e} |")
    rows = d.get("dt", [])
    if rows:
        lines += ["", "**Time step** (RK4, a 4-chain's period):", "",
                  "| Δtγ̇ | γ̇T |", "|---|---|"]
        lines += [f"| {r['dt_gamma']:g} | {r['T_gamma']:.6f} |" for r in rows]
    return "\n".join(lines)


@section_text_for("periodic_plane_speed")
def speed_text(case: dict[str, Any]) -> str:
    """Solve times and the cost exponent."""
    d = case["data"]
    lines = [f"**Speed** (two cores, best of 3): 300 spheres in the default cell "
             f"{d['t300_periodic']:.3f} s (row cell {d['t300_rows']:.3f} s, ratio "
             f"{d['t300_periodic'] / d['t300_rows']:.2f}); a fiber of 8 "
             f"{1e3 * d['t_fiber8']:.1f} ms."]
    if "t300_first" in d:
        lines[0] += (f" The first solve in the cell, which builds its table of the periodic "
                     f"remainder Q, takes {d['t300_first']:.2f} s; Q by the Ewald pair sums "
                     f"instead would cost {d['t300_ewald_q']:.2f} s per solve.")
    lines += ["", "| N | L_x | one solve [s] | first solve (table, compile) [s] | dense route |",
              "|---|---|---|---|---|"]
    lines += [f"| {r['N']} | {r['Lx']:.0f} | {r['time_s']:.3f} | "
              f"{r.get('first_s', float('nan')):.2f} | {r.get('route') or '–'} |"
              for r in d["rows"]]
    if "t1000_float64" in d:
        lines += ["", f"The largest system by the float64 Schur route instead, same run: "
                  f"{d['t1000_float64']:.2f} s."]
    n = [r["N"] for r in d["rows"]]
    t = [r["time_s"] for r in d["rows"]]
    if len(n) > 1:
        p = float(np.polyfit(np.log(n), np.log(t), 1)[0])
        lines += ["", f"Cost exponent over N = {n[0]} … {n[-1]}: {p:.2f} (far field ∝ N², "
                  "the dense Schur-complement solve ∝ N³; from 1200 rows the Schur factors "
                  "are float32 and the solution is refined in float64 to a backward error "
                  "≤ √n u₆₄, `State.solve_info`: at N = 1000 that solve takes ~1 s of the "
                  "total instead of ~2.3 s)."]
    return "\n".join(lines)


@figure_for("periodic_wall_study")
def wall_study_periodic(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Period against L/2l (Fig 4 analogue) and centroid traces (Fig 5) in the periodic
    no-slip cell."""
    tab = case["data"]["table"]
    fig, axes = panels(3, 1, width=15.0, height=4.2)
    ax = axes[0][0]
    for a in sorted({r["a_r"] for r in tab}):
        rr = sorted((r for r in tab if r["a_r"] == a), key=lambda r: r["L2l"])
        line, = ax.plot([r["L2l_actual"] for r in rr], [r["T_over_unbounded"] for r in rr],
                        "o-", ms=4, label=f"a_r = {a}, periodic planes")
        if "T_rows_over_unbounded" in rr[0]:
            ax.plot([r["L2l_actual"] for r in rr], [r["T_rows_over_unbounded"] for r in rr],
                    "s--", ms=3, color=line.get_color(), lw=0.9,
                    label=f"a_r = {a}, paper's rows")
    ax.axhline(1.0, color="0.5", lw=0.8, ls=":")
    ax.set_xscale("log")
    ax.set_xlabel("L/2l (centroid height / fiber length) [–]")
    ax.set_ylabel("T γ̇ / T_unbounded [–]")
    ax.set_title("period against distance from the wall (Fig 4 analogue)")
    legend(ax, fontsize=7)
    ax = axes[0][1]
    for r in case["data"]["runs"]:
        if abs(r["L2l"] - 0.75) > 1e-9:
            continue
        tr = r["trace"]
        y = np.asarray(tr["y"])
        ax.plot(tr["t"], (y - y[0]) / (2.0 * r["a_r"]), lw=0.9, label=f"a_r = {r['a_r']}")
    ax.set_xlabel("strain γ̇t [–]")
    ax.set_ylabel("(y_c − y_c(0)) / 2l [–]")
    ax.set_title("centroid at L/2l = 0.75: pole vaulting (Fig 5 analogue)")
    legend(ax, fontsize=7)
    ax = axes[0][2]
    for r in case["data"]["runs"]:
        tr = r["trace"]
        if abs(r["L2l"] - 0.75) > 1e-9 or "eta" not in tr or "theta" not in tr:
            continue
        w0, w1 = tr.get("period_window", [tr["t"][0], tr["t"][-1]])
        t = np.asarray(tr["t"])
        sel = (t >= w0) & (t <= w1)
        th = np.degrees(np.mod(np.asarray(tr["theta"])[sel], np.pi))
        order = np.argsort(th)
        eta = np.asarray(tr["eta"])[sel]
        ax.plot(th[order], (eta[order] - 1.0) * 1e3, lw=0.9, label=f"a_r = {r['a_r']}")
    ax.set_xlabel("θ [deg]")
    ax.set_ylabel("(η_r − 1) × 10³ [–]")
    ax.set_title("wall shear force as η_r against θ, L/2l = 0.75 (Fig 8a analogue)")
    legend(ax, fontsize=7)
    return [(save_figure(fig, outdir, "periodic_wall_study.png"),
             "One fiber between smooth no-slip planes periodic in x and z (H = 40, "
             "80 × 8; solid) and between the paper's row walls (dashed, each at its cell's "
             "measured shear rate). Left: period relative to unbounded shear against the "
             "centroid's distance from the lower wall, a_r = 2, 4, 8 (L/2l = 5 is capped at "
             "mid-gap). Middle: centroid height against strain at L/2l = 0.75, periodic "
             "planes. Right: η_r from the wall shear force (per 80 × 8 cell, one fiber) "
             "against the fiber angle over one period at L/2l = 0.75, periodic planes.")]


@section_text_for("periodic_wall_study")
def wall_study_periodic_text(case: dict[str, Any]) -> str:
    """The period, pole-vault amplitude and η_r table, and the claims decided on it."""
    tab = case["data"]["table"]
    rows_cell = "T_rows_over_unbounded" in tab[0]
    lines = ["**The wall study between periodic no-slip planes, beside the paper's row "
             "walls** (one period after the first half turn; periodic planes: T against "
             "unbounded SD at γ̇ = 2U/H, the walls do not slip; rows: at the cell's measured "
             "shear rate γ̇_cell, the rows slip).", ""]
    if rows_cell:
        lines += ["| a_r | L/2l | T γ̇/T_unb periodic planes | T γ̇_cell/T_unb rows | "
                  "rows/periodic | T/T_JHP periodic | amplitude [a] periodic | amplitude "
                  "[a] rows | η_r periodic | η_r rows |",
                  "|---|---|---|---|---|---|---|---|---|---|"]
    else:
        lines += ["| a_r | L/2l | T γ̇/T_unb | T/T_JHP | pole-vault amplitude [a] | η_r |",
                  "|---|---|---|---|---|---|"]
    def pos(r: dict[str, Any]) -> str:  # nominal, and where capped at mid-gap the actual
        capped = abs(r["L2l_actual"] - r["L2l"]) > 1e-9
        return f"{r['L2l']:g}" + (f" (mid-gap: {r['L2l_actual']:.3g})" if capped else "")

    for r in sorted(tab, key=lambda r: (r["a_r"], r["L2l"])):
        if rows_cell:
            lines.append(
                f"| {r['a_r']} | {pos(r)} | {r['T_over_unbounded']:.4f} | "
                f"{r['T_rows_over_unbounded']:.4f} | "
                f"{r['T_rows_over_unbounded'] / r['T_over_unbounded']:.4f} | "
                f"{r['T_over_jhp']:.4f} | {r['amplitude']:.3f} | {r['amplitude_rows']:.3f} | "
                f"{r['eta_mean']:.5f} | {r['eta_mean_rows']:.5f} |")
        else:
            lines.append(f"| {r['a_r']} | {pos(r)} | {r['T_over_unbounded']:.4f} | "
                         f"{r['T_over_jhp']:.4f} | {r['amplitude']:.3f} | "
                         f"{r['eta_mean']:.5f} |")
    if rows_cell:
        near = [r for r in tab if abs(r["L2l"] - 0.625) < 1e-9]
        lines += ["", "Nearest the wall (L/2l = 0.625) the row cell's period relative to the "
                  "periodic planes' is " + ", ".join(
                      f"{r['T_rows_over_unbounded'] / r['T_over_unbounded']:.3f} (a_r = "
                      f"{r['a_r']})" for r in sorted(near, key=lambda r: r["a_r"]))
                  + ": the rows' slip and their missing exact plane correction, at each "
                  "cell's own shear rate (the η_r columns differ also because the row "
                  "walls feel the fluid layer below them, see the wall-force dilution). "
                  "The bulk column of a three-cell comparison is T_unb itself "
                  "(T γ̇/T_unb = 1): a near-wall period has no counterpart in the "
                  "Lees–Edwards cell, whose one-fiber period is the unbounded one up to its "
                  "periodic images."]
    longest = max(tab, key=lambda r: (r["a_r"], r["L2l_actual"]))
    lines += ["", f"The cell's z-images act on long fibers: at L_z = 8 an a_r = "
              f"{longest['a_r']} fiber (length {2 * longest['a_r']}) at L/2l = "
              f"{longest['L2l_actual']:.3g} turns with T γ̇/T_unb = "
              f"{longest['T_over_unbounded']:.3f} — the same images as in the paper's cell."]
    claims = case["data"].get("claims", [])
    if claims:
        lines += ["", "Claims decided on these runs (information; the recorded, checked "
                  "outcomes for this cell are `wall_models`'):", "",
                  "| claim | a_r | found | detail |", "|---|---|---|---|"]
        lines += [f"| {c['claim_id']} | {c['a_r'] or 'all'} | {c['found']} | "
                  f"{c['detail']} |" for c in claims]
    return "\n".join(lines)


__all__ = ["wall_study_periodic", "wall_study_periodic_text", "three_cells", "three_cell_table",
           "recommendation", "convergence_text", "speed_text"]
