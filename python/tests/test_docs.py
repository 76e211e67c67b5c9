"""The Python examples of README.md and docs/python.md run as written."""

from __future__ import annotations

import re

import pytest

from conftest import ROOT


def python_blocks(path: str) -> list[str]:
    text = (ROOT / path).read_text()
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


def runnable(block: str) -> bool:
    # Blocks that join a cluster started by `ray start` are shown, not run
    # here; test_ray.py makes the same calls on a local cluster.
    return 'address="auto"' not in block


@pytest.mark.parametrize("path", ["README.md", "docs/python.md"])
def test_python_blocks_run_in_order(path, tmp_path, monkeypatch, capsys):
    blocks = [b for b in python_blocks(path) if runnable(b)]
    assert blocks, f"{path} has no Python example"
    # Run from the checkout (the examples' paths are relative to it), with
    # any store an example makes kept out of it.
    monkeypatch.chdir(ROOT)
    namespace: dict = {}
    for i, block in enumerate(blocks):
        code = block.replace('"sinew.db"', repr(str(tmp_path / "sinew.db")))
        exec(compile(code, f"{path} (Python example {i + 1})", "exec"), namespace)
    printed = capsys.readouterr().out
    if path == "README.md":
        evo = namespace["evo"]
        assert evo.done and evo.best_fitness > 0 and str(evo.run_id) in printed
    else:
        assert namespace["evo"].done
        assert "random agent:" in printed and namespace["info"]["time"] == pytest.approx(5.0)
        assert "mine.toml 2 11" in printed
