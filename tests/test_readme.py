"""The README's Python examples run as written (shorter runs), so the newcomer's page stays
true.  Not a physics check: the printed period is compared with Jeffery only by eye there;
the physics is checked by the benchmark cases."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_readme_python_examples_run(tmp_path: Path, monkeypatch) -> None:  # noqa: ANN001
    """Fails when an example names an API that does not exist or is called wrongly."""
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) <= 150, "the README is a newcomer's page: ~150 lines"
    code = "\n".join(re.findall(r"```python\n(.*?)```", text, re.S))
    assert code, "no python examples found"
    # shorter runs than the README's (the examples' physics is not what is tested here)
    code = code.replace("t_end=100.0, dt=0.05", "t_end=40.0, dt=0.2")
    code = code.replace("t_end=400.0, dt=1.0", "t_end=2.0, dt=1.0")
    monkeypatch.chdir(tmp_path)
    exec(compile(code, str(ROOT / "README.md"), "exec"), {})
    assert (tmp_path / "run.npz").exists() and (tmp_path / "run.csv").exists()
