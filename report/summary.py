"""What the executive summary says, computed from a ``sdfiber.bench/1`` document.

Everything here is a pure function of the results document (and, for the mutation
table, of a ``sdfiber.mutations/1`` document): counts of checks and information,
the headline accuracy table (one row per checked case), the consolidated
performance table, and the list of failed checks and of information items.
The rendering is in :mod:`report.build`.
"""

from __future__ import annotations

import math
import re
from collections import Counter
from typing import Any

Metric = dict[str, Any]
Case = dict[str, Any]

#: A short name of the capability each case validates (headline table); a case not
#: listed falls back to the first clause of its description.
CAPABILITY: dict[str, str] = {
    "jeffery_unbounded": "fiber rotation, unbounded shear",
    "timestep_convergence": "time integration (RK4, Euler)",
    "lubrication_floor": "intra-fiber lubrication floor ε",
    "two_sphere_resistance": "two-sphere resistance functions",
    "bispherical_two_sphere": "exact two-sphere / sphere–plane reference",
    "two_sphere_mobility": "two-sphere mobility functions",
    "rigid_doublet": "rigid doublet rotation",
    "free_pair_shear": "free sphere pair in shear",
    "resistance_spd": "grand resistance assembly (SPD)",
    "monolayer_reduction": "monolayer (in-plane) reduction",
    "ewald_hasimoto": "Ewald sums: cubic array",
    "ewald_splitting": "Ewald sums: splitting independence",
    "zick_homsy": "Ewald + lubrication: Zick & Homsy arrays",
    "lees_edwards_supercell": "Lees–Edwards sheared cell",
    "fem_disc_confinement": "2D FEM reference: confined disc",
    "fem_symmetry_balance": "2D FEM reference: symmetries, force balance",
    "fem_jeffery_ellipse": "2D FEM reference: Jeffery ellipse",
    "fem_mesh_convergence": "2D FEM reference: mesh convergence",
    "fem_long_vs_periodic": "2D FEM reference: long vs periodic channel",
    "fem_period_table": "2D FEM: periods of 2D bodies",
    "fem_near_wall": "2D FEM: body near a wall",
    "fem_sd_comparison": "2D FEM beside SD chains",
    "bem_sphere": "3D BEM reference: sphere",
    "bem_spheroid_jeffery": "3D BEM reference: spheroid",
    "bem_sphere_wall": "3D BEM reference: sphere near a wall",
    "bem_two_sphere": "3D BEM reference: two spheres",
    "bem_sd_chains": "SD chains against 3D BEM",
    "plane_sphere_wall": "plane wall: one sphere",
    "plane_two_walls": "plane walls: sphere between two walls",
    "plane_spd": "plane walls: SPD mobility / resistance",
    "plane_fiber_wall": "plane wall: fiber near one wall",
    "plane_fiber_bem": "plane wall: chain against BEM",
    "sphere_plane_functions": "exact sphere–plane functions (solver table)",
    "wall_cell_empty": "row-wall cell, empty",
    "wall_cell_z": "row-wall cell: z period",
    "free_sphere_wall": "row-wall cell: free sphere near the wall",
    "wall_fiber_far": "row-wall cell: fiber far from the walls",
    "wall_convergence": "row-wall cell: convergence",
    "wall_study": "single fiber near a wall (paper Figs 3–8a)",
    "wall_study_convergence": "wall study: Δt and spacing convergence",
    "wall_study_fem": "wall study beside the 2D FEM",
    "wall_models": "row walls against smooth planes",
    "wall_fiber_bem": "row walls against a BEM plane wall",
    "rigidity_scheme": "the paper's rigidity scheme",
    "suspension_viscosity_time": "suspension η_r(t) (paper Fig 9)",
    "suspension_viscosity_fraction": "suspension η_r(φ) (paper Fig 10)",
    "suspension_consistency": "suspension dilute limits",
    "suspension_bulk_vs_walls": "one suspension in four cells",
    "performance": "speed of one solve",
    "performance_ewald": "speed of the Ewald build",
    "start_up": "start-up time",
}


# ----------------------------------------------------------------------- classification

def is_timing(m: Metric) -> bool:
    """A wall-time metric (checked only in the perf suite)."""
    return bool(m.get("timing"))


def kind(m: Metric) -> str:
    """``"value"``, ``"consistency"`` or ``"claim"`` (old results: ``"value"``)."""
    return str(m.get("kind") or "value")


def is_check(m: Metric) -> bool:
    """A metric with a verdict (``passed`` not ``None``)."""
    return m.get("passed") is not None


def is_information(m: Metric) -> bool:
    """A metric without a verdict that is not a timing (shown, never failing)."""
    return m.get("passed") is None and not is_timing(m)


def cases_of(doc: dict[str, Any]) -> list[Case]:
    """The document's case records."""
    return list(doc.get("cases", []))


def one_line(text: str, width: int = 110) -> str:
    """The first clause of ``text`` (up to ';' or a sentence end), at most ``width`` chars."""
    s = " ".join(str(text or "").split())
    s = re.sub(r"^information:\s*", "", s, flags=re.I)
    cut = len(s)
    for sep in ("; ", ". ", " — "):
        i = s.find(sep)
        while i >= 0 and s[:i].count("(") > s[:i].count(")"):  # not inside parentheses
            i = s.find(sep, i + 1)
        if 20 < i < cut:
            cut = i
    if cut < width:
        s = s[:cut]
    if len(s) > width:
        s = s[: width - 1].rstrip() + "…"
    return s


def fmt(v: Any, spec: str = ".4g") -> str:
    """A number for a table (``n/a`` for None, ``nan``/``inf`` spelled out)."""
    if v is None:
        return "n/a"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, float)):
        if isinstance(v, float) and not math.isfinite(v):
            return str(v)
        return format(v, spec)
    return str(v)


def error_text(m: Metric) -> str:
    """The metric's error, shown once: signed and marked relative/absolute/bound."""
    if kind(m) == "claim" or m.get("value_text"):
        return f"{m.get('value_text') or fmt(m.get('value'))}"
    ek = m.get("error_kind", "relative")
    if ek == "upper bound":
        return f"{fmt(m.get('value'), '.3g')} vs ≤ {fmt(m.get('reference_value'), '.3g')}"
    e = m.get("signed_error", m.get("rel_error"))
    if e is None:
        return "n/a"
    return f"{e:+.2e}" + (" abs" if ek == "absolute" else "")


def margin(m: Metric) -> float:
    """|error| / tolerance of a check (0 for a zero tolerance that passes, inf if it fails)."""
    tol = m.get("tolerance")
    err = m.get("rel_error")
    if tol is None or err is None:
        return 0.0
    if not isinstance(err, (int, float)) or not math.isfinite(err):
        return math.inf
    if tol == 0:
        return 0.0 if m.get("passed") else math.inf
    return abs(err) / tol


# ----------------------------------------------------------------------------- counts

def counts(doc: dict[str, Any]) -> dict[str, int]:
    """Counts for the summary: checks by kind and verdict, information, timings, studies."""
    c: Counter[str] = Counter()
    for case in cases_of(doc):
        c["cases"] += 1
        if case.get("status") != "ok":
            c["errored"] += 1
        if case.get("study"):
            c["studies"] += 1
        for m in case.get("metrics", []):
            if is_timing(m):
                c["timings"] += 1
                if m.get("target_met") is False:
                    c["timings_missed"] += 1
                if not is_check(m):
                    continue
            k = kind(m)
            if is_check(m):
                c[f"{k}_checks"] += 1
                c[f"{k}_failed"] += m["passed"] is False
            elif k == "claim":
                c["claim_info"] += 1
            else:
                c["information"] += 1
    return {k: int(v) for k, v in c.items()}


def counts_line(doc: dict[str, Any]) -> str:
    """The counts in one Markdown sentence."""
    n = counts(doc)
    g = n.get

    def pf(k: str) -> str:
        checks, failed = g(f"{k}_checks", 0), g(f"{k}_failed", 0)
        s = f"{checks - failed}/{checks} pass"
        return s + (f", **{failed} failed**" if failed else "")

    parts = [
        f"**{g('cases', 0)} cases** ({g('studies', 0)} studies, "
        f"{g('errored', 0)} errored)",
        f"**checks against independent references**: {pf('value')}",
        f"**consistency checks** (sd against sd): {pf('consistency')}",
        f"**paper claims** checked against their recorded outcome: {pf('claim')}"
        + (f" (+{g('claim_info')} information)" if g("claim_info") else ""),
        f"**information** (no verdict): {g('information', 0)}",
        f"**timings** (information outside `--suite perf`): {g('timings', 0)}"
        + (f", {g('timings_missed')} over target" if g("timings_missed") else ""),
    ]
    return "; ".join(parts) + "."


# --------------------------------------------------------------------- headline table

def capability(case: Case) -> str:
    """The capability a case validates (short)."""
    if case["name"] in CAPABILITY:
        return CAPABILITY[case["name"]]
    return one_line(case.get("description") or case["name"], 60)


def headline_rows(doc: dict[str, Any]) -> list[list[str]]:
    """capability · reference · measured error · tolerance and reason · status, per case.

    The measured error is that of the case's tightest check (largest |error|/tolerance);
    claim checks are left to the claims table and timings to the performance table.
    """
    rows = []
    for case in cases_of(doc):
        name = case["name"]
        if case.get("status") != "ok":
            rows.append([capability(case), one_line(case.get("reference", ""), 70), "—", "—",
                         f"**ERROR** ([{name}](#case-{slug(name)}))"])
            continue
        checks = [m for m in case.get("metrics", []) if is_check(m) and kind(m) != "claim"
                  and not is_timing(m)]
        if not checks:
            continue
        worst = max(checks, key=margin)
        failed = sum(m["passed"] is False for m in checks)
        cons = sum(kind(m) == "consistency" for m in checks)
        status = (f"**FAIL {failed}**/{len(checks)}" if failed else f"pass {len(checks)}/"
                  f"{len(checks)}") + (f" ({cons} consistency)" if cons else "")
        tol = worst.get("tolerance")
        tol_txt = "exact" if tol == 0 else fmt(tol, ".1e")
        rows.append([
            f"[{capability(case)}](#case-{slug(name)})",
            one_line(case.get("reference", ""), 70),
            f"{error_text(worst)} ({_short(worst['name'], 44)})",
            f"{tol_txt}: {one_line(worst.get('reason', ''), 80)}",
            status,
        ])
    return rows


def _short(s: str, n: int) -> str:
    return s if len(s) <= n else s[: n - 1].rstrip() + "…"


# ------------------------------------------------------------------------ performance

def performance_rows(doc: dict[str, Any]) -> list[list[str]]:
    """Every timing metric (case · quantity · measured · target · met), slowest cases last."""
    rows = []
    for case in cases_of(doc):
        for m in case.get("metrics", []):
            if not is_timing(m):
                continue
            met = m.get("target_met")
            verdict = {True: "met", False: "**over**", None: "n/a"}[met]
            if is_check(m):
                verdict += " (checked)"
            rows.append([case["name"], m["name"], f"{fmt(m.get('value'), '.3g')} s",
                         f"≤ {fmt(m.get('reference_value'), '.3g')} s", verdict])
    return rows


def wall_time_rows(doc: dict[str, Any], n: int = 5) -> list[list[str]]:
    """The ``n`` slowest cases and the total wall time."""
    cs = sorted(cases_of(doc), key=lambda c: -float(c.get("wall_time_s") or 0.0))
    total = sum(float(c.get("wall_time_s") or 0.0) for c in cs)
    rows = [[c["name"], f"{float(c.get('wall_time_s') or 0.0):.1f} s"] for c in cs[:n]]
    rows.append([f"all {len(cs)} cases", f"{total:.0f} s ({total / 60:.1f} min)"])
    return rows


def machine_text(doc: dict[str, Any]) -> str:
    """Cores, BLAS and load average of the run, in one line."""
    m = doc.get("machine") or {}
    if not m:
        return "Machine: not recorded in this results file."

    def load(v: Any) -> str:
        return "n/a" if not v else " / ".join(f"{x:.2f}" for x in v)

    blas = ", ".join(m.get("blas") or []) or "n/a"
    busy = ""
    la = m.get("load_average") or []
    if la and m.get("cores") and la[0] >= 0.5 * m["cores"]:
        busy = " — **the machine was busy**: timings are upper bounds of an idle run"
    return (f"Machine: {m.get('cores', '?')} cores, BLAS {blas}, numba threads "
            f"{m.get('numba_threads', '?')}; load average (1/5/15 min) at the start "
            f"{load(la)}, at the end {load(m.get('load_average_end'))}{busy}.")


# ------------------------------------------------------------- failures, information

def failed_checks(doc: dict[str, Any]) -> list[list[str]]:
    """Every failed check and every errored case: case · metric · error · tolerance · reason."""
    rows = []
    for case in cases_of(doc):
        if case.get("status") != "ok":
            err = (case.get("error") or "").strip().splitlines()
            rows.append([case["name"], "(case raised)", "—", "—",
                         one_line(err[-1] if err else "error", 110)])
        for m in case.get("metrics", []):
            if m.get("passed") is False:
                rows.append([case["name"], m["name"], error_text(m),
                             fmt(m.get("tolerance"), ".1e"), one_line(m.get("reason", ""))])
    return rows


def information_rows(doc: dict[str, Any]) -> list[list[str]]:
    """Studies and information metrics, one line per case with the reason shown once.

    A case's information metrics that share a reason give one line with their count;
    differing reasons are joined (the most common first, at most three).
    """
    rows = []
    for case in cases_of(doc):
        info = [m for m in case.get("metrics", []) if is_information(m)]
        if case.get("study"):
            rows.append([case["name"], "study", str(len(info)),
                         one_line(case.get("description") or "figure/table producer")])
            continue
        if not info:
            continue
        reasons = Counter(one_line(m.get("reason", ""), 80) or "(no reason recorded)"
                          for m in info)
        txt = "; ".join(f"{r}" + (f" (×{k})" if k > 1 and len(reasons) > 1 else "")
                        for r, k in reasons.most_common(3))
        if len(reasons) > 3:
            txt += f"; … {len(reasons) - 3} more"
        rows.append([case["name"], "information", str(len(info)), txt])
    return rows


def missing_reasons(doc: dict[str, Any]) -> list[str]:
    """``case: metric`` of every information metric without a reason (harness gaps)."""
    return [f"{c['name']}: {m['name']}" for c in cases_of(doc) for m in c.get("metrics", [])
            if is_information(m) and not str(m.get("reason", "")).strip()]


# ------------------------------------------------------------------------ mutations

def mutation_rows(mut: dict[str, Any]) -> list[list[str]]:
    """mutation · file · breaks · outcome · caught by · failing metrics."""
    rows = []
    for r in mut.get("records", []):
        outcome = str(r.get("outcome", "?"))
        if outcome != "caught":
            outcome = f"**{outcome.upper()}**"
        mets = list(r.get("failed_metrics") or [])
        mtxt = ", ".join(mets[:3]) + (f", … ({len(mets)})" if len(mets) > 3 else "")
        rows.append([f"`{r.get('name', '?')}`", str(r.get("file", "")),
                     str(r.get("breaks", "")), outcome, str(r.get("caught_by") or "—"), mtxt])
    return rows


def slug(text: str) -> str:
    """An HTML id / Markdown anchor for ``text`` (lower case, dashes)."""
    s = re.sub(r"[^0-9a-zA-Z]+", "-", str(text).lower()).strip("-")
    return s or "section"
