"""Validation of the Lees–Edwards (sheared-lattice) Ewald sums (sd.farfield.ewald,
``strain_offset``).

* ``lees_edwards_supercell`` (quick): the three exact identities of the sheared lattice
  a1 = (Lx, 0, 0), a2 = (s, Ly, 0), a3 = (0, 0, Lz):

  1. s = 0 is today's orthorhombic sum: bit-for-bit against the pre-Lees–Edwards
     sd/ewald.py (git commit 4dd11ca, when the history is available), and the sheared
     code path at a vanishing offset (s = 1e-300) against s = 0 to round-off;
  2. s = Lx (and s + 2Lx, s − Lx) tiles the same lattice as s = 0 (s): the image sets are
     identical, so the sums agree to round-off;
  3. the key check, supercells: for s = Lx/q the sheared lattice is the orthorhombic
     lattice of the cell (Lx, q Ly, Lz) holding each sphere and its copies at x + j a2
     (j < q), so M_sheared(α, β) = Σ_j M_ortho(α, β_j) — the existing orthorhombic sum,
     with its own ξ, cut-offs and k-set, as the independent reference (q = 2, 3, 5), at
     tol 1e-10 and, for ξ from 0.5x to 3x the chosen one, at the default tol 1e-6.

  Reported (information): the build time of the 100-sphere mobility at s = 0 and s ≠ 0.
"""

from __future__ import annotations

import importlib.util
import math
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

from benchmarks.cases.ewald import random_periodic
from benchmarks.registry import CaseResult, Metric, RunContext, best_time, register
from sd.farfield.ewald import EwaldOperator, ewald_mobility

#: last commit of sd/ewald.py (now sd/farfield/ewald.py) before the Lees–Edwards offset was added
PRE_LE_COMMIT = "4dd11ca"
REPO = Path(__file__).resolve().parents[2]


def _row(n: int, i: int, c: int) -> int:
    """Row of sphere i's local component c (0..10) in the 11n layout [U | Ω | E]."""
    if c < 3:
        return 3 * i + c
    if c < 6:
        return 3 * n + 3 * i + c - 3
    return 6 * n + 5 * i + c - 6


def supercell_mobility(x: np.ndarray, L: np.ndarray, q: int, tol: float) -> np.ndarray:
    """The sheared cell's mobility at s = Lx/q from the orthorhombic (Lx, qLy, Lz) cell.

    Copy j of sphere β sits at x_β + j a2 and carries β's generalised force, so
    U_α = Σ_β Σ_j M'(α, β_j) F_β: the supercell's columns summed over the copies."""
    n = x.shape[0]
    a2 = np.array([L[0] / q, L[1], 0.0])
    xs = np.vstack([x + j * a2 for j in range(q)])
    Mq = ewald_mobility(xs, [L[0], q * L[1], L[2]], tol=tol)
    cols = np.array([[_row(q * n, j * n + i, c) for i in range(n) for c in range(11)]
                     for j in range(q)])
    mine = np.array([_row(n, i, c) for i in range(n) for c in range(11)])
    out = np.zeros((11 * n, 11 * n))
    out[np.ix_(mine, mine)] = Mq[np.ix_(cols[0], cols.ravel())].reshape(11 * n, q, 11 * n).sum(1)
    return out


def _pre_le_module():
    """sd/ewald.py as of PRE_LE_COMMIT, imported from a temporary file (None: no git)."""
    try:
        src = subprocess.run(["git", "-C", str(REPO), "show",
                              f"{PRE_LE_COMMIT}:sd/ewald.py"],
                             capture_output=True, text=True, check=True, timeout=30).stdout
    except (OSError, subprocess.SubprocessError):
        return None
    folder = Path(tempfile.mkdtemp(prefix="sd_pre_le_"))
    path = folder / "ewald_pre_le.py"
    path.write_text(src)
    spec = importlib.util.spec_from_file_location("ewald_pre_le", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@register(
    "lees_edwards_supercell",
    suite="quick",
    solver="sd.farfield.ewald with strain_offset s (Ewald sums in the Lees–Edwards sheared "
    "lattice)",
    reference="the orthorhombic Ewald sum: pre-LE code (s = 0), the same lattice (s = Lx), "
    "and the (Lx, qLy, Lz) supercell with copies at x + j a2 (s = Lx/q)",
    description="Sheared-lattice FTS mobility of random spheres against exact lattice "
    "identities: zero offset, a full shift, and q = 2, 3, 5 supercells.",
)
def lees_edwards_supercell(ctx: RunContext) -> CaseResult:
    """Checks 1–3 of the Lees–Edwards Ewald sums, and the build time at s = 0 vs s ≠ 0."""
    metrics: list[Metric] = []
    data: dict = {}
    L = np.array([9.0, 11.0, 10.0])
    x = random_periodic(7, L, seed=1)
    scale = float(np.abs(ewald_mobility(x, L)).max())
    # 1. zero offset
    old = _pre_le_module()
    if old is not None:
        worst = 0.0
        for comp in (None, "monolayer"):
            ref = old.ewald_mobility(x, L, components=comp)
            worst = max(worst, float(np.abs(ewald_mobility(x, L, components=comp,
                                                           strain_offset=0.0) - ref).max()))
        metrics.append(Metric(
            "s=0 vs pre-LE orthorhombic code, max|ΔM|", worst, 0.0, 0.0, absolute=True,
            reason=f"s = 0 runs the orthorhombic code path unchanged: identical bits to "
            f"sd/ewald.py at {PRE_LE_COMMIT} (full and monolayer sets)"))
    else:
        # never skip silently: the skip is a row of the results and of the report
        ctx.progress("SKIPPED: git history unavailable, no pre-LE bit-for-bit comparison")
        metrics.append(Metric(
            "s=0 vs pre-LE orthorhombic code: SKIPPED", math.nan, 0.0, None, absolute=True,
            reason=f"information: skipped — this checkout has no git history to read "
            f"sd/ewald.py at {PRE_LE_COMMIT} from (run from a git clone to include it); the "
            "s = 1e-300 and s = Lx identities below still check the sheared code path"))
    d1 = float(np.abs(ewald_mobility(x, L, strain_offset=1e-300) - ewald_mobility(x, L)).max())
    metrics.append(Metric(
        "sheared path at s=1e-300 vs s=0, max|ΔM|/max|M|", d1 / scale, 0.0, 1e-14,
        absolute=True, reason="the sheared enumerations on what is numerically the "
        "orthorhombic lattice: round-off only"))
    # 2. full shift
    d2 = float(np.abs(ewald_mobility(x, L, strain_offset=L[0]) - ewald_mobility(x, L)).max())
    ma = ewald_mobility(x, L, strain_offset=2.3)
    d2b = max(float(np.abs(ewald_mobility(x, L, strain_offset=s) - ma).max())
              for s in (2.3 + 2 * L[0], 2.3 - L[0]))
    metrics.append(Metric(
        "s=Lx vs s=0, max|ΔM|/max|M|", d2 / scale, 0.0, 1e-13, absolute=True,
        reason="a2 − a1 = (0, Ly, 0): the same lattice, the same images and k-vectors in "
        "another order: round-off, far below the Ewald tolerance"))
    metrics.append(Metric(
        "s+2Lx, s−Lx vs s=2.3, max|ΔM|/max|M|", d2b / scale, 0.0, 1e-13, absolute=True,
        reason="as above; also checks that the widened image and k ranges cover |s| > Lx"))
    ctx.progress(f"zero offset {d1 / scale:.1e}, full shift {d2 / scale:.1e}, {d2b / scale:.1e}")
    # 3. supercells
    L3 = np.array([9.0, 8.0, 10.0])
    data["supercell"] = {}
    for q in (2, 3, 5):
        xq = random_periodic(5, L3, seed=q)
        tol = 1e-10
        ref = supercell_mobility(xq, L3, q, tol)
        dev = float(np.abs(ewald_mobility(xq, L3, tol=tol, strain_offset=L3[0] / q) - ref).max())
        data["supercell"][str(q)] = dev
        metrics.append(Metric(
            f"s=Lx/{q} vs ({q}Ly) supercell, tol 1e-10, max|ΔM|·6π", dev * 6 * math.pi, 0.0,
            2e-10, absolute=True,
            reason="two independent sums (different ξ, cut-offs, k-sets; the supercell is "
            "the validated orthorhombic code), each accurate to tol/(6π) per element"))
        ctx.progress(f"q = {q}: max|ΔM|·6π = {dev * 6 * math.pi:.2e}")
    Lf = np.array([16.0, 8.0, 9.0])
    xf = random_periodic(6, Lf, seed=11)
    ref = supercell_mobility(xf, Lf, 3, 1e-12)
    xi0 = EwaldOperator(Lf, tol=1e-6, n_spheres=6).xi
    worst = max(float(np.abs(EwaldOperator(Lf, tol=1e-6, xi=f * xi0, strain_offset=Lf[0] / 3)
                             .matrix(xf) - ref).max()) for f in (0.5, 1.0, 2.0, 3.0))
    metrics.append(Metric(
        "tol 1e-6 over ξ ∈ [0.5, 3]·ξ*, flat cell, s=Lx/3, max|ΔM|·6π", worst * 6 * math.pi,
        0.0, 1e-6, absolute=True,
        reason="the accuracy control holds in the sheared lattice: the cut-offs rest on the "
        "lattice densities 1/V and V/(2π)³, which the shear leaves unchanged"))
    # timings (information): 100 spheres, φ = 0.1, both component sets
    n = 100
    Lc = (n * (4 * math.pi / 3) / 0.1) ** (1 / 3)
    xc = random_periodic(n, np.array([Lc, Lc, Lc]), seed=n)
    data["timing_100"] = {}
    for comp, label in ((None, "full"), ("monolayer", "monolayer")):
        op0 = EwaldOperator([Lc] * 3, tol=1e-6, n_spheres=n, components=comp)
        op0.matrix(xc)
        t_s0 = best_time(lambda op=op0: op.matrix(xc))
        t0 = time.perf_counter()
        op1 = op0.at_offset(0.37 * Lc)
        t_new = time.perf_counter() - t0
        op1.matrix(xc)
        t_s1 = best_time(lambda op=op1: op.matrix(xc))
        data["timing_100"][label] = {"s0": t_s0, "s_nonzero": t_s1, "at_offset": t_new}
        metrics.append(Metric(f"100 spheres ({label}): matrix at s=0.37Lx / at s=0", t_s1 / t_s0,
                              1.0, None, timing=True,
                              reason=f"informational: {t_s0:.3f} s vs {t_s1:.3f} s "
                              f"(+ {t_new:.3f} s to rebuild the lattice tables for a new s)"))
        ctx.progress(f"{label}: s=0 {t_s0:.3f} s, s≠0 {t_s1:.3f} s, new offset {t_new:.3f} s")
    metrics.append(_image_row_velocity())
    return CaseResult(metrics=metrics, params={"box": L.tolist(), "supercell_box": L3.tolist(),
                                               "flat_box": Lf.tolist()}, data=data)


def _image_row_velocity() -> Metric:
    """The Lees–Edwards boundary condition itself: the image row above must move with the
    flow.  A point advected by u∞ = γ̇ y e_x (CONVENTIONS.md) at height y has its image at
    y + Ly, where the flow is faster by γ̇ Ly, so ds/dt = +γ̇ Ly (mod Lx jumps aside)."""
    import sd

    rate, box = 0.7, sd.Box(12.0, 10.0, 10.0)
    system = sd.System(spheres=[sd.Sphere((1.0, 1.0))], box=box, flow=sd.SimpleShear(rate))
    h = 1e-3
    v = []
    for t in (0.1, 0.9, 2.3):
        ds = system.strain_offset(t + h) - system.strain_offset(t)
        ds -= box.lx * round(ds / box.lx)  # a wrap through Lx is no motion
        v.append(ds / h)
    return Metric("image row velocity ds/dt (System.strain_offset), worst of 3 times",
                  min(v, key=lambda q: -abs(q - rate * box.ly)), rate * box.ly, 1e-9,
                  reason="kinematics of the sheared lattice: the images must move with the flow "
                  "u = γ̇ y e_x, faster by γ̇ Ly one cell up; s(t) is linear in t, so the "
                  "difference quotient is exact to round-off (1e-9 relative)")
