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


def test_a_killed_driver_resumes_with_the_cli(inchworm_path, cli, tmp_path):
    """Kill `python -m sinew evolve --ray` mid-run; `sinew evolve --resume` finishes the same run."""
    import time

    store = str(tmp_path / "killed.db")
    settings = {"population": 16, "generations": 40, "seed": 2}
    args = ["evolve", inchworm_path, "--quiet", "--store", store, "--ray", "local", "--ray-actors", "1"]
    for k, v in settings.items():
        args += [f"--{k}", str(v)]
    driver = subprocess.Popen([sys.executable, "-m", "sinew", *args], start_new_session=True,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    recorded = 0
    deadline = time.monotonic() + 120
    try:
        while recorded < 3 and time.monotonic() < deadline and driver.poll() is None:
            time.sleep(0.1)
            shown = cli("runs", "show", "1", "--store", store, "--json", check=False)
            if shown.returncode == 0:
                recorded = len(json.loads(shown.stdout)["history"])
    finally:
        os.killpg(driver.pid, signal.SIGKILL)
        driver.wait()
    assert 3 <= recorded < 40, f"the driver was not killed mid-run ({recorded} generations recorded)"
    resumed = json.loads(cli("evolve", "--resume", "1", "--store", store, "--json", "--quiet").stdout)
    whole_args = ["evolve", inchworm_path, "--json", "--quiet", "--store", str(tmp_path / "whole.db")]
    for k, v in settings.items():
        whole_args += [f"--{k}", str(v)]
    whole = json.loads(cli(*whole_args).stdout)
    assert without_wall_time(resumed["history"]) == without_wall_time(whole["history"])


def test_two_nodes_and_a_node_removed_mid_run(inchworm_path, cli, tmp_path):
    """A two-node `ray.cluster_utils.Cluster` on loopback; one node is removed during the run."""
    from ray.cluster_utils import Cluster

    if ray.is_initialized():
        ray.shutdown()
    cluster = Cluster(initialize_head=True, head_node_args={"num_cpus": 1, "include_dashboard": False})
    worker = cluster.add_node(num_cpus=1)
    cluster.wait_for_nodes()
    try:
        ray.init(address=cluster.address, log_to_driver=False)
        c = sinew.Creature.from_file(inchworm_path)
        removed: list[bool] = []
        retried: list[int] = []

        def remove_worker_node(evo, stats, evaluator):
            if evo.generation == 2 and not removed:
                cluster.remove_node(worker, allow_graceful=False)
                cluster.add_node(num_cpus=1)  # capacity for the replacement actor
                removed.append(True)
            retried.append(evaluator.retried_batches)

        evo = sinew.ray.evolve(c, num_actors=2, on_generation=remove_worker_node, **SETTINGS)
        # One of the two actors lived on the removed node (one CPU each), so its batch was redone.
        assert removed and retried[-1] >= 1
        shown = cli_run(cli, inchworm_path, tmp_path, "cli.db")
        assert without_wall_time(evo.history) == without_wall_time(shown["history"])
    finally:
        ray.shutdown()
        cluster.shutdown()
