"""What the walls do to the viscosity (issue 12): the same monolayer suspension in the paper's
wall cell, between smooth planes, and in a sheared periodic (Lees–Edwards) bulk cell.

* ``suspension_bulk_vs_walls``: random sphere and fiber suspensions at one areal fraction
  φ = N π/(H Lx): the time-averaged η_r from the wall shear force (paper eq 9) and from the
  particle stresslets in the row cell, η_r between smooth planes (where the two estimates
  are the same number by the reciprocal theorem), and the bulk η_r from the stresslets of
  the same bodies in a Lees–Edwards cell of the same Lx × H × Lz.  The reference of the
  check is exact: at vanishing φ every estimate tends to 1; what is compared is the size of
  η_r − 1 (information) and the dependence of the row cell's wall-force η_r on its
  pure-fluid layer, which a measurement of the suspension cannot have.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

import sd
from benchmarks.registry import CaseResult, Metric, RunContext, info_metric, register


def _run(system: sd.System, strain: float, dt: float, g: float) -> dict[str, Any]:
    """Run for ``strain`` strain units and average the viscosity estimates over the second
    half (the first half is the start-up transient of the random configuration)."""
    traj = sd.simulate(system, t_end=strain / g, dt=dt / g, method="rk4", save_every=1)
    half = traj.t >= 0.5 * traj.t[-1]
    out = {"eta_stresslet": float(np.mean(traj.viscosity_stresslet[half]))}
    if traj.viscosity is not None:
        out["eta_wall"] = float(np.mean(traj.viscosity[half]))
    return out


@register(
    "suspension_bulk_vs_walls",
    suite="standard",
    solver="sd: the same random monolayer in the row-wall cell (two fluid layers), between "
    "smooth planes, and in a sheared Lees-Edwards cell (Ewald in the sheared lattice)",
    reference="internal consistency: between smooth planes the wall-force and stresslet η_r "
    "are one number (reciprocal theorem); bulk η_r from Batchelor's stress theorem",
    description="What the walls do to the viscosity: wall cell against bulk, and the row "
    "cell's dependence on its fluid layer.",
)
def suspension_bulk_vs_walls(ctx: RunContext) -> CaseResult:
    """Spheres and a_r = 4 fibers at φ ≈ 0.1 in the paper's 80 × 40 cell, 20 strain units
    (quick: a_r = 4 fibers only, a 40 × 20 cell, 3 strain units)."""
    full = ctx.suite == "full"
    H, Lx = (40.0, 80.0) if full else (20.0, 40.0)
    strain = 20.0 if full else 3.0
    dt = 0.1 if full else 0.15
    bodies = (("spheres", 1), ("fibers a_r=4", 4)) if full else (("fibers a_r=4", 4),)
    phi = 0.1
    rep = sd.Repulsion()
    metrics, rows = [], []
    for label, a_r in bodies:
        res: dict[str, Any] = {"bodies": label}
        walls = sd.Walls(gap=H, length=Lx)
        base = sd.random_suspension(walls=walls, aspect_ratio=a_r, areal_fraction=phi,
                                    seed=3, repulsion=rep)
        g = walls.shear_rate
        res["phi"] = base.n_spheres * math.pi / (H * Lx)
        res["rows"] = _run(base, strain, dt, g)
        thick = sd.Walls(gap=H, length=Lx, fluid_layer=2 * walls.fluid_layer)
        res["rows_thick_layer"] = _run(
            sd.System(fibers=base.fibers, spheres=base.spheres, walls=thick, repulsion=rep),
            strain, dt, g)
        plane = sd.Walls(gap=H, length=Lx, depth=walls.depth, model="plane")  # periodic
        res["plane"] = _run(
            sd.System(fibers=base.fibers, spheres=base.spheres, walls=plane, repulsion=rep),
            strain, dt, g)
        box = sd.Box(Lx, H, walls.depth)
        # Lz = 8 (the wall cell's) needs a pair cut-off below Lz/2; 3.95 keeps the fibers'
        # second neighbours (at exactly 4) out for every pair alike
        bulk = sd.System(fibers=base.fibers, spheres=base.spheres, box=box,
                         flow=sd.SimpleShear(g), repulsion=rep, lubrication_cutoff=3.95)
        res["bulk"] = _run(bulk, strain, dt, g)
        rows.append(res)
        ctx.progress(f"{label}: rows wall {res['rows']['eta_wall']:.4f} / stresslet "
                     f"{res['rows']['eta_stresslet']:.4f}; plane {res['plane']['eta_wall']:.4f};"
                     f" bulk {res['bulk']['eta_stresslet']:.4f}")
        pl = res["plane"]
        metrics.append(Metric(
            f"{label}: plane walls, wall-force η_r − stresslet η_r",
            pl["eta_wall"] - pl["eta_stresslet"], 0.0, 1e-10, absolute=True, kind="consistency",
            reason="between smooth planes the wall shear force (reciprocal theorem with the "
            "spheres' F, T, S) equals the particle stress Σ_b [S_b − x_b F_b^P] (bodies' "
            "stresslets + repulsion virial) exactly: round-off; a missing fiber dipole, "
            "virial or a wrong wall weight breaks it"))
        for key, lab in (("rows", "row cell (wall force)"),
                         ("rows_thick_layer", "row cell, fluid layer ×2 (wall force)"),
                         ("plane", "smooth planes"), ("bulk", "Lees–Edwards bulk (stresslets)")):
            v = res[key].get("eta_wall", res[key]["eta_stresslet"])
            metrics.append(Metric(f"{label}: (η_r − 1)/φ {lab}", (v - 1.0) / res["phi"],
                                  0.0, None, absolute=True,
                                  reason="information: what each cell calls the viscosity"))
        metrics.append(info_metric(
            f"{label}: row cell (η_r − 1), fluid layer ×2 / ×1",
            (res["rows_thick_layer"]["eta_wall"] - 1.0) / (res["rows"]["eta_wall"] - 1.0), 1.0,
            reason="a property of the suspension would not depend on the "
            "cell's pure-fluid layer; the leaky rows pass part of the particles' stress into it"))
    return CaseResult(metrics=metrics,
                      params={"gap": H, "length": Lx, "phi": phi, "strain": strain,
                              "dt_gamma": dt, "average": "second half of the run"},
                      data={"rows": rows})
