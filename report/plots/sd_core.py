"""Figures for the SD core cases (performance)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from report.figures import figure_for
from report.style import legend, panels, save_figure


@figure_for("performance")
def step_time(case: dict[str, Any], outdir: Path) -> list[tuple[str, str]]:
    """Step time against N (log–log) with the fitted exponent and the issue's targets."""
    d = case["data"]
    n = np.asarray(d["N"], float)
    t = np.asarray(d["time_s"], float)
    fig, axes = panels(1, 1, width=6.4, height=3.4)
    ax = axes[0][0]
    ax.loglog(n, t, "ko-", label=f"free spheres (exponent {d['exponent']:.2f})")
    if "fiber_time_s" in d:
        ax.loglog(n, d["fiber_time_s"], "bs--",
                  label=f"fibers of 4 (exponent {d['fiber_exponent']:.2f})")
    tn = np.array([100, 200, 1000])
    ax.loglog(tn, [0.1, 0.3, 5.0], "r^", label="issue targets")
    ax.set_xlabel("number of spheres N [–]")
    ax.set_ylabel("wall time per solve [s]")
    legend(ax)
    return [(save_figure(fig, outdir, "performance.png"),
             "Wall time of one solve (periodic monolayer, lubrication) against N")]
