"""`python -m sinew`: the command line of the binary, from Python."""

from __future__ import annotations

import json
import subprocess
import sys


def py_sinew(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "sinew", *args], capture_output=True, text=True)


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
