"""Every registered report figure meets the figure standards of :mod:`report.style`.

Each figure function is drawn from a results file — ``$SDFIBER_RESULTS`` when set (a real
run), with synthetic data (:mod:`report.samples`) for every case that file lacks — and
the figure objects are checked: axis labels with a unit, no offset notation, no
overlapping tick labels, legends off the data, ≤ 8 series per panel, ≥ 6 in wide at
≥ 150 dpi, error bars on the statistical figures.  The figures are laid out at a draft
dpi (:func:`report.style.draft`: the checks scale with the dpi) to keep the test fast; one
figure is also written at the real dpi and its PNG measured.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import pytest

from report import samples, style
from report.figures import load_figures


def _doc() -> dict[str, Any]:
    figs = load_figures()
    path = os.environ.get("SDFIBER_RESULTS")
    base = json.loads(Path(path).read_text()) if path else {"cases": []}
    return samples.with_samples(base, sorted(figs))


@pytest.fixture(scope="module")
def drawn(tmp_path_factory: pytest.TempPathFactory) -> list[tuple[str, Any, Path]]:
    """(figure function name, matplotlib figure, PNG path) of every registered figure."""
    out = tmp_path_factory.mktemp("figs")
    figs = load_figures()
    cases = {c["name"]: c for c in _doc()["cases"]}
    res = []
    for name, fns in sorted(figs.items()):
        for fn in fns:
            with style.capture() as got, style.draft():
                files = fn(cases[name], out)
            assert len(got) == len(files), f"{fn.__name__}: write figures with save_figure"
            for fig, (fname, caption) in zip(got, files, strict=True):
                assert caption.strip(), f"{fn.__name__}: {fname} has no caption"
                res.append((f"{name}/{fn.__name__}/{fname}", fig, out / fname))
    return res


def test_every_case_with_a_figure_has_sample_data() -> None:
    assert set(load_figures()) <= set(samples.SAMPLE_DATA)


def test_figures_meet_the_standards(drawn: list[tuple[str, Any, Path]]) -> None:
    problems = [p for name, fig, _ in drawn for p in style.figure_problems(fig, name)]
    assert not problems, "\n".join(problems)


def test_figures_print_size(drawn: list[tuple[str, Any, Path]]) -> None:
    for name, fig, _ in drawn:
        w, _h = fig.get_size_inches()
        assert w >= style.MIN_WIDTH_IN - 1e-6, f"{name}: {w:.2f} in wide"
        assert getattr(fig, "sdfiber_dpi", 0) >= style.DPI, f"{name}: not written at {style.DPI}"


def test_png_at_print_resolution(tmp_path: Path) -> None:
    """A figure written for the report is ≥ 6 in × 150 dpi wide and says 150 dpi."""
    from PIL import Image

    figs = load_figures()
    case = {c["name"]: c for c in _doc()["cases"]}["jeffery_unbounded"]
    files = figs["jeffery_unbounded"][0](case, tmp_path)
    with Image.open(tmp_path / files[0][0]) as im:
        w, _ = im.size
        dpi = im.info.get("dpi", (0, 0))[0]
    assert w >= style.MIN_WIDTH_IN * style.DPI - 2, f"{w} px wide"
    assert round(dpi) >= style.DPI, f"{dpi} dpi"


#: figures of statistical quantities (means over time or seeds): they must show error bars
STATISTICAL = ("suspension_viscosity_fraction", "suspension_consistency")


def test_statistical_figures_have_error_bars(drawn: list[tuple[str, Any, Path]]) -> None:
    from matplotlib.container import ErrorbarContainer

    for name, fig, _ in drawn:
        if not name.startswith(STATISTICAL):
            continue
        bars = [c for ax in fig.axes for c in ax.containers
                if isinstance(c, ErrorbarContainer)]
        assert bars, f"{name}: a statistical figure without error bars"


def test_one_style_module() -> None:
    """Every figure module writes through report.style (no private savefig or rcParams)."""
    import report.plots as plots

    for f in sorted(Path(plots.__file__).parent.glob("*.py")):
        src = f.read_text()
        assert ".savefig(" not in src, f"{f.name}: write figures with style.save_figure"
        assert "rcParams" not in src, f"{f.name}: set styles in report/style.py"


def test_checker_catches_defects(tmp_path: Path) -> None:
    """The checks are not vacuous: a figure with each defect is flagged."""
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(figsize=(3.0, 2.0))
    x = np.linspace(0, 1, 50)
    for k in range(10):
        ax.plot(x, 1e4 + 1e-3 * k * x, label=f"s{k}")
    ax.set_xlabel("x")
    ax.legend(loc="center")
    ax.yaxis.get_major_formatter().set_useOffset(True)
    ax.set_xticks(np.linspace(0, 1, 60))
    found = " ".join(style.figure_problems(fig))
    plt.close(fig)
    for what in ("wide", "lacks '[unit]'", "offset", "overlapping", "series", "legend over"):
        assert what in found, what
