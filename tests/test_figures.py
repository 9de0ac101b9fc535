"""Every registered report figure meets the figure standards of :mod:`report.style`.

Each figure function is drawn from a results file — ``$SDFIBER_RESULTS`` when set (a real
run), with synthetic data (:mod:`report.samples`) for every case that file lacks — and
the figure objects are checked: axis labels with a unit, no offset notation, no
overlapping tick labels, legends off the data, ≤ 8 series per panel, ≥ 6 in wide at
≥ 150 dpi.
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
            with style.capture() as got:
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
    from PIL import Image

    for name, _, png in drawn:
        with Image.open(png) as im:
            w, _ = im.size
            dpi = im.info.get("dpi", (0, 0))[0]
        assert w >= style.MIN_WIDTH_IN * style.DPI - 2, f"{name}: {w} px wide"
        assert round(dpi) >= style.DPI, f"{name}: {dpi} dpi"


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
    ax.set_xticks(np.linspace(0, 1, 60))
    found = " ".join(style.figure_problems(fig))
    plt.close(fig)
    for what in ("wide", "lacks '[unit]'", "offset", "overlapping", "series", "legend over"):
        assert what in found, what
