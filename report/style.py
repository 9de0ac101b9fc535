"""One style for every report figure, and the checks that enforce it.

Standards (issue 17), applied by :func:`apply` and :func:`save_figure` and checked by
:func:`figure_problems` (``tests/test_figures.py`` runs it on every registered figure):

* every axis labelled with its quantity and a unit in square brackets, ``[–]`` for a
  dimensionless one (``"θ [deg]"``, ``"γ̇t [–]"``);
* readable ticks: no offset or ×10ⁿ notation, no overlapping tick labels (log axes drop
  their minor labels, crowded axes are thinned, by :func:`tidy_ticks`);
* legends outside the data (:func:`legend` puts them right of the panel, :func:`fig_legend`
  below a row of panels) — never over a plotted point;
* at most :data:`MAX_SERIES` series per panel (split the panel otherwise);
* a printable size: at least :data:`MIN_WIDTH_IN` inches wide, written at :data:`DPI` dpi.
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker as mticker  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.layout_engine import ConstrainedLayoutEngine  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.transforms import Bbox  # noqa: E402

DPI = 150
MIN_WIDTH_IN = 6.0
MAX_SERIES = 8
#: a panel's default size (inches); a row of n panels is n × PANEL wide (at least MIN_WIDTH_IN)
PANEL = (3.6, 3.0)
#: "[unit]" at the end of an axis label (the unit may be "–" for dimensionless)
UNIT_RE = re.compile(r"\[[^\[\]]+\]\s*\$?\s*$")

RC: dict[str, Any] = {
    "figure.dpi": DPI,
    "savefig.dpi": DPI,
    "font.size": 9,
    "axes.titlesize": 9,
    "axes.labelsize": 9,
    "legend.fontsize": 7.5,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "axes.formatter.useoffset": False,
    "axes.formatter.limits": (-4, 5),
    "axes.grid": True,
    "grid.alpha": 0.25,
    "lines.markersize": 4,
    "legend.frameon": False,
    "axes.prop_cycle": matplotlib.cycler(color=[
        "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000",
        "#999999"]),
}

#: the paper's units, stated once and used by every caption and axis that shows them
PAPER_GAP = 40.0
PAPER_TIME = "tU/a = γ̇t·H/2 (H = 40: tU/a = 20 γ̇t)"
FORCE_NOTE = ("forces in μaU and torques in μa²U (a = μ = U = 1, γ̇ = 2U/H); the paper's "
              "6πμaU and 6πμa²U are ours divided by 6π")


def apply() -> None:
    """Set the report's matplotlib defaults (idempotent)."""
    plt.rcParams.update(RC)


apply()


def panels(ncols: int = 1, nrows: int = 1, width: float | None = None,
           height: float | None = None, **kw: Any) -> tuple[Figure, np.ndarray]:
    """A figure of ``nrows × ncols`` panels at the report's size; axes always 2-D."""
    apply()
    w = max(MIN_WIDTH_IN, width if width is not None else PANEL[0] * ncols + 0.6)
    h = height if height is not None else PANEL[1] * nrows + 0.4
    fig, axes = plt.subplots(nrows, ncols, figsize=(w, h), squeeze=False, **kw)
    return fig, axes


def legend(ax: Axes, **kw: Any) -> Any:
    """The panel's legend right of the panel (outside the data), or none if nothing is labelled."""
    h, lab = ax.get_legend_handles_labels()
    if not h:
        return None
    kw.setdefault("fontsize", RC["legend.fontsize"])
    return ax.legend(h, lab, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0,
                     **kw)


def fig_legend(fig: Figure, axes: Sequence[Axes] | np.ndarray, ncol: int = 4,
               **kw: Any) -> Any:
    """One legend for several panels, below them (labels deduplicated, in order)."""
    seen: dict[str, Any] = {}
    for ax in np.ravel(axes):
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            seen.setdefault(lab, h)
    if not seen:
        return None
    kw.setdefault("fontsize", RC["legend.fontsize"])
    if not fig.get_layout_engine():
        fig.set_layout_engine("constrained")
    return fig.legend(list(seen.values()), list(seen), loc="outside lower center",
                      ncol=min(ncol, len(seen)), **kw)


def _labels(axis: Any) -> list[Any]:
    out = []
    for t in axis.get_majorticklabels() + axis.get_minorticklabels():
        if t.get_visible() and t.get_text().strip():
            out.append(t)
    return out


def _overlapping(texts: list[Any], renderer: Any, horizontal: bool) -> bool:
    boxes = sorted((t.get_window_extent(renderer) for t in texts),
                   key=lambda b: b.x0 if horizontal else b.y0)
    for a, b in zip(boxes, boxes[1:], strict=False):
        if horizontal and b.x0 < a.x1 - 0.5 and a.overlaps(b):
            return True
        if not horizontal and b.y0 < a.y1 - 0.5 and a.overlaps(b):
            return True
    return False


def _renderer(fig: Figure, redraw: bool = True) -> Any:
    """Draw ``fig`` and return its Agg renderer (re-attaching a canvas to a closed figure).

    ``redraw=False`` trusts the layout of the last draw (a figure :func:`save_figure` wrote).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if not hasattr(fig.canvas, "get_renderer"):
        FigureCanvasAgg(fig)
    if redraw:
        fig.canvas.draw()
    return fig.canvas.get_renderer()


def tidy_ticks(fig: Figure) -> bool:
    """Remove tick-label overlaps: drop minor labels of log axes, then thin crowded axes.

    Returns whether any axis was changed (then the figure needs a new layout).
    """
    renderer = _renderer(fig)
    changed = False
    for ax in fig.axes:
        for axis, horizontal in ((ax.xaxis, True), (ax.yaxis, False)):
            texts = _labels(axis)
            if len(texts) < 2 or not _overlapping(texts, renderer, horizontal):
                continue
            changed = True
            if axis.get_scale() == "log":
                axis.set_minor_formatter(mticker.NullFormatter())
                axis.set_major_locator(mticker.LogLocator(numticks=5))
            else:
                axis.set_major_locator(mticker.MaxNLocator(nbins=4))
    if changed:
        fig.canvas.draw()
        for ax in fig.axes:  # a second pass for what the first could not thin
            for axis, horizontal in ((ax.xaxis, True), (ax.yaxis, False)):
                texts = _labels(axis)
                if len(texts) >= 2 and _overlapping(texts, renderer, horizontal):
                    axis.set_minor_formatter(mticker.NullFormatter())
                    if axis.get_scale() == "log":
                        axis.set_major_locator(mticker.LogLocator(numticks=3))
                    else:
                        axis.set_major_locator(mticker.MaxNLocator(nbins=3))
    return changed


#: figures written by :func:`save_figure` while :func:`capture` is active
_CAPTURED: list[Figure] | None = None
#: while set (:func:`draft`), figures are laid out and written at this dpi (fast tests)
_DRAFT_DPI: float | None = None


@contextmanager
def capture() -> Iterator[list[Figure]]:
    """Collect the figures :func:`save_figure` writes (for the standards test)."""
    global _CAPTURED
    prev, _CAPTURED = _CAPTURED, []
    try:
        yield _CAPTURED
    finally:
        _CAPTURED = prev


@contextmanager
def draft(dpi: float = 40.0) -> Iterator[None]:
    """Lay out and write figures at ``dpi`` instead of :data:`DPI` (tests only: the layout
    checks scale with the dpi, the print size is checked on the figure's inches)."""
    global _DRAFT_DPI
    prev, _DRAFT_DPI = _DRAFT_DPI, dpi
    try:
        yield
    finally:
        _DRAFT_DPI = prev


def save_figure(fig: Figure, outdir: Path, name: str, dpi: int = DPI) -> str:
    """Apply the standards (size, layout, ticks) and write ``outdir/name``; returns ``name``."""
    outdir.mkdir(parents=True, exist_ok=True)
    w, h = fig.get_size_inches()
    if w < MIN_WIDTH_IN:
        fig.set_size_inches(MIN_WIDTH_IN, h * max(1.0, 0.8 * MIN_WIDTH_IN / w))
    if not fig.get_layout_engine():
        fig.set_layout_engine("constrained")
    dpi = max(dpi, DPI)
    if _DRAFT_DPI is not None:
        fig.set_dpi(_DRAFT_DPI)
    if not tidy_ticks(fig) and isinstance(fig.get_layout_engine(), ConstrainedLayoutEngine):
        fig.set_layout_engine("none")  # the layout of tidy_ticks's draw is final: keep it
    fig.savefig(outdir / name, dpi=_DRAFT_DPI or dpi)
    fig.sdfiber_dpi = dpi  # type: ignore[attr-defined]  # the dpi a real report writes
    if _CAPTURED is not None:
        _CAPTURED.append(fig)
    plt.close(fig)
    return name


# ---------------------------------------------------------------------------- checks


def _series(ax: Axes) -> int:
    """Data series of a panel: labelled lines (overlays of the same colour without a label,
    e.g. open markers on some points of a series, belong to it) or distinct colours."""
    labelled, colours = 0, set()
    for ln in ax.lines:
        if ln.get_transform() != ax.transData or len(ln.get_xdata()) < 2:
            continue
        colours.add(matplotlib.colors.to_hex(ln.get_color()))
        if not str(ln.get_label()).startswith("_"):
            labelled += 1
    for c in ax.collections:
        if type(c).__name__ == "PathCollection":
            labelled += not str(c.get_label()).startswith("_")
    return max(labelled, len(colours))


def _data_points(ax: Axes) -> np.ndarray:
    pts = []
    for ln in ax.lines:
        if not isinstance(ln, Line2D) or ln.get_transform() != ax.transData:
            continue
        x = np.asarray(ln.get_xdata(), dtype=float)
        y = np.asarray(ln.get_ydata(), dtype=float)
        if x.size < 1 or x.size != y.size:
            continue
        if ln.get_linestyle() not in ("None", "none", "", " ") and x.size > 1:
            # sample along the segments as well as the vertices
            t = np.linspace(0.0, 1.0, 6)[:-1]
            x = np.concatenate([x[:-1, None] + t * np.diff(x)[:, None], x[-1:, None]], None)
            y = np.concatenate([y[:-1, None] + t * np.diff(y)[:, None], y[-1:, None]], None)
        xy = np.column_stack([x, y])
        pts.append(xy[np.all(np.isfinite(xy), axis=1)])
    for c in ax.collections:
        if type(c).__name__ == "PathCollection":
            off = np.asarray(c.get_offsets(), dtype=float)
            if off.size:
                pts.append(off)
    if not pts:
        return np.zeros((0, 2))
    return ax.transData.transform(np.concatenate(pts))


def _label_ok(text: str) -> bool:
    return bool(text.strip()) and bool(UNIT_RE.search(text.strip()))


def figure_problems(fig: Figure, name: str = "") -> list[str]:
    """Every breach of the module's standards in ``fig`` (empty when it meets them)."""
    out: list[str] = []
    tag = f"{name}: " if name else ""
    renderer = _renderer(fig, redraw=not hasattr(fig, "sdfiber_dpi"))
    w, _ = fig.get_size_inches()
    if w < MIN_WIDTH_IN - 1e-6:
        out.append(f"{tag}figure {w:.2f} in wide (< {MIN_WIDTH_IN})")
    legends = [lg for lg in fig.legends]
    for i, ax in enumerate(fig.axes):
        if not ax.get_visible() or not ax.axison:
            continue
        where = f"{tag}panel {i}"
        for axis, lab, horizontal in ((ax.xaxis, ax.get_xlabel(), True),
                                      (ax.yaxis, ax.get_ylabel(), False)):
            texts = _labels(axis)
            if not texts:
                continue  # no tick labels: a shared or blank axis
            if not _label_ok(lab):
                out.append(f"{where}: {'x' if horizontal else 'y'} label {lab!r} lacks '[unit]'")
            off = axis.get_major_formatter()
            if hasattr(off, "get_offset") and off.get_offset().strip():
                out.append(f"{where}: offset/scientific notation {off.get_offset()!r}")
            if _overlapping(texts, renderer, horizontal):
                out.append(f"{where}: overlapping {'x' if horizontal else 'y'} tick labels")
        ns = _series(ax)
        if ns > MAX_SERIES:
            out.append(f"{where}: {ns} series (> {MAX_SERIES})")
        if ax.get_legend() is not None:
            legends.append(ax.get_legend())
    for lg in legends:
        bb = lg.get_window_extent(renderer)
        bb = Bbox.from_extents(bb.x0 + 2, bb.y0 + 2, bb.x1 - 2, bb.y1 - 2)
        for i, ax in enumerate(fig.axes):
            if not ax.get_visible():
                continue
            pts = _data_points(ax)
            ab = ax.get_window_extent(renderer)
            if pts.size == 0:
                continue
            inside_ax = ((pts[:, 0] >= ab.x0) & (pts[:, 0] <= ab.x1)
                         & (pts[:, 1] >= ab.y0) & (pts[:, 1] <= ab.y1))
            hit = inside_ax & (pts[:, 0] > bb.x0) & (pts[:, 0] < bb.x1) \
                & (pts[:, 1] > bb.y0) & (pts[:, 1] < bb.y1)
            if hit.any():
                out.append(f"{tag}legend over {int(hit.sum())} data point(s) of panel {i}")
    return out
