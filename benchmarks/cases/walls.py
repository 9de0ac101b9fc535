"""The paper's wall cell (issue 8): z model, empty cell, sphere near a wall, fiber far from walls.

* ``wall_cell_z``: the z period Lz and the fluid layer decided by measurement — the probe
  profile of the particle-free cell (effective shear rate, apparent wall position, linearity)
  and the period of a mid-gap fiber against the unbounded SD result at the measured local
  shear rate (does the fiber see its z-images?).
* ``wall_cell_empty``: η_r = 1 of the particle-free cell through the solver, the probe
  profile against the Couette flow.
* ``free_sphere_wall``: a force- and torque-free sphere near one wall in the cell against
  Goldman, Cox & Brenner (1967) (the shared table), as a function of h/a.
* ``wall_fiber_far``: one fiber at mid-gap, H = 40, 80, 160: period against the unbounded SD
  period at the measured local shear rate.
* ``wall_cell_performance``: one solve of the paper's cell with a fiber, and with 300 spheres.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.integrate import trapezoid

import sd
from benchmarks.registry import CaseResult, Metric, RunContext, best_time, info_metric, register
from reference import two_sphere
from sd.boundaries.walls import DEFAULT_DEPTH, DEFAULT_FLUID_LAYER
from sd.dynamics.solver import solve_configuration


def _probe(walls: sd.Walls, y: float, x: float | None = None) -> tuple[float, float]:
    """(U_x, Ω_z) of a force- and torque-free probe sphere at height y (lubricated)."""
    x0 = 0.5 * walls.length + 1.0 if x is None else x
    st = sd.solve(sd.System(spheres=[sd.Sphere((x0, y))], walls=walls))
    return float(st.sphere_velocity[0, 0]), float(st.sphere_omega[0])


def profile_fit(walls: sd.Walls, ys: np.ndarray) -> dict[str, float]:
    """Straight-line fit of the probe velocity between the walls.

    Returns the effective shear rate over the nominal 2U/H, the largest deviation from the
    line (units of U), and the apparent lower wall position y0 where the line reaches −U.
    """
    u = np.array([_probe(walls, y)[0] for y in ys])
    g, c = np.polyfit(ys, u, 1)
    return {
        "gamma_ratio": float(g / walls.shear_rate),
        "residual": float(np.abs(u - (g * ys + c)).max()),
        "y0": float((-walls.speed - c) / g),
        "u": u.tolist(),
    }


def local_shear(walls: sd.Walls, y: float, half: float = 5.0) -> float:
    """The cell's shear rate at height y from two probes at y ± half."""
    return (_probe(walls, y + half)[0] - _probe(walls, y - half)[0]) / (2 * half)


def _period(omega_of_theta, n: int = 13) -> float:
    """Rotation period ∫ dθ/|Ω(θ)| over 2π of a fore-aft symmetric body from Ω(θ) on [0, π].

    The periodic trapezoid rule converges exponentially; 13 angles give the period of an
    a_r = 4 chain to < 3e-4 (checked against 49 angles)."""
    th = np.linspace(0.0, math.pi, n)
    om = np.array([omega_of_theta(t) for t in th])
    return float(2.0 * trapezoid(1.0 / np.abs(om), th))


def unbounded_period(n_spheres: int) -> float:
    """γ̇T of a chain in unbounded simple shear (lubricated SD), from Ω(θ) quadrature."""
    return _period(lambda t: sd.solve(sd.System(fibers=[sd.Fiber(n_spheres, (0.0, 0.0), t)]))
                   .fiber_omega[0])


def cell_period(walls: sd.Walls, n_spheres: int, yc: float) -> float:
    """Period of a chain held at centroid height yc (Ω(θ) quadrature; no migration)."""
    xc = 0.5 * walls.length
    return _period(lambda t: sd.solve(sd.System(fibers=[sd.Fiber(n_spheres, (xc, yc), t)],
                                                walls=walls)).fiber_omega[0])


@register(
    "wall_cell_z",
    suite="standard",
    solver="sd wall cell (rows of wall spheres, Ewald, fluid layer), lubricated",
    reference="Couette flow between planes (linear, gamma = 2U/H); unbounded SD period of "
    "the same chain at the measured local shear rate",
    description="The z period Lz and the fluid layer decided by measurement: probe profile "
    "of the empty cell and isolation of a mid-gap fiber.",
)
def wall_cell_z(ctx: RunContext) -> CaseResult:
    """Scan Lz and the fluid layer; report slip, linearity and the fiber's image effect."""
    full = ctx.suite == "full"
    depths = [2.5, 4.0, 8.0, 16.0, 32.0] + ([64.0] if full else [])
    layers = [2.0, 10.0, 40.0]
    ys = np.linspace(8.0, 32.0, 7)
    scan = []
    for lz in depths:
        for layer in layers:
            fit = profile_fit(sd.Walls(depth=lz, fluid_layer=layer), ys)
            scan.append({"depth": lz, "fluid_layer": layer, **fit})
        ctx.progress(f"profile Lz = {lz}")
    fibers = []
    chains = (2, 4, 8) if full else (4,)
    for n in chains:
        Tu = unbounded_period(n)
        for H in (40.0, 160.0):
            for lz in depths:
                w = sd.Walls(gap=H, depth=lz, fluid_layer=DEFAULT_FLUID_LAYER)
                g = local_shear(w, 0.5 * H)
                T = cell_period(w, n, 0.5 * H)
                fibers.append({"n": n, "gap": H, "depth": lz, "gamma_local": g,
                               "ratio": T * g / Tu})
        ctx.progress(f"fiber a_r = {n}")
    metrics = []
    for r in scan:
        metrics.append(info_metric(
            f"γ_eff/γ Lz={r['depth']:g} layer={r['fluid_layer']:g}", r["gamma_ratio"], 1.0,
            reason="wall slip of the bumpy wall (1 = plane wall)"))
    default = next(r for r in scan if r["depth"] == DEFAULT_DEPTH
                   and r["fluid_layer"] == DEFAULT_FLUID_LAYER)
    metrics.append(Metric(
        "default cell: deviation from a straight line / U", default["residual"], 0.0, 1e-4,
        absolute=True,
        reason="Stokes flow between walls periodic in x is linear in y up to terms decaying "
        "as exp(-2π d/spacing) (< 1e-5 at d >= 8 from the rows); 1e-4 U allows the Ewald "
        "tolerance (1e-6 relative) times the wall forces"))
    metrics.append(info_metric(
        "default cell: apparent lower wall y0", default["y0"], 0.0,
        reason="where the fitted profile reaches -U (plane wall: y0 = 0)"))
    for f in fibers:
        ok = f["n"] == 4 and f["gap"] == 160.0 and f["depth"] == DEFAULT_DEPTH
        metrics.append(Metric(
            f"T·γ_loc/T_unb a_r={f['n']} H={f['gap']:g} Lz={f['depth']:g}", f["ratio"], 1.0,
            0.01 if ok else None,
            reason="isolated fiber at the default Lz, far from the walls: the issue's 1 % "
            "(unbounded SD at the same local shear)" if ok else
            "information: the fiber's z-images (small Lz) and the walls (H = 40)"))
    return CaseResult(
        metrics=metrics,
        params={"depths": depths, "fluid_layers": layers, "probe_y": ys.tolist(),
                "default_depth": DEFAULT_DEPTH, "default_fluid_layer": DEFAULT_FLUID_LAYER},
        data={"profile_scan": scan, "fiber_scan": fibers},
    )


@register(
    "wall_cell_empty",
    suite="quick",
    solver="sd wall cell, no particles (general solver path) and probe spheres",
    reference="eta_r = 1 by definition (normalised by a separate particle-free solve); "
    "Couette flow u = U(2y/H - 1)",
    description="Particle-free cell: relative viscosity, wall forces and the probe profile.",
)
def wall_cell_empty(ctx: RunContext) -> CaseResult:
    """η_r of the empty cell at several times and the probe profile against Couette."""
    from sd.boundaries.rows import empty_cell_torque

    w = sd.Walls()
    etas, dtq = [], []
    for t in (0.0, 0.25, 0.7):
        st = solve_configuration(sd.System(walls=w), np.zeros((0, 2)), np.zeros(0), True, t=t)
        etas.append(st.viscosity)
        # scale: the moment of the wall shear force over one sphere spacing (the empty
        # cell's torques themselves vanish to round-off here)
        scale = float(np.abs(st.wall_force[:, 0]).max()) * w.spacing
        dtq.append(float(np.abs(st.wall_torque - empty_cell_torque(w, t)).max()) / scale)
    ys = np.linspace(1.5, w.gap - 1.5, 21)
    probe = np.array([_probe(w, y) for y in ys])
    couette = w.couette(ys)
    mid = abs(_probe(w, 0.5 * w.gap)[0])
    return CaseResult(
        metrics=[
            Metric("max |η_r − 1| (t = 0, 0.25, 0.7)", float(np.abs(np.array(etas) - 1).max()),
                   0.0, 1e-10, absolute=True,
                   reason="consistency of the solver's wall-force path with the dedicated "
                   "particle-free solve; round-off of 480-row dense solves"),
            Metric("max |T_wall − T_empty| / (F_x spacing) (t = 0, 0.25, 0.7)", max(dtq), 0.0,
                   1e-10, absolute=True, kind="consistency",
                   reason="sd against sd: the solver's wall torque about the rows' centre "
                   "lines (CONVENTIONS.md) against the dedicated particle-free solve, which "
                   "places its reference points independently; round-off, relative to the "
                   "moment of the wall force over one spacing (a reference point moved by "
                   "δy changes the torque by δy F_x)"),
            Metric("probe at mid-gap U/U_wall", mid, 0.0, 1e-12, absolute=True,
                   reason="exact: the cell is invariant under rotation by π about a mid-gap "
                   "point (rows aligned at t = 0), which reverses the probe's velocity"),
            Metric("max |u_probe − u_Couette| / U", float(np.abs(probe[:, 0] - couette).max()),
                   0.0, None, reason="information: the bumpy, leaky wall slips; largest next "
                   "to the rows"),
        ],
        params={"gap": w.gap, "length": w.length, "depth": w.depth,
                "fluid_layer": w.fluid_layer},
        data={"y": ys.tolist(), "u_probe": probe[:, 0].tolist(),
              "omega_probe": probe[:, 1].tolist(), "u_couette": couette.tolist()},
    )


def gcb_free_sphere() -> dict[str, np.ndarray]:
    """Free-sphere velocity near a plane in shear from the GCB (1967) table.

    Force- and torque-free sphere at height h in u = γ y (wall at rest): with the table's
    F = 6π(U Ft + Ω Fr) + 6π h γ Fs = 0 and T = 8π(U Tt + Ω Tr) + 4π γ Ts = 0 (their
    rotation about +y is our −z): U/(γh) and Ω_z/γ.
    """
    from reference.two_sphere import reference_data_dir

    path = reference_data_dir() / "sphere_wall_resistance_GCB1967.csv"
    rows = [ln.split(",") for ln in path.read_text().splitlines()
            if ln.strip() and not ln.startswith("#")][1:]
    tab = np.array([[float(v) if v else np.nan for v in r[:7]] for r in rows])
    tab = tab[np.isfinite(tab[:, 0])]
    h, Ft, Tt, Fr, Tr, Fs, Ts = tab.T
    U = np.empty(h.size)
    W = np.empty(h.size)
    for i in range(h.size):
        u, om = np.linalg.solve([[Ft[i], Fr[i]], [Tt[i], Tr[i]]], [-h[i] * Fs[i], -Ts[i] / 2])
        U[i], W[i] = u / h[i], -om
    return {"h": h, "U": U, "Omega": W}


@register(
    "free_sphere_wall",
    suite="quick",
    solver="sd wall cell with the exact sphere-plane correction (sd.boundaries.walls, "
    "sd.nearfield.sphere_plane)",
    reference="Goldman, Cox & Brenner (1967) free sphere near a plane in shear (shared table)",
    description="Force- and torque-free sphere near the lower wall: U/(γh), Ω/γ against GCB.",
)
def free_sphere_wall(ctx: RunContext) -> CaseResult:
    """Deviation from GCB with h/a, near the lower and the upper wall, for the default
    cell and other spacings / Lz.

    The upper wall is the lower one under the cell's point symmetry (x, y) → (−x, H − y):
    a sphere at y = H − h moves relative to the upper wall (+U) at −(U − u_x) = the lower
    case's (u_x + U), and Ω_z is unchanged.  Checking it exercises the upper plane's
    columns (frame map, signs), which a lower-wall-only check cannot see.
    """
    ref = gcb_free_sphere()
    cells = {"default": sd.Walls(), "Lz=2.5": sd.Walls(depth=2.5), "Lz=16": sd.Walls(depth=16.0),
             "spacing=2.5": sd.Walls(spacing=2.5)}
    if ctx.suite != "full":
        cells = {k: cells[k] for k in ("default", "Lz=16")}
    out = {}
    metrics = []
    reason_check = ("inside the inner cut-off the sphere feels the exact plane wall: checks "
                    "the double-counting plumbing (R_ss, u_bg, Couette terms) and "
                    "sd.nearfield.sphere_plane; 2e-3 = the table's 4-5 printed digits on U, "
                    "Ω solved from 6 entries")
    for name, w in cells.items():
        g = w.shear_rate
        x0 = 0.5 * w.length + 0.5 * w.spacing
        for wall in ("lower", "upper"):
            res = []
            for h in ref["h"]:
                if wall == "lower":
                    u, om = _probe(w, float(h), x=x0)
                    res.append(((u + w.speed) / (g * h), om / g))
                else:
                    u, om = _probe(w, w.gap - float(h), x=x0)
                    res.append(((w.speed - u) / (g * h), om / g))
            res = np.array(res)
            key = name if wall == "lower" else f"{name} upper"
            out[key] = {"U": res[:, 0].tolist(), "Omega": res[:, 1].tolist()}
            for i, h in enumerate(ref["h"]):
                near = h - 1.0 <= 2.0  # inside WALL_INNER: the exact correction acts fully
                check = near and name == "default"
                for q, col in (("U/(γh)", 0), ("Ω/γ", 1)):
                    refv = ref["U" if col == 0 else "Omega"][i]
                    metrics.append(Metric(
                        f"{name} {wall} h={h:.4g} {q}", float(res[i, col]), float(refv),
                        2e-3 if check else None,
                        reason=reason_check if check else
                        "information: beyond δ = 2 the bumpy wall's far field (slip) decides"))
    return CaseResult(metrics=metrics, params={"cells": list(cells), "walls": ["lower", "upper"]},
                      data={"h": ref["h"].tolist(), "gcb_U": ref["U"].tolist(),
                            "gcb_Omega": ref["Omega"].tolist(), "sd": out})


@register(
    "wall_fiber_far",
    suite="quick",
    solver="sd wall cell, one lubricated chain at mid-gap (Ω(θ) quadrature)",
    reference="the exact rigid doublet (reference.two_sphere) for a_r = 2; unbounded "
    "lubricated SD period of the same chain at the cell's measured local shear rate "
    "(consistency)",
    description="Fiber far from the walls: H = 40, 80, 160.",
)
def wall_fiber_far(ctx: RunContext) -> CaseResult:
    """T·γ_loc / T_unbounded for a_r = 2, 4 at mid-gap."""
    chains = (2, 4)
    gaps = (40.0, 80.0, 160.0)
    metrics, rows = [], []
    for n in chains:
        Tu = unbounded_period(n)
        for H in gaps:
            w = sd.Walls(gap=H)
            g = local_shear(w, 0.5 * H)
            ratio = cell_period(w, n, 0.5 * H) * g / Tu
            rows.append({"n": n, "gap": H, "ratio": ratio, "gamma_local": g})
            last = H == gaps[-1]
            metrics.append(Metric(
                f"T·γ_loc/T_unb a_r={n} H={H:g}", ratio, 1.0, 0.01 if last else None,
                kind="consistency" if last else "value",
                reason="consistency (sd against sd's own unbounded period): within 1 % at the "
                "largest H (issue; walls 80a away, the residual is the fiber's z-images at "
                "the default Lz, see wall_cell_z)" if last
                else "information: wall effect at smaller H"))
            if last and n == 2:
                # independent: the exact rigid doublet from the published two-sphere tables
                T_ex = two_sphere.doublet_period(1.0)
                metrics.append(Metric(
                    f"T·γ_loc a_r=2 H={H:g} vs the exact doublet", ratio * Tu, T_ex, 0.01,
                    reason="the exact touching doublet (reference.two_sphere: Jeffrey–Onishi "
                    "functions, contact limit) far from the walls: 1 % as the issue's "
                    "far-field bound (walls 80a away; SD's own doublet error is 0.02 %, "
                    "rigid_doublet)"))
        ctx.progress(f"a_r = {n}")
    return CaseResult(metrics=metrics, params={"gaps": list(gaps), "chains": list(chains)},
                      data={"rows": rows})


@register(
    "wall_cell_performance",
    perf=True,
    suite="standard",
    solver="sd.solve in the wall cell (H = 40, Lx = 80: 80 wall spheres)",
    reference="issue targets: fiber of 4 <= 0.05 s; 300 free spheres <= 0.5 s (2 cores)",
    description="Wall-clock time of one lubricated solve of the paper's cell.",
)
def wall_cell_performance(ctx: RunContext) -> CaseResult:
    """Best of 3 (fiber) and of 2 (300 spheres) solves."""
    w = sd.Walls()
    fib = sd.System(fibers=[sd.Fiber(4, (40.0, 5.0), 0.3)], walls=w)
    sd.solve(fib)
    t_fib = best_time(lambda: sd.solve(fib), 3)
    rng = np.random.default_rng(7)
    pts: list[np.ndarray] = []
    while len(pts) < 300:
        p = rng.uniform([0.0, 1.05], [w.length, w.gap - 1.05])
        if all(math.hypot(d[0] - w.length * round(d[0] / w.length), d[1]) > 2.05
               for d in (p - q for q in pts)):
            pts.append(p)
    many = sd.System(spheres=[sd.Sphere(tuple(p)) for p in pts], walls=w)
    sd.solve(many)
    t_many = best_time(lambda: sd.solve(many), 2)
    return CaseResult(
        metrics=[
            Metric("one solve, fiber of 4 + walls [s]", t_fib, 0.05, 0.0, bound=True, unit="s",
                   timing=True,
                   reason="issue target (one step of the cell)"),
            Metric("one solve, 300 spheres + walls [s]", t_many, 0.5, 0.0, bound=True, timing=True,
                   unit="s", reason="issue target"),
        ],
        params={"n_wall_spheres": 2 * w.n_per_wall},
        data={"t_fiber": t_fib, "t_300": t_many},
    )


def half_turn_period(walls: sd.Walls, n_spheres: int, yc: float, dt_gamma: float,
                     tol: float = 1e-6, t_gamma: float = 24.0) -> dict[str, float]:
    """Period from the first half turn of a chain started upright at centroid height yc.

    The run lasts ``t_gamma``/γ̇ with step ``dt_gamma``/γ̇ (RK4, lubricated); T = 2 × the
    time between the first two upright crossings (:func:`sd.half_turn_times`), in units of
    the nominal 1/γ̇ = H/(2U).
    """
    g = walls.shear_rate
    system = sd.System(fibers=[sd.Fiber(n_spheres, (0.5 * walls.length, yc), math.pi / 2)],
                       walls=walls, ewald_tolerance=tol)
    traj = sd.simulate(system, t_end=t_gamma / g, dt=dt_gamma / g)
    tc = sd.half_turn_times(traj)
    if tc.size < 2:
        raise RuntimeError(f"no half turn within γ̇t = {t_gamma}: increase t_gamma")
    y = traj.fiber_center[:, 0, 1]
    return {"T": float(2.0 * (tc[1] - tc[0]) * g), "y_min": float(y.min()),
            "y_max": float(y.max())}


@register(
    "wall_convergence",
    suite="standard",
    solver="sd wall cell, one a_r = 4 fiber started upright near the wall (RK4, lubricated)",
    reference="the same run at the finest setting of each parameter (convergence, observed "
    "orders where they exist)",
    description="Period against wall-sphere spacing, Lx, Lz, fluid layer, Δt, Ewald tolerance.",
)
def wall_convergence(ctx: RunContext) -> CaseResult:
    """One parameter at a time about the defaults; standard suite: Δt at L/2l = 0.75 only."""
    n = 4
    two_l = 2.0 * n
    full = ctx.suite == "full"
    base = {"spacing": 2.0, "length": 80.0, "depth": DEFAULT_DEPTH,
            "fluid_layer": DEFAULT_FLUID_LAYER}
    studies_def = {"dt": [0.2, 0.1, 0.05]}
    if full:
        studies_def.update({"spacing": [4.0, 2.5, 2.0], "length": [40.0, 80.0, 160.0],
                            "depth": [4.0, 8.0, 16.0], "fluid_layer": [10.0, 40.0, 160.0],
                            "ewald_tol": [1e-4, 1e-6, 1e-8]})
    positions = (0.75, 2.5) if full else (0.75,)
    studies: dict[str, Any] = {}
    metrics: list[Metric] = []
    for name, values in studies_def.items():
        st = {"values": values, "T": {}}
        for L2l in positions:
            Ts = []
            for v in values:
                cell = dict(base)
                dt, tol = 0.05, 1e-6
                if name == "dt":
                    dt = v
                elif name == "ewald_tol":
                    tol = v
                else:
                    cell[name] = v
                w = sd.Walls(**cell)
                res = half_turn_period(w, n, L2l * two_l, dt, tol)
                Ts.append(res["T"])
                ctx.progress(f"{name} = {v}, L/2l = {L2l}: γ̇T = {res['T']:.5f}")
            st["T"][str(L2l)] = Ts
            e2 = abs(Ts[1] - Ts[2])
            metrics.append(info_metric(
                f"{name}: γ̇T change coarsest→finest, L/2l={L2l}", Ts[0], Ts[2],
                reason=f"convergence in {name} (finest = reference); "
                f"middle→finest {e2 / abs(Ts[2]):.1e} relative"))
            if name == "dt":
                metrics += dt_convergence_checks(Ts, values, f"L/2l={L2l}")
        studies[name] = st
    return CaseResult(metrics=metrics, params={"a_r": n, "base": base, "positions": positions},
                      data={"studies": studies})


def dt_convergence_checks(Ts: list[float], dts: list[float], tag: str) -> list[Metric]:
    """Observed order of the RK4 period in Δt and its Richardson error at the finest Δt.

    ``Ts`` at ``dts`` (halving).  The order must lie in [3, 6]: RK4 is fourth order in the
    phase, and the period of a periodic orbit may converge one order faster through error
    cancellation over the orbit (Euler's period converges at order 2, timestep_convergence);
    an order outside the band means the integrator or the step control is not what it
    claims.  The Richardson estimate |T(Δt) − T(Δt/2)| / (2^p − 1) at the finest Δt must be
    ≤ 1e-4 relative: an order of magnitude below the smallest period change the wall study
    reports (0.3 % at L/2l = 2.5), fixed by that purpose.  A NaN order (a zero difference,
    or a non-monotone sequence) fails.
    """
    d1, d2 = abs(Ts[0] - Ts[1]), abs(Ts[1] - Ts[2])
    ratio = dts[0] / dts[1]
    order = math.log(d1 / d2) / math.log(ratio) if d1 > 0 and d2 > 0 else math.nan
    est = d2 / (ratio ** order - 1.0) / abs(Ts[2]) if math.isfinite(order) else math.nan
    return [
        Metric(f"dt: observed order, {tag}", order, 4.5, 1.5, absolute=True,
               reason="RK4: order 4 in the phase, up to 5 on the period of a periodic orbit; "
               "band [3, 6] (see dt_convergence_checks)"),
        Metric(f"dt: Richardson error of γ̇T at Δtγ̇ = {dts[2]:g}, {tag}", est, 0.0, 1e-4,
               absolute=True,
               reason="relative; ≤ 1e-4, a tenth of the smallest period effect the wall "
               "study reports (see dt_convergence_checks)"),
    ]


@register(
    "sphere_plane_functions",
    suite="quick",
    solver="sd.nearfield.sphere_plane.resistance (the solver's tabulated exact functions)",
    reference="reference.bispherical.sphere_plane (independent exact solutions) and the "
    "Goldman-Cox-Brenner / Brenner table",
    description="Sphere-plane resistance functions Ft, Tt, Fr, Tr, Fs, Ts, Fn for gaps "
    "0.003-10.",
)
def sphere_plane_functions(ctx: RunContext) -> CaseResult:
    """Max relative deviation of each function from the bispherical reference."""
    from reference import bispherical
    from sd.nearfield import sphere_plane

    names = ("Ft", "Tt", "Fr", "Tr", "Fs", "Ts", "Fn")
    ref_key = {"Fn": "lambda"}
    delta = np.geomspace(0.003, 10.0, 25)
    mine = sphere_plane.resistance(delta)
    ref = np.array([[bispherical.sphere_plane(1.0 + d)[ref_key.get(k, k)] for k in names]
                    for d in delta])
    err = np.abs(mine[:, :7] - ref) / np.abs(ref)
    metrics = [Metric(f"max rel. error {k} (δ = 0.003-10)", float(err[:, j].max()), 0.0, 1e-3,
                      absolute=True,
                      reason="issue requirement 1e-3 (the solver's table against an "
                      "independent exact solution written from the papers)")
               for j, k in enumerate(names)]
    return CaseResult(metrics=metrics, params={"delta": delta.tolist()},
                      data={"delta": delta.tolist(), "names": list(names),
                            "sd": mine[:, :7].tolist(), "ref": ref.tolist()})


@register(
    "wall_fiber_bem",
    suite="full",
    study=True,
    solver="sd wall cell (bumpy walls, exact sphere-plane correction), chain of 4 at spacing "
    "2.05 held at its centroid height",
    reference="reference.bem.chain_in_shear above one no-slip plane (3D boundary integrals, "
    "mesh-extrapolated)",
    description="Near-wall angular velocity of a rigid chain: the paper's row walls against "
    "a true plane wall.",
)
def wall_fiber_bem(ctx: RunContext) -> CaseResult:
    """Ω/γ̇ at θ = 0, π/4, π/2 for L/2l = 0.75 and 2.5, SD cell (nominal and local γ̇) vs BEM."""
    from reference.bem import chain_in_shear

    n, sp = 4, 2.05
    two_l = (n - 1) * sp + 2.0
    w = sd.Walls()
    g = w.shear_rate
    g_loc = local_shear(w, 0.5 * w.gap)
    metrics, rows = [], []
    for L2l in (0.75, 2.5):
        yc = L2l * two_l
        for th in (0.0, math.pi / 4, math.pi / 2):
            st = sd.solve(sd.System(fibers=[sd.Fiber(n, (0.5 * w.length, yc), th, spacing=sp)],
                                    walls=w))
            om_sd = float(st.fiber_omega[0]) / g
            v_sd = float(st.fiber_velocity[0, 1]) / g
            _, v_bem, om_bem = chain_in_shear(n, sp, th, height=yc)
            rows.append({"L2l": L2l, "theta": th, "omega_sd": om_sd, "omega_bem": om_bem,
                         "omega_sd_local": om_sd * g / g_loc, "v_sd": v_sd, "v_bem": v_bem})
            metrics.append(Metric(
                f"Ω/γ̇ L/2l={L2l} θ={math.degrees(th):.0f}°", om_sd, om_bem, None,
                reason=f"information (a study): SD row walls (nominal γ̇) vs BEM plane wall, "
                f"{om_sd / om_bem - 1:+.2%}; with the cell's local γ̇: {om_sd * g / g_loc:.4f} "
                f"({om_sd * g / g_loc / om_bem - 1:+.2%}). Cause of the difference: the rows "
                "are not a plane — they slip (γ̇_cell/γ̇ ≈ 0.91) and their apparent no-slip "
                "surface lies behind the row (wall_models); the smooth-plane model is the one "
                "checked against the BEM (plane_fiber_bem, plane_fiber_bem_table)"))
            ctx.progress(f"L/2l={L2l} θ={th:.2f}: SD {om_sd:.4f}, BEM {om_bem:.4f}")
    return CaseResult(metrics=metrics, params={"n": n, "spacing": sp, "gamma_local": g_loc},
                      data={"rows": rows})
