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
import time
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


def _sphere_near_wall(H: float, h: float, wall: str) -> dict[str, float]:
    """λ, U_F, U_shear, Ω_shear (as :func:`benchmarks.cases.plane.exact_sphere_plane`) of
    one sphere at distance h from the lower or the upper plane of a periodic cell
    H = L_x = L_z; the upper wall's by the mirror y → H − y (x → −x keeps the shear: the
    normal force and velocity change sign, U relative to the nearer wall)."""
    quiet = sd.Walls(gap=H, speed=0.0, model="plane", length=H, depth=H)
    shear = sd.Walls(gap=H, speed=0.5 * H, model="plane", length=H, depth=H)  # γ̇ = 1
    up = wall == "upper"
    y, s = (H - h, -1.0) if up else (h, 1.0)
    st_n = _sphere(quiet, y, (0.0, -s))
    st_p = _sphere(quiet, y, (1.0, 0.0))
    st_s = _sphere(shear, y)
    u_wall = 0.5 * H if up else -0.5 * H
    return {"lambda": 1.0 / (6 * math.pi * -s * float(st_n.sphere_velocity[0, 1])),
            "U_F": float(st_p.sphere_velocity[0, 0]),
            "U_shear": s * (float(st_s.sphere_velocity[0, 0]) - u_wall) / h,
            "Omega_shear": float(st_s.sphere_omega[0])}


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
    for H, L in ((10.0, 700.0), (20.0, 1400.0)):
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
                    "≲ 1e-4 of the self mobility at these L (derived: G₁/(A M₀) ≤ 1.2e-4 "
                    "at mid-gap, the Hele-Shaw sum cancelling part of it; measured 5e-6 at "
                    "L = 2000)"))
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

    # -- one sphere near either wall (H = L_x = L_z = 1000) against the exact bispherical
    #    sphere-plane solutions, at the heights where the exact table acts fully
    from benchmarks.cases.plane import HEIGHTS, exact_sphere_plane
    from sd.boundaries.planes import PLANE_INNER

    Hs = 1000.0
    worst: dict[tuple[str, str], float] = {}
    rows_b = []
    for h in HEIGHTS:
        if h - 1.0 > PLANE_INNER:
            continue
        ex = exact_sphere_plane(h)
        for wall in ("lower", "upper"):
            got = _sphere_near_wall(Hs, h, wall)
            for key, val in got.items():
                e = abs(val / ex[key] - 1.0)
                worst[(wall, key)] = max(worst.get((wall, key), 0.0), e)
            rows_b.append({"h": h, "wall": wall, "periodic": got, "exact": ex})
    for (wall, key), e in worst.items():
        metrics.append(Metric(
            f"one sphere near the {wall} wall (H = L = 1000, δ ≤ {PLANE_INNER:g}): max |{key} "
            "/ bispherical − 1|", e, 0.0, 1e-5, absolute=True,
            reason="issue 19: ≤ 1e-5 against the exact sphere-plane solutions (reference."
            "bispherical); the sphere-plane table is built to ≤ 1e-6, the far plane sees "
            "the near wall's screened Stokeslet (a force dipole, reflected back as O(h a/H²) "
            "≈ 1e-6) and the images at L = 1000 less; measured ≤ 1.5e-6"))
    data["one_sphere_bispherical"] = rows_b
    ctx.progress("bispherical rows done")

    # -- periodicity against the direct image sum (dense and sparse cells)
    rows2 = []
    # the sparse cell (40 × 24) and absolute values: periodic_plane_convergence (standard)
    for label, (H, Lx, Lz) in (("dense cell H=10, 20×8", (10.0, 20.0, 8.0)),):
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

    # -- the k = 0 term: the mean flow of a net force per cell
    H, Lx, Lz, y, y0 = 10.0, 12.0, 8.0, 3.0, 6.5
    gx, gz = np.meshgrid((np.arange(24) + 0.5) * Lx / 24, (np.arange(16) + 0.5) * Lz / 16)
    pts = np.column_stack([gx.ravel(), np.full(gx.size, y), gz.ravel()])
    P = ps.periodic_oseen(np.vstack([[0.0, y0, 0.0], pts]), ps.SlabSplit(H, Lx, Lz, 0.8))
    mean_flow = y * (H - y0) / (H * Lx * Lz)
    for c, lab in ((0, "x"), (2, "z")):
        metrics.append(Metric(
            f"mean u_{lab} over a period of a unit F_{lab} per cell (y = 3, y0 = 6.5, H = 10)",
            float(np.mean(P[3 + c::3, c])), mean_flow, 1e-8,
            reason="exact (Poisson): the cell average of the periodic field is its k = 0 "
            "term, the Couette-channel mean flow F y_<(H − y_>)/(H A) of a net force with "
            "the walls at rest; the trapezoid average over 24 × 16 points is spectrally "
            "accurate (measured 8e-11); 1e-8 = 10 × tol"))
    metrics.append(Metric("mean u_y over a period of a unit F_y per cell",
                          float(np.mean(P[4::3, 1])), 0.0, 1e-10, absolute=True,
                          reason="exact: no mean flow through the walls (incompressible, "
                          "u_y = 0 on both), the pressure carries a net normal force"))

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

    # -- the per-cell table of a monolayer against the pair sums (a different algorithm)
    from sd.farfield import periodic_table as pt

    rows_t = []
    for label, (H, Lx, Lz, n) in (("H=20, 40×8, 60 spheres", (20.0, 40.0, 8.0, 60)),
                                  ("H=10, 24×4, 24 spheres", (10.0, 24.0, 4.0, 24))):
        wt = sd.Walls(gap=H, model="plane", length=Lx, depth=Lz)
        xt = sd.random_suspension(walls=wt, aspect_ratio=1, n_spheres=n,
                                  seed=4).sphere_positions()
        sp = ps.choose_split(H, Lx, Lz)
        step = ps.table_step(H, Lx, Lz)
        q_tab = ps.remainder(xt, sp, "table")
        q_sum = ps.remainder(xt, sp, "ewald")
        err = float(np.abs(q_tab - q_sum).max() * 6 * math.pi)
        rows_t.append({"cell": label, "step": step, "error": err,
                       "table_MB": pt.table_nbytes(sp) / 2**20})
        metrics.append(Metric(
            f"{label}: tabulated Q vs the Ewald pair sums (× 6π)", err, 0.0, 1e-7,
            absolute=True,
            reason="a different algorithm for the same lattice sum: grid values by matrix "
            "products over modes and Hankel nodes, then degree-7 Lagrange interpolation; its "
            "error at the default step min(0.5, min(L_z, L_x/2, H)/16) is O(h⁸), measured "
            "≤ 2e-8 × 6π⁻¹ (periodic_plane_convergence); a wrong sign, image or symmetry is "
            "≥ 1e-4"))
    data["table"] = rows_t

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
    metrics.append(Metric("pulled bodies: normal force on both walls (State."
                          "wall_normal_force_total) − total push", float(
                              stp.wall_normal_force_total), 0.1, 1e-8,
                          reason="momentum balance (exact): the mean pressure difference "
                          "across the gap carries the net normal force Σ F_y = 0.1; the "
                          "solve's residual (~2e-10) sets the tolerance"))
    susp = sd.random_suspension(walls=wb, aspect_ratio=4, areal_fraction=0.2, seed=5)
    sts = sd.solve(susp)
    metrics.append(Metric("force-free suspension: wall-force η_r − stresslet η_r",
                          float(sts.viscosity - sts.viscosity_stresslet), 0.0, 1e-10,
                          absolute=True, reason="reciprocal theorem (exact): the wall shear "
                          "force of force- and torque-free bodies is their stresslet sum; "
                          "round-off"))

    # -- large cells: the dense solve in float32 factors refined in float64
    from sd.dynamics.solver import solve_configuration

    wm = sd.Walls(gap=20.0, speed=1.0, model="plane", length=130.0, depth=8.0)
    big = sd.random_suspension(walls=wm, aspect_ratio=1, n_spheres=250, seed=11)
    cb, ab = big.body_centers(), big.body_angles()
    st_m = solve_configuration(big, cb, ab, True)  # auto: 1500 rows, the mixed route
    st_i = solve_configuration(big, cb, ab, True, route="inverse")
    info = st_m.solve_info
    metrics.append(Metric("250 spheres (1500 rows): auto took the mixed route and its "
                          "refinement converged (1 = yes)",
                          float(info["route"] == "mixed" and "fallback" not in info), 1.0, 0.0,
                          reason="a refinement that stalls (a wrong residual or correction) "
                          "falls back to float64 silently; this says it did not"))
    metrics.append(info_metric("mixed route: refinement steps", float(info.get("steps", -1)),
                               reason="the error contracts by ~κ(M) u₃₂ per step"))
    rel = max(float(np.abs(getattr(st_m, k) - getattr(st_i, k)).max()
                    / np.abs(getattr(st_i, k)).max())
              for k in ("body_velocity", "body_omega", "stresslet"))
    metrics.append(Metric("mixed route vs the explicit inverse R = M⁻¹ + L (float64): max "
                          "relative difference", rel, 0.0, 1e-10, absolute=True,
                          reason="linear algebra, not a validation: the refinement stops at "
                          "a backward error ≤ √n u₆₄ ≈ 9e-15 of the same equations; the "
                          "lubricated system's conditioning may amplify both routes' "
                          "round-off to ~1e-11 (measured 1e-14)"))
    metrics.append(Metric("mixed route, 250 spheres: wall-force η_r − stresslet η_r",
                          float(st_m.viscosity - st_m.viscosity_stresslet), 0.0, 1e-10,
                          absolute=True, reason="reciprocal theorem (exact) on the mixed "
                          "route's own solution: round-off"))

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


# ---------------------------------------------------------------------------------- convergence
def _fiber_omega(walls: Any, yc: float, th: float, n: int = 4) -> float:
    st = sd.solve(sd.System(fibers=[sd.Fiber(n, (0.5 * walls.length, yc), th)], walls=walls))
    return float(st.fiber_omega[0])


@register(
    "periodic_plane_convergence",
    suite="standard",
    solver="sd.farfield.periodic_slab (Ewald split) and the periodic plane cell",
    reference="the same kernel at tol = 1e-12 (error vs cost); the direct image sum with the "
    "k = 0 term (absolute); otherwise convergence tables (information)",
    description="Periodic plane cell: error against cost of tol, the absolute image-sum "
    "comparison, convergence in L_z, L_x and Δt.",
)
def periodic_plane_convergence(ctx: RunContext) -> CaseResult:
    """tol sweep on 100 spheres in the default cell; image sums at R = 100 … 400 (absolute);
    a 4-chain's Ω against L_z and L_x; a fiber's period against Δt."""
    from sd.bodies.rigid import active_index
    from sd.farfield import periodic_slab as ps

    metrics: list[Metric] = []
    data: dict[str, Any] = {}
    # -- error vs cost of the method parameter
    H, Lx, Lz = 40.0, 80.0, 8.0
    sus = sd.random_suspension(walls=sd.Walls(gap=H, model="plane", length=Lx, depth=Lz),
                               aspect_ratio=1, areal_fraction=0.2, seed=4)
    x = sus.sphere_positions()
    comp = active_index(x.shape[0], True)
    sp13 = ps.choose_split(H, Lx, Lz, 1e-13)
    ref = ps.periodic_plane_mobility(x, H, Lx, Lz, comp, sp13, "ewald")
    scale = np.abs(ref).max()
    rows = []
    for tol in (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10):
        sp = ps.choose_split(H, Lx, Lz, tol)
        ps.periodic_plane_mobility(x[:3], H, Lx, Lz, active_index(3, True), sp)  # warm
        t0 = time.perf_counter()
        M = ps.periodic_plane_mobility(x, H, Lx, Lz, comp, sp, "ewald")
        dt = time.perf_counter() - t0
        err = float(np.abs(M - ref).max() / scale)
        rows.append({"tol": tol, "error": err, "time_s": dt, "modes": sp.n_modes(),
                     "rho_c": sp.rho_c, "w": sp.w})
        ctx.progress(f"tol {tol:g}: error {err:.2e}, {dt:.3f} s, {sp.n_modes()} modes")
        metrics.append(Metric(
            f"tol={tol:g}: max |M − M(tol=1e-13)|/max|M| (N={x.shape[0]})", err, 0.0, 10 * tol,
            absolute=True,
            reason="the error control: each neglected tail (Fourier beyond k_max, images "
            "beyond ρ_c, the residual's modes) is below tol of its sum's leading term; ×10 "
            "for the handful of such terms and components"))
    data["tol_sweep"] = rows
    metrics.append(info_metric("time ratio tol=1e-10 / tol=1e-4", rows[-1]["time_s"]
                               / rows[1]["time_s"], 1.0, timing=True,
                               reason="the cost of six more digits"))
    # -- the per-cell table: error against the pair sums vs grid step and degree
    from sd.farfield import periodic_table as pt

    q_ref = ps.remainder(x, sp13, "ewald")
    rows = []
    for step, deg in ((1.0, 7), (0.5, 7), (0.4, 7), (1.0 / 3.0, 7), (0.25, 7), (0.5, 5),
                      (0.5, 9)):
        t0 = time.perf_counter()
        tab = pt.monolayer_table(sp13, step, deg)
        t_build = time.perf_counter() - t0
        pt.table_remainder(x[:3], tab)  # compile
        t0 = time.perf_counter()
        q = pt.table_remainder(x, tab)
        t_eval = time.perf_counter() - t0
        err = float(np.abs(q - q_ref).max() * 6 * math.pi)
        rows.append({"step": step, "degree": deg, "error": err, "build_s": t_build,
                     "eval_s": t_eval, "MB": tab.nbytes / 2**20})
        ctx.progress(f"table h={step:.3g} p={deg}: error {err:.2e}, build {t_build:.2f} s")
        pt.clear_tables()
    data["table_sweep"] = rows
    h7 = [r for r in rows if r["degree"] == 7]
    order = float(np.polyfit(np.log([r["step"] for r in h7[1:]]),
                             np.log([r["error"] for r in h7[1:]]), 1)[0])
    metrics.append(Metric("table: observed order in the step (degree 7, h = 0.5 … 0.25)",
                          order, 8.0, 1.5, absolute=True,
                          reason="degree-7 Lagrange interpolation of a smooth function "
                          "converges as h⁸; an off-by-one stencil or a kink in the tabulated "
                          "function (a wrong image at n₀, a wrong margin) lowers the order"))
    default = next(r for r in rows if r["step"] == 0.5 and r["degree"] == 7)
    metrics.append(Metric("table at its default (h = 0.5, degree 7): max |ΔQ| × 6π",
                          default["error"], 0.0, 1e-7, absolute=True,
                          reason="the default's error budget, as stated in "
                          "sd.farfield.periodic_table (about 2e-8 measured)"))
    # -- absolute image-sum comparison, k = 0 term included
    rows = []
    for label, (Hc, Lxc, Lzc) in (("dense cell H=10, 20×8", (10.0, 20.0, 8.0)),
                                  ("sparse cell H=10, 40×24", (10.0, 40.0, 24.0))):
        xi, xj = np.array([3.0, 2.0, 1.0]), np.array([0.0, 6.5, 0.0])
        fast = _fast_block(xi, xj, Hc, Lxc, Lzc)
        fself = _fast_block(xj, xj, Hc, Lxc, Lzc)
        for f in (1.0, 2.0):
            R = f * 200.0 * math.sqrt(Lxc * Lzc / 160.0)
            d = direct_image_sum(3.0, 1.0, 2.0, 6.5, Hc, Lxc, Lzc, R)
            e = direct_image_sum(0.0, 0.0, 6.5, 6.5, Hc, Lxc, Lzc, R, self_pair=True)
            err = float(np.abs(d - fast).max() / np.abs(fast).max())
            err_s = float(np.abs(e - fself).max() / np.abs(fself).max())
            rows.append({"cell": label, "R": R, "pair": err, "self": err_s})
            ctx.progress(f"{label} R={R:.0f}: pair {err:.2e}, self {err_s:.2e}")
        metrics.append(Metric(f"{label}: pair block vs image sum, absolute (R={R:.0f})", err,
                              0.0, 1e-6, absolute=True,
                              reason="issue 19: ≤ 1e-6; absolute values test the k = 0 mean "
                              "flow as well (the window's k = 0 term added analytically, "
                              "module docstring); the window converges as the R rows show"))
        metrics.append(Metric(f"{label}: self block vs image sum, absolute (R={R:.0f})",
                              err_s, 0.0, 1e-6, absolute=True,
                              reason="as the pair block: the self term's images and the "
                              "residual at zero offset"))
    data["image_sum_absolute"] = rows
    # -- convergence in Lz and Lx: a 4-chain near the lower wall
    rows = []
    yc = 0.75 * 2.0 * 4  # L/2l = 0.75 for a_r = 4
    for Lzc in (8.0, 16.0, 32.0, 64.0):
        w = sd.Walls(gap=40.0, model="plane", length=80.0, depth=Lzc)
        rows.append({"Lz": Lzc, "Lx": 80.0, "omega_0": _fiber_omega(w, yc, 0.0),
                     "omega_90": _fiber_omega(w, yc, 0.5 * math.pi)})
    for Lxc in (40.0, 160.0, 320.0):
        w = sd.Walls(gap=40.0, model="plane", length=Lxc, depth=8.0)
        rows.append({"Lz": 8.0, "Lx": Lxc, "omega_0": _fiber_omega(w, yc, 0.0),
                     "omega_90": _fiber_omega(w, yc, 0.5 * math.pi)})
    iso = sd.Walls(gap=40.0, model="plane")
    rows.append({"Lz": math.inf, "Lx": math.inf, "omega_0": _fiber_omega(iso, yc, 0.0),
                 "omega_90": _fiber_omega(iso, yc, 0.5 * math.pi)})
    for r in rows:
        metrics.append(info_metric(f"Ω(θ=0)/γ̇, 4-chain at L/2l=0.75, Lx={r['Lx']:g} "
                                   f"Lz={r['Lz']:g}", r["omega_0"] / iso.shear_rate,
                                   rows[-1]["omega_0"] / iso.shear_rate,
                                   reason="the periodic images' effect on a lone chain "
                                   "(reference: isolated planes)"))
    data["cell_size"] = rows
    # -- Δt: a fiber's period in the periodic cell
    w = sd.Walls(gap=40.0, model="plane", length=80.0, depth=8.0)
    g = w.shear_rate
    rows = []
    for dtg in (0.4, 0.2, 0.1):
        traj = sd.simulate(sd.System(fibers=[sd.Fiber(4, (40.0, 12.0), 0.5 * math.pi)],
                                     walls=w), t_end=40.0 / g, dt=dtg / g, method="rk4",
                           save_every=1)
        tc = sd.half_turn_times(traj)
        T = 2.0 * (tc[-1] - tc[1]) / (tc.size - 2) * g
        rows.append({"dt_gamma": dtg, "T_gamma": float(T)})
        ctx.progress(f"Δtγ̇ = {dtg}: γ̇T = {T:.6f}")
    d1 = abs(rows[0]["T_gamma"] - rows[1]["T_gamma"])
    d2 = abs(rows[1]["T_gamma"] - rows[2]["T_gamma"])
    order = math.log2(d1 / d2) if d2 > 0 and d1 > 0 else math.nan
    metrics.append(info_metric("observed order of the period in Δt (RK4)", order, 4.0,
                               reason="Richardson from Δtγ̇ = 0.4, 0.2, 0.1 (the crossing "
                               "times are interpolated, which may cap the order)"))
    data["dt"] = rows
    return CaseResult(metrics=metrics, params={"H": H, "Lx": Lx, "Lz": Lz}, data=data)


# ---------------------------------------------------------------------------------- speed
@register(
    "periodic_plane_speed",
    suite="standard",
    perf=True,
    solver="sd.solve in the periodic plane cell and, side by side, in the paper's row cell",
    reference="issue 19 targets on 2 cores: 300 spheres ≤ 0.5 s, a fiber of 8 ≤ 20 ms, "
    "N = 1000 ≤ 3 s (timings: checked in the perf suite only)",
    description="Cost of one solve in the periodic plane cell: 300 spheres beside the row "
    "cell, a fiber of 8, N = 100 … 1000 and the cost exponent.",
)
def periodic_plane_speed(ctx: RunContext) -> CaseResult:
    """Best-of-3 solve times; the N sweep keeps φ ≈ 0.3 by growing L_x with N."""
    from benchmarks.registry import best_time, timing_metric
    from sd.farfield import periodic_slab as ps
    from sd.farfield import periodic_table as pt

    metrics: list[Metric] = []
    phi = 300 * math.pi / (40.0 * 80.0)
    per = sd.Walls(gap=40.0, model="plane", length=80.0, depth=8.0)
    rows_cell = sd.Walls(gap=40.0, length=80.0)
    s_p = sd.random_suspension(walls=per, aspect_ratio=1, areal_fraction=phi, seed=7)
    s_r = sd.random_suspension(walls=rows_cell, aspect_ratio=1, areal_fraction=phi, seed=7)
    sd.solve(s_p)
    sd.solve(s_r)
    pt.clear_tables()
    t0 = time.perf_counter()
    sd.solve(s_p)  # the first solve in a cell builds its table of Q (once per cell)
    t_first300 = time.perf_counter() - t0
    t_p = best_time(lambda: sd.solve(s_p), 3)
    t_r = best_time(lambda: sd.solve(s_r), 3)
    metrics.append(timing_metric(f"periodic planes, {s_p.n_spheres} spheres, H=40 80×8: one "
                                 "solve", t_p, 0.5, reason="issue 19 target"))
    metrics.append(info_metric("row cell, same spheres (+ 80 wall spheres): one solve", t_r,
                               0.5, timing=True, unit="s", reason="the paper's cell beside it"))
    metrics.append(info_metric("periodic planes / row cell time", t_p / t_r, 1.0, timing=True,
                               reason="the ratio, same run"))
    metrics.append(info_metric("periodic planes, 300 spheres: first solve in the cell (builds "
                               "the table of Q)", t_first300, t_p, timing=True, unit="s",
                               reason="once per cell and process (sd.farfield.periodic_table)"))
    x_p, sp_p = s_p.sphere_positions(), s_p.boundary.the_split()
    ps.remainder(x_p[:3], sp_p, "ewald")  # compile
    t0 = time.perf_counter()
    ps.remainder(x_p, sp_p, "ewald")
    t_ewald = time.perf_counter() - t0
    metrics.append(info_metric("periodic planes, 300 spheres: Q by the Ewald pair sums (the "
                               "method without the table)", t_ewald, t_p, timing=True,
                               unit="s", reason="what the table replaces in every solve"))
    f8 = sd.System(fibers=[sd.Fiber(8, (40.0, 12.0), 0.7)], walls=per)
    sd.solve(f8)
    t8 = best_time(lambda: sd.solve(f8), 5)
    metrics.append(timing_metric("periodic planes, a fiber of 8: one solve", t8, 0.02,
                                 reason="issue 19 target"))
    rows = []
    for n in (100, 200, 400, 1000):
        Lx = 80.0 * n / 300.0
        w = sd.Walls(gap=40.0, model="plane", length=Lx, depth=8.0)
        s = sd.random_suspension(walls=w, aspect_ratio=1, n_spheres=n, seed=3)
        t0 = time.perf_counter()
        # first call: compilation for a new size and the cell's table, not timed
        info = sd.solve(s).solve_info or {}
        t_first = time.perf_counter() - t0
        tt = best_time(lambda s=s: sd.solve(s), 2 if n >= 1000 else 3)
        rows.append({"N": n, "Lx": Lx, "time_s": tt, "first_s": t_first,
                     "route": info.get("route"), "steps": info.get("steps")})
        ctx.progress(f"N={n}: {tt:.3f} s ({info.get('route')})")
    # the float64 Schur route on the largest system, same run: what the mixed route saves
    from sd.dynamics.solver import solve_configuration

    c_l, a_l = s.body_centers(), s.body_angles()
    t64 = best_time(lambda: solve_configuration(s, c_l, a_l, True, route="schur"), 1)
    metrics.append(info_metric("periodic planes, N=1000: one solve by the float64 Schur route",
                               t64, rows[-1]["time_s"], timing=True, unit="s",
                               reason="the same system without the mixed-precision route "
                               "(auto's choice from 1200 rows)"))
    p = float(np.polyfit(np.log([r["N"] for r in rows]), np.log([r["time_s"] for r in rows]),
                         1)[0])
    metrics.append(timing_metric("periodic planes, N=1000 (Lx=267): one solve",
                                 rows[-1]["time_s"], 3.0, reason="issue 19 target"))
    metrics.append(info_metric("cost exponent in N (100 … 1000, φ ≈ 0.3)", p, 2.0, timing=True,
                               reason="fit of log t against log N: dense far field (N²) and "
                               "its Cholesky (N³) on 2 cores"))
    return CaseResult(metrics=metrics, params={"phi": phi},
                      data={"rows": rows, "t300_periodic": t_p, "t300_rows": t_r, "t_fiber8": t8,
                            "t300_first": t_first300, "t300_ewald_q": t_ewald,
                            "t1000_float64": t64})
