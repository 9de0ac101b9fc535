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


# -- issue 16: checks that count ------------------------------------------------------------


def _with_cases(tmp_path: Path, cases: dict, suite: str = "full") -> dict:
    """Register ``cases`` (name → metrics factory, or (metrics factory, options)) for one run."""
    from benchmarks import registry

    load_cases()
    names = []
    for name, spec in cases.items():
        fn, opts = spec if isinstance(spec, tuple) else (spec, {})

        def case(ctx: registry.RunContext, fn=fn) -> CaseResult:
            return CaseResult(metrics=fn())

        registry.register(name, suite=opts.pop("suite", "full"), solver="none",
                          reference="exact", **opts)(case)
        names.append(name)
    try:
        return run(suite=suite, names=names, out=tmp_path, verbose=False)
    finally:
        for n in names:
            registry.CASES.pop(n, None)


def _status(doc: dict) -> dict[str, str]:
    return {c["name"]: c.get("status") for c in doc["cases"]}


def test_check_rules_are_enforced(tmp_path: Path) -> None:
    """A case without a check, a check without a reason, or a study with a check is a
    case error (which fails the run); a study of information rows and a checked case pass."""
    info = Metric("x", 1.0, 1.0, None, reason="information")
    check = Metric("x", 1.0, 1.0, 1e-9, reason="exact")
    doc = _with_cases(tmp_path, {
        "_t_no_check": lambda: [info],
        "_t_no_reason": lambda: [Metric("x", 1.0, 1.0, 1e-9)],
        "_t_study_checked": (lambda: [check], {"study": True}),
        "_t_study": (lambda: [info], {"study": True}),
        "_t_ok": lambda: [check],
    })
    st = _status(doc)
    assert st["_t_no_check"] == st["_t_no_reason"] == st["_t_study_checked"] == "error"
    assert st["_t_study"] == st["_t_ok"] == "ok"


def test_timing_is_information_outside_perf(tmp_path: Path) -> None:
    """A missed wall-time target never fails quick/standard/full; the perf suite checks it."""
    from benchmarks.registry import timing_metric

    def metrics() -> list[Metric]:
        return [Metric("x", 1.0, 1.0, 1e-9, reason="exact"),
                timing_metric("slow", 10.0, 1.0, reason="target 1 s")]

    doc = _with_cases(tmp_path, {"_t_timed": (metrics, {"perf": True})}, suite="full")
    m = [m for m in doc["cases"][0]["metrics"] if m.get("timing")][0]
    assert m["passed"] is None and m["target_met"] is False
    doc = _with_cases(tmp_path, {"_t_timed": (metrics, {"perf": True})}, suite="perf")
    m = [m for m in doc["cases"][0]["metrics"] if m.get("timing")][0]
    assert m["passed"] is False


def test_claim_metric_fails_when_the_outcome_changes() -> None:
    from benchmarks.registry import claim_metric

    same = claim_metric("pole-vault", "rows", "reproduced", "reproduced", reason="r")
    changed = claim_metric("pole-vault", "rows", "not reproduced", "reproduced", reason="r")
    assert same.passed is True and changed.passed is False and same.kind == "claim"
    with pytest.raises(ValueError):
        claim_metric("no-such-claim", "rows", "reproduced", "reproduced", reason="r")
    with pytest.raises(ValueError):
        claim_metric("pole-vault", "rows", "kind of", "reproduced", reason="r")


def test_stop_on_failure(tmp_path: Path) -> None:
    from benchmarks import registry

    load_cases()
    ran = []

    def make(name: str, ok: bool):
        def case(ctx: registry.RunContext) -> CaseResult:
            ran.append(name)
            return CaseResult(metrics=[Metric("x", 1.0 if ok else 2.0, 1.0, 1e-9, reason="e")])
        return case

    for n, ok in (("_t_a", False), ("_t_b", True)):
        registry.register(n, suite="full", solver="none", reference="exact")(make(n, ok))
    try:
        run(names=["_t_a", "_t_b"], out=tmp_path, verbose=False, stop_on_failure=True)
    finally:
        for n in ("_t_a", "_t_b"):
            registry.CASES.pop(n, None)
    assert ran == ["_t_a"]


def test_statistical_rule_rejects_unusable_error_bars() -> None:
    """Issue 16: an η_r falling 1.30 → 1.10 with σ = 0 once passed a rise check."""
    from benchmarks.stats import MIN_INDEPENDENT, difference_check, mean_check

    def rise(d: float, sigma: float, n: int) -> bool | None:
        return difference_check("rise", d, sigma, n, floor=1e-3, reason="r").passed

    assert rise(0.2, 0.01, 10) is True
    assert rise(-0.2, 0.0, 10) is False          # σ = 0: unusable, fails
    assert rise(0.2, 0.0, 10) is False           # even when the sign is right
    assert rise(0.2, float("nan"), 10) is False
    assert rise(0.2, 0.01, MIN_INDEPENDENT - 1) is False
    assert rise(1e-4, 1e-9, 10) is False         # the floor: 1e-4 < 2 × 1e-3
    assert mean_check("m", 1.0, 0.0, 10, 1.0, 0.01, reason="r").passed is False
    assert mean_check("m", 1.005, 0.01, 10, 1.0, 0.01, reason="r").passed is True


def test_every_registered_case_is_a_check_or_a_study() -> None:
    """The registry's declared kinds are consistent: studies are marked, suites nest."""
    from benchmarks.registry import NESTED, SUITES

    cases = load_cases()
    assert set(NESTED) <= set(SUITES) and "perf" in SUITES
    assert any(c.study for c in cases.values())
    assert any(c.perf for c in cases.values())
    assert not any(c.perf and c.suite == "quick" for c in cases.values()), \
        "timing cases belong to perf (and standard/full), not to the main job"
