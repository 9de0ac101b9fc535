"""Two-sphere hydrodynamics: exact resistance/mobility functions, doublet, free pair.

* ``two_sphere_resistance``: the eleven functions (self and pair) of
  :mod:`sd.nearfield.resistance_functions` (the solver path) against both shared tables, s <= 4; a
  table entry is set aside only on the word of :mod:`reference.bispherical` (A, B, C) or,
  for G, H, M, reported as unverified where the two tables disagree.
* ``bispherical_two_sphere``: the ten A, B, C functions against the exact bispherical
  solution, s = 2.0001-4 (1e-5), and the sphere-plane reference against GCB/Brenner.
* ``two_sphere_mobility``: the inverted exact pair resistance against the Lamb's-solution
  mobility table (Wilson 2013) and Jeffrey & Onishi (1984) Tables 9-20.
* ``rigid_doublet``: SD (``sd.solve(..., lubrication=True)``, i.e. M_inf^-1 + R2B - R2B_inf)
  rotation rate of two touching spheres against :mod:`reference.two_sphere` (tables).
* ``free_pair_shear``: SD relative trajectory of two free spheres against the
  Batchelor & Green (1972) ODE integrated with the tabulated mobility functions.
"""

from __future__ import annotations

import math

import numpy as np

from benchmarks.registry import CaseResult, Metric, RunContext, register
from reference import two_sphere as ref
from sd.nearfield.lubrication import mobility_scalars

TOL = 1e-3
FLOOR = 0.1
_FLOOR_REASON = (
    "issue requirement 1e-3 (the tables' stated accuracy near contact); relative error with "
    "an absolute floor 0.1 (error/max(|F|, 0.1)): the tables' own contact constants differ "
    "by ~1e-4 absolute and several functions cross zero (Y^M_12 at s~2.001, Y^H_11 at ~2.12)"
)
TABLES = {"A": "two_sphere_resistance_equal_A.csv", "B": "two_sphere_resistance_equal_B.csv"}
#: the functions reference.bispherical solves exactly (A, B, C); the others (G, H, M) are not
EXACT_NAMES = (
    "XA11", "XA12", "YA11", "YA12", "YB11", "YB12", "XC11", "XC12", "YC11", "YC12",
)  # fmt: skip
#: two tables confirm a G, H, M entry only if they agree to TOL/10: the near-contact rows of both
#: are asymptotic forms that can share an O(1e-3) error (table A's A, B, C entries at s = 2.005
#: are off the exact solution by up to 1.3e-3 while agreeing with table B to 1e-3)
AGREE = TOL / 10
#: status of a table entry (see :func:`classify_table_entries`)
CHECKED, SET_ASIDE, UNVERIFIED = "checked", "set aside (bispherical)", "unverified"


def _err(v: np.ndarray, r: np.ndarray) -> np.ndarray:
    return np.abs(v - r) / np.maximum(np.abs(r), FLOOR)


def classify_table_entries(tol: float = TOL, s_max: float = 4.0, agree: float = AGREE) -> dict:
    """Which entries of tables A and B can judge the solver, decided without ``sd``.

    * A, B, C functions: an entry is *set aside* iff it deviates from the exact bispherical
      solution (:mod:`reference.bispherical`) by more than ``tol`` (floored relative error);
      otherwise it is *checked*.
    * G, H, M functions (no exact solution built): at a separation present in both tables,
      the entry is *checked* iff the two tables agree within ``agree`` (:data:`AGREE`), else
      *unverified*; an entry of one table only is *checked* iff the two tables agree at the
      nearest common separations on both sides (so the Lamb-code rows between verified rows
      count), else *unverified* (e.g. below s = 2.001, the first common row).

    Returns ``{"A": {...}, "B": {...}}``, each with ``s`` (array), ``table``, ``sd`` (the
    solver path, :func:`sd.nearfield.resistance_functions.resistance_scalars_array`), ``sd_err``
    (floored error of sd vs the table), ``evidence`` (ABC: table vs exact; GHM: A vs B at the
    common separation, NaN elsewhere) and ``status`` (per function, arrays of strings).
    """
    from reference import bispherical as bs
    from sd.nearfield import resistance_functions as rf

    tabs = {k: ref.load_table(v) for k, v in TABLES.items()}
    out: dict = {}
    for key, tab in tabs.items():
        m = tab["s"] <= s_max + 1e-9
        s = tab["s"][m]
        exact = [bs.two_sphere_functions(float(x)) for x in s]
        me = rf.resistance_scalars_array(s)
        out[key] = {
            "s": s,
            "exact": exact,
            "table": {n: tab[n][m] for n in rf.NAMES},
            "sd": {n: me[:, f] for f, n in enumerate(rf.NAMES)},
        }
    sa, sb = out["A"]["s"], out["B"]["s"]
    common = np.array([x for x in sa if np.min(np.abs(sb - x)) < 1e-9])
    ia = {float(x): int(np.argmin(np.abs(sa - x))) for x in common}
    ib = {float(x): int(np.argmin(np.abs(sb - x))) for x in common}
    for d in out.values():
        d["sd_err"], d["evidence"], d["status"] = {}, {}, {}
        for n in d["table"]:
            tabv, sdv = d["table"][n], d["sd"][n]
            d["sd_err"][n] = _err(sdv, tabv)
            if n in EXACT_NAMES:
                ex = np.array([e[n] for e in d["exact"]])
                ev = _err(tabv, ex)
                st = np.where(ev > tol, SET_ASIDE, CHECKED)
            else:
                ta_n, tb_n = out["A"]["table"][n], out["B"]["table"][n]
                diff_ab = {
                    float(x): float(_err(np.array(ta_n[ia[x]]), np.array(tb_n[ib[x]])))
                    for x in common
                }
                ev = np.full(len(d["s"]), np.nan)
                st = np.empty(len(d["s"]), dtype=object)
                for i, x in enumerate(d["s"]):
                    c = common[np.abs(common - x) < 1e-9]
                    if len(c):
                        ev[i] = diff_ab[float(c[0])]
                        ok = ev[i] <= agree
                    else:
                        lo, hi = common[common < x], common[common > x]
                        ok = bool(len(lo) and len(hi))
                        ok = ok and max(diff_ab[float(lo[-1])], diff_ab[float(hi[0])]) <= agree
                    st[i] = CHECKED if ok else UNVERIFIED
                st = st.astype(str)
            d["evidence"][n] = ev
            d["status"][n] = st
    return out


@register(
    "two_sphere_resistance",
    suite="quick",
    solver="sd.nearfield.resistance_functions.resistance_scalars_array (the solver path: JO 1984 / "
    "J 1992 "
    "series, singular-subtracted, 200 terms)",
    reference="tables A (Townsend 2023 near forms; Wilson 2013 Lamb code) and B (libstokes); "
    "entries set aside only by reference.bispherical (A, B, C) or by A-B disagreement (G, H, M)",
    description="eleven exact two-sphere resistance functions (11 and 12) vs both tables",
)
def two_sphere_resistance(ctx: RunContext) -> CaseResult:
    """Max floored-relative error of each function against each table, on the checked rows."""
    from sd.nearfield import resistance_functions as rf

    cls = classify_table_entries()
    metrics: list[Metric] = []
    data: dict = {"s_A": cls["A"]["s"].tolist(), "s_B": cls["B"]["s"].tolist()}
    for key in ("A", "B"):
        d = cls[key]
        data[f"err_{key}"] = {n: d["sd_err"][n].tolist() for n in rf.NAMES}
        data[f"status_{key}"] = {n: d["status"][n].tolist() for n in rf.NAMES}
        data[f"evidence_{key}"] = {
            n: [float(v) if np.isfinite(v) else None for v in d["evidence"][n]] for n in rf.NAMES
        }
    for name in rf.NAMES:
        for key in ("A", "B"):
            d = cls[key]
            e, st, s = d["sd_err"][name], d["status"][name], d["s"]
            ok = st == CHECKED
            skipped = ", ".join(f"{x:g}" for x in s[~ok])
            reason = _FLOOR_REASON
            if (~ok).any():
                why = (
                    "deviate from the exact bispherical solution by > 1e-3"
                    if name in EXACT_NAMES
                    else "are not confirmed by the other table within 1e-3"
                )
                reason += f"; rows s = {skipped} {why} (reported separately as info)"
            metrics.append(
                Metric(
                    f"{name} vs {key}", float(np.max(e[ok])), 0.0, TOL, absolute=True, reason=reason
                )  # fmt: skip
            )
            if (~ok).any():
                i = int(np.argmax(np.where(ok, -np.inf, e)))
                ev = d["evidence"][name][i]
                what = "table vs exact" if name in EXACT_NAMES else "A vs B"
                ev_txt = f"{what} {ev:.2g}" if np.isfinite(ev) else "no second table at this s"
                metrics.append(
                    Metric(
                        f"{name} vs {key}, {st[i]} rows (info)",
                        float(e[i]),
                        0.0,
                        None,
                        absolute=True,
                        reason=f"largest sd deviation on rows s = {skipped}; at s = {s[i]:g}: "
                        f"{ev_txt}"
                        + ("" if name in EXACT_NAMES else "; these entries are unverified"),
                    )
                )
    metrics.append(
        Metric(
            "join error at s = 2.5",
            rf.join_error(),
            0.0,
            1e-12,
            absolute=True,
            reason="singular-subtracted and plain series are the same series",
        )
    )
    from sd.nearfield.lubrication import far_table_interpolation_error

    metrics.append(
        Metric(
            "R2B∞ table: interpolation error (cubic in log(s−2))",
            far_table_interpolation_error(4.5),
            0.0,
            1e-4,
            absolute=True,
            reason="issue 3 bound for tabulated functions (a code interpolating linearly "
            "in s is 11–21% off between nodes); relative to max(|f|, 1)",
        )
    )
    return CaseResult(
        metrics=metrics,
        params={"n_terms": rf.N_TERMS, "s_switch": rf.S_SWITCH, "floor": FLOOR, "tol": TOL},
        data=data,
    )


#: separations of the sd-vs-exact comparison: gaps 1e-4 ... 1 (log), then 3 ... 4
BISPH_S = np.concatenate([2.0 + np.logspace(-4, 0, 21), np.linspace(3.0, 4.0, 6)[1:]])
BISPH_TOL = 1e-5


def _gcb_raw() -> tuple[list[str], list[list[str]]]:
    """Header and rows of the GCB/Brenner table as printed (strings keep the digits)."""
    path = ref.reference_data_dir() / "sphere_wall_resistance_GCB1967.csv"
    lines = [ln.strip() for ln in path.read_text().splitlines()]
    lines = [ln for ln in lines if ln and not ln.startswith("#")]
    return lines[0].split(","), [ln.split(",") for ln in lines[1:]]


def _fourth_figure(txt: str) -> float:
    """One unit of the 4th significant figure of the printed value ``txt``."""
    v = abs(float(txt))
    return 10.0 ** (math.floor(math.log10(v)) - 3) if v > 0 else _last_digit(txt)


#: Tolerance of a published table, in units of its last trustworthy digit: 0.5 for correct
#: rounding of the printed value plus 1 for the authors' own truncated series (GCB compute
#: by truncated bispherical sums and print what they trust).  A property of the table, not
#: of the measured agreement.
TABLE_UNITS = 1.5


def _last_digit(txt: str) -> float:
    """One unit of the last printed digit of ``txt`` (mantissa decimals and exponent)."""
    mant, _, exp = txt.lower().partition("e")
    frac = mant.split(".")[1] if "." in mant else ""
    return 10.0 ** (-len(frac) + (int(exp) if exp else 0))


@register(
    "bispherical_two_sphere",
    suite="quick",
    solver="sd.nearfield.resistance_functions.resistance_scalars_array (the solver path)",
    reference="reference.bispherical: exact Stokes solutions in bispherical coordinates "
    "(Stimson & Jeffery 1926, Jeffery 1915, O'Neill 1964 / GCB 1967 m = 1 problem)",
    description="sd's ten A/B/C two-sphere functions vs the exact solution, s = 2.0001-4; "
    "sphere-plane reference vs the GCB (1967) / Brenner (1961) tables; truncation study",
)
def bispherical_two_sphere(ctx: RunContext) -> CaseResult:
    """Block-relative error of sd vs the exact functions; sphere-plane tables; truncation."""
    from reference import bispherical as bs
    from sd.nearfield import resistance_functions as rf

    names = bs.TWO_SPHERE_NAMES
    me = rf.resistance_scalars_array(BISPH_S)
    ex = [bs.two_sphere_functions(float(x)) for x in BISPH_S]
    block = {n: [] for n in names}
    plain = {n: [] for n in names}
    for i, w in enumerate(ex):
        for n in names:
            v = float(me[i, rf.NAMES.index(n)])
            scale = max(abs(w[n[:2] + "11"]), abs(w[n[:2] + "12"]))
            block[n].append(abs(v - w[n]) / scale)
            plain[n].append(abs(v - w[n]) / abs(w[n]))
    metrics: list[Metric] = []
    for n in names:
        k = int(np.argmax(block[n]))
        metrics.append(
            Metric(
                f"{n}: sd vs exact, s = 2.0001-4",
                float(block[n][k]),
                0.0,
                BISPH_TOL,
                absolute=True,
                reason="required 1e-5; error relative to the 2x2 block [[F11, F12], [F12, F11]] "
                "the solver assembles (max(|F11|, |F12|)), so a small pair entry next to an O(1) "
                f"self entry is not over-weighted; worst at s = {BISPH_S[k]:.6g}",
            )
        )
        k = int(np.argmax(plain[n]))
        metrics.append(
            Metric(
                f"{n}: plain relative error (info)",
                float(plain[n][k]),
                0.0,
                None,
                absolute=True,
                reason=f"|F - F_exact| / |F_exact|, worst at s = {BISPH_S[k]:.6g}",
            )
        )
    # sphere-plane reference vs the published tables (units of the last printed digit)
    head, rows = _gcb_raw()
    sp_alpha, sp_units = [], {n: [] for n in ("Ft", "Tt", "Fr", "Tr", "Fs", "Ts", "lambda_ser")}
    lam_tab = []
    for row in rows:
        if row[0] == "inf":
            continue
        alpha = round(math.acosh(float(row[0])), 2)  # GCB tabulate at round alpha
        v = bs.sphere_plane(math.cosh(alpha))
        sp_alpha.append(alpha)
        for n in ("Ft", "Tt", "Fr", "Tr", "Fs", "Ts"):
            txt = row[head.index(n)]
            # Fs, Ts come from a transcription of GCB II that mixes 4 and 5 significant
            # figures (1.278 next to 0.97419): only the first 4 are known to be GCB's
            unit = _fourth_figure(txt) if n in ("Fs", "Ts") else _last_digit(txt)
            sp_units[n].append(abs(float(txt) - v[n]) / unit)
        txt = row[head.index("Brenner_lambda_series_computed")]
        sp_units["lambda_ser"].append(abs(float(txt) - v["lambda"]) / _last_digit(txt))
        txt = row[head.index("Brenner61_table")]
        if txt:
            lam_tab.append(abs(float(txt) - v["lambda"]) / v["lambda"])
    for n, units in sp_units.items():
        unit_name = "4th significant figure" if n in ("Fs", "Ts") else "last digit"
        metrics.append(
            Metric(
                f"sphere-plane {n} vs table (units of {unit_name})",
                float(max(units)),
                0.0,
                TABLE_UNITS,
                absolute=True,
                reason="1.5 units = 0.5 (rounding of the printed value) + 1 (the authors' "
                "truncated sums), see TABLE_UNITS; GCB 1967 I for Ft..Tr (last printed digit), "
                "GCB II for Fs, Ts via a transcription whose digits beyond the 4th significant "
                "figure are not known to be GCB's (unit: 4th figure); Brenner's series summed "
                "to 8 digits (lambda_ser), same rule; evaluated at GCB's alpha (h = cosh alpha)",
            )
        )
    metrics.append(
        Metric(
            "sphere-plane lambda vs Brenner (1961) Table 1 (info)",
            float(max(lam_tab)),
            0.0,
            None,
            absolute=True,
            reason="relative; 7.9e-6 at alpha = 2 (1.4128629 printed vs 1.4128741 summed)",
        )
    )
    # contact constants (info) and the truncation study
    d5 = 1e-5
    v5 = bs.sphere_plane(1 + d5)
    w5 = bs.two_sphere_functions(2 + d5)
    L5 = math.log(d5)
    consts = {
        "Stimson-Jeffery X11A+X12A (xi=1e-5)": (w5["XA11"] + w5["XA12"], 0.645, 5e-4),
        "lambda - 1/d - (1/5)log(1/d) (d=1e-5)": (v5["lambda"] - 1 / d5 + 0.2 * L5, 0.971, 1e-3),
        "Ft - (8/15) log d vs GCB -0.9588 (info)": (v5["Ft"] - 8 / 15 * L5, -0.9588, None),
        "Tt + (1/10) log d vs GCB -0.1895 (info)": (v5["Tt"] + 0.1 * L5, -0.1895, None),
        "Fr + (2/15) log d vs GCB -0.2526 (info)": (v5["Fr"] + 2 / 15 * L5, -0.2526, None),
        "Tr - (2/5) log d vs GCB -0.3817 (info)": (v5["Tr"] - 0.4 * L5, -0.3817, None),
    }
    for label, (val, refv, tol) in consts.items():
        metrics.append(
            Metric(
                label,
                float(val),
                refv,
                tol,
                absolute=True,
                reason="printed to 3 digits (Stimson & Jeffery 1926; Cox & Brenner 1967)"
                if tol
                else "GCB's matched-asymptotics constant; the exact series differs by "
                "0.003-0.011 (the O(delta log delta) remainder at delta = 1e-5 is ~1e-4)",
            )
        )
    gaps = [1e-4, 1e-3, 1e-2, 1e-1, 1.0]
    trunc = {k: bs.truncation_study(k, gaps) for k in ("two_sphere", "sphere_plane")}
    for k, st in trunc.items():
        metrics.append(
            Metric(
                f"truncation {k}: max change N -> 2N, gaps 1e-4..1",
                float(max(st["max_rel_change"])),
                0.0,
                1e-8,
                absolute=True,
                reason="required 1e-8 relative (floor 1e-3); N = ceil(18/alpha) + 16",
            )
        )
    deltas = np.logspace(-4, 1, 26)
    curve = [bs.sphere_plane(1 + d) for d in deltas]
    return CaseResult(
        metrics=metrics,
        params={"tol": BISPH_TOL, "n_terms_rule": "ceil(18/alpha) + 16"},
        data={
            "s": BISPH_S.tolist(),
            "block_err": block,
            "plain_err": plain,
            "truncation": {
                k: {key: v[key] for key in ("gap", "n_terms", "max_rel_change")}
                for k, v in trunc.items()
            },
            "plane_delta": deltas.tolist(),
            "plane": {n: [c[n] for c in curve] for n in bs.SPHERE_PLANE_NAMES},
            "plane_table_alpha": sp_alpha,
            "plane_table_units": sp_units,
        },
    )


@register(
    "two_sphere_mobility",
    suite="quick",
    solver="inverse of sd.nearfield.lubrication.pair_resistance (22x22), projected on mobility "
    "functions",
    reference="Wilson (2013) Lamb's-solution mobility table; Jeffrey & Onishi 1984 Tables 9-20",
    description="two-sphere mobility functions (Batchelor 1976 A11, A12, B11, B12, ...)",
)
def two_sphere_mobility(ctx: RunContext) -> CaseResult:
    """Max error of each mobility function over 2.05 <= s <= 4, and the JO table entries."""
    from sd.nearfield import resistance_functions as rf

    tab = ref.load_table("two_sphere_mobility_equal.csv")
    names = [n.lower() for n in rf.NAMES]
    s = tab["s"][(tab["s"] >= 2.049) & (tab["s"] <= 4.0 + 1e-9)]
    me = np.array([mobility_scalars(float(x)) for x in s])
    idx = [int(np.argmin(np.abs(tab["s"] - x))) for x in s]
    metrics = []
    data = {"s": s.tolist(), "err": {}}
    for f, n in enumerate(names):
        r = tab[n][idx]
        e = np.abs(me[:, f] - r) / np.maximum(np.abs(r), 0.01)
        data["err"][n] = e.tolist()
        metrics.append(
            Metric(
                f"{n} vs Wilson table",
                float(e.max()),
                0.0,
                TOL,
                absolute=True,
                reason="issue requirement 1e-3; floor 0.01 for zero crossings (y^c_12, y^g_11)",
            )
        )
    jo = ref.load_table("two_sphere_mobility_JO1984_tables.csv")
    cols = {"xa11": 0, "xa12": 1, "ya11": 2, "ya12": 3, "yb11": 4, "yb12": 5, "yc11": 8, "yc12": 9}
    worst = 0.0
    for k, x in enumerate(jo["s"]):
        if x <= 2.0 or abs(x - 2.015) < 1e-9:
            continue
        m = mobility_scalars(float(x))
        for n, f in cols.items():
            if not np.isnan(jo[n][k]):
                digits = 4 if n.startswith("xa") else 3
                worst = max(worst, abs(m[f] - jo[n][k]) / max(10.0**-digits, 1e-3 * abs(jo[n][k])))
    metrics.append(
        Metric(
            "JO 1984 tables: max error / (one unit of last digit)",
            worst,
            0.0,
            1.0,
            absolute=True,
            reason="3-4 printed digits, not all correctly "
            "rounded (B12(2.5) = 0.333 vs 0.33248); s = 2.015 rows are JO's "
            "average of two approximations and are skipped",
        )
    )
    return CaseResult(metrics=metrics, data=data)


def _sd_doublet_omega(theta: float) -> float:
    import sd

    system = sd.System(fibers=[sd.Fiber(n_spheres=2, angle=theta)], flow=sd.SimpleShear(1.0))
    return float(sd.solve(system, lubrication=True).fiber_omega[0])


@register(
    "rigid_doublet",
    suite="quick",
    solver="sd.solve(lubrication=True): M_inf^-1 + R2B - R2B_inf, touching pair (gap floor 1e-6)",
    reference="reference.two_sphere: torque balance from tabulated exact resistance functions",
    description="rotation rate and period of a rigid doublet of touching spheres in shear",
)
def rigid_doublet(ctx: RunContext) -> CaseResult:
    """Omega(theta) on a grid and the period from the fitted Bretherton constant."""
    thetas = np.linspace(0.0, math.pi, 9)[:-1]
    om = np.array([_sd_doublet_omega(float(t)) for t in thetas])
    om_ref = ref.doublet_omega(thetas)
    # Jeffery form omega = -(1/2)(1 - B cos 2 theta): least-squares B from the SD samples
    c2 = np.cos(2 * thetas)
    b_sd = float(np.sum((2 * om + 1.0) * c2) / np.sum(c2 * c2))
    T_sd = 4 * math.pi / math.sqrt(1 - b_sd**2)
    T_ref = ref.doublet_period()
    fine = np.linspace(0, math.pi, 181)
    metrics = [
        Metric(
            "period gamma_dot T",
            T_sd,
            T_ref,
            5e-3,
            reason="issue requirement 0.5%; both sides use exact two-sphere functions",
        ),
        Metric(
            "max |Omega - Omega_ref| / (gamma_dot/2)",
            float(np.max(np.abs(om - om_ref)) * 2),
            0.0,
            5e-3,
            absolute=True,
            reason="same 0.5% as the period",
        ),
        Metric(
            "Jeffery-form residual of SD Omega(theta)",
            float(np.max(np.abs(om - (-0.5 * (1 - b_sd * c2))))),
            0.0,
            1e-6,
            absolute=True,
            reason="an axisymmetric body obeys Jeffery's equation exactly (Bretherton 1962)",
        ),
        Metric(
            "equivalent aspect ratio r_e",
            math.sqrt((1 + b_sd) / (1 - b_sd)),
            ref.doublet_equivalent_aspect_ratio(),
            5e-3,
            reason="follows from the period",
        ),
    ]
    return CaseResult(
        metrics=metrics,
        params={"B_ref": ref.doublet_bretherton()[0], "B_sd": b_sd},
        data={
            "theta": thetas.tolist(),
            "omega_sd": om.tolist(),
            "theta_ref": fine.tolist(),
            "omega_ref": ref.doublet_omega(fine).tolist(),
        },
    )


@register(
    "free_pair_shear",
    suite="quick",
    solver="sd.solve(lubrication=True) for two free spheres, relative motion by solve_ivp",
    reference="Batchelor & Green (1972) ODE with tabulated mobility functions (Wilson 2013)",
    description="relative trajectory of two force/torque-free spheres in simple shear",
)
def free_pair_shear(ctx: RunContext) -> CaseResult:
    """Open in-plane trajectory from x = -8, y = 1.5: deviation from the BG trajectory."""
    from scipy.integrate import solve_ivp

    import sd

    r0 = np.array([-8.0, 1.5, 0.0])
    t_end = 2 * 8.0 / 1.5
    t_ref, r_ref = ref.batchelor_green_trajectory(r0, t_end, n_out=200)

    def rhs(_t: float, r2: np.ndarray) -> np.ndarray:
        c = 0.5 * r2
        system = sd.System(
            spheres=[sd.Sphere(center=(-c[0], -c[1])), sd.Sphere(center=(c[0], c[1]))],
            flow=sd.SimpleShear(1.0),
        )
        v = sd.solve(system, lubrication=True).sphere_velocity
        return v[1] - v[0]

    rtol = 1e-8 if ctx.suite == "full" else 1e-6
    sol = solve_ivp(rhs, (0, t_end), r0[:2], t_eval=t_ref, rtol=rtol, atol=1e-9)
    r_sd = sol.y.T
    dev = np.linalg.norm(r_sd - r_ref[:, :2], axis=1)
    s_ref = np.linalg.norm(r_ref, axis=1)
    # pointwise relative velocity along the reference path, SD vs Batchelor-Green
    om = np.array([0.0, 0.0, -0.5])
    E = np.zeros((3, 3))
    E[0, 1] = E[1, 0] = 0.5
    dv = np.empty(len(t_ref))
    for k, r in enumerate(r_ref):
        s = float(np.linalg.norm(r))
        e = r / s
        A, B = ref.batchelor_green_AB(s)
        Er = E @ r
        pe = e * (e @ Er)
        v_bg = np.cross(om, r) + Er - (A[0] * pe + B[0] * (Er - pe))
        dv[k] = float(np.linalg.norm(rhs(0.0, r[:2]) - v_bg[:2]))
    cut = sd.System(spheres=[sd.Sphere()]).lubrication_cutoff  # the solver's default
    inside = s_ref < cut
    budget = float(np.trapezoid(dv, t_ref))
    metrics = [
        Metric(
            f"max |dv| inside the cutoff (s < {cut:g})",
            float(dv[inside].max()),
            0.0,
            1e-4,
            absolute=True,
            reason="for two spheres M_inf^-1 + R2B - R2B_inf = R2B exactly; "
            "what is left is the reference's spline between mobility-table rows (0.1 apart "
            "at s = 2.1-2.5): ~3e-5 mid-row, 1e-7 at the rows themselves",
        ),
        Metric(
            "max |dv| beyond the cutoff (info)",
            float(dv[~inside].max()),
            0.0,
            None,
            absolute=True,
            reason=f"R2B - R2B_inf dropped for s >= {cut:g} (lubrication cutoff)",
        ),
        Metric(
            "integral |dv| dt (info)",
            budget,
            0.0,
            None,
            absolute=True,
            reason="error budget of the trajectory from the cutoff",
        ),
        Metric(
            "max |r_SD - r_BG|",
            float(dev.max()),
            0.0,
            5e-3,
            absolute=True,
            reason="trajectory error is the integrated velocity error, dominated by the "
            f"far part s > {cut:g} where the cutoff drops R2B - R2B_inf (see integral |dv| dt)",
        ),
        Metric(
            "final y offset",
            float(r_sd[-1, 1]),
            float(r_ref[-1, 1]),
            1e-3,
            reason="fore-aft symmetry of Stokes flow: the offset is recovered downstream",
        ),
        Metric(
            "min separation",
            float(np.linalg.norm(r_sd, axis=1).min()),
            float(s_ref.min()),
            5e-3,
            absolute=True,
            reason="closest approach, SD vs BG at the same times: |min|r_SD| - min|r_BG|| "
            "<= max|r_SD - r_BG|, so the trajectory's 5e-3 bound applies",
        ),
    ]
    return CaseResult(
        metrics=metrics,
        data={
            "t": t_ref.tolist(),
            "x_sd": r_sd[:, 0].tolist(),
            "y_sd": r_sd[:, 1].tolist(),
            "x_ref": r_ref[:, 0].tolist(),
            "y_ref": r_ref[:, 1].tolist(),
        },
    )
