r"""The one-body correction against the BEM (issue: fibers as accurate as the exact isolated
body; :mod:`sd.bodies.body_correction`).

Free rigid chains N = 2 … 8 at the shipped spacings in unbounded shear: SD's Ω(0), Ω(π/2)
and period with each ``body_correction`` mode against the shipped BEM table
(``reference/data/bem_chains.json``), and the exact doublet (``reference.two_sphere``).

Checks (tolerances fixed in advance, from the references' accuracy, not from the errors):

* ``"exact"``: every row's Ω(0), Ω(π/2) and period within the BEM allowance — twice the
  row's mesh error estimate plus the BEM's quadrature floor 5e-5 (``bem_tables``) — plus the
  exact body's own error estimate; the issue's 0.2 % is far looser.  A wrong rotation of ΔR,
  a sign of the strain coupling or a correction built for the wrong shape fails it (each
  moves the period of N ≥ 3 by the size of SD's pairwise error, ~1 %).
* N = 2: the correction vanishes where SD is already exact — corrected Ω(0) against the
  exact doublet at s = 2.05, 2.1, 2.5, 3 within 1e-6 (the two-sphere tables' accuracy at
  these spacings, ``reference/data/README.md``, plus SD's pair functions, 1e-7).
* The default mode is the most accurate one measured here (max |ε_T| over the rows).

Information: the other modes' errors (``"none"``: pairwise SD, −0.9 % … −3.2 % at
s = 2.05; ``"no_intra"``; ``"nearest"``), and the corrected body stresslet of the free chain
against the exact body's (a consistency check of the solver's bookkeeping, sd against sd —
the exact body's stresslet is checked against direct BEM solves in ``tests/test_exact_body``).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from benchmarks.cases.bem_tables import BEM_FLOOR, bem_allowance
from benchmarks.registry import CaseResult, Metric, RunContext, info_metric, register
from reference.bem import tables as bem_tables
from reference.two_sphere import doublet_coefficients

PI = math.pi
MODES = ("exact", "none", "no_intra", "nearest")
#: the exact body's accuracy (docs/exact_body_notes.md: level changes ≤ 2e-8 of Ω)
EXACT_ACCURACY = 1e-7
#: the exact doublet of reference.two_sphere at s ≥ 2.05 (tables to 1e-7, README) + SD's
#: pair functions (1e-7 at these spacings)
DOUBLET_TOL = 1e-6


def _omega(n: int, s: float, theta: float, mode: str) -> tuple[float, np.ndarray]:
    import sd

    system = sd.System(fibers=[sd.Fiber(n_spheres=n, angle=theta, spacing=s)],
                       flow=sd.SimpleShear(1.0), body_correction=mode)
    st = sd.solve(system)
    return float(st.fiber_omega[0]), st.body_stresslet[0]


@register(
    "body_correction_bem",
    suite="quick",
    solver="sd.solve with System.body_correction = exact / none / no_intra / nearest",
    reference="shipped BEM table reference/data/bem_chains.json (reference.bem); exact "
    "doublet (reference.two_sphere)",
    description="Free chains N = 2 … 8: the one-body correction against the BEM; the "
    "simple alternatives beside it; the default chosen by this measurement.",
)
def body_correction_bem(ctx: RunContext) -> CaseResult:
    """Ω(0), Ω(π/2), T per mode and row (module docstring)."""
    from sd.bodies.body_correction import DEFAULT_BODY_CORRECTION
    from sd.bodies.exact_body import isolated_body_resistance

    tab = bem_tables.load()
    metrics: list[Metric] = []
    rows: list[dict[str, Any]] = []
    worst = {m: 0.0 for m in MODES}
    # quick: the s = 2.05 rows (the paper's near-touching chains; each new shape costs its
    # exact body once, 2–15 s); standard and full: every shipped row
    rows_in = [r for r in tab.free() if ctx.suite != "quick" or abs(r["s"] - 2.05) < 1e-9]
    for row in rows_in:
        n, s = int(row["N"]), float(row["s"])
        ref0, ref90 = row["omega_0"]["value"], row["omega_90"]["value"]
        T_ref = bem_tables.period(ref0, ref90)
        rec: dict[str, Any] = {"N": n, "s": s, "T_bem": T_ref}
        for mode in MODES:
            om0, S0 = _omega(n, s, 0.0, mode)
            om90, _ = _omega(n, s, 0.5 * PI, mode)
            eT = bem_tables.period(om0, om90) / T_ref - 1.0
            worst[mode] = max(worst[mode], abs(eT))
            rec[mode] = {"omega_0": om0, "omega_90": om90, "eps_T": eT}
            lab = f"N={n},s={s:g}"
            if mode == "exact":
                for key, om, ref in (("omega_0", om0, ref0), ("omega_90", om90, ref90)):
                    metrics.append(Metric(
                        f"exact: {key} ({lab})", om, ref,
                        bem_allowance(row, key) + EXACT_ACCURACY,
                        reason="the corrected isolated chain is the exact body: within the "
                        f"BEM allowance (2 × the row's mesh estimate + the {BEM_FLOOR:g} "
                        f"floor) + the exact body's {EXACT_ACCURACY:g}"))
                metrics.append(Metric(
                    f"exact: period error ε_T ({lab})", eT, 0.0,
                    bem_allowance(row) + EXACT_ACCURACY, absolute=True,
                    reason="as Ω: the BEM allowance of the period + the exact body's "
                    "accuracy (the issue's bound, 0.2 %, is looser)"))
                if n == 3 and abs(s - 2.05) < 1e-9:
                    # the solver's stresslet bookkeeping: corrected S_xy = exact body's
                    ex = isolated_body_resistance(n, s)
                    e = np.zeros(5)
                    e[2] = 1.0 / math.sqrt(2.0)  # E∞ of u = y e_x, b3 = (xy + yx)/√2
                    s_fluid = ex.free_stresslet(e)  # the body's on the fluid
                    sxy_exact = -float(s_fluid[2]) / math.sqrt(2.0)
                    metrics.append(Metric(
                        f"consistency: body stresslet S_xy vs the exact body ({lab})",
                        float(S0[0, 1]), sxy_exact, 1e-6, kind="consistency",
                        reason="sd against sd: the solver adds ΔS to the body stresslet "
                        "(particle sign); 1e-6 is the exact body's accuracy"))
            elif ctx.suite != "quick":  # quick: the per-mode maxima below and the figure
                metrics.append(info_metric(f"{mode}: period error ε_T ({lab})", eT,
                                           absolute=True,
                                           reason=f"the {mode!r} alternative against the BEM"))
        rows.append(rec)
    # the correction rotated with the body: θ ≠ 0, π/2 (where the table has no rows)
    # against Bretherton's Ω(θ) = −½(1 − B cos 2θ), B = 1 + 2 Ω_BEM(0)
    for n in (4, 8):
        row = tab.free_row(n, 2.05)
        B = 1.0 + 2.0 * row["omega_0"]["value"]
        for th in (0.3, 0.25 * PI, 1.2):
            om, _ = _omega(n, 2.05, th, "exact")
            ref = -0.5 * (1.0 - B * math.cos(2.0 * th))
            tol = abs(math.cos(2.0 * th)) * (bem_allowance(row, "omega_0") * abs(
                row["omega_0"]["value"])) + 1e-7
            metrics.append(Metric(
                f"exact: Ω(θ={th:.3g}) vs Bretherton with the BEM's B (N={n},s=2.05)", om, ref,
                tol, absolute=True,
                reason="a body of revolution: Ω(θ) = −½(1 − B cos 2θ) (Bretherton 1962) with "
                "B from the BEM's Ω(0); the BEM allowance on Ω(0) carried by |cos 2θ| + the "
                "exact body's accuracy.  Catches a wrong rotation of ΔR, which θ = 0, π/2 "
                "cannot see (a rotation by ±π/2 acts alike on the strain)"))
    # the whole stresslet tensor at θ = 0.3 against the exact body's, rotated here by plain
    # tensor algebra (S_lab = Q S_body Qᵀ, E_body = Qᵀ E Q): the rotation of ΔR's strain
    # block, which Ω and S_xy cannot see (even in θ for the shear), shows in S_xx − S_yy
    from sd.farfield.mobility import BASIS

    th = 0.3
    ex = isolated_body_resistance(4, 2.05)
    Q = np.array([[math.cos(th), -math.sin(th), 0.0], [math.sin(th), math.cos(th), 0.0],
                  [0.0, 0.0, 1.0]])
    E = np.zeros((3, 3))
    E[0, 1] = E[1, 0] = 0.5
    e_body = np.einsum("mij,ij->m", BASIS, Q.T @ E @ Q)
    s_body = -np.einsum("m,mij->ij", ex.free_stresslet(e_body), BASIS)  # particle sign
    s_lab = Q @ s_body @ Q.T
    _, S_sd = _omega(4, 2.05, th, "exact")
    for (i, j), what in (((0, 0), "xx − yy"), ((0, 1), "xy")):
        got = S_sd[0, 0] - S_sd[1, 1] if i == j else S_sd[0, 1]
        ref = s_lab[0, 0] - s_lab[1, 1] if i == j else s_lab[0, 1]
        metrics.append(Metric(
            f"consistency: S_{what.replace(' ', '')} at θ=0.3 vs the rotated exact body "
            "(N=4,s=2.05)", float(got), float(ref), 1e-6, kind="consistency",
            reason="sd against sd's exact body, rotated by plain tensor algebra here (not "
            "sd's rotation): the corrected isolated chain's stresslet tensor is the exact "
            "body's; 1e-6 = the exact body's accuracy"))
    # N = 2: the correction vanishes where SD is exact (vs the exact doublet)
    for s in (2.05, 2.1, 2.5, 3.0) if ctx.suite != "quick" else (2.05,):
        rr, rs = (float(np.asarray(v).ravel()[0]) for v in doublet_coefficients(s))
        B = -rs / rr
        om_ref = -0.5 * (1.0 - B)  # Ω(0) = −γ̇/2 (1 − B cos 0)
        om0, _ = _omega(2, s, 0.0, "exact")
        metrics.append(Metric(
            f"N=2 doublet: corrected Ω(0) vs exact (s={s:g})", om0, om_ref, DOUBLET_TOL,
            reason="SD is exact for two spheres, so the correction must vanish: the "
            f"two-sphere tables' accuracy + SD's pair functions, {DOUBLET_TOL:g}"))
    best = min(MODES, key=lambda m: worst[m])
    for m in MODES:
        metrics.append(info_metric(f"max |ε_T| over the rows: {m}", worst[m],
                                   absolute=True, reason="the choice of the default"))
    metrics.append(Metric(
        f"default ({DEFAULT_BODY_CORRECTION!r}) is the most accurate mode (1 = yes)",
        float(best == DEFAULT_BODY_CORRECTION), 1.0, 0.0, absolute=True,
        reason="the issue: the default is chosen by measured accuracy against the BEM"))
    ctx.progress(", ".join(f"{m} {100 * worst[m]:.4f} %" for m in MODES))
    return CaseResult(metrics=metrics, params={"modes": list(MODES)},
                      data={"rows": rows, "worst": worst, "best": best})
