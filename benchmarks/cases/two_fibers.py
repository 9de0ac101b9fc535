r"""Two fibers side by side against the 3-D BEM (``reference/data/bem_two_chains.json``,
:mod:`reference.bem.two_chains`): what the one-body correction does where bodies interact.

Two parallel free chains (N = 3, s = 2.05) in unbounded shear, axes at θ = 0 or π/2,
centroids at ±(d/2) n̂ (n̂ ⊥ the axes, d = 2 + gap, surface gap 0.25 … 4 between the facing
spheres).  SD with ``body_correction="exact"`` (each fiber exact alone; the pair keeps SD's
far field and pairwise lubrication between the two bodies) and ``"none"`` (pairwise SD)
against the BEM: Ω of each body, and the centroid velocity along the flow (U at θ = 0) or
across it (V at θ = π/2, an interaction effect that vanishes for an isolated chain).

Check, per row and quantity: the correction must not make SD worse than pairwise SD,
|ε_exact| ≤ |ε_none| + the BEM allowance (2 × the row's error estimate + its 5e-5 floor) —
a correction applied with the wrong centroid flow, angle or sign between interacting bodies
fails it.  The errors themselves are information (no bound for interacting bodies was set in
advance); where the corrected error is not smaller the report says so.
"""

from __future__ import annotations

from typing import Any

from benchmarks.registry import CaseResult, Metric, RunContext, register

BEM_FLOOR = 5e-5
BEM_FACTOR = 2.0


def _sd(row: dict[str, Any], mode: str) -> tuple[float, float, float]:
    """(Ω, U, V) of body 0 in SD for the row's geometry."""
    import sd
    from reference.bem.two_chains import centroids

    th = float(row["theta"])
    cc = centroids(float(row["gap"]), th)
    st = sd.solve(sd.System(
        fibers=[sd.Fiber(int(row["N"]), center=(float(c[0]), float(c[1])), angle=th,
                         spacing=float(row["s"])) for c in cc],
        flow=sd.SimpleShear(1.0), body_correction=mode))
    return (float(st.fiber_omega[0]), float(st.fiber_velocity[0, 0]),
            float(st.fiber_velocity[0, 1]))


@register(
    "two_fibers_bem",
    suite="quick",
    solver="sd.solve, two free chains (N = 3, s = 2.05) side by side, body_correction = "
    "exact and none",
    reference="shipped BEM table reference/data/bem_two_chains.json (reference.bem, "
    "two free bodies, mesh-extrapolated)",
    description="Two fibers side by side at surface gaps 0.25 … 4: Ω and the centroid "
    "velocity against the BEM, with and without the one-body correction.",
)
def two_fibers_bem(ctx: RunContext) -> CaseResult:
    """Errors of both modes per row (module docstring)."""
    from reference.bem.two_chains import load

    tab = load()
    metrics: list[Metric] = []
    rows = []
    worse = []
    for row in sorted(tab.rows, key=lambda r: (r["theta"], -r["gap"])):
        b = row["bodies"][0]
        th, gap = float(row["theta"]), float(row["gap"])
        lab = f"gap={gap:g},θ={'0' if th < 0.1 else 'π/2'}"
        got = {m: _sd(row, m) for m in ("exact", "none")}
        rec: dict[str, Any] = {"gap": gap, "theta": th}
        excess = []  # per quantity: |ε_exact| − |ε_none| − the BEM allowance
        for q, i in (("omega", 0), ("U", 1), ("V", 2)):
            if (q == "U" and th > 0.1) or (q == "V" and th < 0.1):
                continue  # the velocity that vanishes by symmetry at this θ
            ref = b[q]["value"]
            allow = BEM_FACTOR * b[q]["error_estimate"] / abs(ref) + BEM_FLOOR
            err = {m: got[m][i] / ref - 1.0 for m in got}
            rec[q] = {"bem": ref, "allowance": allow,
                      **{f"eps_{m}": e for m, e in err.items()}}
            excess.append(abs(err["exact"]) - abs(err["none"]) - allow)
            if abs(err["exact"]) > abs(err["none"]):
                worse.append(f"{q} at {lab}")
        # one check per row (the errors themselves are the report's table)
        metrics.append(Metric(
            f"({lab}) max over Ω and the velocity of |ε| exact body − |ε| pairwise − "
            "allowance", max(excess), 0.0, 0.0, bound=True, absolute=True,
            reason="the correction must not make SD worse than pairwise SD between "
            "interacting bodies (≤ 0 after the BEM allowance: 2 × the row's estimate + the "
            f"{BEM_FLOOR:g} floor)"))
        rows.append(rec)
        ctx.progress(f"{lab}: ε_Ω exact {rec['omega']['eps_exact']:+.2e}, pairwise "
                     f"{rec['omega']['eps_none']:+.2e}")
    return CaseResult(metrics=metrics, params={"N": 3, "s": 2.05},
                      data={"rows": rows, "not_smaller": worse})
