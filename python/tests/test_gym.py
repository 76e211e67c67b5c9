"""The Gymnasium environment: passes check_env, deterministic, rewards the task."""

from __future__ import annotations

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env  # noqa: E402

import sinew  # noqa: E402
from sinew.gym import CreatureEnv  # noqa: E402

CREATURES = ["inchworm", "quadruped", "wall_climber"]


@pytest.mark.parametrize("name", CREATURES)
def test_check_env_passes(name):
    from conftest import EXAMPLES

    env = CreatureEnv(str(EXAMPLES / "creatures" / f"{name}.toml"), seconds=0.5)
    check_env(env, skip_render_check=True)


def test_same_actions_give_the_same_episode(inchworm_path):
    def episode(seed: int) -> list[tuple[np.ndarray, float]]:
        env = CreatureEnv(inchworm_path, seconds=1.0)
        env.action_space.seed(42)
        obs, _ = env.reset(seed=seed)
        out = [(obs, 0.0)]
        done = False
        while not done:
            obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
            out.append((obs, reward))
            done = terminated or truncated
        return out

    a, b = episode(1), episode(7)
    ticks = round(1.0 / sinew.Simulator(sinew.Creature.from_file(inchworm_path)).opcode_seconds)
    assert len(a) == len(b) == ticks + 1  # one op-code period per step, plus the reset
    for (oa, ra), (ob, rb) in zip(a, b):
        assert np.array_equal(oa, ob) and ra == rb


def test_walk_reward_sums_to_the_displacement(inchworm_path):
    c = sinew.Creature.from_file(inchworm_path)
    env = CreatureEnv(c, task="walk", seconds=2.0)
    obs, info = env.reset(seed=0)
    start = info["center_of_mass"][0]
    total = 0.0
    rng = np.random.default_rng(3)
    done = False
    while not done:
        obs, reward, terminated, truncated, info = env.step(rng.integers(env.action_space.nvec))
        total += reward
        done = terminated or truncated
        assert env.observation_space.contains(obs)
    assert total == pytest.approx(info["center_of_mass"][0] - start, abs=1e-12)
    assert info["time"] == pytest.approx(2.0)


def test_bad_actions_and_settings_are_explained(inchworm_path):
    env = CreatureEnv(inchworm_path)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="this creature takes 3"):
        env.step(np.zeros(5, dtype=np.int64))
    with pytest.raises(ValueError, match="a muscle state is 0"):
        env.step(np.array([3, 0, 0]))
    with pytest.raises(ValueError, match="unknown task"):
        CreatureEnv(inchworm_path, task="swim")
