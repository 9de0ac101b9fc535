"""SD rigid fibers in unbounded simple shear against Jeffery's orbit.

* ``jeffery_unbounded``: period of sphere chains a_r = 2, 4, 6, 8 (RK4) against
  Jeffery eq 3 with the Harris–Pitman (eq 11) and Cox equivalent aspect ratios.
* ``timestep_convergence``: error against Δt for RK4 and Euler, against the
  time-integrator-free reference built from Ω(θ) alone (the unbounded fiber's Ω
  depends on θ only; 1/|Ω| is smooth and π-periodic, so its Fourier series
  integrates it spectrally), with the observed orders.
"""

from __future__ import annotations

import math

import numpy as np

import sd
from benchmarks.registry import CaseResult, Metric, RunContext, register
from reference import jeffery

ASPECT_RATIOS = (2, 4, 6, 8)


def _omega(n: int, theta: float, lubrication: bool) -> float:
    system = sd.System(fibers=[sd.Fiber(n_spheres=n, angle=theta)], flow=sd.SimpleShear(1.0))
    return float(sd.solve(system, lubrication=lubrication).fiber_omega[0])


def simulated_period(
    n: int, dt: float, method: str = "rk4", lubrication: bool = False, turns: float = 1.1
) -> tuple[float, sd.Trajectory]:
    """Period from a simulated run started upright (θ0 = π/2), about ``turns`` periods."""
    t_end = turns * jeffery.period(jeffery.harris_pitman(n))
    t_end = dt * math.ceil(t_end / dt)
    system = sd.System(
        fibers=[sd.Fiber(n_spheres=n, angle=math.pi / 2)], flow=sd.SimpleShear(1.0)
    )
    traj = sd.simulate(system, t_end=t_end, dt=dt, method=method, lubrication=lubrication)
    return sd.rotation_period(traj), traj


@register(
    "jeffery_unbounded",
    suite="quick",
    solver="sd: rigid chain, unbounded, RK4 dt=0.1; far-field FTS and with lubrication",
    reference="Jeffery (1922) eq 3 with r_e of Harris & Pitman (1975) eq 11; Cox (1971)",
    description="Rotation period of a rigid chain of a_r touching spheres in simple shear.",
)
def jeffery_unbounded(ctx: RunContext) -> CaseResult:
    """Rotation period of chains a_r = 2..8 against Jeffery + Harris–Pitman and + Cox."""
    dt = 0.1
    metrics: list[Metric] = []
    data: dict = {"a_r": [], "T_sd": [], "T_sd_lub": [], "T_hp": [], "T_cox": [], "theta": {},
                  "r_e_sd": [], "r_e_sd_lub": []}
    for n in ASPECT_RATIOS:
        ctx.progress(f"a_r = {n}")
        T, traj = simulated_period(n, dt)
        T_lub, traj_lub = simulated_period(n, dt, lubrication=True)
        r_hp, r_cox = jeffery.harris_pitman(n), jeffery.cox(n)
        T_hp, T_cox = jeffery.period(r_hp), jeffery.period(r_cox)
        tol = 0.02 if n == 2 else 0.05
        metrics.append(
            Metric(
                f"T(a_r={n}) far-field vs Jeffery+HP",
                T,
                T_hp,
                tol,
                reason=(
                    "far-field FTS without lubrication, and Harris–Pitman is a fit for "
                    "blunt-ended cylinders (paper §3.1: rounded-end chains differ); the issue "
                    "expects ≤2% at a_r=2 and ≤5% for a_r=4..8"
                ),
                unit="1/γ̇",
            )
        )
        metrics.append(
            Metric(
                f"T(a_r={n}) lubricated vs Jeffery+HP",
                T_lub,
                T_hp,
                0.05,
                reason=(
                    "Harris–Pitman is an empirical correlation for blunt-ended cylinders "
                    "(experimental scatter of several %); a chain of spheres with rounded "
                    "ends is a different body, so agreement is expected at the 5% level only; "
                    "the sharp check of the lubricated solver is rigid_doublet (≤0.5%)"
                ),
                unit="1/γ̇",
            )
        )
        metrics.append(
            Metric(
                f"T(a_r={n}) lubricated vs Jeffery+Cox",
                T_lub,
                T_cox,
                None,
                reason="informational: Cox's r_e is a slender-body (a_r ≫ 1) result",
                unit="1/γ̇",
            )
        )
        t = traj_lub.t
        sub = slice(None, None, max(1, t.size // 200))
        data["a_r"].append(n)
        data["T_sd"].append(T)
        data["T_sd_lub"].append(T_lub)
        data["T_hp"].append(T_hp)
        data["T_cox"].append(T_cox)
        data["r_e_sd"].append(jeffery.aspect_ratio_from_period(T))
        data["r_e_sd_lub"].append(jeffery.aspect_ratio_from_period(T_lub))
        data["theta"][str(n)] = {
            "t": t[sub].tolist(),
            "sd": traj_lub.fiber_angle[sub, 0].tolist(),
            "sd_far": np.interp(t[sub], traj.t, traj.fiber_angle[:, 0]).tolist(),
            "jeffery_hp": jeffery.angle(t[sub], r_hp, 1.0, math.pi / 2).tolist(),
        }
    metrics += _far_claims(data)
    return CaseResult(
        metrics=metrics,
        params={"aspect_ratios": list(ASPECT_RATIOS), "dt": dt, "method": "rk4",
                "shear_rate": 1.0, "lubrication": [False, True]},
        data=data,
    )


#: "very close to Jeffery's orbit" (paper §3.1): within 5 %, the scatter Harris & Pitman's
#: correlation itself has against their cylinders, fixed before any run
FAR_JEFFERY_TOL = 0.05


def _far_claims(data: dict) -> list[Metric]:
    """The paper's far-field claims (Figs 3-4) on the unbounded lubricated chains."""
    from benchmarks.registry import claim_metric

    dev = [t / h - 1.0 for t, h in zip(data["T_sd_lub"], data["T_hp"], strict=True)]
    ok = [abs(d) <= FAR_JEFFERY_TOL for d in dev]
    found = "reproduced" if all(ok) else ("partly reproduced" if any(ok) else "not reproduced")
    txt = ", ".join(f"a_r={a}: {d:+.1%}" for a, d in zip(data["a_r"], dev, strict=True))
    return [
        claim_metric("far-jeffery", "unbounded", found, "reproduced",
                     "unbounded lubricated chains (the large-gap limit) follow Jeffery with "
                     "Harris-Pitman's r_e within the correlation's 5 % (FAR_JEFFERY_TOL); at "
                     "the row cell's nominal shear rate they do not (period-rise, wall_study)",
                     detail=txt),
        claim_metric("far-discrepancy-ends", "unbounded", "not tested", "not tested",
                     "the cause (blunt cylinders vs rounded chain ends) needs blunt and "
                     "rounded bodies of one a_r in one solver; the FEM tables have an ellipse "
                     "and a stadium, no blunt rectangle. The discrepancy itself is measured: "
                     "r_e of the chains vs Harris-Pitman in this case's data",
                     detail=txt),
    ]


@register(
    "lubrication_floor",
    suite="quick",
    solver="sd with lubrication: rigid chains a_r = 2, 4; intra-fiber gap floor ε",
    reference="convergence study in ε → 0 (successive differences; no external reference)",
    description=(
        "Touching spheres of one fiber enter the lubrication sum at the gap floor ε. For "
        "rigid motion the singular squeeze (1/ξ) and shear (log ξ) terms meet no relative "
        "motion, so the fiber's period must converge as ε → 0; this measures how fast."
    ),
)
def lubrication_floor(ctx: RunContext) -> CaseResult:
    """Period (by spectral quadrature of 1/|Ω(θ)|) against the intra-fiber floor ε."""
    floors = [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-8]
    metrics: list[Metric] = []
    data: dict = {"floor": floors}
    for n in (2, 4):
        periods = []
        for fl in floors:
            th = np.arange(48) * math.pi / 48
            w = [
                sd.solve(sd.System(fibers=[sd.Fiber(n_spheres=n, angle=a)],
                                   lubrication_floor=fl), lubrication=True).fiber_omega[0]
                for a in th
            ]
            periods.append(2.0 * math.pi * float(np.mean(1.0 / np.abs(w))))
        diffs = np.abs(np.diff(periods))
        order = float(np.polyfit(np.log(floors[1:-1]), np.log(diffs[:-1]), 1)[0])
        ctx.progress(f"a_r = {n}: T = {periods[-1]:.8f}, order {order:.2f}")
        metrics.append(
            Metric(
                f"T(a_r={n}) at ε=1e-6 vs ε=1e-8",
                periods[-2],
                periods[-1],
                1e-7,
                reason="the default floor 1e-6 must be converged far below the 0.5% doublet "
                "tolerance and the time-step error",
            )
        )
        metrics.append(
            Metric(f"observed order in ε (a_r={n})", order, 1.0, None,
                   reason="informational: leading error of the floor is O(ε) (ε log ε terms)")
        )
        data[str(n)] = {"T": periods, "order": order}
    return CaseResult(metrics=metrics, params={"floors": floors, "n_theta": 48}, data=data)


def observed_order(dts: list[float], errs: list[float]) -> float:
    """Least-squares slope of log(error) against log(Δt)."""
    return float(np.polyfit(np.log(dts), np.log(errs), 1)[0])


class SpectralClock:
    """Time-integrator-free reference for θ(t) of an unbounded fiber.

    g(θ) = 1/|Ω(θ)| is smooth and π-periodic; from its samples on n_theta angles
    the Fourier series g = Σ c_k e^{2ikθ} is integrated exactly:
    G(θ) = c_0 θ + Σ_{k≠0} c_k e^{2ikθ}/(2ik), and a fiber started at θ0 reaches
    θ < θ0 at t = G(θ0) − G(θ).  T = 2π c_0 is the period.
    """

    def __init__(self, n: int, n_theta: int = 96, lubrication: bool = False) -> None:
        th = np.arange(n_theta) * math.pi / n_theta
        w = np.array([_omega(n, t, lubrication) for t in th])
        if np.any(w >= 0):
            raise RuntimeError("fiber does not tumble monotonically (Ω ≥ 0 somewhere)")
        self.c = np.fft.fft(1.0 / np.abs(w)) / n_theta
        k = np.fft.fftfreq(n_theta, d=1.0 / n_theta)
        k[n_theta // 2] = 0.0  # drop the Nyquist mode (unresolved sign)
        self.k = k

    @property
    def period(self) -> float:
        """Full-rotation period 2π c_0."""
        return 2.0 * math.pi * float(self.c[0].real)

    def G(self, theta: float) -> float:
        """Antiderivative of 1/|Ω| (see class docstring)."""
        nz = self.k != 0
        e = np.exp(2j * self.k[nz] * theta)
        return float(self.c[0].real * theta + np.sum(self.c[nz] * e / (2j * self.k[nz])).real)

    def angle(self, t: float, theta0: float) -> float:
        """θ(t) for a fiber started at θ0 (solves G(θ0) − G(θ) = t)."""
        from scipy.optimize import brentq

        g0 = self.G(theta0)
        T = self.period
        lo = theta0 - 2.0 * math.pi * (t / T + 1.0)
        return brentq(lambda th: g0 - self.G(th) - t, lo, theta0, xtol=1e-15, rtol=1e-15)


@register(
    "timestep_convergence",
    suite="quick",
    solver="sd: far-field FTS, a_r = 4 chain, RK4, AB2 (the suspensions' integrator) and "
    "forward Euler",
    reference="time-integrator-free θ(t) and T from the Fourier-integrated 1/|Ω(θ)| (192 angles)",
    description=(
        "Time-step convergence: global error of θ at a fixed time (observed order) and the "
        "period error. For a 1-D autonomous ODE dθ/dt = Ω(θ) the O(Δt) term of Euler's "
        "period error integrates to zero over a period (it is ∫ Ω'/Ω dθ/2), so Euler's "
        "period converges at second order; its phase at a fixed time shows the formal order 1."
    ),
)
def timestep_convergence(ctx: RunContext) -> CaseResult:
    """Observed temporal order of RK4, AB2 and Euler (AB2's band 1.7-2.3 like the issue's
    for the others: its formal global order is 2, with an Euler first step)."""
    n = 4
    theta0 = math.pi / 2
    clock = SpectralClock(n, 192)
    coarse = SpectralClock(n, 96)
    T_ref = clock.period
    schedules = {"rk4": [1.6, 0.8, 0.4, 0.2], "euler": [0.1, 0.05, 0.025, 0.0125],
                 "ab2": [0.4, 0.2, 0.1, 0.05]}
    if ctx.suite == "full":
        schedules["euler"].append(0.00625)
        schedules["rk4"].append(0.1)
    t_star = 1.6 * round(0.6 * T_ref / 1.6)  # a generic time, on every step's grid
    th_ref = clock.angle(t_star, theta0)
    metrics = [
        Metric(
            "reference T (96 vs 192 angles)",
            coarse.period,
            T_ref,
            1e-10,
            reason="spectral quadrature of a smooth periodic integrand: the reference must sit "
            "far below the smallest time-step error studied (~1e-8)",
        ),
        Metric(
            "reference θ(t*) (96 vs 192 angles)",
            coarse.angle(t_star, theta0),
            th_ref,
            1e-10,
            absolute=True,
            reason="as above, for the phase reference",
        ),
    ]
    data: dict = {"T_ref": T_ref, "t_star": t_star, "theta_ref": th_ref}
    bands = {"rk4": (3.5, 4.5), "euler": (0.8, 1.2), "ab2": (1.7, 2.3)}
    for method, dts in schedules.items():
        phase_err, period_err = [], []
        for dt in dts:
            ctx.progress(f"{method} dt={dt}")
            system = sd.System(fibers=[sd.Fiber(n_spheres=n, angle=theta0)])
            tr = sd.simulate(system, t_end=t_star, dt=dt, method=method, lubrication=False)
            phase_err.append(abs(float(tr.fiber_angle[-1, 0]) - th_ref))
            T, _ = simulated_period(n, dt, method=method)
            period_err.append(abs(T - T_ref) / T_ref)
        p = observed_order(dts, phase_err)
        q = observed_order(dts, period_err)
        lo, hi = bands[method]
        mid = 0.5 * (lo + hi)
        metrics.append(
            Metric(
                f"observed order {method} (θ at t*)",
                p,
                mid,
                (hi - lo) / 2 / mid,
                reason=f"formal global order {mid:g}; the issue accepts {lo}–{hi}",
            )
        )
        metrics.append(
            Metric(
                f"observed order {method} (period)",
                q,
                {"euler": 2.0, "ab2": 2.0}.get(method, 4.0),
                None,
                reason="informational: Euler's first-order period error cancels over a "
                "period (see description), so 2 is expected",
            )
        )
        data[method] = {
            "dt": dts,
            "phase_error": phase_err,
            "rel_error": period_err,
            "order": p,
            "period_order": q,
        }
    return CaseResult(
        metrics=metrics,
        params={"a_r": n, "n_theta": 192, "theta0": theta0, "t_star": t_star,
                "schedules": schedules},
        data=data,
    )
