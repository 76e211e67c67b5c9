"""Evolution on a Ray cluster on this machine (loopback): the same run, even when a worker dies."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys

import pytest

ray = pytest.importorskip("ray")

import sinew  # noqa: E402
import sinew.ray  # noqa: E402
from conftest import without_wall_time  # noqa: E402

SETTINGS = {"population": 24, "generations": 5, "seed": 9}


@pytest.fixture(scope="module")
def cluster():
    """A local Ray instance with 2 CPUs, shared by the tests of this module."""
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield
    ray.shutdown()


def cli_run(cli, creature, tmp_path, name):
    args = ["evolve", creature, "--store", str(tmp_path / name), "--json", "--quiet"]
    for k, v in SETTINGS.items():
        args += [f"--{k}", str(v)]
    return json.loads(cli(*args).stdout)


@pytest.mark.parametrize("actors", [1, 2])
def test_ray_evolve_is_the_cli_run(cluster, inchworm_path, cli, tmp_path, actors):
    c = sinew.Creature.from_file(inchworm_path)
    evo = sinew.ray.evolve(c, num_actors=actors, store=str(tmp_path / "ray.db"), **SETTINGS)
    shown = cli_run(cli, inchworm_path, tmp_path, "cli.db")
    assert evo.best_fitness == shown["best_fitness"]
    assert evo.best_program.opcodes == shown["best_program"]["opcodes"]
    assert without_wall_time(evo.history) == without_wall_time(shown["history"])


def test_a_killed_worker_costs_time_not_correctness(cluster, inchworm_path, cli, tmp_path):
    c = sinew.Creature.from_file(inchworm_path)
    killed: list[int] = []
    retried: list[int] = []

    def kill_one(evo, stats, evaluator):
        if evo.generation == 2 and not killed:
            pid = evaluator.actor_pids()[0]
            os.kill(pid, signal.SIGKILL)
            killed.append(pid)
        retried.append(evaluator.retried_batches)

    evo = sinew.ray.evolve(c, num_actors=2, on_generation=kill_one, **SETTINGS)
    assert killed and retried[-1] >= 1, "the dead actor's batch was not evaluated again"
    shown = cli_run(cli, inchworm_path, tmp_path, "cli.db")
    assert without_wall_time(evo.history) == without_wall_time(shown["history"])


def test_python_m_sinew_evolve_ray_is_the_cli_run(inchworm_path, cli, tmp_path):
    args = ["evolve", inchworm_path, "--json", "--quiet"]
    for k, v in SETTINGS.items():
        args += [f"--{k}", str(v)]
    ours = subprocess.run(
        [sys.executable, "-m", "sinew", *args, "--store", str(tmp_path / "r.db"), "--ray", "local",
         "--ray-actors", "2"],
        capture_output=True, text=True, check=True,
    )
    theirs = cli_run(cli, inchworm_path, tmp_path, "c.db")
    got = json.loads(ours.stdout)
    assert without_wall_time(got["history"]) == without_wall_time(theirs["history"])
    # The driver wrote the store as `sinew evolve` does.
    runs = json.loads(cli("runs", "list", "--store", str(tmp_path / "r.db"), "--json").stdout)
    assert runs[0]["status"] == "finished"


def test_a_cluster_started_with_ray_start(inchworm_path, cli, tmp_path):
    """`ray start --head` on loopback, joined by address, as docs/python.md shows."""
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    ray_cli = os.path.join(os.path.dirname(sys.executable), "ray")
    env = dict(os.environ, RAY_ADDRESS="")
    subprocess.run(
        [ray_cli, "start", "--head", "--node-ip-address=127.0.0.1", f"--port={port}",
         "--num-cpus=2", "--include-dashboard=false", "--disable-usage-stats"],
        check=True, capture_output=True, text=True, env=env,
    )
    try:
        args = ["evolve", inchworm_path, "--json", "--quiet", "--store", str(tmp_path / "r.db"),
                "--ray", f"127.0.0.1:{port}"]
        for k, v in SETTINGS.items():
            args += [f"--{k}", str(v)]
        ours = subprocess.run([sys.executable, "-m", "sinew", *args], capture_output=True, text=True,
                              env=env)
        assert ours.returncode == 0, ours.stderr
        theirs = cli_run(cli, inchworm_path, tmp_path, "c.db")
        assert without_wall_time(json.loads(ours.stdout)["history"]) == without_wall_time(theirs["history"])
    finally:
        subprocess.run([ray_cli, "stop", "--force"], capture_output=True, env=env)
