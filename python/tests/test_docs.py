"""The Python examples of the README and of the guide's Python page, run as
written: each ```python block in a fresh namespace, from a scratch
directory that sees the repository's whipple/ folder (where the examples
name their files), with matplotlib drawing off screen."""

import os
import pathlib
import re

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
PAGES = [REPO / "README.md", REPO / "docs" / "python.md"]


def blocks(page):
    return re.findall(r"^```python\n(.*?)^```", page.read_text(), re.S | re.M)


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_every_python_example_runs(page, tmp_path, monkeypatch):
    examples = blocks(page)
    assert examples, f"{page}: no Python example"
    (tmp_path / "whipple").symlink_to(REPO / "whipple")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    for code in examples:
        if "bicycleparameters" in code:
            pytest.importorskip("bicycleparameters")
        if "matplotlib" in code:
            pytest.importorskip("matplotlib")
        exec(compile(code, str(page), "exec"), {"__name__": "__example__"})
