"""The paper's rigidity scheme (sd.dynamics.penalty) against the exact rigid-body constraint.

``rigidity_scheme``: one fiber of a_r = 2 and 4 touching spheres, started upright in
unbounded unit shear with lubrication.  The exact constraint's period and period-averaged
stresslet come time-integrator-free from Ω(θ) and S_xy(θ) at 48 angles (an unbounded
fiber's motion depends on θ only; 1/|Ω| and S_xy/|Ω| are smooth and π-periodic, so their
trapezoidal means are spectrally accurate).  The paper's scheme (forward Euler, the
paper's eq 8 integration) runs at three step sizes per reading of its restoring torque
(:data:`sd.dynamics.penalty.TORQUES`); measured: its period, ⟨S_xy⟩ over whole half-turns (the
dilute-suspension η_r − 1 is n⟨S_xy⟩/μγ̇, so its relative deviation is that of η_r − 1),
the wall-clock cost of a step, and the dependence on the lubrication floor of the touching
spheres.  The full suite adds "drag", the finest step, RK4, a_r = 8, the far field (no
lubrication) and the sensitivity to the gap floor of eq 7.
"""

from __future__ import annotations

import math

import numpy as np

import sd
from benchmarks.registry import CaseResult, Metric, RunContext, best_time, info_metric, register
from reference import jeffery
from sd.dynamics.integrate import step_sizes
from sd.dynamics.penalty import PaperRigidity, PaperScheme

N_THETA = 48
FLOORS = (1e-4, 1e-6, 1e-8, 1e-10)


def exact_reference(n: int, lubrication: bool = True) -> dict:
    """Exact-constraint period T, ⟨S_xy⟩ over a turn and S_xy(θ) on N_THETA angles."""
    th = np.arange(N_THETA) * math.pi / N_THETA
    om, sxy = [], []
    for a in th:
        system = sd.System(fibers=[sd.Fiber(n_spheres=n, angle=float(a))])
        st = sd.solve(system, lubrication=lubrication)
        om.append(float(st.fiber_omega[0]))
        sxy.append(float(sd.body_stresslet(st, system.body_of_sphere(),
                                           system.body_centers())[0, 0, 1]))
    g = 1.0 / np.abs(np.asarray(om))
    sxy = np.asarray(sxy)
    return {"T": 2.0 * math.pi * float(g.mean()), "S_mean": float((sxy * g).mean() / g.mean()),
            "theta": th.tolist(), "S": sxy.tolist(), "omega": om}


def paper_run(n: int, h: float, t_end: float, params: PaperRigidity, method: str = "euler",
              lubrication: bool = True, floor: float = 1e-6) -> dict:
    """The paper's scheme from upright: θ(t), Ω(t), S_xy(t) at every step start, the
    period (None if the fiber makes fewer than two upright crossings) and ⟨S_xy⟩ over
    whole half-turns (over the whole run if none), and the chain diagnostics.  ``floor``:
    the lubrication floor (where touching spheres are evaluated)."""
    system = sd.System(fibers=[sd.Fiber(n_spheres=n, angle=math.pi / 2)],
                       lubrication_floor=floor)
    body = system.body_of_sphere()
    sc = PaperScheme(system, params, lubrication)
    c, a, lag = system.body_centers(), system.body_angles(), None
    steps = step_sizes(t_end, h)
    t_list, th, om, sxy = [], [], [], []
    stretch = bend = 0.0
    t = 0.0
    for hk in steps:
        r = sc.step(c, a, t, float(hk), method, lag)
        t_list.append(t)
        th.append(float(a[0]))
        om.append(float(r.body_omega[0]))
        sxy.append(float(sd.body_stresslet(r.state, body, c)[0, 0, 1]))
        stretch, bend = max(stretch, r.stretch), max(bend, r.bend)
        c, a, lag = r.centers, r.angles, r.lagged
        t += float(hk)
    tt, th_a, om_a, s_a = (np.asarray(v) for v in (t_list, th, om, sxy))
    traj = sd.Trajectory(t=tt, body_center=np.zeros((tt.size, 1, 2)), body_angle=th_a[:, None],
                         body_omega=om_a[:, None], n_fibers=1)
    tc = sd.half_turn_times(traj)
    period = None if tc.size < 2 else 2.0 * (tc[-1] - tc[0]) / (tc.size - 1)
    # ⟨S_xy⟩: trapezoid over the steps inside whole half-turns (S is π-periodic in θ for a
    # fore–aft symmetric fiber); neighbouring steps average the sign-switching force
    w = (tt >= tc[0]) & (tt <= tc[-1]) if tc.size >= 2 else np.ones(tt.size, bool)
    s_mean = float(np.trapezoid(s_a[w], tt[w]) / (tt[w][-1] - tt[w][0]))
    return {"T": period, "S_mean": s_mean, "t": tt, "theta": th_a, "omega": om_a, "S": s_a,
            "stretch": stretch, "bend": bend, "theta_end": float(th_a[-1]),
            "omega_end": float(om_a[-1])}


def _step_costs(n: int) -> dict:
    """Best wall time (s) of one step: exact RK4, paper Euler, paper RK4 (a_r = n)."""
    system = sd.System(fibers=[sd.Fiber(n_spheres=n, angle=1.0)])
    sc = PaperScheme(system, PaperRigidity(), True)
    c, a = system.body_centers(), system.body_angles()
    lag = sc.step(c, a, 0.0, 0.05, "euler", None).lagged
    reps = 10

    def exact() -> None:
        sd.simulate(system, t_end=0.05 * reps, dt=0.05, method="rk4")

    def paper(method: str) -> None:
        for k in range(reps):
            sc.step(c, a, 0.05 * k, 0.05, method, lag)

    return {"exact_rk4": best_time(exact) / reps,
            "paper_euler": best_time(lambda: paper("euler")) / reps,
            "paper_rk4": best_time(lambda: paper("rk4")) / reps}


@register(
    "rigidity_scheme",
    suite="standard",
    solver="sd.dynamics.penalty: the paper's rigidity scheme (free spheres + eq 7 forces + "
    "restoring "
    "torques + straight-line correction), Euler; vs sd's exact rigid constraint; unbounded "
    "shear, lubrication",
    reference="exact constraint (time-integrator-free, 48 angles); Jeffery (1922) eq 3 with "
    "Harris & Pitman (1975) r_e",
    description=(
        "What the paper's way of keeping a fiber rigid costs: rotation period and "
        "period-averaged stresslet S_xy (∝ η_r − 1 of a dilute suspension) of a_r = 2, 4 "
        "fibers against the exact constraint, at three time steps, for each reading of the "
        "paper's restoring torque; wall-clock cost of a step."
    ),
)
def rigidity_scheme(ctx: RunContext) -> CaseResult:
    """Period and ⟨S_xy⟩ of the paper's scheme against Δt, per torque reading."""
    full = ctx.suite == "full"
    aspect = (2, 4, 8) if full else (2, 4)
    dts = [0.1, 0.05, 0.025] + ([0.0125] if full else [])
    torques = ("hold", "internal", "none") + (("drag",) if full else ())
    metrics: list[Metric] = []
    data: dict = {"dt": dts, "torques": list(torques), "aspect_ratios": list(aspect)}
    for n in aspect:
        ref = exact_reference(n)
        T_ex, S_ex = ref["T"], ref["S_mean"]
        T_hp = jeffery.period(jeffery.harris_pitman(n))
        ctx.progress(f"a_r = {n}: exact T = {T_ex:.4f}, <S_xy> = {S_ex:.4f}")
        metrics.append(Metric(
            f"a_r={n}: exact-constraint T vs Jeffery+HP", T_ex, T_hp, 0.05,
            reason="as jeffery_unbounded (lubricated): Harris–Pitman is a fit for blunt "
            "cylinders, chains have rounded ends; 5 %", unit="1/γ̇"))
        t_end = 2.0 * T_ex  # ≥ 3 upright crossings unless a reading slows the turn > 33 %
        ex_traj = sd.simulate(sd.System(fibers=[sd.Fiber(n_spheres=n, angle=math.pi / 2)]),
                              t_end=t_end, dt=0.1, method="rk4")
        d_n: dict = {"exact": ref, "T_hp": T_hp, "paper": {},
                     "exact_trace": {"t": ex_traj.t[::2].tolist(),
                                     "theta": ex_traj.fiber_angle[::2, 0].tolist()}}
        for tq in torques:
            rows = {"T": [], "S_mean": [], "stretch": [], "bend": [], "theta_end": [],
                    "omega_end": []}
            for h in dts:
                r = paper_run(n, h, t_end, PaperRigidity(torque=tq))
                for k in rows:
                    rows[k].append(r[k])
                ctx.progress(f"a_r = {n}, {tq}, dt = {h}: T = {r['T']}, "
                             f"<S_xy> = {r['S_mean']:.4f}")
                if r["T"] is not None:
                    metrics.append(info_metric(
                        f"a_r={n} {tq} dt={h}: T paper vs exact", r["T"], T_ex,
                        reason="the scheme's model error (free spheres carry "
                        "no transverse constraint force) plus its step error", unit="1/γ̇"))
                metrics.append(info_metric(
                    f"a_r={n} {tq} dt={h}: <S_xy> paper vs exact", r["S_mean"], S_ex,
                    reason="relative deviation = that of the dilute η_r − 1 "
                    "(over whole half-turns; over the run if the fiber stalls)"))
            T = rows["T"]
            if all(v is not None for v in T[-2:]):
                metrics.append(Metric(
                    f"a_r={n} {tq}: T at dt={dts[-1]} vs dt={dts[-2]}", T[-1], T[-2], 0.005,
                    reason="the scheme must be converged in Δt well below its deviation "
                    "from the exact constraint (several %), so that what is reported is "
                    "the scheme's, not the step's"))
            else:
                metrics.append(info_metric(
                    f"a_r={n} {tq}: turns at dt={dts[-1]} (1 = tumbles)", 0.0, 1.0,
                    reason=f"the fiber stalls at θ = {rows['theta_end'][-1]:.3f} "
                    f"(|Ω| = {abs(rows['omega_end'][-1]):.2e} at γ̇t = {t_end:.1f}): the "
                    "restoring torques are a net external torque on the fiber"))
            d_n["paper"][tq] = rows
            if tq in ("hold", "internal"):  # r: the finest step's run, traced for the figure
                sub = slice(None, None, max(1, r["t"].size // 300))
                rows["trace"] = {k: r[k][sub].tolist() for k in ("t", "theta", "S")}
        # the touching spheres' lubrication floor ε: the exact constraint does not depend on
        # it (lubrication_floor case, < 1e-7), the paper's scheme does, as ~1/ln(1/ε): only
        # the tangential lubrication (resistance ∝ ln(1/ε)) resists the sliding and bending
        # that the free spheres' missing transverse constraint force would forbid
        d_n["floor"] = {"floor": list(FLOORS), "T": [], "dev_log": []}
        for fl in FLOORS:
            r = paper_run(n, 0.05, t_end, PaperRigidity(torque="internal"), floor=fl)
            dev = (r["T"] - T_ex) / T_ex
            d_n["floor"]["T"].append(r["T"])
            d_n["floor"]["dev_log"].append(dev * math.log(1.0 / fl))
            ctx.progress(f"a_r = {n}, internal, lubrication floor {fl:g}: T = {r['T']:.5f}")
            metrics.append(info_metric(
                f"a_r={n} internal dt=0.05 floor={fl:g}: T paper vs exact", r["T"], T_ex,
                reason="the scheme's deviation against the touching spheres' "
                "lubrication floor ε (default 1e-6); dev·ln(1/ε) ≈ const means ~1/ln(1/ε)"))
        data[str(n)] = d_n
    if full:
        # sensitivity to the gap floor of eq 7 and the far field, a_r = 4, torque "internal"
        ref_ff = exact_reference(4, lubrication=False)
        data["gap_floor"] = {}
        for lub in (True, False):
            for fl in (1e-2, 1e-3, 1e-4):
                r = paper_run(4, 0.025, 2.0 * (data["4"]["exact"]["T"] if lub else
                                               ref_ff["T"]),
                              PaperRigidity(torque="internal", gap_floor=fl), lubrication=lub)
                key = f"{'lub' if lub else 'far'} {fl:g}"
                data["gap_floor"][key] = {"T": r["T"], "S_mean": r["S_mean"],
                                          "stretch": r["stretch"]}
                ref_T = data["4"]["exact"]["T"] if lub else ref_ff["T"]
                if r["T"] is not None:
                    metrics.append(info_metric(
                        f"a_r=4 internal {key}: T paper vs exact", r["T"], ref_T,
                        reason="sensitivity to the eq-7 gap floor and to "
                        "lubrication"))
        data["rk4"] = {"dt": [0.1, 0.05, 0.025], "T": []}
        for h in data["rk4"]["dt"]:
            r = paper_run(4, h, 2.0 * data["4"]["exact"]["T"], PaperRigidity(torque="internal"),
                          method="rk4")
            data["rk4"]["T"].append(r["T"])
            metrics.append(info_metric(
                f"a_r=4 internal RK4 dt={h}: T paper vs exact", r["T"], data["4"]["exact"]["T"],
                reason="RK4 with the lagged loads frozen over the step; "
                "its stages open the contacts to gaps ~h², where the touching spheres' "
                "lubrication is weaker (log), so it converges slowly to Euler's limit"))
    costs = _step_costs(4)
    data["step_cost"] = costs
    for k, v in costs.items():
        metrics.append(info_metric(f"wall time per step, a_r=4, {k}", v, costs["exact_rk4"],
                              reason="best of 3 × 10 steps (s); reference = "
                              "the exact scheme's RK4 step", unit="s"))
    return CaseResult(
        metrics=metrics,
        params={"aspect_ratios": list(aspect), "dt": dts, "torques": list(torques),
                "method": "euler", "shear_rate": 1.0, "lubrication": True,
                "F0": 0.01, "tau": 100.0, "gap_floor": 1e-3, "n_theta": N_THETA,
                "t_end": "2 × exact period"},
        data=data,
    )
