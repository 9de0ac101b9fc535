"""The paper side by side: its figures, which cases give our analogue, and its claims.

:data:`PAPER_FIGURES` lists the paper's result figures (section 3) with what each shows,
the cases whose figures are its analogue and the smallest suite that runs them.
:func:`claims_rows` builds the claims table from the catalog ``paper_claims`` of the
results file and the claim metrics (``kind == "claim"``) of its cases: one row for
**every** claim of the catalog, tested in this run or not.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from report.summary import cases_of, kind, one_line

#: how long each suite takes on two cores (the harness's own estimate, README)
SUITE_TIME = {"quick": "≈ 4 min", "standard": "≈ 25–35 min", "full": "several hours"}
SUITE_CMD = {"quick": "sdfiber bench",
             "standard": "sdfiber bench run --suite standard --out results_std",
             "full": "sdfiber bench run --suite full --out results_full"}


@dataclass(frozen=True)
class PaperFigure:
    """One result figure of the paper and where sdfiber draws its analogue."""

    key: str
    shows: str
    cases: tuple[str, ...]
    suite: str
    quick_note: str = ""


PAPER_FIGURES: tuple[PaperFigure, ...] = (
    PaperFigure("Fig 3", "θ(t) of one fiber near the wall at several L/2l, a_r = 2, 4, 6, 8 "
                "(one panel per a_r), beside Jeffery's orbit", ("wall_study", "wall_models"),
                "standard",
                "the quick suite has the far-field limit only: θ(t) of unbounded chains "
                "against Jeffery + Harris–Pitman (`jeffery_unbounded`)"),
    PaperFigure("Fig 4", "period over Jeffery's against a_r for several L/2l",
                ("wall_study", "wall_models", "periodic_wall_study"), "standard",
                "the quick suite has the far-field limit: the unbounded period against a_r "
                "(Jeffery with the Harris–Pitman and Cox r_e)"),
    PaperFigure("Fig 5", "centroid height y_c(t) (pole vaulting), a_r = 2, 4, 6, 8",
                ("wall_study", "wall_models", "periodic_wall_study"), "standard"),
    PaperFigure("Fig 6", "lift F_y on the wall against θ, several a_r", ("wall_study",),
                "standard"),
    PaperFigure("Fig 7", "torque T_z on the wall against θ, several a_r", ("wall_study",),
                "standard"),
    PaperFigure("Fig 8a", "η_r against θ, one a_r = 4 fiber (dilute)", ("wall_study",),
                "standard"),
    PaperFigure("Fig 8b", "η_r(t) of the dilute a_r = 4 suspension", ("wall_study",
                                                                     "suspension_consistency"),
                "standard"),
    PaperFigure("Fig 9", "η_r(t) of concentrated suspensions at several φ, a_r = 2, 4",
                ("suspension_viscosity_time", "periodic_plane_suspensions"), "standard"),
    PaperFigure("Fig 10", "steady η_r against φ for spheres and fibers a_r = 2, 4",
                ("suspension_viscosity_fraction", "suspension_consistency",
                 "periodic_plane_suspensions"), "standard"),
)

#: which column a claim metric's cell goes to
CELL_COLUMN = {"rows": "rows", "planes": "planes", "plane": "planes",
               "periodic planes": "periodic"}


def claim_metrics(doc: dict[str, Any]) -> dict[str, list[tuple[str, dict[str, Any]]]]:
    """{claim id: [(case name, claim metric), ...]} over the document's cases."""
    out: dict[str, list[tuple[str, dict[str, Any]]]] = {}
    for case in cases_of(doc):
        for m in case.get("metrics", []):
            if kind(m) == "claim" and m.get("claim_id"):
                out.setdefault(m["claim_id"], []).append((case["name"], m))
    return out


def _cell_text(ms: list[dict[str, Any]]) -> str:
    parts = []
    for m in ms:
        label = m["name"].split("[", 1)[-1].rstrip("]")
        label = label.split(",", 1)[1].strip() if "," in label else ""
        found = m.get("value_text") or "?"
        if m.get("passed") is False:
            found = f"**{found}** (recorded: {m.get('reference_text', '?')})"
        parts.append(f"{label + ': ' if label else ''}{found}")
    return "; ".join(parts)


def _verdict(ms: list[dict[str, Any]]) -> str:
    found = {m.get("value_text") for m in ms}
    if any(m.get("passed") is False for m in ms):
        return "**outcome changed**"
    if len(found) == 1:
        return next(iter(found)) or "?"
    order = ("reproduced", "partly reproduced", "not reproduced", "not defined", "not tested")
    tested = [f for f in order if f in found and f not in ("not defined", "not tested")]
    if tested and set(tested) == {"reproduced"}:
        return "reproduced where defined"
    return "mixed: " + ", ".join(f for f in order if f in found)


def claims_rows(doc: dict[str, Any]) -> list[list[str]]:
    """One row per catalog claim: figure · paper says · rows cell · smooth planes · periodic
    planes · other cells · verdict · reason."""
    by = claim_metrics(doc)
    present = {c["name"]: c for c in cases_of(doc)}
    suite = doc.get("suite", "?")
    rows = []
    for cl in doc.get("paper_claims", []):
        cid = cl["id"]
        ms = [m for _, m in by.get(cid, [])]
        cols: dict[str, list[dict[str, Any]]] = {"rows": [], "planes": [], "periodic": [],
                                                 "other": []}
        for m in ms:
            cols[CELL_COLUMN.get(m.get("cell", ""), "other")].append(m)
        other = "; ".join(f"{m.get('cell')}: {m.get('value_text')}" for m in cols["other"])
        head = [cl.get("figure") or "—", f"{cl['text']} `{cid}`"]
        if cl.get("untestable"):
            rows.append(head + ["—", "—", "—", "—", "untestable",
                                one_line(cl["untestable"], 140)])
            continue
        if ms:
            reasons = []
            for m in ms:
                r = one_line(m.get("reason", ""), 120)
                if r and r not in reasons:
                    reasons.append(r)
            rows.append(head + [_cell_text(cols["rows"]) or "—",
                                _cell_text(cols["planes"]) or "—",
                                _cell_text(cols["periodic"]) or "—", other or "—",
                                _verdict(ms), " / ".join(reasons[:2])])
            continue
        ran = [c for c in cl.get("cases", []) if c in present]
        if ran:
            checks = [m for c in ran for m in present[c].get("metrics", [])
                      if m.get("passed") is not None and kind(m) != "claim"]
            npass = sum(m["passed"] is True for m in checks)
            verdict = "checks pass" if checks and npass == len(checks) else (
                f"**{len(checks) - npass} check(s) fail**" if checks else "no check")
            rows.append(head + ["—", "—", "—", ", ".join(f"`{c}`" for c in ran), verdict,
                                f"no claim metric: tested by the checks of "
                                f"{', '.join(ran)} ({npass}/{len(checks)} pass)"])
            continue
        need = cl.get("suite") or "standard"
        rows.append(head + ["—", "—", "—", "—", "not run",
                            f"needs the {need} suite ({SUITE_TIME.get(need, '?')}); this run: "
                            f"{suite}"])
    return rows


def claim_ids_without_metric(doc: dict[str, Any]) -> list[str]:
    """Testable claims whose cases ran in this document but returned no claim metric."""
    by = claim_metrics(doc)
    present = {c["name"] for c in cases_of(doc)}
    return [cl["id"] for cl in doc.get("paper_claims", [])
            if not cl.get("untestable") and cl["id"] not in by
            and any(c in present for c in cl.get("cases", []))]


def figure_status(doc: dict[str, Any], fig: PaperFigure) -> str:
    """Whether this run has the figure's cases, or which suite to run (and how long)."""
    present = {c["name"] for c in cases_of(doc) if c.get("status") == "ok" and c.get("data")}
    have = [c for c in fig.cases if c in present]
    if have:
        return "drawn from " + ", ".join(f"`{c}`" for c in have)
    return f"needs the {fig.suite} suite ({SUITE_TIME[fig.suite]} on two cores)"
