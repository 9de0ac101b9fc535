"""The periodic no-slip plane cell (issue 19): ``sd.Walls(model="plane", length=Lx, depth=Lz)``.

* ``periodic_plane_cell`` (quick): the checks — empty cell, one sphere against the isolated
  planes and Faxén, the fast periodic kernel against a direct image sum of the isolated
  two-wall kernel, independence of the Ewald split, momentum balance, a 4-chain near a wall
  against the BEM table, SPD of M and R in dense cells.
* ``periodic_plane_convergence`` (standard): error against cost of the method parameter
  (tol), the absolute image-sum comparison with the k = 0 term, convergence in L_z, L_x and
  Δt.
* ``periodic_plane_speed`` (perf): one solve of 300 spheres beside the row cell, a fiber of 8,
  N = 100 … 1000 and the cost exponent.

The direct image sum (:func:`direct_image_sum`) is the reference: the isolated two-wall
point-force kernel — Blake's images evaluated from ``reference.blake``'s symbolic tensor plus
the slab residual of :mod:`sd.farfield.slab` (a Hankel quadrature, not the Fourier sum) —
summed over explicit lattice images with a smooth radial window W(|n|/R) (a sharp disc
converges like R^-1 for the Hele-Shaw dipoles; a C∞ window converges faster than any
power, measured).  An isotropic window gives the conditionally convergent k = 0 term the
angular mean of the slab's long-wave limit, G₁ I − (3/2) f(y) f(y₀)/H³ I (f = y(H − y); the
Hele-Shaw pressure term averaged over directions), while a periodic cell, whose pressure is
periodic, has G₁ I (Ĝ_TT(0) in every direction): the reference adds (3/2) f f₀/(H³ A) to
xx and zz — derived, not fitted (the comparison of differences at equal heights, where the
term cancels, is made as well).
"""

from __future__ import annotations

import math
from functools import cache
from typing import Any

import numpy as np

import sd
from benchmarks.registry import CaseResult, Metric, RunContext, info_metric, register


# ---------------------------------------------------------------------------------- reference
@cache
def _blake_image_fn():
    """Blake's image tensor 8πG_img(R0, R1, R2, h) from reference.blake (sympy ring), as a
    numpy function (lower wall y = 0, R = x − P x₀, h = y₀)."""
    import sympy as sp

    from reference import blake as rb

    img, _ = rb.green_function()
    R0, R1, R2, h, s = sp.symbols("R0 R1 R2 h s")
    gens = (R0, R1, R2, h, s)
    exprs = [[img[i][j].as_expr(*gens) for j in range(3)] for i in range(3)]
    return sp.lambdify(gens, exprs, "numpy")


def _images_B(dx: np.ndarray, dz: np.ndarray, y: float, y0: float, H: float,
              free: np.ndarray) -> np.ndarray:
    """Superposed Blake point-force tensor B (n, 3, 3) at offsets (dx, dz): free Oseen
    (where ``free``) + lower image + upper image (reflected), from reference.blake."""
    f = _blake_image_fn()
    c = 1.0 / (8.0 * math.pi)
    out = np.zeros(dx.shape + (3, 3))
    for u, h, sign in ((y, y0, 1.0), (H - y, H - y0, -1.0)):
        R1 = np.full_like(dx, u + h)
        s = 1.0 / np.sqrt(dx * dx + R1 * R1 + dz * dz)
        m = np.array(f(dx, R1, dz, np.full_like(dx, h), s), dtype=float)  # (3, 3, n)
        m = np.moveaxis(np.broadcast_to(m, (3, 3) + dx.shape), (0, 1), (-2, -1))
        if sign < 0:
            m = m * np.array([1.0, -1.0, 1.0])[:, None] * np.array([1.0, -1.0, 1.0])[None, :]
        out += c * m
    r = np.stack([dx, np.full_like(dx, y - y0), dz], axis=-1)
    rn = np.linalg.norm(r, axis=-1)
    ok = free & (rn > 0)
    J = (np.eye(3) / np.where(ok, rn, 1.0)[:, None, None]
         + r[:, :, None] * r[:, None, :] / np.where(ok, rn, 1.0)[:, None, None] ** 3)
    out[ok] += c * J[ok]
    return out


def _window(s: np.ndarray) -> np.ndarray:
    """C∞ radial window: 1 for s ≤ 1/2, 0 for s ≥ 1."""
    t = np.clip(2.0 * s - 1.0, 0.0, 1.0)

    def f(u: np.ndarray) -> np.ndarray:
        return np.where(u > 0, np.exp(-1.0 / np.maximum(u, 1e-300)), 0.0)

    return f(1.0 - t) / (f(1.0 - t) + f(t))


def direct_image_sum(dx: float, dz: float, y: float, y0: float, H: float, Lx: float,
                     Lz: float, R: float, self_pair: bool = False) -> np.ndarray:
    """Σ_n W(|n|/R) G_slab(r + n) + the window's k = 0 correction (module docstring); for
    ``self_pair`` the free Stokeslet of n = 0 is left out (as in the periodic kernel)."""
    from sd.farfield.slab import pair_residual

    mx, mz = int(R / Lx) + 2, int(R / Lz) + 2
    p, q = np.meshgrid(np.arange(-mx, mx + 1), np.arange(-mz, mz + 1), indexing="ij")
    nx, nz = p.ravel() * Lx, q.ravel() * Lz
    s = np.hypot(nx, nz) / R
    keep = s < 1.0
    X, Z, wt = dx + nx[keep], dz + nz[keep], _window(s[keep])
    free = ~(self_pair & (np.hypot(nx[keep], nz[keep]) == 0.0))
    G = pair_residual(X, Z, y, y0, H) + _images_B(X, Z, y, y0, H, free)
    out = np.einsum("n,nij->ij", wt, G)
    c = 1.5 * y * (H - y) * y0 * (H - y0) / H**3 / (Lx * Lz)
    out[0, 0] += c
    out[2, 2] += c
    return out


def _fast_block(xi: np.ndarray, xj: np.ndarray, H: float, Lx: float, Lz: float,
                split: Any = None) -> np.ndarray:
    from sd.farfield import periodic_slab as ps

    sp = ps.choose_split(H, Lx, Lz) if split is None else split
    if np.array_equal(xi, xj):
        P = ps.periodic_oseen(np.array([xi]), sp)
        return P[0:3, 0:3]
    P = ps.periodic_oseen(np.array([xi, xj]), sp)
    return P[0:3, 3:6]


# ---------------------------------------------------------------------------------- helpers
def _iso_and_periodic(H: float, L: float) -> tuple[sd.Walls, sd.Walls]:
    return (sd.Walls(gap=H, speed=0.0, model="plane"),
            sd.Walls(gap=H, speed=0.0, model="plane", length=L, depth=L))


def _sphere(walls: Any, y: float, force: tuple[float, float] = (0.0, 0.0)) -> sd.State:
    return sd.solve(sd.System(spheres=[sd.Sphere((0.0, y), force=force)], walls=walls))


def _dense_configs(rng: np.random.Generator, n_cfg: int) -> list[sd.System]:
    """Random dense spheres and fibers (φ = 0.25–0.35) in a small periodic plane cell."""
    out = []
    for k in range(n_cfg):
        w = sd.Walls(gap=10.0, model="plane", length=16.0, depth=8.0)
        a_r = (1, 2, 4)[k % 3]
        out.append(sd.random_suspension(walls=w, aspect_ratio=a_r,
                                        areal_fraction=float(rng.uniform(0.25, 0.35)),
                                        seed=int(rng.integers(1_000_000))))
    return out


# ---------------------------------------------------------------------------------- the checks
@register(
    "periodic_plane_cell",
    suite="quick",
    solver="sd.Walls(model='plane', length, depth): RPB at the nearest image + the exact "
    "periodic two-wall point-force remainder (sd.farfield.periodic_slab), exact sphere-plane "
    "near field",
    reference="exact: Couette flow, momentum balance, SPD; the isolated plane model (L → ∞); "
    "Faxén's two-wall series (reference.two_walls); a direct image sum of the isolated "
    "two-wall kernel (reference.blake images + sd.farfield.slab residual); the BEM table",
    description="The periodic no-slip cell's checks: empty cell, one sphere, periodicity, "
    "split independence, momentum balance, a chain near a wall, SPD.",
)
def periodic_plane_cell(ctx: RunContext) -> CaseResult:
    """Every check of issue 19 that is cheap enough for the quick suite."""
    from benchmarks.cases import bem_tables
    from benchmarks.cases.plane import _omega_v, faxen_drag, plane_grand_resistance
    from sd.dynamics.solver import far_field_mobility
    from sd.farfield import periodic_slab as ps

    metrics: list[Metric] = []
    data: dict[str, Any] = {}

    # -- empty cell: Couette flow, η_r = 1
    w = sd.Walls(gap=20.0, speed=1.0, model="plane", length=40.0, depth=8.0)
    far = sd.System(spheres=[sd.Sphere((20.0, 10.0))], walls=w)
    u = far.boundary.ambient_velocity(np.array([[3.0, 0.0, 0.0], [3.0, 20.0, 0.0]]))
    metrics.append(Metric("empty cell: ambient u_x at the planes − (∓U)",
                          float(np.abs(u[:, 0] - [-1.0, 1.0]).max()), 0.0, 1e-14,
                          absolute=True, reason="the Couette flow is exact on the planes: "
                          "round-off"))
    st0 = sd.solve(sd.System(walls=w))
    metrics.append(Metric("empty cell η_r (wall shear force)", float(st0.viscosity), 1.0, 1e-12,
                          absolute=True, reason="exact: the particle-free wall stress is μγ̇ "
                          "over A_W = L_x L_z: round-off"))
    metrics.append(Metric("empty cell η_r (stresslets)", float(st0.viscosity_stresslet), 1.0,
                          1e-12, absolute=True, reason="exact: no bodies, no particle stress"))

    # -- one sphere, L ≫ H: the isolated-plane model; Faxén between the walls
    rows1 = []
    for H, L in ((10.0, 2000.0), (20.0, 4000.0)):
        iso, per = _iso_and_periodic(H, L)
        for y in (1.1, 0.25 * H, 0.5 * H, H - 1.1):
            for lab, F in (("parallel", (1.0, 0.0)), ("normal", (0.0, 1.0))):
                a = _sphere(iso, y, F).sphere_velocity[0]
                b = _sphere(per, y, F).sphere_velocity[0]
                comp = 0 if lab == "parallel" else 1
                rows1.append({"H": H, "L": L, "y": y, "force": lab, "iso": float(a[comp]),
                              "periodic": float(b[comp])})
                metrics.append(Metric(
                    f"H={H:g} y={y:g} {lab} mobility: periodic (L={L:g}) vs isolated planes",
                    float(b[comp]), float(a[comp]), 1e-4,
                    reason="issue 19: ≤ 1e-4; the periodic images add the mean flow "
                    "y(H−y)/(H A) of a net force and the Hele-Shaw lattice sum, "
                    "≲ 2e-5 of the self mobility at these L (derived: G₁/(A M₀))"))
        for where, y in (("mid", 0.5 * H), ("quarter", 0.25 * H)):
            st = _sphere(per, y, (1.0, 0.0))
            val = 1.0 / (6 * math.pi * float(st.sphere_velocity[0, 0]))
            ref = faxen_drag(H, where)
            metrics.append(Metric(
                f"H={H:g} {where} drag vs Faxén (periodic, L={L:g})", val, ref,
                0.003 if H == 10.0 else 0.001,
                reason="issue 19: ≤ 0.3 % at H = 10, better at larger H; what is left is the "
                "two-wall residual's O((a/H)³) Faxén terms (the series itself is exact to "
                "(a/l)⁵, its λ³… coefficients transcribed from Happel & Brenner)"))
    data["one_sphere"] = rows1
    ctx.progress("one sphere done")

    # -- periodicity against the direct image sum (dense and sparse cells)
    rows2 = []
    for label, (H, Lx, Lz) in (("dense cell H=10, 20×8", (10.0, 20.0, 8.0)),
                               ("sparse cell H=10, 40×24", (10.0, 40.0, 24.0))):
        pts = ((np.array([3.0, 2.0, 1.0]), np.array([0.0, 6.5, 0.0])),
               (np.array([-7.0, 2.0, 3.5]), np.array([0.0, 6.5, 0.0])))
        R = 200.0 * math.sqrt(Lx * Lz / 160.0)  # the same number of images in each window
        fast = [_fast_block(a, b, H, Lx, Lz) for a, b in pts]
        ref = [direct_image_sum(*(a - b)[[0, 2]], a[1], b[1], H, Lx, Lz, R) for a, b in pts]
        d_fast, d_ref = fast[0] - fast[1], ref[0] - ref[1]
        err = float(np.abs(d_fast - d_ref).max() / np.abs(d_ref).max())
        rows2.append({"cell": label, "R": R, "difference_error": err})
        metrics.append(Metric(
            f"{label}: periodic kernel difference vs direct image sum (R={R:.0f})", err, 0.0,
            1e-6, absolute=True,
            reason="issue 19: ≤ 1e-6 (fast method at tol 1e-9); the difference of two offsets "
            "at equal heights cancels the window's k = 0 term; the windowed image sum with "
            "πR²/A ≈ 785 images converges to ~3e-7 (periodic_plane_convergence: 8e-5, 3e-7, "
            "2e-9 at R = 100, 200, 400 in the dense cell)"))
    data["image_sum"] = rows2

    # -- independence of the Ewald split
    rng = np.random.default_rng(3)
    x = np.column_stack([rng.uniform(0, 20, 6), rng.uniform(1.05, 8.95, 6), rng.uniform(0, 8, 6)])
    P = [ps.periodic_oseen(x, ps.SlabSplit(10.0, 20.0, 8.0, wv)) for wv in (0.3, 0.6, 1.2)]
    spread = float(max(np.abs(p - P[0]).max() for p in P[1:]) / np.abs(P[0]).max())
    metrics.append(Metric("split width w = 0.3, 0.6, 1.2: max change of the periodic kernel",
                          spread, 0.0, 1e-8, absolute=True,
                          reason="the Ewald split is exact: the result cannot depend on w "
                          "beyond the tails neglected at tol = 1e-9 (a missing or double "
                          "counted piece of either sum moves with w)"))

    # -- momentum balance: pulled bodies; force-free suspension
    wb = sd.Walls(gap=20.0, speed=1.0, model="plane", length=40.0, depth=8.0)
    pulled = sd.System(fibers=[sd.Fiber(4, (10.0, 6.0), 0.4, force=(0.7, 0.0))],
                       spheres=[sd.Sphere((25.0, 12.0), force=(-0.2, 0.1))], walls=wb)
    stp = sd.solve(pulled)
    base = 2.0 * wb.speed * wb.area / wb.gap
    excess = (stp.wall_force[0, 0] - base) + (stp.wall_force[1, 0] + base)
    metrics.append(Metric("pulled bodies: excess wall shear forces − total pull", float(excess),
                          0.5, 1e-10, reason="momentum balance (exact): the walls take the net "
                          "force on the fluid, Σ F_x = 0.7 − 0.2"))
    susp = sd.random_suspension(walls=wb, aspect_ratio=4, areal_fraction=0.2, seed=5)
    sts = sd.solve(susp)
    metrics.append(Metric("force-free suspension: wall-force η_r − stresslet η_r",
                          float(sts.viscosity - sts.viscosity_stresslet), 0.0, 1e-10,
                          absolute=True, reason="reciprocal theorem (exact): the wall shear "
                          "force of force- and torque-free bodies is their stresslet sum; "
                          "round-off"))

    # -- a 4-chain near one wall (H large, L large) against the BEM table
    from reference.bem import tables as bem_data

    tab = bem_data.load()
    Hb, Lb = 400.0, 400.0
    wbem = sd.Walls(gap=Hb, speed=0.5 * Hb, model="plane", length=Lb, depth=Lb)  # γ̇ = 1
    rows3 = []
    for row in tab.plane():
        n, s, l2l, th = int(row["N"]), float(row["s"]), float(row["L2l"]), float(row["theta"])
        if n != 4 or not any(abs(l2l - q) < 1e-9 for q in (0.75, 2.5)):
            continue
        lab = f"N=4 L/2l={l2l:g} θ={math.degrees(th):.0f}°"
        om_b, v_b = float(row["omega"]["value"]), float(row["V"]["value"])
        om, v = _omega_v(wbem, n, float(row["height"]), th, s, "exact")
        a_om = bem_tables.BEM_FACTOR * bem_tables._rel(row["omega"]) + bem_tables.BEM_FLOOR
        metrics.append(Metric(f"Ω ({lab}) vs BEM", om, om_b, 0.005 + a_om,
                              reason="issue 19: within 0.5 % near a wall (H = L = 400: the far "
                              "wall and the images act at O((l/400)³) ~ 1e-6) + the BEM's "
                              "allowance"))
        if abs(math.sin(2.0 * th)) > 1e-9:
            metrics.append(Metric(f"V ({lab}) vs BEM", v, v_b, 0.05,
                                  reason="issue 19: within 5 % (V, the wall-induced drift, "
                                  "vanishes by symmetry at θ = 0, 90°, where it is not "
                                  "compared)"))
        rows3.append({"label": lab, "omega": om, "omega_bem": om_b, "v": v, "v_bem": v_b})
    data["bem"] = rows3
    ctx.progress("BEM rows done")

    # -- SPD in dense cells
    lam_m, lam_r = [], []
    for system in _dense_configs(np.random.default_rng(11), 6):
        xs = system.sphere_positions()
        M = far_field_mobility(system, xs)
        R = plane_grand_resistance(system)
        lam_m.append(float(np.linalg.eigvalsh(0.5 * (M + M.T)).min()))
        lam_r.append(float(np.linalg.eigvalsh(0.5 * (R + R.T)).min()))
    metrics.append(Metric("M positive definite on 6 dense cells (1 = all)",
                          float(all(v > 0 for v in lam_m)), 1.0, 0.0,
                          reason="a mobility must be positive definite"))
    metrics.append(Metric("R positive definite on 6 dense cells (1 = all)",
                          float(all(v > 0 for v in lam_r)), 1.0, 0.0,
                          reason="a resistance must be positive definite"))
    metrics.append(info_metric("min eig sym(M) × 6π, dense cells", 6 * math.pi * min(lam_m),
                               reason="smallest eigenvalue over the configurations"))
    data["spd"] = {"lam_m": lam_m, "lam_r": lam_r}
    return CaseResult(metrics=metrics, params={"tol": ps.DEFAULT_TOL}, data=data)
