"""Registry of report figures keyed by benchmark case name.

A figure function receives the case record from ``results.json`` (a dict with
``params``, ``metrics`` and ``data``) and the output folder, writes PNG files
there with matplotlib and returns ``[(file_name, caption), ...]``::

    @figure_for("jeffery_unbounded")
    def theta_vs_time(case: dict, outdir: Path) -> list[tuple[str, str]]:
        ...

``figure_for(case, paper="Fig 3")`` marks the figure as the analogue of a figure of the
paper: the report shows it in that figure's section (before the per-case details).
Figures follow :mod:`report.style` (write them with :func:`save_figure`).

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
#: paper figure ("Fig 3", …) of a figure function, for those that reproduce one
PAPER_FIGURE: dict[FigureFn, str] = {}


def figure_for(case_name: str, paper: str = "") -> Callable[[FigureFn], FigureFn]:
    """Register a figure function for the case ``case_name`` (``paper``: the paper's
    figure it is the analogue of, e.g. ``"Fig 3"``)."""

    def deco(fn: FigureFn) -> FigureFn:
        FIGURES.setdefault(case_name, []).append(fn)
        if paper:
            PAPER_FIGURE[fn] = paper
        return fn

    return deco


def section_text_for(case_name: str) -> Callable[[TextFn], TextFn]:
    """Register a function returning Markdown prose for the case ``case_name``."""

    def deco(fn: TextFn) -> TextFn:
        TEXTS.setdefault(case_name, []).append(fn)
        return fn

    return deco


def save_figure(fig: Any, outdir: Path, name: str, dpi: int = 150) -> str:
    """Write ``outdir/name`` to the report's standards (:func:`report.style.save_figure`)."""
    from report import style

    return style.save_figure(fig, outdir, name, dpi=dpi)


def load_figures() -> dict[str, list[FigureFn]]:
    """Import every figure module and return the registry."""
    from report import plots  # noqa: F401

    return FIGURES
