"""Command-line interface: ``sdfiber bench [list|run]``, ``sdfiber report``,
``sdfiber simulate CONFIG.toml`` and ``sdfiber sweep SWEEP.toml``.

``sdfiber bench`` with no sub-command runs the quick suite and builds the
report (the main job).

Exit status of ``sdfiber bench`` and ``sdfiber bench run``: 0 when every case ran
and every checked metric passed; 1 when a case raised or any metric failed (the
failures are listed last); 2 for usage errors (unknown case or suite, bad option).

``sdfiber simulate`` / ``sdfiber sweep``: 0 the run(s) finished (or were already
finished); 1 a run failed, was interrupted or stopped before t_end (resume it);
2 usage error or bad config (unknown key, wrong type, impossible value, overlapping
bodies, unreachable areal fraction).
"""

from __future__ import annotations

import argparse
import sys
from typing import TextIO


def _bench_list(args: argparse.Namespace) -> int:
    from benchmarks.registry import load_cases

    cases = load_cases()
    w = max(len(n) for n in cases)
    for c in cases.values():
        first = c.description.strip().splitlines()[0] if c.description.strip() else ""
        tags = c.suite + (",perf" if c.perf else "")
        kind = "study" if c.study else "check"
        print(f"{c.name:<{w}}  [{tags:<13}] {kind:<5}  {first}")
    n_study = sum(c.study for c in cases.values())
    print(f"\n{len(cases)} cases: {len(cases) - n_study} checks, {n_study} studies "
          "(a study produces figures/tables and backs no validation claim)")
    return 0


def _bench_run(args: argparse.Namespace) -> int:
    from benchmarks.runner import run

    doc = run(suite=args.suite, names=args.case or None, out=args.out,
              stop_on_failure=args.stop_on_failure)
    return _verdict(doc)


def failures(doc: dict) -> list[str]:
    """``case: metric`` for every failed metric and ``case: ERROR`` for every case that raised."""
    out = []
    for c in doc["cases"]:
        if c.get("status") != "ok":
            out.append(f"{c['name']}: ERROR")
        out += [f"{c['name']}: {m['name']}" for m in c.get("metrics", []) if m["passed"] is False]
    return out


def _verdict(doc: dict) -> int:
    """Print the failures last and return the exit status (1 if any, else 0)."""
    bad = failures(doc)
    if bad:
        print(f"\nFAILED: {len(bad)} metric(s)/case(s) outside tolerance or in error:")
        for line in bad:
            print(f"  {line}")
        return 1
    print("\nall checked metrics passed")
    return 0


def _report(args: argparse.Namespace) -> int:
    from report.build import build_report

    md, html = build_report(results=args.results, out=args.out, mutations=args.mutations)
    print(f"wrote {md}\nwrote {html}")
    return 0


def _bench_default(args: argparse.Namespace) -> int:
    from pathlib import Path

    from benchmarks.runner import run
    from report.build import build_report

    doc = run(suite="quick", out=args.out, warm_ahead=True)
    md, html = build_report(results=Path(args.out) / "results.json", out=Path(args.out) / "report")
    print(f"wrote {md}\nwrote {html}")
    return _verdict(doc)


def _warn(message: object) -> None:
    """One ``sdfiber: warning:`` line on stderr."""
    print(f"sdfiber: warning: {message}", file=sys.stderr)


def _simulate(args: argparse.Namespace) -> int:
    import warnings

    from sd.dynamics.integrate import CheckpointWarning
    from sd.runs.config import load_config
    from sd.runs.run import run_simulation

    cfg = load_config(args.config)
    if args.max_steps is not None and args.max_steps < 1:
        raise ValueError(f"--max-steps must be >= 1, got {args.max_steps}")
    if cfg.boundary_note:  # a defaulted flow is said first, never silent
        print(f"{cfg.source}: {cfg.boundary_note}", flush=True)
    with warnings.catch_warnings():  # checkpoint fallbacks: one clean line, at once
        warnings.simplefilter("always", CheckpointWarning)
        shown = warnings.showwarning

        def show(message: Warning | str, category: type[Warning], filename: str, lineno: int,
                 file: TextIO | None = None, line: str | None = None) -> None:
            if issubclass(category, CheckpointWarning):
                _warn(message)
            else:
                shown(message, category, filename, lineno, file, line)

        warnings.showwarning = show
        res = run_simulation(cfg, folder=args.out, resume=args.resume, force=args.force,
                             progress=not args.no_progress, max_steps=args.max_steps)
    print(f"{res.folder}: {res.status}: {res.message}")
    return 0 if res.ok else 1


def _sweep(args: argparse.Namespace) -> int:
    from sd.runs.sweep import load_sweep, run_sweep, summarise

    sweep = load_sweep(args.sweep)
    if args.workers is not None and args.workers < 1:
        raise ValueError(f"--workers must be >= 1, got {args.workers}")
    if args.dry_run:
        for r in sweep.runs:
            print(f"{r.name}: {r.folder}  {r.overrides}")
        return 0
    if not args.connect_timeout > 0:
        raise ValueError(f"--connect-timeout must be > 0 seconds, got {args.connect_timeout}")
    notes: dict[str, int] = {}
    for r in sweep.runs:
        note = r.config().boundary_note
        if note:
            notes[note] = notes.get(note, 0) + 1
    for note, n in notes.items():  # a defaulted flow is said first, never silent
        print(f"{sweep.source}: {n} of {len(sweep.runs)} runs: {note}", flush=True)
    results = run_sweep(sweep, scheduler=args.scheduler, n_workers=args.workers,
                        connect_timeout=args.connect_timeout)
    code, line = summarise(results)
    for r in results:
        for w in r.get("warnings", ()):
            _warn(f"{r['name']}: {w}")
        if r["status"] not in ("complete", "skipped", "already-complete"):
            print(f"  {r['name']}: {r['status']}: {r['message']}")
    print(f"sweep {sweep.folder}: {line}")
    return code


#: Default of ``sdfiber sweep --connect-timeout`` (seconds): sd.runs.run.SCHEDULER_TIMEOUT,
#: copied so that ``--help`` does not import the solver (tests check they agree).
SCHEDULER_TIMEOUT = 5.0


RUN_EXIT_CODES = """exit status:
  0  the run(s) finished (or had finished before)
  1  a run failed, was interrupted or stopped before t_end (continue with --resume)
  2  usage error or bad config (unknown key, wrong type, impossible value, overlap,
     unreachable areal fraction)
"""


EXIT_CODES = """exit status:
  0  every case ran and every checked metric passed
  1  a metric failed its tolerance or a case raised (listed at the end of the output)
  2  usage error (unknown case or suite, bad option)
"""


def build_parser() -> argparse.ArgumentParser:
    """The ``sdfiber`` argument parser."""
    from benchmarks.registry import SUITES
    p = argparse.ArgumentParser(
        prog="sdfiber", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = p.add_subparsers(dest="command", required=True)
    bench = sub.add_parser(
        "bench",
        help="benchmark harness (no sub-command: quick suite + report)",
        description="Benchmark harness. No sub-command: run the quick suite and build the report.",
        epilog=EXIT_CODES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    bench.add_argument("--out", default="results", help="output folder (default: results/)")
    bench.set_defaults(func=_bench_default)
    bsub = bench.add_subparsers(dest="bench_command")
    bl = bsub.add_parser("list", help="list the registered cases")
    bl.set_defaults(func=_bench_list)
    bsub.add_parser("mutate", add_help=False,
                    help="apply one-line mutations of the physics code to scratch copies and "
                         "prove the quick suite catches each (benchmarks/mutate.py; "
                         "'sdfiber bench mutate --help')")
    br = bsub.add_parser(
        "run",
        help="run cases and write DIR/results.json",
        epilog=EXIT_CODES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    br.add_argument("--suite", choices=SUITES, default="quick",
                    help="quick (the main job, CI) ⊂ standard ⊂ full; perf: the timing "
                         "cases with their targets checked (run it on an idle machine)")
    br.add_argument("--stop-on-failure", action="store_true",
                    help="stop after the first case that fails")
    br.add_argument("--case", action="append", metavar="NAME", help="run only this case (repeat)")
    br.add_argument("--out", default="results", help="output folder (default: results/)")
    br.set_defaults(func=_bench_run)
    rp = sub.add_parser("report", help="build the Markdown/HTML report from results.json")
    rp.add_argument("--results", default="results/results.json")
    rp.add_argument("--out", default="results/report")
    rp.add_argument("--mutations", default=None, metavar="PATH",
                    help="a mutations.json of 'sdfiber bench mutate' (default: mutations.json "
                         "next to the results, or results/mutations/mutations.json)")
    rp.set_defaults(func=_report)
    sm = sub.add_parser(
        "simulate",
        help="run one simulation described by a TOML config",
        description="Run one simulation described by a TOML config (schema: sd/runs/config.py).",
        epilog=RUN_EXIT_CODES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sm.add_argument("config", help="the run's TOML config")
    sm.add_argument("--resume", action="store_true",
                    help="continue from the folder's last checkpoint (bit-identical); if "
                         "checkpoint.npz is unusable, from checkpoint.prev.npz (a warning)")
    sm.add_argument("--force", action="store_true",
                    help="start over, deleting the outputs of an earlier run in the folder")
    sm.add_argument("--out", default=None, help="output folder (default: output.folder)")
    sm.add_argument("--max-steps", type=int, default=None, metavar="N",
                    help="stop after N steps (checkpoint written; continue with --resume)")
    sm.add_argument("--no-progress", action="store_true", help="no progress bar")
    sm.set_defaults(func=_simulate)
    sw = sub.add_parser(
        "sweep",
        help="run a sweep of independent simulations on Dask",
        description="Run a sweep (base config x overrides; format: sd/runs/run.py) on Dask. "
                    "Finished runs are skipped, unfinished ones resume from checkpoints.",
        epilog=RUN_EXIT_CODES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sw.add_argument("sweep", help="the sweep's TOML file")
    sw.add_argument("--scheduler", default=None, metavar="ADDRESS",
                    help="an existing Dask scheduler, tcp://HOST:PORT (default: a "
                         "LocalCluster on this machine's cores; 'sync' runs in this "
                         "process); one that does not answer within --connect-timeout "
                         "is an error (exit 2)")
    sw.add_argument("--connect-timeout", type=float, default=SCHEDULER_TIMEOUT,
                    metavar="S", help="seconds to wait for --scheduler ADDRESS to answer "
                                      f"(default: {SCHEDULER_TIMEOUT:g})")
    sw.add_argument("--workers", type=int, default=None, metavar="N",
                    help="LocalCluster worker processes (default: the number of cores)")
    sw.add_argument("--dry-run", action="store_true", help="list the runs and exit")
    sw.set_defaults(func=_sweep)
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``sdfiber`` console script."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:2] == ["bench", "mutate"]:  # its own parser (benchmarks.mutate)
        from benchmarks import mutate

        return int(mutate.main(argv[2:]))
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except ValueError as exc:
        print(f"sdfiber: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
