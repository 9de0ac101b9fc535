r"""Convergence of the exact isolated body (:mod:`sd.bodies.exact_body`), the reference the
one-body correction is built on.

The axisymmetric single-layer boundary-integral solve is run at resolutions n = 1, 2, 4, 8
(uniform panels per semicircle, p = 8 Gauss nodes each, graded towards the neighbours) for
a touching chain (s = 2, the paper's fibers, where no other reference exists) and a chain
at s = 2.05; the table gives B (Ω = −γ̇/2 (1 − B cos 2θ)) and the translational resistance
R_FU,xx per level, the level-to-level changes and their ratio (the observed convergence;
spectral in p, so the ratios are large and irregular rather than a fixed power of 2).

Checks: the doublet at s = 2.05 against the exact two-sphere functions of
``reference.two_sphere`` (1e-7: the tables' accuracy, ``reference/data/README.md``) at every
level ≥ 2, and the finest level change ≤ 1e-8 relative (the accuracy the correction claims,
``docs/exact_body_notes.md``).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from benchmarks.registry import CaseResult, Metric, RunContext, info_metric, register
from reference.two_sphere import doublet_coefficients

LEVELS = (1, 2, 4, 8)
#: the exact two-sphere tables at s ≥ 2.05 (Wilson 2013, Lamb's solution)
DOUBLET_TOL = 1e-7
#: the accuracy claimed for the default levels (1, 2, 4)
FINEST_CHANGE = 1e-8


@register(
    "exact_body_convergence",
    suite="standard",
    solver="sd.bodies.exact_body (axisymmetric single-layer BIE), levels 1, 2, 4, 8",
    reference="exact two-sphere functions (reference.two_sphere) for N = 2; level-to-level "
    "changes for N = 4, s = 2 and 2.05",
    description="Convergence of the exact isolated chain: B and R_FU,xx per resolution, "
    "observed ratios, the doublet against the exact functions.",
)
def exact_body_convergence(ctx: RunContext) -> CaseResult:
    """Levels 1 … 8 for (N, s) = (2, 2.05), (4, 2.0), (4, 2.05)."""
    from sd.bodies.exact_body import jeffery_b, resistance_at_level

    metrics: list[Metric] = []
    table: list[dict[str, Any]] = []
    for n, s in ((2, 2.05), (4, 2.0), (4, 2.05)):
        Bs, Rs = [], []
        for lv in LEVELS:
            r = resistance_at_level(n, s, lv)
            Bs.append(jeffery_b(r["R"]))
            Rs.append(float(r["R"][0, 0]))
            table.append({"N": n, "s": s, "level": lv, "B": Bs[-1], "R_xx": Rs[-1],
                          "n_nodes": r["n_nodes"], "wall_time_s": r["wall_time_s"]})
        dB = np.abs(np.diff(Bs)) / abs(Bs[-1])
        lab = f"N={n},s={s:g}"
        for k in range(1, dB.size):
            ratio = dB[k - 1] / dB[k] if dB[k] > 0 else math.inf
            metrics.append(info_metric(f"{lab}: B change {LEVELS[k]}→{LEVELS[k + 1]}",
                                       float(dB[k]), absolute=True,
                                       reason=f"ratio to the previous change {ratio:.3g}"))
        metrics.append(Metric(
            f"{lab}: B change at the default finest level (2→4)", float(dB[1]), 0.0,
            FINEST_CHANGE, absolute=True,
            reason="the exact body's claimed accuracy at the default levels (1, 2, 4); the "
            "correction's error in Ω is this change (docs/exact_body_notes.md)"))
        if n == 2:
            rr, rs = (float(np.asarray(v).ravel()[0]) for v in doublet_coefficients(s))
            for lv, B in zip(LEVELS, Bs, strict=True):
                if lv >= 2:
                    metrics.append(Metric(
                        f"{lab}: B level {lv} vs the exact doublet", B, -rs / rr, DOUBLET_TOL,
                        reason="the exact two-sphere functions (tables to 1e-7)"))
        ctx.progress(f"{lab}: B = {Bs[-1]:.10f}, changes {', '.join(f'{d:.1e}' for d in dB)}")
    return CaseResult(metrics=metrics, params={"levels": list(LEVELS)},
                      data={"table": table})
