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


def docstrings():
    """(name, docstring) of the package, its classes, their methods and
    properties, and its functions."""
    import whipple

    seen = []
    for name in dir(whipple):
        obj = getattr(whipple, name)
        if name.startswith("_") or not (callable(obj) or isinstance(obj, type)):
            continue
        seen.append((f"whipple.{name}", obj.__doc__))
        if isinstance(obj, type):
            for attr, member in vars(obj).items():
                if not attr.startswith("_"):
                    seen.append((f"whipple.{name}.{attr}", getattr(member, "__doc__", None)))
    return [(n, d) for n, d in seen if d and ">>>" in d]


def test_every_docstring_example_runs(tmp_path, monkeypatch):
    """The docstrings' examples, run as doctests (the extension's methods
    are not found by doctest.testmod, so they are collected here)."""
    import doctest

    (tmp_path / "whipple").symlink_to(REPO / "whipple")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    found = docstrings()
    assert len(found) >= 15, f"only {len(found)} docstrings have examples"
    parser = doctest.DocTestParser()
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    for name, doc in found:
        runner.run(parser.get_doctest(doc, {}, name, None, 0))
    results = runner.summarize(verbose=False)
    assert results.failed == 0, f"{results.failed} of {results.attempted} docstring examples failed"
    assert results.attempted >= 15
