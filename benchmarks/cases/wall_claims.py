"""The paper's single-fiber claims (Figs 3-8a) decided from wall-study runs, as checks.

:func:`claim_metrics` turns the reduced runs of :func:`benchmarks.cases.wall_study.run_fiber`
for one cell (``"rows"``: the paper's row walls; ``"planes"``: smooth no-slip planes;
``"periodic planes"``: smooth planes periodic along them) into
one :func:`benchmarks.registry.claim_metric` per claim (ids of ``benchmarks/claims.py``)
and aspect ratio.  Each compares the outcome measured now with the outcome recorded in
:data:`RECORDED` with its measured cause, so a change of outcome fails the run and must be
re-argued in the commit that changes it.

The decision rules are fixed here, before any run, from what the paper's words claim:

* "significant deviation" of the period: |T γ̇_cell/T_unbounded − 1| ≥ 2 % at the nearest
  position (2 % = twice the 1 % far-field agreement wall_fiber_far requires, so a
  deviation below it is not distinguishable from the cell's own error);
* "very close to Jeffery's" far away: |T γ̇/T_JHP − 1| ≤ 5 % at the paper's nominal
  γ̇ = 2U/H (Harris & Pitman's correlation fits their cylinders to about ±5 %);
* angles "near 45°" / "near 60°": within 15° (the paper's figures resolve ~10°; our
  traces sample θ every Δt γ̇ = 0.1 rad ≈ 6° at the fastest);
* "least at 0° and 90°" / "≈ 0 there": below 20 % of the extremum's magnitude;
* pole vaulting: the nearest run's centroid amplitude at least twice the far run's and
  above 0.05 a (the far run's numerical jitter is ~1e-3 a);
* "longer aligned": the fraction of the period with the fiber within 30° of the flow
  is larger at the nearest position than far away.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from benchmarks.registry import Metric, claim_metric

#: (claim id, cell, a_r or 0 for cross-a_r claims) → (recorded outcome, why).  Recorded
#: from the runs named in the reason; a change of outcome fails the run.
RECORDED: dict[tuple[str, str, int], tuple[str, str]] = {}


def _rec(claim: str, cell: str, ars: tuple[int, ...], outcome: str, why: str) -> None:
    for a in ars:
        RECORDED[(claim, cell, a)] = (outcome, why)


_ROWS_SLIP = ("the row walls slip (γ̇_cell = 0.909·2U/H at the default Lz, apparent wall 2a "
              "behind the row) and the exact sphere–plane correction, tapered off between "
              "δ = 2 and 4, pulls the other way: a near-wall fiber turns faster, not slower "
              "(wall_models, wall_fiber_bem)")
_NOMINAL = ("at the nominal 2U/H the row cell's slip (γ̇_cell/γ̇ = 0.909) lengthens every "
            "period by ~10 %: T/T_JHP = 1.096 far from the walls (a_r = 4)")
_NOT_DEFINED = ("the lift and torque of one body on an infinite plane are not defined by "
                "the multipoles (sd.boundaries.planes: NaN); the paper's F_y is a property of its "
                "finite periodic rows")

# a_r = 4: the standard suite's runs (L/2l = 0.75 and mid-gap), recorded 2026-12-20
_rec("near-deviation", "rows", (4,), "not reproduced", _ROWS_SLIP)
_rec("near-deviation", "planes", (4,), "reproduced",
     "T γ̇/T_unb = 1.064 at L/2l = 0.75 (no slip, exact near field)")
_rec("period-rise", "rows", (4,), "not reproduced", _ROWS_SLIP + "; " + _NOMINAL)
_rec("period-rise", "planes", (4,), "reproduced",
     "the period rises near the plane and is within 5 % of Jeffery-Harris-Pitman at mid-gap")
_rec("pole-vault", "rows", (4,), "reproduced", "amplitude ≫ far amplitude")
_rec("pole-vault", "planes", (4,), "reproduced",
     "about half the rows' amplitude: the rows' bumps add to it")
_rec("near-deviation", "periodic planes", (4,), "reproduced",
     "T γ̇/T_unb = 1.069 at L/2l = 0.75 (isolated planes 1.065: the z-images at L_z = 8 "
     "add 0.4 %)")
_rec("period-rise", "periodic planes", (4,), "reproduced",
     "1.069 near vs 0.983 at mid-gap (the fiber's own z-images at L_z = 8 speed it up far "
     "from the walls); T/T_JHP = 0.989 there")
_rec("pole-vault", "periodic planes", (4,), "reproduced",
     "centroid amplitude 0.177a near (isolated planes 0.114a, rows 0.226a) vs 0 far")
_rec("near-aligned", "periodic planes", (4,), "reproduced",
     "the aligned fraction of the period grows (0.737 near vs 0.717 far)")
_rec("eta-angle", "periodic planes", (4,), "reproduced", "max near 45° (folded), min near 0°")
_rec("near-aligned", "rows", (4,), "reproduced", "the aligned fraction of the period grows")
_rec("near-aligned", "planes", (4,), "reproduced", "the aligned fraction of the period grows")
_rec("eta-angle", "rows", (4,), "reproduced", "max near 45° (folded), min near 0°/90°")
_rec("eta-angle", "planes", (4,), "reproduced", "max near 45° (folded), min near 0°/90°")
for _c in ("lift-angle", "torque-45", "torque-zero-ends"):
    _rec(_c, "planes", (2, 4, 6, 8), "not defined", _NOT_DEFINED)
    _rec(_c, "periodic planes", (2, 4, 6, 8), "not defined",
         "a periodic cell leaves the mean pressure free, so the normal force on one wall is "
         "not defined (only the sum over both, −Σ F_y, is: sd.boundaries.periodic_planes), "
         "nor the torque of a body on one wall")
_rec("lift-angle", "rows", (4,), "reproduced", "F_y largest near 60°, small at 0° and 90°")
_rec("torque-45", "rows", (4,), "reproduced", "|T_z| largest near 45° (folded)")
_rec("torque-zero-ends", "rows", (4,), "not reproduced",
     "T_z(0°) and T_z(90°) are of the order of the extremum (T_z ≈ −0.8 … −1.4 there, "
     "the background subtracted): the torque of the rows' own slip flow on a body near "
     "them does not vanish at the symmetric orientations")


def _fold(angle: float) -> float:
    """min(θ, 180° − θ): a fore-aft symmetric fiber has mirror extrema at θ and 180° − θ."""
    return min(angle, 180.0 - angle)


def _period_slice(r: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    tr = r["trace"]
    t = np.asarray(tr["t"])
    lo, hi = tr["period_window"]
    sel = (t >= lo) & (t <= hi)
    return t[sel], np.mod(np.asarray(tr["theta"])[sel], math.pi)


def aligned_fraction(r: dict[str, Any], within_deg: float = 30.0) -> float:
    """Fraction of one period the fiber spends within ``within_deg`` of the flow."""
    t, th = _period_slice(r)
    d = np.degrees(np.minimum(th, math.pi - th))
    dt = np.diff(t)
    mid = 0.5 * (d[1:] + d[:-1])
    return float(np.sum(dt[mid < within_deg]) / np.sum(dt))


def value_at_angles(r: dict[str, Any], key: str, angles: tuple[float, ...]) -> list[float]:
    """Interpolated ``trace[key]`` at the given θ (degrees) over one period."""
    tr = r["trace"]
    t = np.asarray(tr["t"])
    lo, hi = tr["period_window"]
    sel = (t >= lo) & (t <= hi)
    th = np.degrees(np.mod(np.asarray(tr["theta"])[sel], math.pi))
    q = np.asarray(tr[key])[sel]
    o = np.argsort(th)
    th, q = th[o], q[o]
    # periodic in θ (period 180°): pad so 0° and 180° interpolate across the wrap
    th = np.concatenate([th - 180.0, th, th + 180.0])
    q = np.concatenate([q, q, q])
    return [float(np.interp(a, th, q)) for a in angles]


def _outcome(parts: list[bool]) -> str:
    if all(parts):
        return "reproduced"
    return "partly reproduced" if any(parts) else "not reproduced"


def evaluate(rows: list[dict[str, Any]], cell: str) -> list[tuple[str, int, str, str]]:
    """(claim id, a_r (0: across a_r), found outcome, detail) from one cell's runs."""
    out: list[tuple[str, int, str, str]] = []
    planes = cell in ("planes", "periodic planes")
    ars = sorted({r["a_r"] for r in rows})
    per: dict[int, dict[str, Any]] = {}
    for a in ars:
        rs = sorted((r for r in rows if r["a_r"] == a), key=lambda r: r["L2l_actual"])
        near, far = rs[0], rs[-1]
        if near is far or near["L2l_actual"] >= 1.0 or far["L2l_actual"] < 2.5:
            continue  # the claims compare a run near the wall (L/2l < 1) with a far one
        per[a] = {"near": near, "far": far}
        dev = near["T_over_unbounded"] - 1.0
        out.append(("near-deviation", a, "reproduced" if abs(dev) >= 0.02 else
                    "not reproduced",
                    f"T γ̇_cell/T_unb − 1 = {dev:+.3f} at L/2l = {near['L2l_actual']:g}"))
        rise = near["T_over_unbounded"] > far["T_over_unbounded"]
        close = abs(far["T_over_jhp"] - 1.0) <= 0.05
        out.append(("period-rise", a, _outcome([rise, close]),
                    f"T γ̇_cell/T_unb {near['T_over_unbounded']:.3f} (L/2l = "
                    f"{near['L2l_actual']:g}) vs {far['T_over_unbounded']:.3f} (L/2l = "
                    f"{far['L2l_actual']:g}); far T/T_JHP at the nominal γ̇ = "
                    f"{far['T_over_jhp']:.3f}"))
        amp_n, amp_f = near["amplitude"], far["amplitude"]
        out.append(("pole-vault", a,
                    "reproduced" if amp_n >= 2.0 * amp_f and amp_n > 0.05 else
                    "not reproduced",
                    f"centroid amplitude {amp_n:.3f}a near vs {amp_f:.3f}a far"))
        fn, ff = aligned_fraction(near), aligned_fraction(far)
        out.append(("near-aligned", a, "reproduced" if fn > ff else "not reproduced",
                    f"fraction of the period within 30° of the flow {fn:.3f} near vs "
                    f"{ff:.3f} far"))
        e_max = _fold(near["eta_angle"])
        e_min = _fold(near["eta_min_angle"])
        out.append(("eta-angle", a, _outcome([abs(e_max - 45.0) <= 15.0,
                                              e_min <= 15.0 or e_min >= 75.0]),
                    f"η_r largest at θ = {near['eta_angle']:.0f}° (folded {e_max:.0f}°), "
                    f"least at {near['eta_min_angle']:.0f}°"))
        if planes:
            for c in ("lift-angle", "torque-45", "torque-zero-ends"):
                out.append((c, a, "not defined", "infinite planes"))
            continue
        f0, f90 = value_at_angles(near, "fy", (0.0, 90.0))
        fmax = near["fy_max"]
        out.append(("lift-angle", a, _outcome([abs(near["fy_angle"] - 60.0) <= 15.0,
                                               max(abs(f0), abs(f90)) < 0.2 * abs(fmax)]),
                    f"max F_y = {fmax:.3g} at θ = {near['fy_angle']:.0f}°; F_y(0°) = "
                    f"{f0:.2g}, F_y(90°) = {f90:.2g}"))
        tz_fold = _fold(near["tz_angle"])
        out.append(("torque-45", a, "reproduced" if abs(tz_fold - 45.0) <= 15.0 else
                    "not reproduced",
                    f"|T_z| largest at θ = {near['tz_angle']:.0f}° (folded {tz_fold:.0f}°)"))
        t0, t90 = value_at_angles(near, "tz", (0.0, 90.0))
        tmax = near["tz_max"]
        out.append(("torque-zero-ends", a,
                    "reproduced" if max(abs(t0), abs(t90)) < 0.2 * abs(tmax) else
                    "not reproduced",
                    f"T_z(0°) = {t0:.3g}, T_z(90°) = {t90:.3g}, extremum {tmax:.3g} at "
                    f"{near['tz_angle']:.0f}°"))
    if len(per) >= 3:  # across a_r (full suite: a_r = 2 … 8)
        ks = sorted(per)

        def increasing(f: Any) -> tuple[bool, str]:
            v = [f(per[a]) for a in ks]
            return (all(v[i] < v[i + 1] for i in range(len(v) - 1)),
                    ", ".join(f"a_r={a}: {x:.3g}" for a, x in zip(ks, v, strict=True)))

        inc_T, txt_T = increasing(lambda p: p["far"]["T"])
        out.append(("period-ar", 0, "reproduced" if inc_T else "not reproduced",
                    f"far γ̇T {txt_T}"))
        inc_d, txt_d = increasing(lambda p: abs(p["near"]["T_over_unbounded"] - 1.0))
        out.append(("deviation-ar", 0, "reproduced" if inc_d else "not reproduced",
                    f"|T γ̇_cell/T_unb − 1| nearest {txt_d}"))
        inc_a, txt_a = increasing(lambda p: p["near"]["amplitude"])
        out.append(("pole-vault-ar", 0, "reproduced" if inc_a else "not reproduced",
                    f"nearest amplitude {txt_a}"))
        parts = [inc_d, inc_a]
        detail = f"deviation: {txt_d}; amplitude: {txt_a}"
        if not planes:
            inc_f, txt_f = increasing(lambda p: abs(p["near"]["fy_max"]))
            out.append(("lift-ar", 0, "reproduced" if inc_f else "not reproduced",
                        f"nearest max F_y {txt_f}"))
            parts.append(inc_f)
            detail += f"; lift: {txt_f}"
        else:
            out.append(("lift-ar", 0, "not defined", "infinite planes"))
        out.append(("wall-effects-ar", 0, _outcome(parts), detail))
    return out


def claim_metrics(rows: list[dict[str, Any]], cell: str) -> list[Metric]:
    """One claim metric per decided claim (recorded outcomes checked; others information).

    A claim whose outcome for this (cell, a_r) has not been recorded yet is information
    that says so: record it in :data:`RECORDED` with its measured cause.
    """
    out = []
    for cid, a, found, detail in evaluate(rows, cell):
        label = f"a_r={a}" if a else "all a_r"
        rec = RECORDED.get((cid, cell, a))
        if rec is None:
            m = claim_metric(cid, cell, found, None, "information: outcome not recorded yet "
                             "for this cell and a_r (benchmarks/cases/wall_claims.py)", detail,
                             label)
        else:
            m = claim_metric(cid, cell, found, rec[0], rec[1], detail, label)
        out.append(m)
    return out
