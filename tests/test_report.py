"""The report's structure: summary first, the paper side by side, every claim, no
repetition, the size limit, the mutation table (issue 17).

Two inputs, both available on a fresh clone: the synthetic document of
:mod:`report.samples` (cut to a few cases, so that few figures are drawn) and
``tests/data/results_quick_metrics.json.gz``, a real quick-suite results file with the
figure data stripped (its metrics drive the size of ``report.md``).
"""

from __future__ import annotations

import gzip
import json
import re
from pathlib import Path
from typing import Any

import pytest

from report import samples, style
from report.build import build_report, compress_reason, reason_notes, shown_metrics

DATA = Path(__file__).parent / "data" / "results_quick_metrics.json.gz"

#: cases of the synthetic document kept for the structure tests
KEEP = ("jeffery_unbounded", "wall_study", "wall_models", "performance", "broken_case",
        "free_sphere_wall")


def _small_doc() -> dict[str, Any]:
    doc = samples.sample_results()
    doc["cases"] = [c for c in doc["cases"] if c["name"] in KEEP]
    for c in doc["cases"]:
        if c["name"] in ("wall_models", "free_sphere_wall"):
            c["data"] = {}  # their metrics matter here, not their figures (test_figures)
    return doc


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory: pytest.TempPathFactory) -> tuple[str, str, Path]:
    """(report.md, report.html, folder) of the synthetic document, with a mutation table."""
    d = tmp_path_factory.mktemp("synthetic")
    (d / "results.json").write_text(json.dumps(_small_doc()))
    (d / "mutations.json").write_text(json.dumps({
        "schema": "sdfiber.mutations/1", "commit": "abc1234", "created": "2026-01-01",
        "records": [
            {"name": "blake_pair_s3_sign", "file": "sd/farfield/blake.py", "breaks": "Blake s³ "
            "sign",
             "outcome": "caught", "caught_by": "plane_spd", "failed_metrics": ["M sym"]},
            {"name": "ts_scale", "file": "sd/nearfield/sphere_plane.py", "breaks": "Ts × 1.003",
             "outcome": "escaped", "caught_by": None, "failed_metrics": []},
        ]}))
    with style.draft():
        md, ht = build_report(d / "results.json", d / "report")
    return md.read_text(), ht.read_text(), d / "report"


@pytest.fixture(scope="module")
def quick(tmp_path_factory: pytest.TempPathFactory) -> tuple[str, dict[str, Any]]:
    """(report.md, document) of the shipped quick-suite metrics."""
    d = tmp_path_factory.mktemp("quick")
    doc = json.loads(gzip.decompress(DATA.read_bytes()))
    (d / "results.json").write_text(json.dumps(doc))
    md, _ = build_report(d / "results.json", d / "report")
    return md.read_text(), doc


def _pos(md: str, text: str) -> int:
    i = md.find(text)
    assert i >= 0, f"{text!r} not in the report"
    return i


def test_summary_first_then_paper_then_cases(synthetic: tuple[str, str, Path]) -> None:
    md = synthetic[0]
    order = [_pos(md, s) for s in ("## 1. Executive summary", "### Headline accuracy",
                                   "### The paper reproduced", "### Performance",
                                   "### Failed checks", "### Studies and information",
                                   "## 2. The paper, side by side", "### Fig 3:",
                                   "### Fig 10:", "### Claims of the paper",
                                   "## 3. Cases in detail", "## 4. Mutation testing")]
    assert order == sorted(order)
    summary = md[: _pos(md, "## 2. The paper")]
    assert "checks against independent references" in summary
    assert "consistency checks" in summary and "studies" in summary


def test_failures_and_errors_are_listed_with_reasons(synthetic: tuple[str, str, Path]) -> None:
    md = synthetic[0]
    fails = md[_pos(md, "### Failed checks"): _pos(md, "### Studies and information")]
    assert "T(a_r=8)" in fails and "Harris-Pitman r_e is good to 2 %" in fails
    assert "broken_case" in fails and "synthetic failure" in fails
    info = md[_pos(md, "### Studies and information"): _pos(md, "## 2. The paper")]
    assert "wall_study" in info and "study" in info
    assert "(no reason recorded)" in info  # the information metric without a reason


def test_every_claim_has_a_row(synthetic: tuple[str, str, Path], quick: tuple[str, dict]
                               ) -> None:
    for md, doc in ((synthetic[0], _small_doc()), quick):
        table = md[_pos(md, "### Claims of the paper"): _pos(md, "## 3. Cases")]
        for cl in doc["paper_claims"]:
            rows = [ln for ln in table.splitlines() if f"`{cl['id']}`" in ln]
            assert len(rows) == 1, cl["id"]
            cells = rows[0].split(" | ")
            assert cells[-2].strip() and cells[-1].strip(" |"), f"{cl['id']}: no verdict/reason"
            if cl.get("untestable"):
                assert "untestable" in rows[0]


def test_claim_cells_from_claim_metrics(synthetic: tuple[str, str, Path]) -> None:
    md = synthetic[0]
    row = next(ln for ln in md.splitlines() if "`pole-vault`" in ln)
    cells = [c.strip() for c in row.strip("|").split(" | ")]
    assert cells[2] == "reproduced" and cells[3] == "partly reproduced"  # rows | planes
    assert cells[4] == "—"  # periodic planes: no claim metric in the synthetic document
    assert "mixed" in cells[6]


def test_paper_figures_say_which_suite(quick: tuple[str, dict]) -> None:
    md = quick[0]
    paper = md[_pos(md, "## 2. The paper"): _pos(md, "### Claims of the paper")]
    for key in ("Fig 3", "Fig 4", "Fig 5", "Fig 6", "Fig 7", "Fig 8a", "Fig 8b", "Fig 9",
                "Fig 10"):
        assert f"### {key}:" in paper
    from report.paper import SUITE_TIME

    assert "--suite standard" in paper and SUITE_TIME["standard"] in paper and "hours" in paper


def test_shared_reasons_stated_once(quick: tuple[str, dict]) -> None:
    md, doc = quick
    for case in doc["cases"]:
        sec = md[_pos(md, f"### {case['name']} — "):]
        nxt = re.search(r"\n### |\n## ", sec[5:])
        sec = sec[: nxt.start() + 5] if nxt else sec
        labels, _ = reason_notes(shown_metrics(case["metrics"])[0])
        for reason in labels:
            assert sec.count(reason) <= 1, (case["name"], reason[:60])
            assert sec.count(compress_reason(reason, labels)) == 1, (case["name"], reason[:60])


def test_quick_report_size(quick: tuple[str, dict]) -> None:
    size = len(quick[0].encode())
    assert size <= 100 * 1024, f"report.md {size / 1024:.0f} KB > 100 KB"


def test_mutation_table(synthetic: tuple[str, str, Path]) -> None:
    md = synthetic[0]
    mut = md[_pos(md, "## 4. Mutation testing"):]
    assert "1/2 mutations caught" in mut
    assert "`blake_pair_s3_sign`" in mut and "**ESCAPED**" in mut


def test_html_is_one_page(synthetic: tuple[str, str, Path]) -> None:
    _, ht, outdir = synthetic
    assert "<nav>" in ht and "href='#summary'" in ht and "href='#claims'" in ht
    assert ht.count("<details") >= len(KEEP) - 1
    srcs = re.findall(r"<img src='([^']*)'", ht)
    assert srcs and all(s.startswith("data:image/png;base64,") for s in srcs)
    ids = set(re.findall(r"id='([^']+)'", ht))
    for target in re.findall(r"href='#([^']+)'", ht):
        assert target in ids, f"broken link #{target}"
    assert (outdir / "wall_study_theta.png").is_file()
    assert "(figure" not in ht and "(text" not in ht  # no figure or prose failed


def test_missing_results_and_wrong_schema(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="not found"):
        build_report(tmp_path / "none.json", tmp_path / "r")
    (tmp_path / "bad.json").write_text(json.dumps({"schema": "other/1"}))
    with pytest.raises(ValueError, match="schema"):
        build_report(tmp_path / "bad.json", tmp_path / "r")


def test_long_case_tables_keep_failures_and_tightest_checks() -> None:
    """A case with more than MAX_ROWS metrics shows every failure and its tightest checks."""
    from report.build import MAX_ROWS

    ms = [{"name": f"m{i}", "passed": True, "tolerance": 1.0, "signed_error": i / 100}
          for i in range(MAX_ROWS + 20)]
    ms[3] = {"name": "bad", "passed": False, "tolerance": 1.0, "signed_error": 5.0}
    shown, left = shown_metrics(ms)
    names = [m["name"] for m in shown]
    assert len(shown) == MAX_ROWS and left == 20 and "bad" in names
    assert f"m{MAX_ROWS + 19}" in names and "m0" not in names


def test_every_section_text_renders_on_the_sample_data(tmp_path: Path) -> None:
    """A section text that raises is swallowed by the report as "(text … failed …)": run
    every registered text on its case's sample data so such a failure fails here (the
    wall_models claims table once read a key its claims never had)."""
    from report.figures import TEXTS, load_figures

    load_figures()  # imports every plot module, which registers the texts
    ran = 0
    for name, fns in TEXTS.items():
        if name not in samples.SAMPLE_DATA:
            continue
        case = samples.sample_case(name)
        for fn in fns:
            assert isinstance(fn(case), str), f"{name}: {fn.__name__}"
            ran += 1
    assert ran >= 10
