"""Run benchmark cases, print the comparison table, write ``results.json``.

Results schema ``sdfiber.bench/1`` (a contract: the report and outside tools
read it)::

    {"schema": "sdfiber.bench/1", "created": ISO-8601, "version": str,
     "cases": [{"name", "suite", "solver", "reference", "params": {},
                "metrics": [{"name", "value", "reference_value", "rel_error",
                             "tolerance", "passed", ...}],
                "wall_time_s", ...}]}

Added keys (allowed by the schema): ``description``, ``status``
("ok"/"error"), ``error`` (traceback text), ``data`` (figure arrays), ``study``
(a figure/table producer without checks), ``perf`` (a timing case), ``n_checks``;
metric ``signed_error``/``error_kind``/``reason``/``unit``/``kind`` ("value" or
"claim")/``value_text``/``reference_text``, and for timings ``timing: true`` with
``target_met`` (``passed`` is null outside the perf suite).  Top level:
``machine`` (cores, load average before and after, BLAS, numba threads),
``paper_claims`` (the catalog of :mod:`benchmarks.claims`; claim metrics carry
``claim_id`` and ``cell``), ``stopped_at`` (``--stop-on-failure``).  The file is rewritten
after every case, so an interrupted run keeps what finished.
"""

from __future__ import annotations

import datetime as _dt
import json
import os
import time
import traceback
from collections.abc import Callable
from pathlib import Path
from typing import Any

from benchmarks.claims import catalog as claims_catalog
from benchmarks.registry import SUITES, Case, RunContext, case_problems, load_cases

SCHEMA = "sdfiber.bench/1"


def _version() -> str:
    try:
        from importlib.metadata import version

        return version("sdfiber")
    except Exception:  # not installed (running from a checkout)
        import sd

        return sd.__version__


def select_cases(suite: str = "quick", names: list[str] | None = None) -> list[Case]:
    """Cases of ``suite`` (or exactly the named ones, in registry order)."""
    if suite not in SUITES:
        raise ValueError(f"suite must be one of {SUITES}, got {suite!r}")
    cases = load_cases()
    if names:
        unknown = [n for n in names if n not in cases]
        if unknown:
            raise ValueError(
                f"unknown case(s) {unknown}; `sdfiber bench list` shows the {len(cases)} cases"
            )
        return [cases[n] for n in names]
    return [c for c in cases.values() if c.in_suite(suite)]


def _jsonable(x: Any) -> Any:
    import numpy as np

    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, (np.floating, float)):
        v = float(x)
        return v if np.isfinite(v) else None
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (np.bool_,)):
        return bool(x)
    return x


def run_case(case: Case, ctx: RunContext) -> dict[str, Any]:
    """Run one case; never raises (an exception becomes ``status: error``)."""
    t0 = time.perf_counter()
    rec: dict[str, Any] = {
        "name": case.name,
        "suite": case.suite,
        "solver": case.solver,
        "reference": case.reference,
        "description": case.description.strip(),
    }
    rec.update(study=case.study, perf=case.perf)
    try:
        res = case.run(ctx)
        rec.update(
            params=_jsonable(res.params),
            metrics=[_jsonable(m.to_json(check_timing=ctx.suite == "perf"))
                     for m in res.metrics],
            data=_jsonable(res.data),
            status="ok",
            n_checks=sum(m.is_check for m in res.metrics),
        )
        problems = case_problems(case, res.metrics)
        if problems:
            rec.update(status="error", error="check rules: " + "; ".join(problems))
    except Exception:
        rec.update(params={}, metrics=[], data={}, status="error", error=traceback.format_exc())
    rec["wall_time_s"] = time.perf_counter() - t0
    return rec


def _write(path: Path, doc: dict[str, Any]) -> None:
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(doc, indent=1))
    os.replace(tmp, path)


def format_table(cases: list[dict[str, Any]]) -> str:
    """Plain-text table: case, metric, value, reference, signed error, tolerance, verdict."""
    head = f"{'case':<24} {'metric':<34} {'value':>13} {'reference':>13} {'error':>10} "
    head += f"{'tol':>8}  ok"
    lines = [head, "-" * len(head)]
    for c in cases:
        if c.get("status") == "error":
            lines.append(f"{c['name']:<24} ERROR: {c['error'].strip().splitlines()[-1]}")
            continue
        for m in c["metrics"]:
            tol = "" if m["tolerance"] is None else f"{m['tolerance']:.1e}"
            ok = {True: "PASS", False: "FAIL", None: "info"}[m["passed"]]
            err = m["signed_error"]
            errs = "n/a" if err is None else f"{err:+.2e}"
            v = m["value"]
            r = m["reference_value"]
            lines.append(
                f"{c['name'][:24]:<24} {m['name'][:34]:<34} "
                f"{'n/a' if v is None else f'{v:.6g}':>13} "
                f"{'n/a' if r is None else f'{r:.6g}':>13} {errs:>10} {tol:>8}  {ok}"
            )
    return "\n".join(lines)


def machine_info() -> dict[str, Any]:
    """Cores, load average, BLAS and numba threads: what a timing depends on."""
    info: dict[str, Any] = {"cores": os.cpu_count()}
    try:
        info["load_average"] = list(os.getloadavg())
    except OSError:  # not on every platform
        info["load_average"] = None
    try:
        import numpy  # noqa: F401  (loads the BLAS that threadpoolctl reports)
        from threadpoolctl import threadpool_info

        info["blas"] = [f"{d.get('internal_api')} {d.get('version')} "
                        f"({d.get('num_threads')} threads)" for d in threadpool_info()
                        if d.get("user_api") == "blas"]
    except Exception:  # threadpoolctl missing or failing: not essential
        info["blas"] = None
    try:
        import numba

        info["numba_threads"] = int(numba.config.NUMBA_NUM_THREADS)
    except Exception:
        info["numba_threads"] = None
    return info


def _failed(rec: dict[str, Any]) -> bool:
    return rec.get("status") != "ok" or any(m["passed"] is False for m in rec["metrics"])


def run(
    suite: str = "quick",
    names: list[str] | None = None,
    out: str | Path = "results",
    verbose: bool = True,
    stop_on_failure: bool = False,
    warm_ahead: bool = False,
) -> dict[str, Any]:
    """Run the selected cases, print the table and write ``out/results.json``.

    ``stop_on_failure``: stop after the first case that fails or errors (the
    mutation runs use it; the results file then holds the cases run so far).
    ``warm_ahead``: a helper process compiles the later cases' kernels meanwhile
    (:mod:`benchmarks.warm_ahead`; the main job uses it).
    """
    from benchmarks import warm_ahead as wa

    cases = select_cases(suite, names)
    outdir = Path(out)
    outdir.mkdir(parents=True, exist_ok=True)
    path = outdir / "results.json"
    progress = outdir / ".warm_ahead_progress"
    helper = wa.start([c.name for c in cases], progress, suite) if warm_ahead else None
    try:
        return _run_cases(cases, suite, names, path, verbose, stop_on_failure,
                          lambda i: wa.mark(progress, i) if helper is not None else None,
                          helper is not None)
    finally:
        if helper is not None:
            wa.stop(helper, progress)


def _run_cases(cases: list, suite: str, names: list[str] | None, path: Path, verbose: bool,
               stop_on_failure: bool, at: Callable[[int], None], helper: bool
               ) -> dict[str, Any]:
    """The loop of :func:`run`; ``at(i)`` is called as case i (1-based) starts, ``helper``
    says whether a compile-ahead helper ran beside (recorded in the results)."""
    doc: dict[str, Any] = {
        "schema": SCHEMA,
        "created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "version": _version(),
        "suite": suite if not names else "selection",
        "machine": machine_info(),
        "paper_claims": claims_catalog(),
        "warm_ahead": helper,
        "cases": [],
    }
    ctx = RunContext(suite=suite, verbose=verbose)
    for i, case in enumerate(cases, 1):
        at(i)
        if verbose:
            print(f"[{i}/{len(cases)}] {case.name} ...", flush=True)
        rec = run_case(case, ctx)
        doc["cases"].append(rec)
        _write(path, doc)
        if verbose:
            status = rec["status"]
            fails = sum(1 for m in rec["metrics"] if m["passed"] is False)
            print(f"    {status}, {fails} failed metric(s), {rec['wall_time_s']:.1f} s", flush=True)
            if status != "ok":
                print(f"    {rec['error'].strip().splitlines()[-1]}", flush=True)
        if stop_on_failure and _failed(rec):
            doc["stopped_at"] = case.name
            _write(path, doc)
            break
    try:
        doc["machine"]["load_average_end"] = list(os.getloadavg())
    except OSError:
        doc["machine"]["load_average_end"] = None
    _write(path, doc)
    if verbose:
        print()
        print(format_table(doc["cases"]))
        print(f"\nwrote {path}")
    return doc
