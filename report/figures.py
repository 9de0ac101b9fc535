"""Registry of report figures keyed by benchmark case name.

A figure function receives the case record from ``results.json`` (a dict with
``params``, ``metrics`` and ``data``) and the output folder, writes PNG files
there with matplotlib and returns ``[(file_name, caption), ...]``::

    @figure_for("jeffery_unbounded")
    def theta_vs_time(case: dict, outdir: Path) -> list[tuple[str, str]]:
        ...

Optionally a case may also contribute prose to the report with
:func:`section_text_for` (a function ``case -> markdown str``).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

FigureFn = Callable[[dict[str, Any], Path], list[tuple[str, str]]]
TextFn = Callable[[dict[str, Any]], str]

FIGURES: dict[str, list[FigureFn]] = {}
TEXTS: dict[str, list[TextFn]] = {}


def figure_for(case_name: str) -> Callable[[FigureFn], FigureFn]:
    """Register a figure function for the case ``case_name``."""

    def deco(fn: FigureFn) -> FigureFn:
        FIGURES.setdefault(case_name, []).append(fn)
        return fn

    return deco


def section_text_for(case_name: str) -> Callable[[TextFn], TextFn]:
    """Register a function returning Markdown prose for the case ``case_name``."""

    def deco(fn: TextFn) -> TextFn:
        TEXTS.setdefault(case_name, []).append(fn)
        return fn

    return deco


def save_figure(fig: Any, outdir: Path, name: str, dpi: int = 110) -> str:
    """Lay out, write ``outdir/name`` as PNG and close a matplotlib figure; returns ``name``."""
    import matplotlib.pyplot as plt

    outdir.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(outdir / name, dpi=dpi)
    plt.close(fig)
    return name


def load_figures() -> dict[str, list[FigureFn]]:
    """Import every figure module and return the registry."""
    from report import plots  # noqa: F401

    return FIGURES
