"""A synthetic ``sdfiber.bench/1`` results document for tests and previews.

:func:`sample_results` returns a results document whose cases carry plausibly shaped
``data`` for every case that has a registered figure (so every figure can be drawn
without running the suite), and that exercises every field the report reads: checks
that pass and fail, an errored case, a study, information metrics with and without a
reason, timing metrics (met and missed), paper-claim metrics in two cells, the machine
record and the claims catalog.  The numbers are made up; nothing here is a result.

:func:`with_samples` fills the cases a real results file lacks (for the figure test).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable
from typing import Any

import numpy as np

_RNG = np.random.default_rng(17)


def _jeffery_theta(t: np.ndarray, r_e: float, theta0: float = math.pi / 2) -> np.ndarray:
    """Jeffery's θ(γ̇t) (unwrapped, clockwise) from θ0, by RK4 on a fine grid."""
    def f(th: np.ndarray) -> np.ndarray:
        return -(r_e ** 2 * np.sin(th) ** 2 + np.cos(th) ** 2) / (r_e ** 2 + 1.0)
    out = np.empty_like(t)
    th = theta0
    out[0] = th
    for i in range(1, t.size):
        h = t[i] - t[i - 1]
        k1 = f(th)
        k2 = f(th + 0.5 * h * k1)
        k3 = f(th + 0.5 * h * k2)
        k4 = f(th + h * k3)
        th = th + h * (k1 + 2 * k2 + 2 * k3 + k4) / 6.0
        out[i] = th
    return out


def _hp(a_r: float) -> float:
    return 1.14 * a_r ** 0.844


def _metric(name: str, value: float, ref: float, tol: float | None, reason: str = "",
            **kw: Any) -> dict[str, Any]:
    absolute = kw.pop("absolute", ref == 0.0)
    err = value - ref if absolute else (value - ref) / abs(ref)
    passed = None if tol is None else bool(abs(err) <= tol)
    timing = kw.pop("timing", False)
    rec: dict[str, Any] = {
        "name": name, "value": value, "reference_value": ref, "rel_error": abs(err),
        "tolerance": tol, "passed": passed, "kind": kw.pop("kind", "value"),
        "signed_error": err, "error_kind": "absolute" if absolute else "relative",
        "reason": reason, "unit": kw.pop("unit", ""),
    }
    if timing:
        rec.update(timing=True, target_met=bool(value <= ref), passed=None,
                   error_kind="upper bound", tolerance=0.0)
    rec.update(kw)
    return rec


def _claim(claim_id: str, cell: str, found: str, recorded: str, reason: str) -> dict[str, Any]:
    outcomes = ("reproduced", "partly reproduced", "not reproduced", "not defined",
                "not tested")
    v, r = float(outcomes.index(found)), float(outcomes.index(recorded))
    return _metric(f"claim {claim_id} [{cell}]", v, r, 0.0, reason, absolute=True,
                   kind="claim", value_text=found, reference_text=recorded,
                   claim_id=claim_id, cell=cell)


# ------------------------------------------------------------------ data per case

def _trace(a_r: int, L2l: float, n: int = 260, plane: bool = False) -> dict[str, Any]:
    re_ = _hp(a_r)
    T = 2 * math.pi * (re_ + 1 / re_) * (1.0 + 0.3 * math.exp(-2 * L2l))
    t = np.linspace(0.0, 1.6 * T, n)
    th = _jeffery_theta(t * (1.0 - 0.3 * math.exp(-2 * L2l)), re_)
    yc = min(L2l * 2 * a_r, 20.0)
    y = yc + 0.4 * math.exp(-L2l) * np.sin(2 * th) ** 2
    tr = {"t": t.tolist(), "theta": th.tolist(), "x": (40 + 0.1 * t).tolist(),
          "y": y.tolist(), "eta": (1.002 + 0.002 * np.sin(2 * th) ** 2).tolist(),
          "eta_s": (1.004 + 0.004 * np.sin(2 * th) ** 2).tolist(),
          "period_window": [float(0.25 * T), float(1.25 * T)]}
    if not plane:
        tr["fy"] = (0.05 * math.exp(-L2l) * a_r * np.sin(2 * th + 0.5) ** 2).tolist()
        tr["tz"] = (-0.8 - 0.6 * np.sin(2 * th) ** 2).tolist()
    return tr


def _wall_run(a_r: int, L2l: float, model: str = "spheres") -> dict[str, Any]:
    yc = min(L2l * 2 * a_r, 20.0)
    plane = model == "plane"
    r = {"a_r": a_r, "L2l": L2l, "L2l_actual": yc / (2 * a_r), "yc0": yc, "model": model,
         "T_over_jhp": 1.05 + 0.2 * math.exp(-L2l), "T_over_unbounded": 1.0 + 0.1 *
         math.exp(-2 * L2l) * (1 if plane else -1), "amplitude": 0.4 * math.exp(-L2l),
         "y_drift_per_period": 0.0, "fy_max": None if plane else 0.05, "fy_angle": None if
         plane else 57.0, "fy_min": None if plane else -0.01, "fy_min_angle": None if plane
         else 120.0, "fy_at_0_90": None if plane else [0.001, 0.002],
         "tz_max": None if plane else -1.4, "tz_angle": None if plane else 135.0,
         "eta_mean": 1.003, "eta_angle": 45.0, "eta_min_angle": 0.0,
         "eta_stresslet_mean": 1.006, "gamma_cell_ratio": 1.0 if plane else 0.93,
         "trace": _trace(a_r, L2l, plane=plane)}
    return r


def _wall_study() -> dict[str, Any]:
    runs = [_wall_run(a, p) for a in (2, 4) for p in (0.75, 1.0, 2.5, 5.0)]
    claims = [{"claim_id": "pole-vault", "cell": "rows", "a_r": 4, "found": "reproduced",
               "detail": "centroid amplitude 0.19a near vs 0.01a far"}]
    return {"runs": runs, "claims": claims}


def _wall_models() -> dict[str, Any]:
    runs = [_wall_run(4, p, m) for m in ("spheres", "plane") for p in (0.75, 5.0)]
    table = [{"a_r": 4, "L2l": p, "T_rows": 0.97, "T_plane": 1.08, "amp_rows": 0.2,
              "amp_plane": 0.1, "drift_rows": 0.0, "drift_plane": 0.0, "eta_rows": 1.003,
              "eta_plane": 1.002, "eta_angle_rows": 45.0, "eta_angle_plane": 40.0}
             for p in (0.75, 5.0)]
    c = [{"claim_id": "pole-vault", "cell": "rows", "a_r": 4, "found": "reproduced",
          "detail": "amplitude 0.2a"}]
    return {"runs": runs, "table": table, "claims": {"spheres": c, "plane": c}}


def _susp_runs() -> list[dict[str, Any]]:
    runs = []
    strain = np.linspace(0, 20, 200)
    for a in (1, 2, 4):
        for phi in (0.05, 0.1, 0.2, 0.3):
            for seed in ((1, 2) if phi <= 0.1 else (1,)):
                eta = 1 + 2 * phi + 0.3 * phi * np.exp(-strain / 3) + \
                    0.02 * phi * _RNG.standard_normal(strain.size)
                runs.append({
                    "a_r": a, "phi": phi, "seed": seed, "phi_actual": phi * 0.98,
                    "n_spheres": 40, "strain": 20.0, "cut_strain": 3.0, "eta_mean": 1 + 2 * phi,
                    "eta_sem": 0.004, "eta_var": 1e-4, "eta_tau_strain": 0.5,
                    "eta_plateau": seed == 1, "eta_s_mean": 1 + 3 * phi, "eta_s_sem": 0.004,
                    "eta_early": 1 + 2.2 * phi, "order": None if a == 1 else 0.5,
                    "order_start": None if a == 1 else 0.0, "retries": 0, "wall_s": 50.0,
                    "trace": {"strain": strain.tolist(), "eta": eta.tolist(),
                              "eta_s": (eta + phi).tolist(),
                              "order": [] if a == 1 else
                              (0.5 * (1 - np.exp(-strain / 4))).tolist()}})
    return runs


def _susp_points() -> list[dict[str, Any]]:
    return [{"a_r": a, "phi": phi, "phi_actual": phi * 0.98, "seeds": [1, 2], "eta":
             1 + (2 + 0.2 * a) * phi, "eta_err": 0.005, "eta_s": 1 + (3 + 0.2 * a) * phi,
             "eta_s_err": 0.005, "eta_var": 1e-4, "cut_strain": 3.0, "plateau": True,
             "retries": 0, "leak": 0.1, "near_wall_fraction": 0.2,
             "order": None if a == 1 else 0.4, "eta_early": 1 + 2.5 * phi}
            for a in (1, 2, 4) for phi in (0.05, 0.1, 0.2, 0.3)]


def _periodic_suspensions() -> dict[str, Any]:
    runs = [r for r in _susp_runs() if r["phi"] in (0.1, 0.3) and r["seed"] == 1]
    table = [{"bodies": "spheres" if a == 1 else f"a_r={a}", "phi": phi,
              "phi_actual": 0.98 * phi, "eta_rows": 1 + (2.5 + 0.2 * a) * phi,
              "eta_rows_err": 0.004, "eta_rows_stresslet": 1 + (2.2 + 0.2 * a) * phi,
              "eta_periodic": 1 + (2 + 0.2 * a) * phi, "eta_periodic_err": 0.004,
              "eta_bulk": 1 + (1.9 + 0.2 * a) * phi, "eta_bulk_err": 0.005,
              "near_wall_fraction": 0.2} for a in (1, 2, 4) for phi in (0.1, 0.3)]
    return {"runs": runs, "points": [], "three_cell": table, "bulk": [], "suite": "quick"}


def _periodic_wall_study() -> dict[str, Any]:
    pos = (0.625, 0.75, 1.0, 2.5, 5.0)
    tab = [{"a_r": a, "L2l": p, "L2l_actual": min(p, 10.0 / a), "T_over_unbounded":
            1 + 0.05 / p, "T_over_jhp": 1.02 + 0.05 / p, "amplitude": 0.2 / p,
            "eta_mean": 1.001, "eta_angle": 45.0, "T_rows_over_unbounded": 1 + 0.03 / p,
            "T_rows_over_jhp": 1.0, "amplitude_rows": 0.25 / p, "eta_mean_rows": 1.002,
            "gamma_cell_ratio_rows": 0.91} for a in (2, 4, 8) for p in pos]
    t = np.linspace(0, 30, 40)
    runs = [{"a_r": a, "L2l": p, "trace": {"t": t.tolist(), "y": (2 * a * p + 0.1 * np.sin(
        t / 5)).tolist(), "theta": (t / 5).tolist(), "eta": (1.001 + 1e-3 * np.sin(
            2 * t / 5) ** 2).tolist(), "period_window": [0.0, 30.0]}}
            for a in (2, 4, 8) for p in pos]
    return {"table": tab, "runs": runs,
            "claims": [{"claim_id": "pole-vault", "cell": "periodic planes", "a_r": 4,
                        "found": "reproduced", "detail": "amplitude 0.18a"}]}


def _susp_consistency() -> dict[str, Any]:
    y = np.linspace(1.5, 20, 12)
    static = {str(a): {"points": [{"phi": p, "k": 1.0 + 0.1 * a, "err": 0.02}
                                  for p in (0.005, 0.01, 0.02)], "k0": 1.0 + 0.1 * a,
                       "k0_err": 0.02} for a in (1, 2, 4)}
    coeff = {str(a): {"k": 1.0 + 0.1 * a, "k_s": 2.0 + 0.2 * a, "k_uniform": 1.05 + 0.1 * a}
             for a in (1, 2, 4)}
    return {"profile": {"y": y.tolist(), "k": (1 + 5 / y ** 2).tolist(),
                        "k_s": (2 + 1 / y).tolist()},
            "static": static, "coefficients": coeff,
            "dynamic": [{"a_r": a, "points": [{"phi": p, "k": 1.2, "err": 0.03}
                                              for p in (0.01, 0.02)], "k0": 1.2, "k0_err": 0.03,
                         "k_single": 1.15} for a in (1, 2, 4)],
            "dilution": [{"fluid_layer": f, "k": 1.0, "k_s": 2.0, "ratio": 0.5, "model": 0.5}
                         for f in (20.0, 40.0)],
            "k_avg": 1.6, "gamma_ratio": 0.93, "k_einstein": 0.42,
            "k_whole_gap_study": {"1": 1.7, "2": 1.8, "4": 1.9},
            "points": _susp_points(), "depth": None}


def _curves(names: list[str], s: np.ndarray, scale: float = 1e-5) -> dict[str, list[float]]:
    return {n: (scale * (1 + i) / (0.1 + s)).tolist() for i, n in enumerate(names)}


def _two_sphere() -> dict[str, Any]:
    s = np.geomspace(2.001, 6.0, 20)
    names = ["XA11", "XA12", "YA11", "YA12", "YB11", "YB12", "XC11", "XC12", "YC11", "YC12",
             "XG11", "XG12", "YG11", "YG12", "YH11", "YH12", "XM11", "XM12", "YM11", "YM12",
             "ZM11", "ZM12"]
    st = {n: ["checked"] * (len(s) - 2) + ["aside", "aside"] for n in names}
    return {"s_A": s.tolist(), "s_B": s.tolist(), "err_A": _curves(names, s - 2, 1e-6),
            "err_B": _curves(names, s - 2, 2e-6), "status_A": st, "status_B": st}


def _bispherical() -> dict[str, Any]:
    s = np.geomspace(2.001, 6.0, 15)
    delta = np.geomspace(1e-3, 10, 30)
    return {"s": s.tolist(),
            "block_err": _curves(["XA11", "XA12", "YA11", "YA12", "YB11", "YB12", "XC11",
                                  "XC12", "YC11", "YC12"], s - 2, 1e-9),
            "plane_delta": delta.tolist(),
            "plane": {n: (1.0 + 0.1 * i + 1 / (delta + 0.1)).tolist() for i, n in
                      enumerate(("Ft", "Tt", "Fr", "Tr", "Fs", "Ts", "Tn"))},
            "plane_table_alpha": [0.1, 0.5, 1.0],
            "truncation": {k: {"gap": [0.01, 0.1, 1.0], "max_rel_change": [1e-10, 1e-12,
                                                                          1e-14]}
                           for k in ("two-sphere", "sphere-plane")}}


def _jeffery_unbounded() -> dict[str, Any]:
    t = np.linspace(0, 40, 200)
    th = {}
    for a in (2, 4, 8):
        j = _jeffery_theta(t, _hp(a))
        th[str(a)] = {"t": t.tolist(), "sd": (j * 1.01).tolist(), "sd_far": (j * 0.99).tolist(),
                      "jeffery_hp": j.tolist()}
    ars = [2, 4, 6, 8]
    return {"theta": th, "a_r": ars, "T_sd": [2 * math.pi * (_hp(a) + 1 / _hp(a)) * 1.02
                                             for a in ars],
            "T_sd_lub": [2 * math.pi * (_hp(a) + 1 / _hp(a)) for a in ars],
            "T_hp": [2 * math.pi * (_hp(a) + 1 / _hp(a)) for a in ars],
            "T_cox": [2 * math.pi * (1.1 * _hp(a) + 1 / _hp(a)) for a in ars]}


def _loglog(n: int = 5) -> np.ndarray:
    return np.geomspace(0.01, 0.2, n)


SAMPLE_DATA: dict[str, Callable[[], dict[str, Any]]] = {
    "jeffery_unbounded": _jeffery_unbounded,
    "timestep_convergence": lambda: {m: {"dt": _loglog().tolist(),
                                         "phase_error": (_loglog() ** k).tolist(),
                                         "rel_error": (0.5 * _loglog() ** k).tolist(),
                                         "order": float(k), "period_order": float(k)}
                                     for m, k in (("rk4", 4), ("euler", 1))},
    "lubrication_floor": lambda: {"floor": [1e-2, 1e-3, 1e-4, 1e-5],
                                  **{n: {"T": [20.0, 20.1, 20.11, 20.111], "order": 1.0}
                                     for n in ("2", "4")}},
    "performance": lambda: {"N": [50, 100, 200, 400], "time_s": [0.02, 0.06, 0.2, 0.9],
                            "exponent": 1.7, "fiber_time_s": [0.02, 0.05, 0.2, 0.8],
                            "fiber_exponent": 1.7},
    "two_sphere_resistance": _two_sphere,
    "rigid_doublet": lambda: {"theta_ref": np.linspace(0, math.pi, 50).tolist(),
                              "omega_ref": (-0.5 - 0.3 * np.cos(2 * np.linspace(
                                  0, math.pi, 50))).tolist(),
                              "theta": np.linspace(0, math.pi, 9).tolist(),
                              "omega_sd": (-0.5 - 0.3 * np.cos(2 * np.linspace(
                                  0, math.pi, 9))).tolist()},
    "free_pair_shear": lambda: {"x_ref": np.linspace(-10, 10, 100).tolist(),
                                "y_ref": (2.0 + 0.5 * np.exp(-np.linspace(-10, 10, 100) ** 2
                                                             / 8)).tolist(),
                                "x_sd": np.linspace(-10, 10, 60).tolist(),
                                "y_sd": (2.0 + 0.5 * np.exp(-np.linspace(-10, 10, 60) ** 2
                                                            / 8)).tolist()},
    "bispherical_two_sphere": _bispherical,
    "fem_jeffery_ellipse": lambda: {"table": [{"r": r, "theta": th, "H_over_b": h,
                                               "rel_error": 8 / h ** 2}
                                              for r in (2.0, 4.0) for th in (0.0, math.pi / 2)
                                              for h in (10.0, 20.0, 40.0, 80.0)]},
    "fem_mesh_convergence": lambda: {"table": [{"r": r, "theta": th, "n_dofs": n,
                                                "err_vs_richardson": 1e3 / n ** 2}
                                               for r in (2.0,) for th in (0.0, math.pi / 2)
                                               for n in (3e3, 1.2e4, 4.8e4, 1.9e5)]},
    "fem_long_vs_periodic": lambda: {"L": [31.0, 62.0, 124.0],
                                     **{k: [1e-3, 5e-4, 2.5e-4] for k in ("dOmega", "dU",
                                                                         "dV")}},
    "fem_period_table": lambda: {sh: {"theta": np.linspace(0, math.pi, 36).tolist(),
                                      "Omega": (-(r ** 2 * np.sin(np.linspace(0, math.pi, 36))
                                                  ** 2 + np.cos(np.linspace(0, math.pi, 36))
                                                  ** 2) / (r ** 2 + 1)).tolist(), "r_e": r}
                                 for sh, r in (("ellipse", 4.0), ("stadium", 3.5))},
    "fem_near_wall": lambda: {"rows": [{"a_r": a, "L_over_2l": p, "period": 20 + a / p,
                                        "theta": np.linspace(0, math.pi, 12).tolist(),
                                        "lift_bottom": np.sin(np.linspace(0, 2 * math.pi, 12))
                                        .tolist(), "torque_bottom": np.cos(
                                            np.linspace(0, 2 * math.pi, 12)).tolist(),
                                        "V": np.sin(np.linspace(0, 2 * math.pi, 12)).tolist()}
                                       for a in (2, 4) for p in (0.75, 1.0, 2.5)]},
    "fem_sd_comparison": lambda: {"fem": [{"shape": sh, "a_r": a, "r_e": 0.8 * a,
                                           "period": 20.0 + a} for sh in
                                          ("ellipse", "stadium", "disc_chain")
                                          for a in (2, 4, 6)],
                                  "sd": [{"a_r": a, "r_e": _hp(a) * 0.98,
                                          "r_e_harris_pitman": _hp(a), "period": 20.0 + a,
                                          "period_harris_pitman": 20.0 + a} for a in (2, 4, 6)],
                                  "sd_status": "ok"},
    "bem_sphere": lambda: {"table": [{"quantity": q, "n_unknowns": n,
                                      "rel_error": 4e-4 * (n / 300) ** -2}
                                     for q in ("drag", "torque", "spin", "stresslet")
                                     for n in (300.0, 1200.0, 4800.0)]},
    "body_correction_bem": lambda: {"rows": [
        {"N": n, "s": 2.05, **{m: {"eps_T": e * (n - 2 if m != "exact" else 1e-3)}
                               for m, e in (("exact", 1e-5), ("none", -0.008),
                                            ("no_intra", 0.01), ("nearest", -0.0078))}}
        for n in (2, 3, 4, 6, 8)]},
    "body_correction_effect": lambda: {
        "jeffery": [{"a_r": a, "T_harris_pitman": 20.0 + a,
                     "none": {"T": 19.8 + a, "r_e": a * 0.9, "S_xy": 10.0 * a},
                     "exact": {"T": 20.1 + a, "r_e": a * 0.92, "S_xy": 9.8 * a}}
                    for a in (2, 4, 8)],
        "near_wall": [{"cell": c, "a_r": a, "L2l": p, "none": 20.0 + a, "exact": 20.3 + a}
                      for c in ("plane", "rows") for a in (2, 4) for p in (0.75, 2.5)],
        "suspensions": [{"a_r": a, "phi": p, "seed": 1,
                         **{m: {"eta": 1.1 + p + d, "eta_err": 0.01, "eta_s": 1.12 + p + d,
                                "eta_s_err": 0.01} for m, d in (("none", 0.0), ("exact", -0.01))}}
                        for a in (2, 4) for p in (0.1, 0.3)],
        "suspension_size": "quick"},
    "bem_sd_chains": lambda: {"rows": [{"N": n, "s": 2 + g, "gap": g, "T_bem": 20.0 + n,
                                        "T_sd_lub": 20.1 + n, "T_sd_ff": 20.5 + n,
                                        "bem": [-0.1, -0.5, -0.9], "sd_lub": [-0.101, -0.5,
                                                                              -0.9],
                                        "sd_ff": [-0.105, -0.5, -0.9]}
                                       for n in (2, 3, 4) for g in (0.01, 0.1, 1.0)]},
    "ewald_hasimoto": lambda: {"L": [2.5, 5.0, 10.0, 20.0],
                               "translational": [0.4, 0.45, 0.72, 0.86],
                               "translational_ref": [0.4, 0.45, 0.72, 0.86],
                               "rotational": [0.73, 0.97, 0.996, 0.9995],
                               "strain_mean": [0.73, 0.97, 0.996, 0.9995],
                               "one_minus_phi": [0.73, 0.966, 0.9958, 0.99948]},
    "ewald_splitting": lambda: {"xi": [0.3, 0.5, 0.8, 1.2], "tol": [1e-4, 1e-6, 1e-8],
                                "err_vs_ref": {str(t): [0.3 * t] * 4 for t in (1e-4, 1e-6,
                                                                                1e-8)}},
    "zick_homsy": lambda: {"phi": [0.01, 0.05, 0.1, 0.2], "K_zick_homsy": [1.3, 1.8, 2.5, 4.3],
                           "K_far_field": [1.3, 1.7, 2.3, 3.6], "K_sd": [1.3, 1.8, 2.5, 4.2]},
    "performance_ewald": lambda: {"N": [50, 100, 200],
                                  **{k: {"build_s": [0.01, 0.04, 0.15], "exponent": 1.9,
                                         "cholesky_s": [0.001, 0.006, 0.04]}
                                     for k in ("full", "monolayer")}},
    "plane_sphere_wall": lambda: {"rows": [{"h": h, **{src: {k: 1.0 + 0.01 * (src != "exact")
                                                              / h for k in (
                                                                  "lambda", "U_F", "U_shear",
                                                                  "Omega_shear")}
                                                        for src in ("exact", "sd", "rpb")}}
                                           for h in (1.01, 1.1, 1.5, 2.0, 4.0, 8.0)]},
    "plane_fiber_wall": lambda: {"rows": [{"a_r": a, "L2l": p, "ratio": 1 + 0.1 / p,
                                           "v_max": 0.01 / p,
                                           "theta": np.linspace(0, math.pi, 12).tolist(),
                                           "v": (0.01 * np.sin(2 * np.linspace(0, math.pi, 12)
                                                               )).tolist()}
                                          for a in (2, 4) for p in (0.75, 1.0, 2.5, 5.0)]},
    "wall_models": _wall_models,
    "periodic_plane_suspensions": _periodic_suspensions,
    "periodic_wall_study": _periodic_wall_study,
    "rigidity_scheme": lambda: {
        "dt": [0.05, 0.1, 0.2], "aspect_ratios": [2, 4],
        **{str(n): {"exact": {"T": 20.0, "theta": np.linspace(0, math.pi, 20).tolist(),
                              "S": np.sin(2 * np.linspace(0, math.pi, 20)).tolist(),
                              "S_mean": 1.0},
                    "exact_trace": {"t": np.linspace(0, 30, 50).tolist(),
                                    "theta": np.linspace(1.5, -3, 50).tolist()},
                    "paper": {tq: {"T": [21.0, 21.0, 21.1], "S_mean": [1.1, 1.1, 1.1],
                                   "theta_end": [0.3, 0.3, 0.3],
                                   "trace": {"t": np.linspace(0, 30, 50).tolist(),
                                             "theta": np.linspace(1.5, -2.5, 50).tolist(),
                                             "S": np.sin(2 * np.linspace(1.5, -2.5, 50))
                                             .tolist()}}
                              for tq in ("hold", "internal", "none")},
                    "floor": {"floor": [1e-2, 1e-3, 1e-4], "T": [22.0, 21.5, 21.2]}}
           for n in (2, 4)},
        "step_cost": {"exact_rk4": 1e-3, "paper_euler": 2e-4, "paper_rk4": 8e-4}},
    "suspension_viscosity_time": lambda: {"runs": _susp_runs(), "suite": "full"},
    "suspension_viscosity_fraction": lambda: {"points": _susp_points(), "suite": "full"},
    "suspension_consistency": _susp_consistency,
    "suspension_performance": lambda: {"rows": [{"a_r": a, "n_total": n, "n_mobile": n - 80,
                                                 "length": n / 4, "time_s": 1e-4 * n ** 1.5,
                                                 "time_1thread_s": 1.5e-4 * n ** 1.5}
                                                for a in (1, 4) for n in (200, 400, 800)],
                                       "n300": 300, "t300": 0.4},
    "wall_cell_z": lambda: {"profile_scan": [{"fluid_layer": f, "depth": d, "gamma_ratio":
                                              1 - 0.02 * d, "residual": 1e-3, "y0": 0.5}
                                             for f in (20.0, 40.0) for d in (2.5, 4.0, 8.0,
                                                                              16.0)],
                            "fiber_scan": [{"n": 4, "gap": g, "depth": d, "ratio": 1 + 0.1 / d}
                                           for g in (40.0, 160.0) for d in (2.5, 4.0, 8.0,
                                                                             16.0)]},
    "wall_cell_empty": lambda: {"y": np.linspace(2, 38, 10).tolist(),
                                "u_couette": (np.linspace(2, 38, 10) / 20 - 1).tolist(),
                                "u_probe": (0.93 * (np.linspace(2, 38, 10) / 20 - 1)).tolist()},
    "free_sphere_wall": lambda: {"h": np.geomspace(1.01, 10, 12).tolist(),
                                 "gcb_U": (1 - 0.5 / np.geomspace(1.01, 10, 12)).tolist(),
                                 "gcb_Omega": (0.5 - 0.2 / np.geomspace(1.01, 10, 12)).tolist(),
                                 "sd": {"default": {"U": (1 - 0.5 / np.geomspace(1.01, 10, 12))
                                                    .tolist(),
                                                    "Omega": (0.5 - 0.2 / np.geomspace(
                                                        1.01, 10, 12)).tolist()}}},
    "wall_fiber_far": lambda: {"rows": [{"n": n, "gap": g, "ratio": 1 + 0.5 / g}
                                        for n in (2, 4) for g in (40.0, 80.0, 160.0)]},
    "wall_convergence": lambda: {"studies": {
        name: {"values": v, "T": {"0.75": [30.0 + 0.01 * i for i in range(3)],
                                  "2.5": [28.0 + 0.001 * i for i in range(3)]}}
        for name, v in (("dt", [0.2, 0.1, 0.05]), ("spacing", [4.0, 2.5, 2.0]),
                        ("length", [40.0, 80.0, 160.0]), ("depth", [4.0, 8.0, 16.0]),
                        ("fluid_layer", [10.0, 40.0, 160.0]),
                        ("ewald_tol", [1e-4, 1e-6, 1e-8]))}},
    "wall_study": _wall_study,
}

#: params the figure/text functions read, for the cases that need any
SAMPLE_PARAMS: dict[str, dict[str, Any]] = {
    "bispherical_two_sphere": {"tol": 1e-5},
    "ewald_hasimoto": {"tol": 1e-6},
    "wall_cell_z": {"default_depth": 8.0, "default_fluid_layer": 40.0},
    "wall_study": {"gap": 40.0, "a_r": [2, 4], "positions": [0.75, 5.0]},
}


def sample_case(name: str, suite: str = "quick", **kw: Any) -> dict[str, Any]:
    """A case record with synthetic ``data`` (and one passing check) for ``name``."""
    rec: dict[str, Any] = {
        "name": name, "suite": suite, "solver": "synthetic", "reference": "synthetic",
        "description": f"synthetic sample for {name}", "study": False, "perf": False,
        "params": copy.deepcopy(SAMPLE_PARAMS.get(name, {})),
        "metrics": [_metric(f"{name}: sample value", 1.0005, 1.0, 1e-3,
                            "synthetic: a sample check")],
        "data": SAMPLE_DATA[name]() if name in SAMPLE_DATA else {},
        "status": "ok", "n_checks": 1, "wall_time_s": 1.0,
    }
    rec.update(kw)
    return rec


def _catalog() -> list[dict[str, Any]]:
    ids = [("far-jeffery", "Fig 3", "quick", ("jeffery_unbounded",), ""),
           ("period-rise", "Fig 4", "standard", ("wall_study", "wall_models"), ""),
           ("pole-vault", "Fig 5", "standard", ("wall_study", "wall_models"), ""),
           ("torque-zero-ends", "Fig 7", "standard", ("wall_study",), ""),
           ("period-ar", "Figs 3-4", "full", ("wall_study",), ""),
           ("eta-translational", "Fig 8a", "standard", (), "the paper gives no split"),
           ("ar-fades", "Fig 10", "standard", ("suspension_viscosity_fraction",), "")]
    return [{"id": i, "figure": f, "section": "3.1", "text": f"synthetic claim {i}",
             "cases": list(c), "suite": s, "untestable": u} for i, f, s, c, u in ids]


def sample_results() -> dict[str, Any]:
    """The synthetic document (see the module docstring)."""
    cases = [sample_case(n) for n in SAMPLE_DATA]
    by = {c["name"]: c for c in cases}
    by["jeffery_unbounded"]["metrics"] += [
        _metric("T(a_r=4)", 30.02, 30.0, 0.02, "Harris-Pitman r_e is good to 2 %", unit="γ̇⁻¹"),
        _metric("T(a_r=8)", 41.5, 40.0, 0.02, "Harris-Pitman r_e is good to 2 %"),  # fails
        _metric("T(a_r=6) far field", 35.0, 34.0, None, ""),  # information without reason
        _claim("far-jeffery", "unbounded", "reproduced", "reproduced",
               "the unbounded period matches Jeffery + HP within 2 %"),
    ]
    by["wall_study"].update(study=True, n_checks=0)
    by["wall_study"]["metrics"] = [
        _metric("a_r=4 L/2l=0.75: T/T_JHP", 1.096, 1.0, None, "information: the wall effect"),
        _claim("period-rise", "rows", "not reproduced", "not reproduced",
               "the row walls slip: the near-wall fiber turns faster"),
        _claim("pole-vault", "rows", "reproduced", "reproduced", "amplitude 0.19a near"),
    ]
    by["wall_models"]["metrics"] += [
        _claim("period-rise", "planes", "reproduced", "reproduced",
               "smooth planes slow the near-wall fiber"),
        _claim("pole-vault", "planes", "partly reproduced", "partly reproduced",
               "smaller amplitude than the rows"),
    ]
    by["performance"].update(perf=True)
    by["performance"]["metrics"] = [
        _metric("performance: step N=100 [s]", 0.06, 0.1, 0.0, "issue target", timing=True,
                unit="s"),
        _metric("performance: step N=1000 [s]", 7.5, 5.0, 0.0, "issue target", timing=True,
                unit="s"),
        _metric("performance: exponent", 1.7, 2.0, 0.3, "dense solve scaling"),
    ]
    cases.append(sample_case("broken_case", metrics=[], data={}, status="error",
                             error="Traceback (most recent call last):\n  ...\n"
                             "RuntimeError: synthetic failure"))
    return {
        "schema": "sdfiber.bench/1", "created": "2026-01-01T00:00:00+00:00",
        "version": "0.0.0+sample", "suite": "quick",
        "machine": {"cores": 2, "load_average": [1.5, 1.2, 1.0],
                    "load_average_end": [2.0, 1.6, 1.2],
                    "blas": ["openblas 0.3.27 (2 threads)"], "numba_threads": 2},
        "paper_claims": _catalog(), "cases": cases,
    }


def with_samples(doc: dict[str, Any], names: list[str]) -> dict[str, Any]:
    """A copy of ``doc`` with a synthetic case for every name of ``names`` it lacks (or
    whose data are empty)."""
    out = copy.deepcopy(doc)
    have = {c["name"] for c in out.get("cases", []) if c.get("data")}
    out["cases"] = [c for c in out.get("cases", []) if c["name"] in have] + [
        sample_case(n) for n in names if n not in have and n in SAMPLE_DATA]
    return out
