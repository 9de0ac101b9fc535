"""SD core checks: the monolayer reduction, and step time against N.

* ``monolayer_reduction``: random planar configurations of fibers and free
  spheres; the in-plane (monolayer) solve against the full 3D solve of the same
  configuration (exact by z-reflection symmetry, so round-off is the reference),
  and the speed-up.
* ``performance``: wall time of one solve (one Euler/AB2 step, a quarter of an
  RK4 step) of N free spheres in a periodic monolayer cell with lubrication,
  against N, with the fitted exponent.
"""

from __future__ import annotations

import math
import time

import numpy as np

import sd
from benchmarks.registry import CaseResult, Metric, RunContext, best_time, register


def _random_monolayer(rng: np.random.Generator, n_fib: int, n_sph: int, L: float) -> sd.System:
    fibers: list[sd.Fiber] = []
    spheres: list[sd.Sphere] = []
    while len(fibers) < n_fib:
        f = sd.Fiber(n_spheres=int(rng.integers(2, 6)), center=tuple(rng.uniform(-L, L, 2)),
                     angle=float(rng.uniform(0, math.pi)))
        try:
            sd.System(fibers=[*fibers, f], min_gap=0.05)
        except ValueError:
            continue
        fibers.append(f)
    while len(spheres) < n_sph:
        s = sd.Sphere(center=tuple(rng.uniform(-L, L, 2)))
        try:
            sd.System(fibers=fibers, spheres=[*spheres, s], min_gap=0.05)
        except ValueError:
            continue
        spheres.append(s)
    return sd.System(fibers=fibers, spheres=spheres, min_gap=0.05)


@register(
    "monolayer_reduction",
    suite="quick",
    solver="sd: in-plane (Ux, Uy, Ωz, b1..b3) solve vs full 3D (11 unknowns a sphere)",
    reference="full 3D solve of the same planar configuration (exact z-reflection symmetry)",
    description="Random planar fibers + spheres: the monolayer reduction equals the 3D solve.",
)
def monolayer_reduction(ctx: RunContext) -> CaseResult:
    """Max deviation of the reduced solve from the 3D solve, and the speed-up."""
    rng = np.random.default_rng(2024)
    worst_v = worst_w = 0.0
    t2d = t3d = 0.0
    n_sph_total = 0
    for trial in range(3):
        s2 = _random_monolayer(rng, 6, 12, 14.0)
        s3 = sd.System(fibers=s2.fibers, spheres=s2.spheres, monolayer=False, min_gap=0.05)
        a = sd.solve(s2, lubrication=True)
        b = sd.solve(s3, lubrication=True)
        scale = max(np.abs(b.body_velocity).max(), 1e-300)
        worst_v = max(worst_v, np.abs(a.body_velocity - b.body_velocity).max() / scale)
        worst_w = max(worst_w, np.abs(a.body_omega - b.body_omega).max()
                      / max(np.abs(b.body_omega).max(), 1e-300))
        t2d += best_time(lambda s=s2: sd.solve(s, lubrication=True))
        t3d += best_time(lambda s=s3: sd.solve(s, lubrication=True))
        n_sph_total = s2.n_spheres
        ctx.progress(f"trial {trial}: N = {s2.n_spheres}")
    reason = ("the reduction is exact (z → −z symmetry decouples the odd set), so only "
              "round-off of two different dense solves separates them; touching spheres of "
              "a fiber sit at the lubrication floor ε = 1e-6, giving entries ~1/ε and a "
              "round-off level ~ε_mach/ε ≈ 2e-10, hence 1e-8")
    return CaseResult(
        metrics=[
            Metric("max rel. deviation of body velocity", worst_v, 0.0, 1e-8, reason=reason,
                   absolute=True),
            Metric("max rel. deviation of body Ω", worst_w, 0.0, 1e-8, reason=reason,
                   absolute=True),
            Metric("speed-up 3D/monolayer (time ratio)", t3d / t2d, 1.0, None, timing=True,
                   reason="informational: > 1 means the reduction is faster"),
        ],
        params={"trials": 3, "fibers": 6, "free_spheres": 12, "lubrication": True,
                "n_spheres_last": n_sph_total},
        data={"t_monolayer_s": t2d / 3, "t_3d_s": t3d / 3},
    )


def _periodic_monolayer(n: int, phi: float, rng: np.random.Generator) -> sd.System:
    """n free spheres on a jittered square lattice at areal fraction phi in a periodic cell."""
    L = math.sqrt(n * math.pi / phi)
    m = math.ceil(math.sqrt(n))
    h = L / m
    pts = [((i + 0.5) * h, (j + 0.5) * h) for i in range(m) for j in range(m)][:n]
    jitter = max(0.0, min(0.3, (h - 2.1) / 2))
    spheres = [sd.Sphere(center=(x + rng.uniform(-jitter, jitter), y + rng.uniform(-jitter,
                                                                                 jitter)))
               for x, y in pts]
    box = sd.Box(L, L, max(L / 4, 10.0))
    return sd.System(spheres=spheres, box=box)


def _periodic_fibers(n: int, phi: float, rng: np.random.Generator) -> sd.System:
    """n/4 rigid fibers of 4 spheres on a jittered lattice at areal fraction phi."""
    nf = n // 4
    cell_x, cell_y = 9.5, 4 * math.pi / phi / 9.5
    mx = math.ceil(math.sqrt(nf * cell_y / cell_x))
    my = math.ceil(nf / mx)
    fibers = [
        sd.Fiber(n_spheres=4, center=((i + 0.5) * cell_x, (j + 0.5) * cell_y),
                 angle=float(rng.uniform(-0.05, 0.05)))
        for i in range(mx) for j in range(my)
    ][:nf]
    box = sd.Box(mx * cell_x, my * cell_y, 10.0)
    return sd.System(fibers=fibers, box=box)


_COLD_SCRIPT = """
import numpy as np, sd
box = sd.Box(30.0, 30.0, 12.0)
spheres = [sd.Sphere(center=(3.0 * i + 1.5, 20.0 + (i % 2))) for i in range(8)]
system = sd.System(fibers=[sd.Fiber(n_spheres=4, center=(10.0, 8.0), angle=0.3)],
                   spheres=spheres, box=box)
sd.solve(system, lubrication=True)
sd.solve(sd.System(fibers=[sd.Fiber(n_spheres=3)]), lubrication=True)
"""


def _start_time(env_extra: dict[str, str]) -> float:
    """Wall time of a fresh interpreter importing sd and solving small systems."""
    import os
    import subprocess
    import sys

    env = dict(os.environ, **env_extra)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", _COLD_SCRIPT], env=env, check=True)
    return time.perf_counter() - t0


@register(
    "start_up",
    perf=True,
    suite="full",
    solver="sd: fresh interpreter, import + first periodic solve with lubrication",
    reference="issue 3 targets: cold start (numba compilation) ≤ 20 s; cached start fast",
    description=(
        "Cold start with an empty numba cache (NUMBA_CACHE_DIR set to a new folder), then "
        "the same again with the cache filled. The two-sphere series coefficients are "
        "cached separately (about 20 s to compute once per checkout) and are not counted "
        "as compilation."
    ),
)
def start_up(ctx: RunContext) -> CaseResult:
    """Cold and cached start-up times."""
    import tempfile

    _start_time({})  # make sure the coefficient cache exists
    with tempfile.TemporaryDirectory() as d:
        cold = _start_time({"NUMBA_CACHE_DIR": d})
        ctx.progress(f"cold start {cold:.1f} s")
        warm = _start_time({"NUMBA_CACHE_DIR": d})
        ctx.progress(f"cached start {warm:.1f} s")
    return CaseResult(
        metrics=[
            Metric("cold start (s)", cold, 20.0, 0.0, bound=True, unit="s", timing=True,
                   reason="the issue's target for numba compilation on this machine"),
            Metric("cached start (s)", warm, 5.0, 0.0, bound=True, unit="s", timing=True,
                   reason="cached kernels must load quickly; 5 s covers interpreter, numpy, "
                   "scipy and numba imports on a loaded 2-core machine"),
        ],
        params={"script": _COLD_SCRIPT.strip()},
        data={"cold_s": cold, "cached_s": warm},
    )


@register(
    "performance",
    perf=True,
    suite="standard",
    solver="sd: periodic monolayer of free spheres, lubrication on",
    reference="targets of issue 3: 0.1 s (N=100), 0.3 s (N=200), 5 s (N=1000) per step",
    description=(
        "Wall time of one solve (= one Euler/AB2 step) against N, free spheres (the issue's "
        "targets) and rigid fibers of 4 spheres; fitted exponents."
    ),
)
def performance(ctx: RunContext) -> CaseResult:
    """Step time against N on this machine (best of a few repeats)."""
    rng = np.random.default_rng(7)
    ns = [50, 100, 200] + ([400, 1000] if ctx.suite == "full" else [])
    targets = {100: 0.1, 200: 0.3, 1000: 5.0}
    times = []
    fiber_times = []
    metrics = []
    for n in ns:
        system = _periodic_monolayer(n, 0.3, rng)
        sd.solve(system, lubrication=True)  # compile / warm caches
        t = best_time(lambda s=system: sd.solve(s, lubrication=True), repeat=3 if n < 500 else 1)
        times.append(t)
        fib = _periodic_fibers(n, 0.3, rng)
        tf = best_time(lambda s=fib: sd.solve(s, lubrication=True), repeat=3 if n < 500 else 1)
        fiber_times.append(tf)
        ctx.progress(f"N = {n}: {t:.3f} s (free spheres), {tf:.3f} s (fibers of 4)")
        if n in targets:
            metrics.append(Metric(f"step time N={n} (s) vs target", t, targets[n], 0.0,
                                  bound=True, unit="s", timing=True,
                                  reason="the issue's target on this 2-core machine (an upper "
                                  "bound; timings vary with machine load)"))
    p = float(np.polyfit(np.log(ns), np.log(times), 1)[0])
    pf = float(np.polyfit(np.log(ns), np.log(fiber_times), 1)[0])
    metrics.append(Metric("fibers of 4 vs free spheres, time ratio at largest N",
                          fiber_times[-1] / times[-1], 1.0, None, timing=True,
                          reason="informational: fibers have 4× fewer body dof, so the solver "
                          "takes the Cholesky-and-solve route instead of the inverse"))
    metrics.append(Metric("fitted exponent of step time vs N", p, 3.0, None, timing=True,
                          reason="informational: dense Cholesky inverse is O(N³), pair "
                          "kernels O(N²)"))
    return CaseResult(
        metrics=metrics,
        params={"N": ns, "phi": 0.3, "lubrication": True, "periodic": True},
        data={"N": ns, "time_s": times, "exponent": p, "fiber_time_s": fiber_times,
              "fiber_exponent": pf},
    )


# ---------------------------------------------------------------------------------------
# resistance_spd: reciprocity without mirroring.  sd mirrors the pair blocks
# (sd.nearfield.lubrication._assemble_pair) and the Cholesky inverse
# (sd.dynamics.linalg.spd_inverse), so
# |R − Rᵀ| of sd's R is zero by construction.  The checked R is built here instead from a
# general (LU) inverse of M∞ and pair blocks that write every block, the upper ones
# (F←W, F←E, T←E) included, from its own Kim & Karrila / Jeffrey–Onishi formula
# (reference.pair_tensors, also used by tests/test_reciprocity.py).

def unmirrored_resistance(x: np.ndarray, box: np.ndarray | None, cutoff: float,
                           floor: float) -> np.ndarray:
    """LU inverse of M∞ (not Cholesky) + Σ_pairs unmirrored (R2B − R2B∞), 11N layout."""
    import scipy.linalg as sla

    from reference.pair_tensors import independent_pair_matrix
    from sd.farfield.ewald import ewald_mobility
    from sd.farfield.mobility import grand_mobility
    from sd.nearfield import lubrication as lub
    from sd.nearfield import resistance_functions as rf

    n = len(x)
    M = grand_mobility(x) if box is None else ewald_mobility(x, box)
    R = sla.lu_solve(sla.lu_factor(M), np.eye(11 * n))
    for a in range(n):
        for b in range(a + 1, n):
            r = x[b] - x[a]
            if box is not None:
                r = r - box * np.round(r / box)
            s = float(np.linalg.norm(r))
            if s >= cutoff:
                continue
            s = max(s, 2.0 + floor)
            f = rf.resistance_scalars(s) - lub.far_field_scalars(s)  # direct, no spline
            loc = np.r_[3 * a:3 * a + 3, 3 * b:3 * b + 3, 3 * n + 3 * a:3 * n + 3 * a + 3,
                        3 * n + 3 * b:3 * n + 3 * b + 3, 6 * n + 5 * a:6 * n + 5 * a + 5,
                        6 * n + 5 * b:6 * n + 5 * b + 5]
            R[np.ix_(loc, loc)] += independent_pair_matrix(r, f)
    return R


@register(
    "resistance_spd",
    suite="quick",
    solver="sd: grand resistance M∞⁻¹ + Σ(R2B − R2B∞), random 3D-solve monolayers, "
    "centre distances ≥ 2.001",
    reference="independent: the block assembly — an LU inverse of M∞ and pair blocks written "
    "block by block from reference.pair_tensors (KK 1991, JO 1984), the reciprocal theorem; "
    "NOT independent: the scalar two-sphere functions and M∞ are sd's own (they are checked "
    "against exact solutions in two_sphere_resistance / bispherical_two_sphere / "
    "ewald_hasimoto)",
    description="Block assembly of R checked independently of sd's: symmetry of the "
    "unmirrored R, sd's R against it, and the smallest eigenvalue of R, unbounded and "
    "periodic (sd's scalars and M∞ shared, not checked here).",
)
def resistance_spd(ctx: RunContext) -> CaseResult:
    """Worst residuals and worst eigenvalue ratio over random configurations."""
    from sd.dynamics.solver import grand_resistance

    rng = np.random.default_rng(99)
    L = 16.0
    worst_sym = worst_dev = worst_sd_sym = 0.0
    min_ratio = math.inf
    for periodic in (False, True):
        for _ in range(3):
            pts: list[np.ndarray] = []
            while len(pts) < 24:
                p = rng.uniform(0.0, L, 2)
                if all(np.linalg.norm(((p - q) + L / 2) % L - L / 2) >= 2.001 for q in pts):
                    pts.append(p)
            system = sd.System(spheres=[sd.Sphere(center=tuple(p)) for p in pts],
                               box=sd.Box(L, L, 12.0) if periodic else None, monolayer=False)
            x = system.sphere_positions()
            box = np.asarray(system.box.lengths, dtype=float) if periodic else None
            R = grand_resistance(system, x, lubrication=True)
            Ru = unmirrored_resistance(x, box, system.lubrication_cutoff,
                                        system.lubrication_floor)
            scale = float(np.abs(Ru).max())
            worst_sym = max(worst_sym, float(np.abs(Ru - Ru.T).max()) / scale)
            worst_dev = max(worst_dev, float(np.abs(R - Ru).max()) / scale)
            worst_sd_sym = max(worst_sd_sym, float(np.abs(R - R.T).max() / np.abs(R).max()))
            ev = np.linalg.eigvalsh(0.5 * (R + R.T))
            min_ratio = min(min_ratio, float(ev[0] / ev[-1]))
        ctx.progress(f"periodic={periodic}: min λ/λmax so far {min_ratio:.3e}")
    return CaseResult(
        metrics=[
            Metric("independent assembly: max |R − Rᵀ| / max |R|", worst_sym, 0.0, 1e-11,
                   absolute=True,
                   reason="reciprocal theorem with nothing mirrored: the upper pair blocks "
                   "(B̃, G̃, H̃) from their own formulas against the lower ones, and a general "
                   "LU inverse of M∞; LU round-off n·ε·cond(M∞) ≈ 264 · 2e-16 · 30 ≈ 2e-12 "
                   "(cond(M∞) ≈ 11–30 here)"),
            Metric("sd vs independent assembly (shared scalars, M∞): max|Δ|/max|R|", worst_dev,
                   0.0, 5e-8, absolute=True,
                   reason="sd mirrors its lower blocks, so a sign error there keeps sd's R "
                   "symmetric but fails this; the bound is sd's spline table for R2B∞ "
                   "(1e-9 of max(|f|,1)) × |f∞| ≤ 2.2 × 25 × 6 pairs / max|R| ≥ 6π ≈ 2e-8"),
            Metric("sd R: max |R − Rᵀ| / max |R|", worst_sd_sym, 0.0, None, absolute=True,
                   reason="informational: symmetric by construction (mirrored pair blocks "
                   "and Cholesky inverse), so it cannot fail"),
            Metric("min λ(R) / max λ(R) > 0", min_ratio, 0.0, None,
                   reason="informational value; positivity is the next line"),
            Metric("positive definite (1 = yes)", float(min_ratio > 0.0), 1.0, 0.0,
                   reason="dissipation vᵀRv > 0 for every rigid motion"),
        ],
        params={"configurations": 6, "spheres": 24, "min_centre_distance": 2.001,
                "box": [L, L, 12.0]},
    )


@register(
    "repulsion_pair_forces",
    suite="quick",
    solver="sd.dynamics.forces.repulsion_forces (paper eq 7), with the pair virial",
    reference="eq 7 written out by hand: F = F0 τ e^{−τε}/(1 − e^{−τε}) along the centre "
    "line, Newton's third law, the virial Σ r_αβ ⊗ F_αβ",
    description="Three spheres of different bodies at known gaps, and one near a plane: "
    "forces, action-reaction and virial against the closed form.",
)
def repulsion_pair_forces(ctx: RunContext) -> CaseResult:
    """A triangle of spheres (gaps 0.01, 0.03, 0.03), two of them 0.05 above the plane."""
    from sd.dynamics.forces import Repulsion, repulsion_forces

    rep = Repulsion(F0=0.01, tau=100.0, walls=True)
    unit = 6.0 * math.pi  # 6πμa·U with U = 1
    x = np.array([[0.0, 1.05], [2.01, 1.05], [1.0, 1.05 + math.sqrt(2.03**2 - 1.0)]])
    body = np.array([0, 1, 2])
    f, W = repulsion_forces(x, body, rep, unit, planes=(0.0,), virial=True)

    def law(gap: float) -> float:
        e = math.exp(-rep.tau * gap)
        return unit * rep.F0 * rep.tau * e / (1.0 - e)

    f_ref = np.zeros((3, 2))
    W_ref = np.zeros((2, 2))
    for i in range(3):
        for j in range(i + 1, 3):
            d = x[i] - x[j]
            r = math.hypot(*d)
            fij = law(r - 2.0) * d / r  # on i, away from j
            if r - 2.0 < rep.gap_cutoff:
                f_ref[i] += fij
                f_ref[j] -= fij
                W_ref += np.outer(d, fij)
    f_plane = np.zeros((3, 2))
    for i in range(3):  # the plane y = 0 pushes up
        gap = x[i, 1] - 1.0
        if gap < rep.gap_cutoff:
            f_plane[i, 1] = law(gap)
    f_ref += f_plane
    scale = np.abs(f_ref).max()
    return CaseResult(metrics=[
        Metric("forces: max |F − F_eq7| / max |F|", float(np.abs(f - f_ref).max() / scale),
               0.0, 1e-12, absolute=True,
               reason="the same closed form in double precision: round-off only"),
        Metric("virial: max |W − W_ref| / max |W_ref|",
               float(np.abs(W - W_ref).max() / np.abs(W_ref).max()), 0.0, 1e-12,
               absolute=True, reason="Σ r_αβ ⊗ F_αβ by hand: round-off only"),
        Metric("action-reaction: |Σ pair forces| / max |F|",
               float(np.abs((f - f_plane).sum(0)).max() / scale),
               0.0, 1e-12, absolute=True,
               reason="Newton's third law: the pair forces sum to zero (the plane's "
               "reaction removed); round-off only"),
    ], params={"F0": rep.F0, "tau": rep.tau, "gaps": [0.01, 0.03, 0.03]})


@register(
    "mobility_pair_blocks",
    suite="quick",
    solver="sd.farfield.mobility.pair_block (the far-field FTS pair mobility M∞, numba)",
    reference="reference.blake.free_pair_reference: the Oseen tensor with the Faxén "
    "operators applied symbolically (sympy), the free part of Blake's image system",
    description="Every block (UF … ES) of the unbounded pair mobility at random separations "
    "r = 2 … 12.",
)
def mobility_pair_blocks(ctx: RunContext) -> CaseResult:
    """Max relative error per block type over 12 random separations.

    Two spheres alone cannot see an error of M∞ (SD subtracts R2B∞ and adds M∞⁻¹, so
    the exact two-sphere result survives any M∞): the blocks are checked directly.
    """
    from benchmarks.cases.plane import block_type_errors
    from reference import blake as rb
    from sd.farfield.mobility import pair_block

    rng = np.random.default_rng(17)
    worst: dict[str, float] = {}
    for _ in range(12):
        d = rng.normal(size=3)
        r = rng.uniform(2.0, 12.0) * d / np.linalg.norm(d)
        block_type_errors(rb.free_pair_reference(r), pair_block(r), "", worst)
    return CaseResult(metrics=[
        Metric(f"{k}: max relative block error", v, 0.0, 1e-10, absolute=True,
               reason="an independent symbolic derivation of the same Faxén algebra in double "
               "precision: round-off only (observed ~1e-15); a 0.3 % coefficient error is "
               "seven orders above") for k, v in worst.items()],
        params={"separations": 12, "range": [2.0, 12.0]})
