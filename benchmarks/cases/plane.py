"""Smooth plane walls (issue 10): the Rotne–Prager–Blake far field with the exact near field.

* ``plane_sphere_wall``: one sphere above one plane (``sd.PlaneWall``) against the exact
  bispherical solutions (Brenner 1961; Goldman, Cox & Brenner 1967; ``reference.bispherical``):
  normal resistance, parallel mobility, the free sphere in shear, h/a = 1.003 … 10.
* ``plane_two_walls``: one sphere between two planes against Faxén's series (midplane and
  quarter plane, Happel & Brenner 1965 §7-4; ``reference.two_walls``).
* ``plane_spd``: the plane model's grand resistance symmetric positive definite on random
  configurations (spheres and fibers touching the planes and each other).
* ``plane_fiber_wall``: a rigid fiber above one plane: the period against L/2l and the
  normal velocity of the centroid against θ.
* ``plane_fiber_bem``: the same fiber held at its height, Ω and V against the 3D BEM
  (``reference.bem``, Blake's tensor), full suite.
* ``plane_performance``: one solve of a fiber of 8 above a plane, and of 200 spheres.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

import sd
from benchmarks.registry import CaseResult, Metric, RunContext, best_time, info_metric, register
from sd.boundaries.planes import PLANE_INNER
from sd.dynamics.solver import solve_configuration

#: heights h/a of the single-sphere checks (the issue's range)
HEIGHTS = (1.003, 1.01, 1.03, 1.1, 1.25, 1.5, 2.0, 3.0, 5.0, 7.5, 10.0)


def exact_sphere_plane(h: float) -> dict[str, float]:
    """Exact one-sphere quantities at centre height h above a plane (reference.bispherical):
    normal resistance λ, parallel mobility (U, Ω) under a unit force F_x in quiescent fluid,
    and the free sphere in shear U/(γ̇h), Ω/γ̇ (our Ω_z = −their Ω_y)."""
    from reference.bispherical import sphere_plane

    r = sphere_plane(h)
    K = np.array([[6 * math.pi * r["Ft"], 6 * math.pi * r["Fr"]],
                  [8 * math.pi * r["Tt"], 8 * math.pi * r["Tr"]]])
    # force/torque ON the sphere: F = 6π(U Ft + Ω_y Fr) + F_ext = 0 with F_ext = 1
    u_f, om_f = np.linalg.solve(K, [-1.0, 0.0])
    # free in shear: 6π(U Ft + Ω Fr) + 6π h Fs = 0, 8π(U Tt + Ω Tr) + 4π Ts = 0 (γ̇ = 1)
    u_s, om_s = np.linalg.solve(K, [-6 * math.pi * h * r["Fs"], -4 * math.pi * r["Ts"]])
    return {"lambda": r["lambda"], "U_F": u_f, "Omega_F": -om_f, "U_shear": u_s / h,
            "Omega_shear": -om_s}


def sd_sphere_plane(h: float, lubrication: bool = True) -> dict[str, float]:
    """The same quantities from sd with ``sd.PlaneWall``."""
    quiet = sd.PlaneWall(shear_rate=0.0)
    st_n = sd.solve(sd.System(spheres=[sd.Sphere((0.0, h), force=(0.0, -1.0))], walls=quiet),
                    lubrication)
    st_p = sd.solve(sd.System(spheres=[sd.Sphere((0.0, h), force=(1.0, 0.0))], walls=quiet),
                    lubrication)
    st_s = sd.solve(sd.System(spheres=[sd.Sphere((0.0, h))], walls=sd.PlaneWall(1.0)),
                    lubrication)
    return {"lambda": 1.0 / (6 * math.pi * -float(st_n.sphere_velocity[0, 1])),
            "U_F": float(st_p.sphere_velocity[0, 0]), "Omega_F": float(st_p.sphere_omega[0]),
            "U_shear": float(st_s.sphere_velocity[0, 0]) / h,
            "Omega_shear": float(st_s.sphere_omega[0])}


#: Tolerance of a lone sphere's motion for gaps δ ≤ PLANE_INNER, where sd applies the full
#: exact sphere-plane resistance: its (U, Ω, e3) rows are then sd.nearfield.sphere_plane's spline
#: table, built to ≤ 1e-6 from a bispherical solver converged to 1e-8
# (sd/nearfield/sphere_plane.py);
#: 1e-4 leaves two orders for the solve's round-off and is thirty times tighter than the
#: 0.3 % a wrong coefficient (Ts × 1.003) makes.
NEAR_TOL = 1e-4
NEAR_REASON = ("δ ≤ PLANE_INNER: the exact sphere-plane table acts fully, so this checks the "
               "double-counting rule, the frame map and sd.nearfield.sphere_plane against the "
               "independent bispherical solution; 1e-4 = table accuracy 1e-6 plus two orders "
               "for round-off (NEAR_TOL)")
#: Beyond PLANE_INNER the tapered correction fades and the Rotne-Prager-Blake far field
#: decides; its error is the first reflection it lacks, O((a/h)^4) ≤ (1/7.5)^4 = 3.2e-4
#: here, times coefficients of order one: 1e-3.
FAR_TOL = 1e-3
FAR_REASON = ("δ > PLANE_INNER: RPB far field with the tapered correction; its truncation "
              "O((a/h)^4) ≤ 3.2e-4 at h ≥ 7.5 times O(1) coefficients (FAR_TOL)")


@register(
    "plane_sphere_wall",
    suite="quick",
    solver="sd.PlaneWall: RPB far field + exact sphere-plane near field (sd.boundaries.planes)",
    reference="exact bispherical solutions (Brenner 1961; Goldman, Cox & Brenner 1967), "
    "reference.bispherical",
    description="One sphere above a smooth plane: normal resistance, parallel mobility, free "
    "sphere in shear, h/a = 1.003 … 10.",
)
def plane_sphere_wall(ctx: RunContext) -> CaseResult:
    """sd with and without the near field against the exact solutions."""
    metrics, rows = [], []
    for h in HEIGHTS:
        ex = exact_sphere_plane(h)
        lub = sd_sphere_plane(h, True)
        far = sd_sphere_plane(h, False)
        rows.append({"h": h, "exact": ex, "sd": lub, "rpb": far})
        near = h - 1.0 <= PLANE_INNER
        for key in ("lambda", "U_F", "U_shear", "Omega_shear"):
            metrics.append(Metric(
                f"h={h:g} {key}", lub[key], ex[key], NEAR_TOL if near else FAR_TOL,
                reason=(NEAR_REASON if near else FAR_REASON)))
        metrics.append(info_metric(
            f"h={h:g} Ω_F (rotation under F_x)", lub["Omega_F"], ex["Omega_F"],
            reason="the coupling vanishes far away (relative error meaningless "
            "there); the same solve as U_F"))
        for key in ("lambda", "U_shear"):
            metrics.append(info_metric(
                f"h={h:g} {key} far field only", far[key], ex[key],
                reason="RPB alone (no near field)"))
        ctx.progress(f"h = {h:g}")
    return CaseResult(metrics=metrics, params={"heights": list(HEIGHTS)}, data={"rows": rows})


def faxen_drag(H: float, where: str) -> float:
    """Faxén's parallel drag factor F/(6πμaU) at the midplane or quarter plane
    (reference.two_walls)."""
    from reference import two_walls

    return two_walls.faxen_midplane_parallel(1.0 / (0.5 * H)) if where == "mid" else \
        two_walls.faxen_quarter_parallel(1.0 / (0.25 * H))


def sd_drag_between(H: float, y: float) -> float:
    """sd's parallel drag factor of a sphere at height y between two planes at rest."""
    w = sd.Walls(gap=H, speed=0.0, model="plane")
    st = sd.solve(sd.System(spheres=[sd.Sphere((0.0, y), force=(1.0, 0.0))], walls=w))
    # torque-free: the translation–rotation coupling (zero at the midplane by symmetry,
    # O((a/l)^4) elsewhere) changes the drag only at O((a/l)^8)
    return 1.0 / (6 * math.pi * float(st.sphere_velocity[0, 0]))


def superposition_drag(H: float, y: float) -> float:
    """The drag factor of the far field with the two single-wall corrections superposed
    and no slab residual (information: what Swan & Brady 2010's superposition gives)."""
    from sd.bodies.rigid import active_index
    from sd.farfield.blake import blake_mobility

    M = blake_mobility(np.array([[0.0, y, 0.0]]), ((0.0, 1), (H, -1)),
                       components=active_index(1, True))
    # torque-free, strain-free: eliminate T and S (rows Ux, Uy, Ωz, e1, e2, e3)
    free = [1, 2, 3, 4, 5]
    u = M[0, 0] - M[0, free] @ np.linalg.solve(M[np.ix_(free, free)], M[free, 0])
    return 1.0 / (6 * math.pi * u)


@register(
    "plane_two_walls",
    suite="quick",
    solver="sd.Walls(model='plane'): two planes, superposed RPB wall corrections (+ the slab "
    "residual if present) and the exact sphere-plane near field",
    reference="Faxén (1923) series for a sphere between two walls, midplane and quarter plane "
    "(Happel & Brenner 1965, §7-4), reference.two_walls",
    description="Parallel drag of a sphere between two smooth planes, H/a = 10, 20, 40.",
)
def plane_two_walls(ctx: RunContext) -> CaseResult:
    """Drag factor at the midplane and quarter plane against Faxén."""
    metrics, rows = [], []
    for H in (10.0, 20.0, 40.0):
        for where, y in (("mid", 0.5 * H), ("quarter", 0.25 * H)):
            ref = faxen_drag(H, where)
            val = sd_drag_between(H, y)
            rows.append({"H": H, "where": where, "sd": val, "faxen": ref,
                         "superposition": superposition_drag(H, y)})
            metrics.append(Metric(
                f"H={H:g} {where} drag", val, ref, 0.01,
                reason="issue: within 1 % of Faxén's series (its truncation at (a/l)^5 is "
                "< 0.1 % here); superposing two single walls alone misses the first-order "
                "wall-wall reflection (2·9/16 vs 1.004 at the midplane: 3 % at H = 10), "
                "restored by the slab residual (sd.farfield.slab); what is left is its O((a/H)^3) "
                "Faxén terms"))
            metrics.append(info_metric(
                f"H={H:g} {where} drag, superposition only", rows[-1]["superposition"], ref,
                reason="far field with the two Blake images superposed, "
                "no slab residual (Swan & Brady 2010)"))
    return CaseResult(metrics=metrics, params={"gaps": [10, 20, 40]}, data={"rows": rows})


def _random_config(rng: np.random.Generator, n_fib: int, n_sph: int, H: float | None
                   ) -> sd.System:
    """Random non-overlapping fibers and spheres near the plane(s), some touching."""
    walls = sd.PlaneWall(1.0) if H is None else sd.Walls(gap=H, model="plane")
    top = 12.0 if H is None else H
    for _ in range(2000):
        fibers, spheres = [], []
        for _ in range(n_fib):
            th = rng.uniform(0, math.pi)
            n = int(rng.integers(2, 5))
            half = (n - 1) * abs(math.sin(th))
            yc = rng.uniform(1.0 + half, min(top - 1.0 - half, 1.0 + half + 4.0))
            if rng.random() < 0.3:
                yc = 1.0 + half + 1e-3  # touching the lower plane
            fibers.append(sd.Fiber(n, (rng.uniform(0, 12), yc), th))
        for _ in range(n_sph):
            y = 1.0 + 1e-3 if rng.random() < 0.3 else rng.uniform(1.0, min(top - 1.0, 8.0))
            spheres.append(sd.Sphere((rng.uniform(0, 12), y)))
        try:
            return sd.System(fibers=fibers, spheres=spheres, walls=walls)
        except sd.OverlapError:
            continue
    raise RuntimeError("no non-overlapping configuration found")


def plane_grand_resistance(system: sd.System) -> np.ndarray:
    """The plane model's full grand resistance R = M_RPB⁻¹ + pairs + sphere-plane terms."""
    from sd.bodies.rigid import active_index
    from sd.boundaries.planes import plane_terms
    from sd.dynamics.assembly import add_pair_blocks, position_map
    from sd.dynamics.solver import far_field_mobility, lubrication_terms

    x = system.sphere_positions()
    n = x.shape[0]
    R = np.linalg.inv(far_field_mobility(system, x))
    loc, blocks = lubrication_terms(system, x)
    if len(loc):
        add_pair_blocks(R, loc, blocks)
    where = position_map(11 * n, active_index(n, True))
    p_loc, p_blocks = plane_terms(system.walls, x, where, system.lubrication_floor)
    if len(p_loc):
        add_pair_blocks(R, p_loc, p_blocks)
    return R


@register(
    "plane_spd",
    suite="quick",
    solver="sd plane model: M_RPB and R = M_RPB⁻¹ + pair + sphere-plane terms",
    reference="exact properties: a mobility/resistance is symmetric positive definite "
    "(dissipation > 0) for every non-overlapping configuration",
    description="Symmetry and positive definiteness on random configurations, one and two "
    "planes.",
)
def plane_spd(ctx: RunContext) -> CaseResult:
    """Smallest eigenvalue of sym(M), sym(R) and the asymmetry over random configurations."""
    from sd.dynamics.solver import far_field_mobility

    rng = np.random.default_rng(7)
    n_cfg = 40 if ctx.suite == "full" else 12
    lam_m, lam_r, asym_m, asym_r = [], [], [], []
    for k in range(n_cfg):
        H = (None, 10.0, 40.0)[k % 3]
        system = _random_config(rng, 2, 4, H)
        x = system.sphere_positions()
        M = far_field_mobility(system, x)
        R = plane_grand_resistance(system)
        asym_m.append(float(np.abs(M - M.T).max() / np.abs(M).max()))
        asym_r.append(float(np.abs(R - R.T).max() / np.abs(R).max()))
        lam_m.append(float(np.linalg.eigvalsh(0.5 * (M + M.T)).min()))
        lam_r.append(float(np.linalg.eigvalsh(0.5 * (R + R.T)).min()))
    metrics = [
        Metric("max |M − Mᵀ|/max|M|", max(asym_m), 0.0, 1e-12, absolute=True,
               reason="every block built from its own formula (no mirroring in sd.farfield.blake): "
               "round-off only"),
        Metric("max |R − Rᵀ|/max|R|", max(asym_r), 0.0, 1e-10, absolute=True,
               reason="M⁻¹ (round-off amplified by cond(M)) plus symmetric corrections"),
        info_metric("min eig sym(M)", min(lam_m), 0.0,
               reason="smallest eigenvalue over the configurations"),
        Metric("M positive definite (1 = all)", float(all(v > 0 for v in lam_m)), 1.0, 0.0,
               reason="a mobility must be positive definite"),
        Metric("R positive definite (1 = all)", float(all(v > 0 for v in lam_r)), 1.0, 0.0,
               reason="a resistance must be positive definite (the sphere-plane correction "
               "R_ex − R_1 keeps it so)"),
    ]
    metrics.append(info_metric("min eig sym(R)", min(lam_r), 0.0,
                          reason="smallest eigenvalue over the configurations"))
    return CaseResult(metrics=metrics, params={"configurations": n_cfg},
                      data={"lam_m": lam_m, "lam_r": lam_r})


def _omega_v(walls: Any, n: int, yc: float, th: float, spacing: float = 2.0,
             body_correction: str | None = None, x0: float = 0.0) -> tuple[float, float]:
    st = sd.solve(sd.System(fibers=[sd.Fiber(n, (x0, yc), th, spacing=spacing)], walls=walls),
                  body_correction=body_correction)
    return float(st.fiber_omega[0]), float(st.fiber_velocity[0, 1])


def fixed_height_period(walls: Any, n: int, yc: float, n_theta: int = 25,
                        body_correction: str | None = None, x0: float = 0.0
                        ) -> dict[str, Any]:
    """Period ∫dθ/|Ω(θ)| of the fiber held at height yc (Ω(θ) on [0, π], fore-aft
    symmetric), and V(θ) of its centroid (``body_correction``: System's default if None)."""
    from scipy.integrate import trapezoid

    th = np.linspace(0.0, math.pi, n_theta)
    om, v = np.array([_omega_v(walls, n, yc, t, body_correction=body_correction, x0=x0)
                      for t in th]).T
    T = 2.0 * trapezoid(1.0 / np.abs(om), th)
    return {"theta": th.tolist(), "omega": om.tolist(), "v": v.tolist(), "T": float(T)}


def _block_index(n: int, i: int) -> np.ndarray:
    """Rows/columns of sphere i in an 11N matrix ordered [U|Ω|E] (F|T|S)."""
    return np.r_[3 * i + np.arange(3), 3 * n + 3 * i + np.arange(3),
                 6 * n + 5 * i + np.arange(5)]


#: 11×11 block slices: rows U, Ω, E; columns F, T, S
_ROWS = {"U": slice(0, 3), "Ω": slice(3, 6), "E": slice(6, 11)}
_COLS = {"F": slice(0, 3), "T": slice(3, 6), "S": slice(6, 11)}


def block_type_errors(R: np.ndarray, G: np.ndarray, prefix: str,
                      worst: dict[str, float]) -> None:
    """Update ``worst[prefix + "UF"]`` … with max |G − R| / max |R| of each block type of
    one 11×11 block (absolute where the reference block type is zero)."""
    for rk, rs in _ROWS.items():
        for ck, cs in _COLS.items():
            scale = np.abs(R[rs, cs]).max()
            d = np.abs(G[rs, cs] - R[rs, cs]).max()
            key = f"{prefix}{rk}{ck}"
            worst[key] = max(worst.get(key, 0.0), float(d / scale if scale > 0 else d))
#: both sides evaluate exact closed forms in double precision (observed ≲ 2e-15); 1e-10
#: leaves five orders for round-off and is eight orders below any coefficient error
BLAKE_TOL = 1e-10


@register(
    "plane_blake_blocks",
    suite="quick",
    solver="sd.farfield.blake.wall_correction (the RPB wall correction of the FTS mobility)",
    reference="reference.blake.wall_correction_reference: Blake's image system "
    "differentiated symbolically (sympy), Faxén operators applied exactly",
    description="Every self and pair block (UF … ES) of the wall correction on random "
    "configurations above a lower plane and below an upper one.",
)
def plane_blake_blocks(ctx: RunContext) -> CaseResult:
    """Max relative error per block type (self and pair apart), three configurations per
    side: a wrong sign or coefficient of any term of any block fails."""
    from reference import blake as rb
    from sd.farfield import blake as sb

    rng = np.random.default_rng(16)
    worst: dict[str, float] = {}
    for side, plane_y in ((1, 0.0), (-1, 3.5)):
        for _ in range(3):
            n = 4
            x = np.c_[rng.uniform(-4.0, 4.0, n), np.zeros(n), rng.uniform(-2.0, 2.0, n)]
            # heights 1.05 … 5 above (side 1) or below (side -1) the plane, spheres apart
            while True:
                x[:, 1] = plane_y + side * rng.uniform(1.05, 5.0, n)
                d = np.linalg.norm(x[:, None] - x[None], axis=-1) + 10 * np.eye(n)
                if d.min() >= 2.05:
                    break
                x[:, 0] = rng.uniform(-4.0, 4.0, n)
            ref = rb.wall_correction_reference(x, plane_y, side)
            got = sb.wall_correction(x, plane_y, side)
            for a in range(n):
                for b in range(n):
                    ia, ib = _block_index(n, a), _block_index(n, b)
                    block_type_errors(ref[np.ix_(ia, ib)], got[np.ix_(ia, ib)],
                                      "self " if a == b else "pair ", worst)
    metrics = [Metric(f"{k}: max relative block error", v, 0.0, BLAKE_TOL, absolute=True,
                      reason="independent symbolic derivation of the same image system; "
                      "round-off only (BLAKE_TOL)") for k, v in sorted(worst.items())]
    return CaseResult(metrics=metrics, params={"configurations": 6, "spheres": 4})


#: allowed deviation of a fitted far-field decay exponent from the theoretical one
DECAY_BAND = 0.5


@register(
    "plane_fiber_wall",
    suite="quick",
    solver="sd.PlaneWall (γ̇ = 1), one lubricated fiber held at centroid height L",
    reference="far-field theory: decay exponents −3 (rotation) and −2 (normal velocity) of "
    "the reflected stresslet (Blake 1971); the ratios' denominator is the unbounded "
    "lubricated SD period of the same fiber; the shipped BEM rows: plane_fiber_bem_table",
    description="Fiber above one smooth plane: period ratio against L/2l, normal velocity "
    "against θ, decay with L/2l.",
)
def plane_fiber_wall(ctx: RunContext) -> CaseResult:
    """T(L/2l)/T_unbounded and max V(θ) for a_r = 2, 4; power-law fit of the decay."""
    from benchmarks.cases.walls import unbounded_period

    full = ctx.suite == "full"
    positions = (0.625, 0.667, 0.75, 1.0, 1.667, 2.5, 5.0)
    chains = (2, 4)
    nth = 25 if full else 13
    w = sd.PlaneWall(1.0)
    metrics, rows = [], []
    for n in chains:
        Tu = unbounded_period(n)
        for L2l in positions:
            yc = L2l * 2.0 * n
            r = fixed_height_period(w, n, yc, nth)
            v = np.array(r["v"])
            i = int(np.argmax(np.abs(v)))
            rows.append({"a_r": n, "L2l": L2l, "ratio": r["T"] / Tu, "v_max": float(v[i]),
                         "theta_vmax": float(np.degrees(r["theta"][i])), **r})
            ctx.progress(f"a_r={n} L/2l={L2l}: T/T_unb = {r['T'] / Tu:.4f}")
        fit = [rr for rr in rows if rr["a_r"] == n and rr["L2l"] >= 1.0]
        lx = np.log([rr["L2l"] for rr in fit])
        p_T = np.polyfit(lx, np.log(np.abs(np.array([rr["ratio"] for rr in fit]) - 1.0)), 1)[0]
        p_V = np.polyfit(lx, np.log(np.abs([rr["v_max"] for rr in fit])), 1)[0]
        metrics.append(Metric(f"a_r={n} decay exponent of T/T_unb − 1 (L/2l ≥ 1)", float(p_T),
                              -3.0, DECAY_BAND, absolute=True,
                              reason="far-field theory: a force-free body near a plane feels "
                              "the reflected stresslet, whose velocity gradient at the body "
                              "∝ L^-3 turns it (Ω ∝ ∇u_reflected); ± 0.5 (DECAY_BAND): the "
                              "next reflection, O(L^-4) relative to O(L^-3) at L/2l ≥ 1, "
                              "bends a fit over L/2l = 1 … 5 by less"))
        metrics.append(Metric(f"a_r={n} decay exponent of max V (L/2l ≥ 1)", float(p_V),
                              -2.0, DECAY_BAND, absolute=True,
                              reason="far-field theory: the Blake image of a stresslet moves "
                              "the body at ∝ L^-2 normal to the wall; ± 0.5 as above "
                              "(DECAY_BAND)"))
        for rr in rows:
            if rr["a_r"] == n:
                metrics.append(info_metric(f"a_r={n} L/2l={rr['L2l']} T/T_unb", rr["ratio"], 1.0,
                                      reason="the wall effect on the period"))
    return CaseResult(metrics=metrics, params={"positions": list(positions),
                                               "chains": list(chains), "n_theta": nth},
                      data={"rows": rows})


@register(
    "plane_fiber_bem",
    suite="full",
    solver="sd.PlaneWall, chain of 2 and 4 at spacing 2.05 held at its centroid height",
    reference="reference.bem.chain_in_shear above the no-slip plane (Blake's tensor, "
    "mesh-extrapolated)",
    description="Ω and V of a chain near a smooth plane against the 3D BEM.",
)
def plane_fiber_bem(ctx: RunContext) -> CaseResult:
    """Ω/γ̇ and V/γ̇ at θ = 0, π/4, π/2 for chains of 2 and 4, two heights."""
    from reference.bem import chain_in_shear

    sp = 2.05
    w = sd.PlaneWall(1.0)
    metrics, rows = [], []
    for n in (2, 4):
        two_l = (n - 1) * sp + 2.0
        for L2l in (0.75, 2.5):
            yc = L2l * two_l
            for th in (0.0, math.pi / 4, math.pi / 2):
                if yc - 0.5 * (n - 1) * sp * math.sin(th) < 1.05:
                    continue
                om, v = _omega_v(w, n, yc, th, sp)
                _, v_b, om_b = chain_in_shear(n, sp, th, height=yc)
                rows.append({"n": n, "L2l": L2l, "theta": th, "omega_sd": om,
                             "omega_bem": om_b, "v_sd": v, "v_bem": v_b})
                metrics.append(Metric(
                    f"n={n} L/2l={L2l} θ={math.degrees(th):.0f}° Ω", om, om_b, 0.05,
                    reason="SD chains against BEM in unbounded shear deviate by ≤ 3.2 % "
                    "(N = 8, bem_chain_shear); the plane model should add no more than the "
                    "RPB/lubrication error of one sphere (≤ 1 %, plane_sphere_wall)"))
                if abs(v_b) > 1e-4:  # V = 0 by symmetry at θ = 0, 90°
                    metrics.append(info_metric(
                        f"n={n} L/2l={L2l} θ={math.degrees(th):.0f}° V", v, v_b,
                        reason="V is a small difference (zero far away)"))
                ctx.progress(f"n={n} L/2l={L2l} θ={th:.2f}: SD {om:.4f}, BEM {om_b:.4f}")
    return CaseResult(metrics=metrics, params={"spacing": sp}, data={"rows": rows})


@register(
    "plane_performance",
    perf=True,
    suite="standard",
    solver="sd.solve with sd.PlaneWall (lubricated)",
    reference="issue targets: fiber of 8 above a plane <= 5 ms; 200 free spheres <= 0.3 s "
    "(2 cores)",
    description="Wall-clock time of one solve of the plane model.",
)
def plane_performance(ctx: RunContext) -> CaseResult:
    """Best-of timings after warm-up (numba compiled)."""
    w = sd.PlaneWall(1.0)
    fib = sd.System(fibers=[sd.Fiber(8, (0.0, 4.0), 0.3)], walls=w)
    rng = np.random.default_rng(3)
    pts: list[tuple[float, float]] = []
    while len(pts) < 200:
        p = (rng.uniform(0, 60), rng.uniform(1.05, 30))
        if all((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 > 4.41 for q in pts):
            pts.append(p)
    many = sd.System(spheres=[sd.Sphere(p) for p in pts], walls=w)
    t_fib = best_time(lambda: solve_configuration(fib, fib.body_centers(), fib.body_angles(),
                                                  True), repeat=20)
    t_many = best_time(lambda: solve_configuration(many, many.body_centers(),
                                                   many.body_angles(), True), repeat=3)
    return CaseResult(metrics=[
        Metric("fiber of 8 solve", t_fib, 5e-3, 0.0, bound=True, unit="s", timing=True,
               reason="issue target"),
        Metric("200 spheres solve", t_many, 0.3, 0.0, bound=True, unit="s", timing=True,
               reason="issue target"),
    ], params={"n_many": 200}, data={})


@register(
    "plane_cell_viscosity",
    suite="quick",
    solver="sd.Walls(model='plane'): η_r from the particle stress and from the wall force",
    reference="Einstein's stresslet S = (20/3)πμa³E of a sphere far from the walls; the "
    "reciprocal theorem (wall-force excess = particle stress, force-free bodies)",
    description="One sphere at mid-gap of H = 200: η_r − 1 against Einstein; a fiber of 4 "
    "near a plane: the wall-force and particle-stress η_r equal.",
)
def plane_cell_viscosity(ctx: RunContext) -> CaseResult:
    """η_r of the smooth-plane cell: Einstein and the reciprocal theorem."""
    H = 200.0
    w = sd.Walls(gap=H, model="plane")
    st = sd.solve(sd.System(spheres=[sd.Sphere((0.5 * w.length, 0.5 * H))], walls=w))
    # S_xy = (20/3)π E_xy with E_xy = γ̇/2; η_r − 1 = S_xy / (γ̇ H A_W) (μ = a = 1)
    einstein = (10.0 / 3.0) * math.pi / (H * w.area)
    metrics = [
        Metric("one sphere at mid-gap, H = 200: η_r − 1 (particle stress)",
               st.viscosity_stresslet - 1.0, einstein, 1e-4,
               reason="Einstein's stresslet; the walls 100a away change it by O((a/h)³) = "
               "1e-6 relative: 1e-4 is two orders above that and thirty times below a 0.3 % "
               "error of the stresslet's normalisation"),
        Metric("one sphere at mid-gap, H = 200: η_r − 1 (wall force)",
               st.viscosity - 1.0, einstein, 1e-4,
               reason="the same: the wall force's excess over the Couette stress is the "
               "particle stress (reciprocal theorem), so Einstein bounds it alike"),
    ]
    w40 = sd.Walls(gap=40.0, model="plane")
    for th in (0.0, math.pi / 4, 1.2):
        s = sd.solve(sd.System(fibers=[sd.Fiber(4, (0.5 * w40.length, 12.0), th)], walls=w40))
        metrics.append(Metric(
            f"fiber of 4 at y = 12, θ = {math.degrees(th):.0f}°: (η_wall − 1)/(η_S − 1)",
            (s.viscosity - 1.0) / (s.viscosity_stresslet - 1.0), 1.0, 1e-8,
            kind="consistency",
            reason="consistency (two sd quantities, a theorem between them): for force- and "
            "torque-free bodies between planes in Couette flow the reciprocal theorem makes "
            "the wall shear force's excess equal the bodies' stresslet (incl. the force "
            "dipole of a fiber's spheres); round-off only"))
    return CaseResult(metrics=metrics, params={"H": H, "area": w.area})


@register(
    "plane_slab_reciprocity",
    suite="quick",
    solver="sd.farfield.slab.pair_residual (two-wall residual of the pair mobility, Hankel "
    "quadrature)",
    reference="Lorentz reciprocity G_ij(x1, x2) = G_ji(x2, x1) of the slab Green's function "
    "and its covariance under rotations about the wall normal (theorems)",
    description="Pair residual between two planes at random positions: reciprocity and "
    "rotation covariance, entry by entry.",
)
def plane_slab_reciprocity(ctx: RunContext) -> CaseResult:
    """The symmetry of the assembled pair, which the grand matrix's own transpose cannot
    see (its (b, a) block is built as the (a, b) block's transpose)."""
    from sd.farfield.slab import pair_residual

    rng = np.random.default_rng(18)
    H = 6.0
    recip, rot = 0.0, 0.0
    c, s = math.cos(0.9), math.sin(0.9)
    R = np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])  # rotation about y
    for _ in range(5):
        dx, dz = rng.uniform(-4.0, 4.0, 2)
        y1, y2 = rng.uniform(1.0, H - 1.0, 2)
        M1 = pair_residual(dx, dz, y1, y2, H)
        M2 = pair_residual(-dx, -dz, y2, y1, H)
        recip = max(recip, float(np.abs(M1 - M2.T).max() / np.abs(M1).max()))
        d = R @ np.array([dx, 0.0, dz])
        M3 = pair_residual(d[0], d[2], y1, y2, H)
        rot = max(rot, float(np.abs(M3 - R @ M1 @ R.T).max() / np.abs(M1).max()))
    return CaseResult(metrics=[
        Metric("reciprocity: max |M(x1,x2) − M(x2,x1)ᵀ| / max |M|", recip, 0.0, 1e-10,
               absolute=True, reason="Lorentz reciprocity of the Stokes Green's function "
               "between two walls; the quadrature is the same on both sides, so round-off"),
        Metric("rotation about e_y: max |M(Rd) − R M Rᵀ| / max |M|", rot, 0.0, 1e-10,
               absolute=True, reason="the slab is isotropic in x-z: covariance, round-off"),
    ], params={"H": H, "pairs": 5})
