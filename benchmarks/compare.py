"""Compare two ``results.json`` metric by metric: the largest relative change of every
non-timing metric value and reference value (a restructuring must leave them alone), and
the ratio of every timing metric (new / old, information: timings are not pass/fail).

``python -m benchmarks.compare OLD/results.json NEW/results.json [--top 10]``
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

__all__ = ["compare", "main"]


def _metrics(path: str) -> dict[tuple[str, str], dict[str, Any]]:
    with open(path) as fh:
        data = json.load(fh)
    out: dict[tuple[str, str], dict[str, Any]] = {}
    for case in data["cases"]:
        for m in case.get("metrics", []):
            out[(case["name"], m["name"])] = m
    return out


def _is_timing(m: dict[str, Any]) -> bool:
    return bool(m.get("timing")) or m.get("unit") == "s"


def _rel(a: Any, b: Any) -> float:
    """|a − b| / max(|a|, |b|) (0 for equal values and for two NaNs; inf for NaN vs a number)."""
    if a is None or b is None:
        return 0.0 if a is b else math.inf
    a, b = float(a), float(b)
    if math.isnan(a) or math.isnan(b):
        return 0.0 if math.isnan(a) and math.isnan(b) else math.inf
    if a == b:
        return 0.0
    return abs(a - b) / max(abs(a), abs(b))


def compare(old: str, new: str) -> dict[str, Any]:
    """Changes between two results files (module docstring)."""
    a, b = _metrics(old), _metrics(new)
    values, timings = [], []
    for key in sorted(set(a) & set(b)):
        ma, mb = a[key], b[key]
        if _is_timing(ma) or _is_timing(mb):
            va, vb = ma.get("value"), mb.get("value")
            if va and vb and math.isfinite(va) and math.isfinite(vb):
                timings.append((key, vb / va))
            continue
        change = max(_rel(ma.get("value"), mb.get("value")),
                     _rel(ma.get("reference_value"), mb.get("reference_value")))
        values.append((key, change, ma.get("passed"), mb.get("passed")))
    values.sort(key=lambda r: -r[1])
    return {"n_common": len(values), "only_old": sorted(set(a) - set(b)),
            "only_new": sorted(set(b) - set(a)), "values": values, "timings": timings}


def main(argv: list[str] | None = None) -> int:
    """Print the comparison; exit 1 when a metric changed by more than ``--max``."""
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("old")
    p.add_argument("new")
    p.add_argument("--top", type=int, default=10)
    p.add_argument("--max", type=float, default=1e-12, help="largest relative change allowed")
    args = p.parse_args(argv)
    r = compare(args.old, args.new)
    print(f"{r['n_common']} common non-timing metrics; only in old: {len(r['only_old'])}, "
          f"only in new: {len(r['only_new'])}")
    for k in r["only_old"][: args.top]:
        print("  only old:", k)
    for k in r["only_new"][: args.top]:
        print("  only new:", k)
    worst = r["values"][0][1] if r["values"] else 0.0
    print(f"largest relative change: {worst:.3g}")
    for key, ch, pa, pb in r["values"][: args.top]:
        if ch > 0:
            print(f"  {ch:.3g}  {key[0]} / {key[1]}  passed {pa} -> {pb}")
    if r["timings"]:
        ratios = sorted(t for _, t in r["timings"])
        print(f"timing ratios new/old over {len(ratios)} metrics: median "
              f"{ratios[len(ratios) // 2]:.3f}, min {ratios[0]:.3f}, max {ratios[-1]:.3f}")
    return 1 if worst > args.max or r["only_old"] else 0


if __name__ == "__main__":
    sys.exit(main())
