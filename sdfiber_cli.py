"""Command-line interface: ``sdfiber bench [list|run]`` and ``sdfiber report``.

``sdfiber bench`` with no sub-command runs the quick suite and builds the
report (the main job).

Exit status of ``sdfiber bench`` and ``sdfiber bench run``: 0 when every case ran
and every checked metric passed; 1 when a case raised or any metric failed (the
failures are listed last); 2 for usage errors (unknown case or suite, bad option).
"""

from __future__ import annotations

import argparse
import sys


def _bench_list(args: argparse.Namespace) -> int:
    from benchmarks.registry import load_cases

    cases = load_cases()
    w = max(len(n) for n in cases)
    for c in cases.values():
        first = c.description.strip().splitlines()[0] if c.description.strip() else ""
        print(f"{c.name:<{w}}  [{c.suite}]  {first}")
    return 0


def _bench_run(args: argparse.Namespace) -> int:
    from benchmarks.runner import run

    doc = run(suite=args.suite, names=args.case or None, out=args.out)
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

    md, html = build_report(results=args.results, out=args.out)
    print(f"wrote {md}\nwrote {html}")
    return 0


def _bench_default(args: argparse.Namespace) -> int:
    from pathlib import Path

    from benchmarks.runner import run
    from report.build import build_report

    doc = run(suite="quick", out=args.out)
    md, html = build_report(results=Path(args.out) / "results.json", out=Path(args.out) / "report")
    print(f"wrote {md}\nwrote {html}")
    return _verdict(doc)


EXIT_CODES = """exit status:
  0  every case ran and every checked metric passed
  1  a metric failed its tolerance or a case raised (listed at the end of the output)
  2  usage error (unknown case or suite, bad option)
"""


def build_parser() -> argparse.ArgumentParser:
    """The ``sdfiber`` argument parser."""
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
    br = bsub.add_parser(
        "run",
        help="run cases and write DIR/results.json",
        epilog=EXIT_CODES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    br.add_argument("--suite", choices=("quick", "full"), default="quick")
    br.add_argument("--case", action="append", metavar="NAME", help="run only this case (repeat)")
    br.add_argument("--out", default="results", help="output folder (default: results/)")
    br.set_defaults(func=_bench_run)
    rp = sub.add_parser("report", help="build the Markdown/HTML report from results.json")
    rp.add_argument("--results", default="results/results.json")
    rp.add_argument("--out", default="results/report")
    rp.set_defaults(func=_report)
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``sdfiber`` console script."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except ValueError as exc:
        print(f"sdfiber: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
