"""Harness and report plumbing: schema, CLI, report files (no physics here)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from benchmarks.registry import CaseResult, Metric, load_cases
from benchmarks.runner import SCHEMA, run
from report.build import build_report


def test_metric_errors_and_verdicts() -> None:
    m = Metric("x", 1.01, 1.0, 0.02)
    assert m.rel_error == pytest.approx(0.01) and m.passed is True
    assert Metric("x", 1.05, 1.0, 0.02).passed is False
    assert Metric("x", 3e-7, 0.0, 1e-6, absolute=True).passed is True
    assert Metric("x", 1.0, 2.0, None).passed is None
    assert Metric("x", float("nan"), 1.0, 0.1).passed is False


def test_registered_cases_are_well_formed() -> None:
    cases = load_cases()
    assert {"jeffery_unbounded", "timestep_convergence"} <= set(cases)
    for c in cases.values():
        assert c.suite in ("quick", "standard", "full") and c.solver and c.reference


def test_run_writes_schema_and_report(tmp_path: Path) -> None:
    doc = run(names=["timestep_convergence"], out=tmp_path, verbose=False)
    data = json.loads((tmp_path / "results.json").read_text())
    assert data["schema"] == SCHEMA == doc["schema"]
    case = data["cases"][0]
    for key in ("name", "suite", "solver", "reference", "params", "metrics", "wall_time_s"):
        assert key in case
    for m in case["metrics"]:
        assert set(m) >= {"name", "value", "reference_value", "rel_error", "tolerance", "passed"}
    md, html = build_report(tmp_path / "results.json", tmp_path / "rep")
    assert "timestep_convergence" in md.read_text()
    assert "data:image/png;base64" in html.read_text()


def test_cli_list_and_unknown_case(capsys: pytest.CaptureFixture[str]) -> None:
    from sdfiber_cli import main

    assert main(["bench", "list"]) == 0
    assert "jeffery_unbounded" in capsys.readouterr().out
    assert main(["bench", "run", "--case", "no_such_case"]) == 2


def test_case_result_defaults() -> None:
    r = CaseResult(metrics=[])
    assert r.params == {} and r.data == {}


def test_failing_metric_fails_the_run(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A case whose metric misses its tolerance makes `sdfiber bench run` exit 1 (issue 7).

    The case is registered only inside this test (and removed afterwards); a passing
    twin shows the exit status depends on the verdict, not on the registration.
    """
    from benchmarks import registry
    from sdfiber_cli import main

    load_cases()

    @registry.register("_test_failing", suite="full", solver="none", reference="1 + 1 = 2")
    def _failing(ctx: registry.RunContext) -> CaseResult:
        return CaseResult(metrics=[Metric("one_plus_one", 3.0, 2.0, 1e-12, reason="exact")])

    @registry.register("_test_passing", suite="full", solver="none", reference="1 + 1 = 2")
    def _passing(ctx: registry.RunContext) -> CaseResult:
        return CaseResult(metrics=[Metric("one_plus_one", 2.0, 2.0, 1e-12, reason="exact")])

    try:
        out = str(tmp_path)
        assert main(["bench", "run", "--case", "_test_passing", "--out", out]) == 0
        capsys.readouterr()
        assert main(["bench", "run", "--case", "_test_failing", "--out", out]) == 1
        tail = capsys.readouterr().out.strip().splitlines()[-1]
        assert "_test_failing: one_plus_one" in tail
    finally:
        registry.CASES.pop("_test_failing", None)
        registry.CASES.pop("_test_passing", None)
