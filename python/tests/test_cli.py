"""`python -m sinew`: the `sinew` binary run from Python, with `evolve --ray`;
and `sinew evolve --evaluator` with an evaluator written in Python."""

from __future__ import annotations

import json
import os
import shlex
import subprocess
import sys

from conftest import ROOT, without_wall_time


def py_sinew(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "sinew", *args], capture_output=True, text=True, env=env
    )


def test_commands_print_what_the_binary_prints(inchworm_path, inchworm_program_path, cli):
    args = ["run", inchworm_path, "-p", inchworm_program_path, "--seconds", "2", "--json"]
    ours = py_sinew(*args)
    assert ours.returncode == 0
    assert json.loads(ours.stdout) == json.loads(cli(*args).stdout)


def test_bad_input_exits_2_with_the_message(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[[particle]]\nname = 1\n")
    shown = py_sinew("check", str(bad))
    assert shown.returncode == 2 and "bad.toml" in shown.stderr
    shown = py_sinew("evolve", "--ray-actors", "2", str(bad))
    assert shown.returncode == 2


def test_help_names_the_ray_options():
    shown = py_sinew("evolve", "--help")
    assert shown.returncode == 0
    assert "--ray <ADDRESS>" in shown.stdout and "--ray-actors <N>" in shown.stdout
    assert "python -m sinew" in shown.stdout


def test_evolve_without_ray_is_the_binary_run(inchworm_path, cli, tmp_path):
    args = ["evolve", inchworm_path, "-n", "8", "-g", "3", "--seed", "4", "--json", "--quiet"]
    ours = json.loads(py_sinew(*args, "--store", str(tmp_path / "a.db")).stdout)
    theirs = json.loads(cli(*args, "--store", str(tmp_path / "b.db")).stdout)
    assert ours["best_program"] == theirs["best_program"]
    assert ours["best_fitness"] == theirs["best_fitness"]


def test_without_a_binary_it_says_how_to_install_one(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "SINEW_BIN"}
    env["PATH"] = str(tmp_path)  # no sinew here
    shown = py_sinew("check", "x.toml", env=env)
    assert shown.returncode == 2
    assert "cargo install --locked --path crates/sinew-cli" in shown.stderr
    assert "SINEW_BIN" in shown.stderr


def test_ray_options_belong_to_evolve():
    shown = py_sinew("run", "--ray", "auto")
    assert shown.returncode == 2 and "options of `evolve`" in shown.stderr
    shown = py_sinew("evolve", "--ray", "auto", "--ray-actors", "0")
    assert shown.returncode == 2 and "--ray-actors must be" in shown.stderr


def test_an_evaluator_written_in_python_gives_the_binary_run(inchworm_path, cli, tmp_path):
    """The protocol of `sinew evolve --evaluator`, spoken by the example in
    python/examples/evaluator.py: same result as the run evaluated by the binary."""
    args = ["evolve", inchworm_path, "-n", "8", "-g", "3", "--seed", "4", "--json", "--quiet"]
    example = ROOT / "python" / "examples" / "evaluator.py"
    command = shlex.join([sys.executable, str(example)])
    theirs = json.loads(cli(*args, "--store", str(tmp_path / "a.db")).stdout)
    ours = json.loads(
        cli(*args, "--store", str(tmp_path / "b.db"), "--evaluator", command).stdout
    )
    assert ours["best_program"] == theirs["best_program"]
    assert ours["best_fitness"] == theirs["best_fitness"]
    assert without_wall_time(ours["history"]) == without_wall_time(theirs["history"])
