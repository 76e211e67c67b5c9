"""The keyword lists: one list in Rust (`SettingsOptions::LIST`), and the stub and every call agree with it."""

from __future__ import annotations

import ast
import json
from pathlib import Path

import pytest

import sinew

STUB = Path(__file__).resolve().parents[1] / "sinew" / "_sinew.pyi"


def stub_keywords() -> dict[str, list[str]]:
    """The keyword-only parameters of each function and constructor of the stub."""
    found: dict[str, list[str]] = {}
    for node in ast.walk(ast.parse(STUB.read_text())):
        if isinstance(node, ast.ClassDef):
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and item.name == "__new__":
                    found[node.name] = [a.arg for a in item.args.kwonlyargs]
        elif isinstance(node, ast.FunctionDef) and node.args.kwonlyargs:
            found.setdefault(node.name, [a.arg for a in node.args.kwonlyargs])
    return found


@pytest.mark.parametrize(
    ("call", "names"),
    [
        ("Evolution", sinew.SETTINGS),
        ("TaskEvaluator", sinew.TASK_SETTINGS),
        ("evaluate", sinew.TASK_SETTINGS),
        ("run", sinew.SCORING_SETTINGS),
    ],
)
def test_the_stub_lists_each_calls_keywords(call, names):
    assert sorted(stub_keywords()[call]) == sorted(names)


def test_the_lists_nest_and_every_keyword_is_read(inchworm_path, inchworm_program_path):
    assert set(sinew.SCORING_SETTINGS) < set(sinew.TASK_SETTINGS) < set(sinew.SETTINGS)
    assert "threads" in sinew.SETTINGS and "seed" not in sinew.TASK_SETTINGS
    c = sinew.Creature.from_file(inchworm_path)
    p = sinew.Program.from_file(inchworm_program_path)
    # Every keyword given as None keeps its default: each is read, none is refused.
    evo = sinew.Evolution(c, **{name: None for name in sinew.SETTINGS})
    assert evo.generation == 0
    plain = sinew.evaluate(c, [p])
    assert sinew.evaluate(c, [p], **{name: None for name in sinew.TASK_SETTINGS}).tolist() == plain.tolist()
    assert sinew.run(c, p, **{name: None for name in sinew.SCORING_SETTINGS}) == sinew.run(c, p)


def test_run_takes_steady_as_sinew_run_does(inchworm_path, inchworm_program_path, cli):
    c = sinew.Creature.from_file(inchworm_path)
    p = sinew.Program.from_file(inchworm_program_path)
    off = sinew.run(c, p, task="walk", steady=False)
    assert off["fitness"] != sinew.run(c, p, task="walk")["fitness"]
    shown = cli("run", inchworm_path, "-p", inchworm_program_path, "--task", "walk", "--steady", "off", "--json").stdout
    assert json.loads(shown)["fitness"] == off["fitness"]


def test_an_unknown_keyword_lists_the_known_ones(inchworm_path):
    c = sinew.Creature.from_file(inchworm_path)
    with pytest.raises(TypeError, match="seed") as info:
        sinew.evaluate(c, [], seed=3)
    assert "max_tilt" in str(info.value)
