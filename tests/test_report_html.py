"""report.html in a real browser: headless Chromium renders it, no image is broken, and
the executive summary is on the first screen (issue 17).

Skips with its reason when no Chromium is installed (Debian: ``apt-get install
chromium``).  The page is rendered twice: once to a screenshot (it must paint), once
with ``--dump-dom`` after a probe script has written the summary's position and the
number of broken images into the DOM.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from report import samples, style
from report.build import build_report

BROWSER = next((b for b in ("chromium", "chromium-browser", "google-chrome")
                if shutil.which(b)), None)
pytestmark = pytest.mark.skipif(BROWSER is None, reason="no headless Chromium on PATH "
                                "(apt-get install chromium)")
WIDTH, HEIGHT = 1280, 800

PROBE = (
    "<script>window.addEventListener('load',function(){"
    "var s=document.getElementById('summary').getBoundingClientRect();"
    "var h=document.getElementById('headline').getBoundingClientRect();"
    "var bad=Array.prototype.filter.call(document.images,function(i){"
    "return !i.complete||i.naturalWidth===0;}).length;"
    "document.body.setAttribute('data-probe',JSON.stringify({summary:s.top,"
    "headline:h.top,broken:bad,images:document.images.length,"
    "details:document.querySelectorAll('details').length}));});</script>"
)


def _chromium(*args: str) -> subprocess.CompletedProcess[str]:
    assert BROWSER is not None
    return subprocess.run([BROWSER, "--headless", "--no-sandbox", "--disable-gpu",
                           "--hide-scrollbars", f"--window-size={WIDTH},{HEIGHT}",
                           "--virtual-time-budget=5000", *args],
                          capture_output=True, text=True, timeout=120)


@pytest.fixture(scope="module")
def page(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """report.html of a small synthetic document."""
    d = tmp_path_factory.mktemp("html")
    doc = samples.sample_results()
    doc["cases"] = [c for c in doc["cases"] if c["name"] in
                    ("jeffery_unbounded", "performance", "broken_case", "free_pair_shear")]
    (d / "results.json").write_text(json.dumps(doc))
    with style.draft():
        _, ht = build_report(d / "results.json", d / "report")
    return ht


def test_renders_to_a_screenshot(page: Path, tmp_path: Path) -> None:
    shot = tmp_path / "shot.png"
    _chromium(f"--screenshot={shot}", page.as_uri())
    assert shot.is_file(), "Chromium wrote no screenshot"
    from PIL import Image

    with Image.open(shot) as im:
        assert im.size == (WIDTH, HEIGHT)
        colours = im.convert("L").getcolors(maxcolors=1 << 16)
    assert colours is None or len(colours) > 8, "the screenshot is blank"


def test_summary_on_first_screen_and_no_broken_images(page: Path, tmp_path: Path) -> None:
    probed = tmp_path / "probed.html"
    probed.write_text(page.read_text().replace("</body>", PROBE + "</body>"))
    out = _chromium("--dump-dom", probed.as_uri()).stdout
    m = re.search(r'data-probe="([^"]+)"', out)
    assert m, "the probe did not run (no data-probe in the dumped DOM)"
    probe = json.loads(m.group(1).replace("&quot;", '"'))
    assert 0 <= probe["summary"] < HEIGHT / 4, probe
    assert probe["headline"] < HEIGHT, probe  # the headline table starts on screen one
    assert probe["images"] > 0 and probe["broken"] == 0, probe
    assert probe["details"] >= 3, probe
