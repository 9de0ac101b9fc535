"""Registry of named benchmark cases.

A *case* runs one solver configuration, compares named quantities with an
independent reference and states the tolerance with the reason for it.  Cases
live in ``benchmarks/cases/*.py`` and register themselves with :func:`register`::

    @register(
        "jeffery_unbounded",
        suite="quick",
        solver="sd (far-field FTS, unbounded)",
        reference="Jeffery (1922) eq 3 with Harris & Pitman (1975) r_e",
        description="rotation period of sphere chains, a_r = 2..8",
    )
    def jeffery_unbounded(ctx: RunContext) -> CaseResult:
        ...
        return CaseResult(metrics=[Metric("T(a_r=2)", T, T_ref, tolerance=0.02,
                                          reason="...")], params={...}, data={...})

``suite`` is the smallest suite a case belongs to; the suites nest,
``quick`` ⊂ ``standard`` ⊂ ``full``: a ``"quick"`` case runs in all three, a
``"standard"`` case in standard and full, a ``"full"`` case only in full.  The
``perf`` suite is separate: it runs the cases registered with ``perf=True``
(timing cases) and is the only suite in which a timing metric
(``Metric(..., timing=True)``) is checked against its target — elsewhere a
timing is a measurement, shown with its target, and a busy machine never fails
a correct run (run ``--suite perf`` on an idle machine).  ``ctx.suite`` tells
the case which suite is running so it may use a finer resolution in the full
suite.

Every case either returns at least one *checked* metric (a tolerance fixed in
advance, with its reason; timings do not count) or is registered as a study
(``study=True``: a figure/table producer whose metrics are all information).
A perf case may hold timings only (their targets are its checks, in the perf
suite).  The runner enforces this: a non-study case without a check, a check
without a reason, or a study with a check is a case error, which fails the run.

``data`` carries arrays (as lists) for the
report's figures; it is written to ``results.json`` under the case.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

SUITES = ("quick", "standard", "full", "perf")

#: The nested suites, smallest first (``perf`` is separate).
NESTED = ("quick", "standard", "full")

#: Outcomes a paper claim can have (see :func:`claim_metric`).
CLAIM_OUTCOMES = ("reproduced", "partly reproduced", "not reproduced", "not defined",
                  "not tested")


@dataclass
class Metric:
    """One compared quantity.

    ``tolerance`` bounds ``rel_error``: the relative error
    ``|value - reference_value| / |reference_value|``, or the absolute error
    ``|value - reference_value|`` when ``absolute=True`` (used where the
    reference value is zero, e.g. a symmetry residual).  ``reason`` says why
    the tolerance is what it is.  ``passed`` is ``None`` for informational
    metrics (``tolerance=None``).  ``bound=True`` makes the reference an upper
    bound (e.g. a time target): passed iff value ≤ reference · (1 + tolerance).
    ``timing=True`` marks a wall-time target: checked only in the ``perf``
    suite, information (with its target) elsewhere.  ``kind`` is ``"claim"``
    for a paper claim's recorded outcome (:func:`claim_metric`),
    ``"consistency"`` for a check of sd against sd (e.g. far from the walls
    against sd's own unbounded result: it can fail, but it is no independent
    validation and is counted apart), else ``"value"``;
    ``value_text``/``reference_text`` are what the report shows for coded values.
    """

    name: str
    value: float
    reference_value: float
    tolerance: float | None
    reason: str = ""
    absolute: bool = False
    unit: str = ""
    bound: bool = False
    timing: bool = False
    kind: str = "value"
    value_text: str = ""
    reference_text: str = ""
    claim_id: str = ""
    cell: str = ""

    @property
    def error(self) -> float:
        """Signed deviation ``value - reference_value`` (relative unless absolute)."""
        d = self.value - self.reference_value
        if self.absolute or self.reference_value == 0.0:
            return d
        return d / abs(self.reference_value)

    @property
    def rel_error(self) -> float:
        """Unsigned error compared with the tolerance."""
        return abs(self.error)

    @property
    def passed(self) -> bool | None:
        """Whether the error is within tolerance (``None`` when informational)."""
        if self.tolerance is None:
            return None
        if self.bound:
            return bool(self.value <= self.reference_value * (1.0 + self.tolerance))
        return bool(math.isfinite(self.rel_error) and self.rel_error <= self.tolerance)

    @property
    def is_check(self) -> bool:
        """A metric that can fail outside the perf suite (a tolerance, not a timing)."""
        return self.tolerance is not None and not self.timing

    def to_json(self, check_timing: bool = False) -> dict[str, Any]:
        """Schema ``sdfiber.bench/1`` metric record (plus a few added keys).

        A timing metric's ``passed`` is ``None`` unless ``check_timing`` (the perf
        suite); its would-be verdict is kept as ``target_met``.
        """
        passed = self.passed
        rec_timing: dict[str, Any] = {}
        if self.timing:
            rec_timing = {"timing": True, "target_met": passed}
            if not check_timing:
                passed = None
        return {
            "name": self.name,
            "value": float(self.value),
            "reference_value": float(self.reference_value),
            "rel_error": float(self.rel_error),
            "tolerance": None if self.tolerance is None else float(self.tolerance),
            "passed": passed,
            **rec_timing,
            "kind": self.kind,
            **({"value_text": self.value_text} if self.value_text else {}),
            **({"reference_text": self.reference_text} if self.reference_text else {}),
            **({"claim_id": self.claim_id, "cell": self.cell} if self.claim_id else {}),
            "signed_error": float(self.error),
            "error_kind": "upper bound"
            if self.bound
            else ("absolute" if (self.absolute or self.reference_value == 0.0) else "relative"),
            "reason": self.reason,
            "unit": self.unit,
        }


@dataclass
class CaseResult:
    """What a case returns: compared metrics, the parameters used, figure data."""

    metrics: list[Metric]
    params: dict[str, Any] = field(default_factory=dict)
    data: dict[str, Any] = field(default_factory=dict)


@dataclass
class RunContext:
    """Passed to every case: which suite runs, and a progress printer."""

    suite: str = "quick"
    verbose: bool = True

    def progress(self, msg: str) -> None:
        """Print a progress line (long cases call this between steps)."""
        if self.verbose:
            print(f"    .. {msg}", flush=True)


@dataclass
class Case:
    """A named benchmark case (see the module docstring)."""

    name: str
    suite: str
    solver: str
    reference: str
    description: str
    run: Callable[[RunContext], CaseResult]
    study: bool = False
    perf: bool = False

    def in_suite(self, suite: str) -> bool:
        """True if this case runs in ``suite`` (quick ⊂ standard ⊂ full; perf = ``perf`` cases)."""
        if suite == "perf":
            return self.perf
        return NESTED.index(self.suite) <= NESTED.index(suite)


CASES: dict[str, Case] = {}


def best_time(fn: Callable[[], object], repeat: int = 3) -> float:
    """Best wall time of ``repeat`` calls of ``fn`` (the harness's timing rule)."""
    import time

    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def register(
    name: str, *, suite: str, solver: str, reference: str, description: str = "",
    study: bool = False, perf: bool = False,
) -> Callable[[Callable[[RunContext], CaseResult]], Callable[[RunContext], CaseResult]]:
    """Decorator registering a case function under ``name``.

    ``suite``: the smallest of :data:`NESTED` the case runs in; ``study``: a
    figure/table producer without checks; ``perf``: also in the perf suite.
    """
    if suite not in NESTED:
        raise ValueError(f"suite must be one of {NESTED}, got {suite!r}")

    def deco(fn: Callable[[RunContext], CaseResult]) -> Callable[[RunContext], CaseResult]:
        if name in CASES:
            raise ValueError(f"benchmark case {name!r} registered twice")
        CASES[name] = Case(name, suite, solver, reference, description or (fn.__doc__ or ""), fn,
                           study=study, perf=perf)
        return fn

    return deco


def load_cases() -> dict[str, Case]:
    """Import every case module and return the registry."""
    from benchmarks import cases  # noqa: F401  (imports register the cases)

    return CASES


def claim_metric(claim_id: str, cell: str, found: str, recorded: str | None, reason: str,
                 detail: str = "", label: str = "") -> Metric:
    """A paper claim (``benchmarks.claims`` id) as a check of its recorded outcome.

    ``cell``: where it was measured (``"rows"``, ``"planes"``, ``"bulk"``,
    ``"unbounded"`` …); ``found`` the outcome this run measured, ``recorded`` the
    outcome the case records (both from :data:`CLAIM_OUTCOMES`); ``reason`` why it
    is recorded so (the measured cause when not reproduced); ``detail`` the
    numbers behind ``found``; ``label`` qualifies the name (e.g. ``"a_r=4"``).
    The metric fails when the measured outcome changes:
    a change must be re-argued in the commit.  ``recorded=None``: no outcome is recorded
    for this cell yet, and the metric is information (no verdict).
    """
    from benchmarks.claims import CLAIM_IDS

    if claim_id not in CLAIM_IDS:
        raise ValueError(f"claim_metric: unknown claim id {claim_id!r} (benchmarks/claims.py)")
    for arg, v in (("found", found), ("recorded", recorded)):
        if v not in CLAIM_OUTCOMES and not (arg == "recorded" and v is None):
            raise ValueError(f"claim_metric: {arg}={v!r} is not one of {CLAIM_OUTCOMES}")
    ref = found if recorded is None else recorded
    m = Metric(f"claim {claim_id} [{cell}{', ' + label if label else ''}]",
               float(CLAIM_OUTCOMES.index(found)),
               float(CLAIM_OUTCOMES.index(ref)), None if recorded is None else 0.0,
               reason=f"{reason}{' — ' + detail if detail else ''}", absolute=True,
               kind="claim", value_text=found, reference_text=recorded or "not recorded")
    m.claim_id, m.cell = claim_id, cell
    return m


def info_metric(name: str, value: float, reference: float = 0.0, *, reason: str,
                absolute: bool = False, **kw: Any) -> Metric:
    """An information metric (no tolerance: it cannot fail): ``value`` beside ``reference``
    with the reason saying why it is shown ("information: " is prefixed when missing)."""
    if not reason.lower().startswith(("information", "informational")):
        reason = "information: " + reason
    return Metric(name, value, reference, None, absolute=absolute, reason=reason, **kw)


def timing_metric(name: str, value: float, target: float, reason: str) -> Metric:
    """A wall-time ``value`` (s) against an upper ``target`` (checked in the perf suite only)."""
    return Metric(name, value, target, 0.0, bound=True, unit="s", timing=True, reason=reason)


def case_problems(case: Case, metrics: list[Metric]) -> list[str]:
    """What makes a case's result unacceptable under the check rules (module docstring)."""
    out = []
    checks = [m for m in metrics if m.is_check]
    if case.perf and any(m.timing for m in metrics):
        checks = checks or [m for m in metrics if m.timing]  # a perf case's check: its target
    if case.study and checks:
        out.append(f"study {case.name!r} returned checked metrics "
                   f"{[m.name for m in checks][:3]}: register it as a check or drop tolerances")
    if not case.study and not checks:
        out.append(f"case {case.name!r} has no checked metric: add a check against an "
                   "independent reference, or register it with study=True")
    out += [f"checked metric {m.name!r} has no reason for its tolerance"
            for m in checks if not m.reason.strip()]
    return out
