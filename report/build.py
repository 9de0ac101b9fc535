"""Build the validation report (Markdown + self-contained HTML) from results.json.

The report reads only the results file (schema ``sdfiber.bench/1``) and, when there is
one, the mutation table (schema ``sdfiber.mutations/1``).  Its order is a referee's:

1. **Executive summary** (one screen): what sdfiber is validated against, the counts,
   the headline accuracy table, the paper-reproduction table, the consolidated
   performance table with the machine, every failed check, every study and
   information item with its reason.
2. **The paper, side by side**: one section per result figure of the paper (Figs 3–10)
   with our analogue or the suite that draws it, and the table of every claim.
3. **Cases in detail** (collapsible in the HTML): metrics with each shared reason
   shown once, prose, the remaining figures.
4. **Mutation testing** (when a mutation table is found) and harness notes.

Figures are drawn by the functions registered in :mod:`report.figures` (see
:mod:`report.style` for the standards) and embedded in the HTML as base64 PNG, so the
page is one file.  Run as ``python -m report.build --results R --out DIR``.
"""

from __future__ import annotations

import argparse
import base64
import html
import json
import math
import re
from collections import Counter
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

from report import paper, summary  # noqa: E402
from report.figures import PAPER_FIGURE, TEXTS, load_figures  # noqa: E402
from report.style import FORCE_NOTE, PAPER_TIME  # noqa: E402
from report.summary import fmt, slug  # noqa: E402

Block = tuple[str, Any]

#: Reading order of the per-case details: the first SD comparison, the hydrodynamics from
#: two spheres up, periodic sums, solver checks, speed, the FEM and BEM references, the
#: paper's wall cell, smooth planes, and the suspension studies.
SECTION_ORDER = (
    "jeffery_unbounded", "timestep_convergence", "two_sphere", "bispherical", "rigid_doublet",
    "free_pair", "lubrication_floor", "rigidity_", "ewald", "zick_homsy", "monolayer",
    "resistance_spd", "lees_edwards", "performance", "start_up", "fem_", "bem", "sphere_plane",
    "wall_cell", "free_sphere_wall", "wall_", "plane_", "suspension_",
)

VALIDATED_AGAINST = (
    "sdfiber is checked against references it does not produce: closed forms (Jeffery's "
    "orbit with the Harris–Pitman and Cox r_e, Hasimoto's array, Faxén, Einstein), "
    "published tables (Jeffrey & Onishi, Goldman–Cox–Brenner, Wilson, Zick & Homsy), exact "
    "bispherical solutions (two spheres, sphere–plane), a separate 2D finite-element Stokes "
    "solver and a 3D boundary-element solver (`reference/`), and theorems (symmetry, "
    "positive definiteness, observed convergence orders). Tolerances are fixed in advance "
    "with their reasons; *consistency* checks compare sd with itself and are counted apart; "
    "the paper's claims are checks of their recorded outcome.")


def _order(name: str) -> int:
    for i, prefix in enumerate(SECTION_ORDER):
        if name.startswith(prefix):
            return i
    return len(SECTION_ORDER)


# ------------------------------------------------------------------ per-case metric table

def _verdict(m: dict[str, Any]) -> str:
    if summary.is_timing(m) and m.get("passed") is None:
        return {True: "timing: met", False: "timing: **over**"}.get(m.get("target_met"),
                                                                    "timing")
    k = summary.kind(m)
    v = {True: "pass", False: "**FAIL**", None: "info"}[m.get("passed")]
    return f"{v} ({k})" if k != "value" and m.get("passed") is not None else v


def _value(m: dict[str, Any], key: str = "value") -> str:
    txt = m.get("value_text" if key == "value" else "reference_text")
    if txt:
        return str(txt)
    unit = m.get("unit") or ""
    return fmt(m.get(key), ".6g") + (f" {unit}" if unit and unit != "s" else "")


def _reason(m: dict[str, Any]) -> str:
    r = " ".join(str(m.get("reason") or "").split())
    return r or "(no reason recorded by the case)"


def reason_notes(ms: list[dict[str, Any]]) -> tuple[dict[str, str], list[str]]:
    """Shared reasons of a case as labelled notes: ({reason: label}, per-metric text).

    A reason used by two or more metrics becomes a note ``R1``, ``R2`` … stated once; a
    reason that extends a note (note + "; …") shows as ``R1 + …`` (notes too).
    """
    cnt = Counter(_reason(m) for m in ms)
    shared = [r for r, k in cnt.most_common() if k >= 2]
    labels = {r: f"R{i + 1}" for i, r in enumerate(shared)}
    texts = [labels.get(_reason(m)) or compress_reason(_reason(m), labels) for m in ms]
    return labels, texts


def compress_reason(r: str, labels: dict[str, str]) -> str:
    """``r`` with the longest note it extends replaced by the note's label."""
    for base in sorted(labels, key=len, reverse=True):
        if base != r and r.startswith(base) and len(r) > len(base) + 2:
            return f"{labels[base]} + {r[len(base):].lstrip(' ;,.—')}"
    return r


#: most metric rows shown per case: a case with more shows its failures and its tightest
#: checks (largest |error| / tolerance), and says how many passing rows it left out
MAX_ROWS = 16


def _tightness(m: dict[str, Any]) -> float:
    """Sort key: failures first, then checks by |error| / tolerance, information last."""
    if m.get("passed") is False:
        return math.inf
    tol, err = m.get("tolerance"), m.get("signed_error")
    if m.get("passed") is None or tol is None or err is None:
        return -1.0
    return abs(err) / tol if tol > 0 else (math.inf if err else 0.0)


def shown_metrics(ms: list[dict[str, Any]]) -> tuple[list[dict[str, Any]], int]:
    """The metrics a case table shows (at most MAX_ROWS, in their order) and how many
    passing or information rows were left out (every metric stays in results.json)."""
    if len(ms) <= MAX_ROWS:
        return ms, 0
    keep = set(sorted(range(len(ms)), key=lambda i: -_tightness(ms[i]))[:MAX_ROWS])
    keep |= {i for i, m in enumerate(ms) if m.get("passed") is False}
    return [m for i, m in enumerate(ms) if i in keep], len(ms) - len(keep)


def metric_blocks(case: dict[str, Any]) -> list[Block]:
    """The case's metric table, each shared reason stated once above it."""
    ms, left_out = shown_metrics(case.get("metrics", []))
    if not ms:
        return []
    labels, texts = reason_notes(ms)
    blocks: list[Block] = []
    all_same = len(labels) == 1 and all(t == "R1" for t in texts)
    if all_same:
        blocks.append(("p", f"*Reason (all {len(ms)} metrics):* {next(iter(labels))}"))
    elif labels:
        blocks.append(("p", "*Shared reasons:* " + " ".join(
            f"**{lab}** ({sum(t == lab for t in texts)} metrics): "
            f"{compress_reason(r, labels)}" for r, lab in labels.items())))
    head = ["metric", "value", "reference", "error", "tolerance", "verdict"]
    if not all_same:
        head.append("reason")
    rows = []
    for m, rtext in zip(ms, texts, strict=True):
        tol = m.get("tolerance")
        ref = m.get("reference_value")
        err = summary.error_text(m)
        if (m.get("error_kind") == "absolute" and not ref and not m.get("value_text")):
            err = "= value"
        row = [m["name"], _value(m), "—" if ref is None else _value(m, "reference"), err,
               "—" if tol is None else ("exact" if tol == 0 else fmt(tol, ".1e")),
               _verdict(m)]
        if not all_same:
            row.append(rtext)
        rows.append(row)
    blocks.append(("table", (head, rows)))
    if left_out:
        blocks.append(("p", f"*{left_out} further rows (passing checks with more margin, or "
                            "information) are left out here; every metric is in "
                            "`results.json`.*"))
    return blocks


# ------------------------------------------------------------------------- the document

def _draw(doc: dict[str, Any], outdir: Path) -> tuple[dict[str, list[Block]],
                                                       dict[str, list[Block]]]:
    """Draw every figure: ({paper figure: blocks}, {case: blocks}) (failures as text)."""
    figs = load_figures()
    by_paper: dict[str, list[Block]] = {}
    by_case: dict[str, list[Block]] = {}
    for c in summary.cases_of(doc):
        if c.get("status") != "ok" or not c.get("data"):
            continue
        for fn in figs.get(c["name"], []):
            where = PAPER_FIGURE.get(fn)
            dest = by_paper.setdefault(where, []) if where else by_case.setdefault(c["name"], [])
            try:
                out = fn(c, outdir)
            except Exception as exc:  # a broken figure must not lose the report
                dest.append(("p", f"(figure `{fn.__name__}` of `{c['name']}` failed: "
                                  f"{type(exc).__name__}: {exc})"))
                continue
            for fname, caption in out:
                dest.append(("fig", (fname, f"{caption} [`{c['name']}`]")))
    return by_paper, by_case


def _summary_blocks(doc: dict[str, Any], by_paper: dict[str, list[Block]]) -> list[Block]:
    b: list[Block] = [("h2", ("summary", "1. Executive summary"))]
    b.append(("p", VALIDATED_AGAINST))
    b.append(("p", summary.counts_line(doc)))
    b.append(("h3", ("headline", "Headline accuracy (tightest check of each case)")))
    b.append(("table", (["capability", "reference", "measured error (metric)",
                         "tolerance: reason", "status"], summary.headline_rows(doc))))
    b.append(("h3", ("paper-table", "The paper reproduced")))
    rows = []
    verdict_of = {r[1].rsplit("`", 2)[-2]: r[-2] for r in paper.claims_rows(doc)}
    for f in paper.PAPER_FIGURES:
        cl = [c for c in doc.get("paper_claims", []) if f.key in _figs_of(c)]
        verdicts = Counter(re.sub(r"\*", "", verdict_of.get(c["id"], "?")) for c in cl)
        vt = ", ".join(f"{k} ×{v}" for k, v in verdicts.most_common()) or "—"
        status = paper.figure_status(doc, f)
        if by_paper.get(f.key) and "needs" in status:
            status = f"far-field limit drawn; near the wall it {status}"
        rows.append([f"[{f.key}](#{slug(f.key)})", f.shows, status, vt])
    b.append(("table", (["paper", "shows", "this run", "its claims (verdicts)"], rows)))
    b.append(("h3", ("performance", "Performance")))
    b.append(("p", summary.machine_text(doc) + " Timings are **information** outside "
                   "`sdfiber bench run --suite perf` (a busy machine never fails a correct "
                   "run); the perf suite checks the targets on an idle machine."))
    perf = summary.performance_rows(doc)
    if perf:
        b.append(("table", (["case", "timing", "measured", "target", "target"], perf)))
    else:
        b.append(("p", "No timing metrics in this run (the perf cases are in `--suite perf`, "
                       "`standard` and `full`)."))
    b.append(("table", (["slowest cases", "wall time"], summary.wall_time_rows(doc))))
    b.append(("h3", ("failures", "Failed checks")))
    fails = summary.failed_checks(doc)
    if fails:
        b.append(("table", (["case", "metric", "error", "tolerance", "reason"], fails)))
    else:
        b.append(("p", "None: every check passed and every case ran."))
    b.append(("h3", ("information", "Studies and information (no verdict)")))
    b.append(("table", (["case", "kind", "metrics", "reason (each shared reason once)"],
                        summary.information_rows(doc))))
    return b


def _figs_of(claim: dict[str, Any]) -> set[str]:
    """Paper figure keys a catalog claim rests on (``"Figs 3-4"`` → Fig 3, Fig 4)."""
    f = str(claim.get("figure") or "")
    nums = re.findall(r"\d+[ab]?", f)
    out = {f"Fig {n}" for n in nums}
    if "Fig 5d" in out:
        out.add("Fig 5")
    if "Fig 8" in out:  # a bare "Fig 8" means both panels
        out |= {"Fig 8a", "Fig 8b"}
    return out


def _paper_blocks(doc: dict[str, Any], by_paper: dict[str, list[Block]]) -> list[Block]:
    b: list[Block] = [("h2", ("paper", "2. The paper, side by side"))]
    b.append(("p", f"Units. Ours: a = μ = 1, time in 1/γ̇ with γ̇ = 2U/H the nominal shear "
                   f"rate of the walls; the paper's time is {PAPER_TIME}. Forces and torques: "
                   f"{FORCE_NOTE}. Figures of the standard suite use the run's actual L/2l "
                   "(far positions are capped at mid-gap, L = H/2)."))
    need = sorted({f.suite for f in paper.PAPER_FIGURES
                   if not any(c in {x['name'] for x in summary.cases_of(doc)} for c in f.cases)})
    if need:
        b.append(("p", "**This run does not draw every figure of the paper.** " + "; ".join(
            f"`{paper.SUITE_CMD[s]}` ({paper.SUITE_TIME[s]} on two cores)" for s in need)
            + f" draws the wall study and suspension figures; `{paper.SUITE_CMD['full']}` "
            f"({paper.SUITE_TIME['full']}) adds a_r = 2, 6, 8 and all L/2l. Then "
            "`sdfiber report --results DIR/results.json --out DIR/report`."))
    for f in paper.PAPER_FIGURES:
        b.append(("h3", (slug(f.key), f"{f.key}: {f.shows}")))
        figs = by_paper.get(f.key, [])
        status = paper.figure_status(doc, f)
        if not figs:
            b.append(("p", f"*Not drawn in this run:* {status}."))
        else:
            note = f" Meanwhile {f.quick_note}." if f.quick_note and "needs" in status else ""
            b.append(("p", f"*Ours:* {status}.{note}"))
        b += figs
    from report.plots.periodic_planes import recommendation

    three = next((c["data"].get("three_cell") for c in summary.cases_of(doc)
                  if c["name"] == "periodic_plane_suspensions" and c.get("data")), None)
    b.append(("h3", ("which-cell", "Which cell to use")))
    b.append(("p", recommendation(three)))
    b.append(("h3", ("claims", "Claims of the paper's section 3 and conclusions")))
    b.append(("p", "Every claim of the catalog (`benchmarks/claims.py`), one row each. Cells: "
                   "*rows* = the paper's wall cell (rows of fixed spheres), *smooth planes* = "
                   "`sd.Walls(model='plane')` (isolated), *periodic planes* = "
                   "`sd.Walls(model='plane', length=Lx, depth=Lz)`, other = bulk or "
                   "unbounded. A claim's metric checks the outcome recorded for it, so a "
                   "change of outcome fails the run."))
    b.append(("table", (["fig", "paper says (id)", "rows cell", "smooth planes",
                         "periodic planes", "other",
                         "verdict", "reason"], paper.claims_rows(doc))))
    return b


def _case_blocks(doc: dict[str, Any], by_case: dict[str, list[Block]]) -> list[Block]:
    b: list[Block] = [("h2", ("cases", "3. Cases in detail"))]
    b.append(("p", "Errors are signed: (value − reference)/|reference| unless marked abs "
                   "(absolute) or given as a bound. ″ = the reason stated above the table. "
                   "Units: a = μ = 1, times in 1/γ̇ (CONVENTIONS.md)."))
    for c in sorted(summary.cases_of(doc), key=lambda c: _order(c["name"])):
        ms = c.get("metrics", [])
        checks = [m for m in ms if summary.is_check(m)]
        failed = sum(m["passed"] is False for m in checks)
        tag = ("ERROR" if c.get("status") != "ok" else "study" if c.get("study") else
               f"{len(checks) - failed}/{len(checks)} checks pass" + (" — FAIL" if failed
                                                                     else ""))
        b.append(("case_start", (f"case-{slug(c['name'])}", c["name"], tag,
                                 bool(failed) or c.get("status") != "ok")))
        desc = " ".join(str(c.get("description") or "").split())
        b.append(("p", f"{desc} *Solver:* {c.get('solver', '?')}. *Reference:* "
                       f"{c.get('reference', '?')}. *Suite:* {c.get('suite', '?')}"
                       f"{', perf' if c.get('perf') else ''}; wall time "
                       f"{float(c.get('wall_time_s') or 0):.1f} s."))
        if c.get("status") != "ok":
            b.append(("pre", c.get("error", "")))
            b.append(("case_end", None))
            continue
        if c.get("params"):
            b.append(("p", "*Parameters:* " + ", ".join(f"{k} = {v}" for k, v in
                                                       c["params"].items())))
        b += metric_blocks(c)
        for fn in TEXTS.get(c["name"], []) if c.get("data") else []:
            try:
                b.append(("md", fn(c)))
            except Exception as exc:  # prose needs data only the standard suite has
                b.append(("p", f"(text `{fn.__name__}` failed: {type(exc).__name__}: {exc})"))
        b += by_case.get(c["name"], [])
        b.append(("case_end", None))
    return b


def _tail_blocks(doc: dict[str, Any], mut: dict[str, Any] | None,
                 mut_path: Path | None) -> list[Block]:
    b: list[Block] = []
    b.append(("h2", ("mutations", "4. Mutation testing")))
    if mut is None:
        b.append(("p", "No mutation table found (`mutations.json` next to results.json or in "
                       "`results/mutations/`). `sdfiber bench mutate --out DIR` writes one: "
                       "each named one-line mutation of the physics code must be caught by "
                       "the quick suite."))
    else:
        recs = mut.get("records", [])
        caught = sum(r.get("outcome") == "caught" for r in recs)
        b.append(("p", f"`{mut_path}` (commit {mut.get('commit', '?')}, "
                       f"{mut.get('created', mut.get('date', '?'))}): **{caught}/{len(recs)} "
                       "mutations caught** by the quick suite."))
        b.append(("table", (["mutation", "file", "breaks", "outcome", "first catching case",
                             "failing metrics"], summary.mutation_rows(mut))))
    notes = []
    miss = summary.missing_reasons(doc)
    if miss:
        notes.append(f"{len(miss)} information metric(s) carry no reason (the report says "
                     f"so in their row): {', '.join(miss[:6])}"
                     + (f", … ({len(miss)})" if len(miss) > 6 else "") + ".")
    nometric = paper.claim_ids_without_metric(doc)
    if nometric:
        notes.append("Claims whose cases ran but returned no claim metric (their verdict "
                     "rests on the cases' checks): " + ", ".join(f"`{c}`" for c in nometric)
                     + ".")
    if notes:
        b.append(("h2", ("notes", "5. Harness notes")))
        for n in notes:
            b.append(("p", n))
    return b


def _blocks(doc: dict[str, Any], outdir: Path, mut: dict[str, Any] | None = None,
            mut_path: Path | None = None) -> list[Block]:
    by_paper, by_case = _draw(doc, outdir)
    head: list[Block] = [
        ("h1", "sdfiber validation report"),
        ("p", f"Results `{doc.get('schema')}` of sdfiber {doc.get('version')}, suite "
              f"**{doc.get('suite', '?')}**, created {doc.get('created')}."),
        ("toc", None),
    ]
    return (head + _summary_blocks(doc, by_paper) + _paper_blocks(doc, by_paper)
            + _case_blocks(doc, by_case) + _tail_blocks(doc, mut, mut_path))


# ------------------------------------------------------------------------------ Markdown

def _md_cell(x: Any) -> str:
    return " ".join(str(x).split()).replace("|", "\\|")


def _md(blocks: list[Block]) -> str:
    out: list[str] = []
    heads = [v for k, v in blocks if k == "h2"]
    for kind, val in blocks:
        if kind == "h1":
            out.append(f"# {val}\n")
        elif kind == "toc":
            out.append("Contents: " + " · ".join(f"[{t}](#{i})" for i, t in heads) + "\n")
        elif kind in ("h2", "h3"):
            i, t = val
            out.append(f"<a id=\"{i}\"></a>\n\n{'#' * int(kind[1])} {t}\n")
        elif kind == "case_start":
            i, name, tag, _ = val
            out.append(f"<a id=\"{i}\"></a>\n\n### {name} — {tag}\n")
        elif kind == "case_end":
            continue
        elif kind in ("p", "md"):
            out.append(f"{val}\n")
        elif kind == "pre":
            out.append(f"```\n{val}\n```\n")
        elif kind == "table":
            head, rows = val
            if not rows:
                out.append("(none)\n")
                continue
            out.append("| " + " | ".join(head) + " |")
            out.append("|" + "---|" * len(head))
            for r in rows:
                out.append("| " + " | ".join(_md_cell(x) for x in r) + " |")
            out.append("")
        elif kind == "fig":
            fname, caption = val
            out.append(f"![{_md_cell(caption)[:120]}]({fname})\n\n*{caption}*\n")
    return "\n".join(out)


# ---------------------------------------------------------------------------------- HTML

def _inline_md(s: str) -> str:
    """Minimal inline Markdown (bold, italics, code, links) for the HTML page."""
    s = html.escape(str(s), quote=False)
    s = re.sub(r"`(.+?)`", r"<code>\1</code>", s)
    s = re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", s)
    s = re.sub(r"(?<![\w*])\*(?!\s)(.+?)(?<!\s)\*(?![\w*])", r"<i>\1</i>", s)
    s = re.sub(r"\[([^\]]+)\]\((#[\w-]+)\)", r"<a href='\2'>\1</a>", s)
    return s


def _md_block_html(text: str) -> str:
    """A prose block that may hold Markdown tables and paragraphs."""
    out = []
    for para in str(text).split("\n\n"):
        lines = [ln for ln in para.strip().splitlines() if ln.strip()]
        if len(lines) >= 2 and all(ln.strip().startswith("|") for ln in lines):
            cells = [[c.strip() for c in ln.strip().strip("|").split("|")] for ln in lines]
            rows = [r for r in cells if not all(set(c) <= set("-: ") for c in r)]
            t = ["<table><tr>" + "".join(f"<th>{_inline_md(h)}</th>" for h in rows[0])
                 + "</tr>"]
            t += ["<tr>" + "".join(f"<td>{_inline_md(c)}</td>" for c in r) + "</tr>"
                  for r in rows[1:]]
            out.append("".join(t) + "</table>")
        elif lines:
            out.append(f"<p>{_inline_md(' '.join(lines))}</p>")
    return "\n".join(out)


STYLE = (
    "body{font-family:system-ui,sans-serif;margin:0;line-height:1.35;font-size:14px}"
    "nav{position:fixed;top:0;left:0;width:190px;height:100%;overflow:auto;background:#f4f4f4;"
    "padding:8px;box-sizing:border-box;font-size:12px;border-right:1px solid #ddd}"
    "nav a{display:block;color:#124;text-decoration:none;padding:1px 0}nav a.h3{padding-left:10px}"
    "main{margin-left:200px;max-width:1150px;padding:0 14px}"
    "h1{font-size:20px;margin:8px 0 2px}h2{font-size:17px;border-bottom:1px solid #ccc;"
    "margin-top:22px}h3{font-size:14px;margin:12px 0 4px}"
    "table{border-collapse:collapse;margin:6px 0;font-size:12px}"
    "td,th{border:1px solid #bbb;padding:2px 5px;text-align:left;vertical-align:top}"
    "th{background:#eee}td.fail{background:#fdd}img{max-width:100%}"
    "figure{margin:8px 0}figcaption{font-style:italic;font-size:12px}"
    "details{border:1px solid #ddd;margin:4px 0;padding:2px 8px}"
    "summary{cursor:pointer;font-weight:600}summary.fail{color:#a00}"
    "p{margin:5px 0}pre{background:#f6f6f6;padding:6px;overflow:auto}"
)

SCRIPT = (
    "function openHash(){var e=document.getElementById(location.hash.slice(1));"
    "if(e&&e.tagName==='DETAILS'){e.open=true;e.scrollIntoView();}}"
    "window.addEventListener('hashchange',openHash);window.addEventListener('load',openHash);"
)


def _html(blocks: list[Block], outdir: Path) -> str:
    body: list[str] = []
    nav: list[str] = []
    for kind, val in blocks:
        if kind == "h1":
            body.append(f"<h1>{html.escape(val)}</h1>")
        elif kind == "toc":
            continue
        elif kind in ("h2", "h3"):
            i, t = val
            body.append(f"<{kind} id='{i}'>{_inline_md(t)}</{kind}>")
            if kind == "h2" or i.startswith("fig-") or i == "claims":
                label = t.split(":")[0] if kind == "h3" else t
                nav.append(f"<a class='{kind}' href='#{i}'>{html.escape(label)}</a>")
        elif kind == "case_start":
            i, name, tag, bad = val
            cls = " class='fail'" if bad else ""
            body.append(f"<details id='{i}'><summary{cls}>{html.escape(name)} — "
                        f"{html.escape(tag)}</summary>")
        elif kind == "case_end":
            body.append("</details>")
        elif kind == "p":
            body.append(f"<p>{_inline_md(val)}</p>")
        elif kind == "md":
            body.append(_md_block_html(val))
        elif kind == "pre":
            body.append(f"<pre>{html.escape(val)}</pre>")
        elif kind == "table":
            head, rows = val
            t = ["<table><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in head) + "</tr>"]
            for r in rows:
                cells = []
                for x in r:
                    cls = " class='fail'" if re.search(r"FAIL|ERROR|\*\*over|ESCAPED|changed",
                                                       str(x)) else ""
                    cells.append(f"<td{cls}>{_inline_md(str(x))}</td>")
                t.append("<tr>" + "".join(cells) + "</tr>")
            t.append("</table>")
            body.append("".join(t))
        elif kind == "fig":
            fname, caption = val
            data = base64.b64encode((outdir / fname).read_bytes()).decode()
            body.append(
                f"<figure><img src='data:image/png;base64,{data}' "
                f"alt='{html.escape(caption, quote=True)}'>"
                f"<figcaption>{_inline_md(caption)}</figcaption></figure>"
            )
    return (
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
        "<meta name='viewport' content='width=device-width'><title>sdfiber validation report"
        f"</title><style>{STYLE}</style><script>{SCRIPT}</script></head><body>"
        "<nav><b>Contents</b>" + "".join(nav) + "</nav><main>" + "\n".join(body)
        + "</main></body></html>"
    )


# ------------------------------------------------------------------------------- entry

def find_mutations(results: Path) -> Path | None:
    """``mutations.json`` next to ``results`` or in ``results/mutations/`` (None if neither)."""
    for p in (results.parent / "mutations.json", Path("results") / "mutations" /
              "mutations.json", results.parent / "mutations" / "mutations.json"):
        if p.is_file():
            return p
    return None


def _load_mutations(path: Path | None) -> dict[str, Any] | None:
    if path is None:
        return None
    doc = json.loads(Path(path).read_text())
    if doc.get("schema") != "sdfiber.mutations/1":
        raise ValueError(f"{path}: schema {doc.get('schema')!r} is not 'sdfiber.mutations/1'")
    return doc


def build_report(
    results: str | Path = "results/results.json", out: str | Path = "results/report",
    mutations: str | Path | None = None,
) -> tuple[Path, Path]:
    """Write ``report.md``, ``report.html`` and the PNG figures into ``out``.

    ``mutations``: a ``sdfiber.mutations/1`` file; by default ``mutations.json`` next to
    ``results`` or in ``results/mutations/`` is used when present.
    """
    rpath = Path(results)
    if not rpath.is_file():
        raise ValueError(
            f"results file {rpath} not found; run `sdfiber bench run --out DIR` first"
        )
    doc = json.loads(rpath.read_text())
    if doc.get("schema") != "sdfiber.bench/1":
        raise ValueError(f"{rpath}: schema {doc.get('schema')!r} is not 'sdfiber.bench/1'")
    mpath = Path(mutations) if mutations is not None else find_mutations(rpath)
    mut = _load_mutations(mpath)
    outdir = Path(out)
    outdir.mkdir(parents=True, exist_ok=True)
    blocks = _blocks(doc, outdir, mut, mpath)
    md = outdir / "report.md"
    md.write_text(_md(blocks))
    ht = outdir / "report.html"
    ht.write_text(_html(blocks, outdir))
    return md, ht


def main(argv: list[str] | None = None) -> int:
    """``python -m report.build --results R --out DIR [--mutations M]``."""
    p = argparse.ArgumentParser(prog="python -m report.build", description=__doc__.split(
        "\n")[0])
    p.add_argument("--results", default="results/results.json")
    p.add_argument("--out", default="results/report")
    p.add_argument("--mutations", default=None, help="sdfiber.mutations/1 file (default: "
                   "mutations.json next to the results or in results/mutations/)")
    a = p.parse_args(argv)
    try:
        md, ht = build_report(a.results, a.out, a.mutations)
    except ValueError as exc:
        print(f"report: {exc}")
        return 2
    print(f"wrote {md} ({md.stat().st_size / 1024:.0f} KB) and {ht}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
