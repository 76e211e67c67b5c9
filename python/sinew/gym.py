"""A Gymnasium environment: any sinew creature as a reinforcement-learning task.

Each step sets every actuator for one op-code period (1/200 s by default):
the action is a ``MultiDiscrete`` vector with one entry per spring and per
torsion spring (0 contracted, 1 relaxed, 2 stretched) and per claw (0
release, 1 grip), in file order. The observation is a bounded ``Box``:
particle positions and velocities relative to the centre of mass, the
joint angles, and a 0/1 contact flag per particle. The reward is the
task's progress during the step: the centre of mass's horizontal advance
(walk), its rise above the best height so far (jump) or its height change
(climb), in metres. An episode ends (``terminated``) if the simulation
becomes unstable, and is cut off (``truncated``) after ``seconds``.

The physics is deterministic: the same actions give the same episode, bit
for bit, whatever the seed (the seed only matters to agents that sample
actions from ``action_space``).

>>> from sinew.gym import CreatureEnv                       # doctest: +SKIP
>>> env = CreatureEnv("examples/creatures/inchworm.toml", task="walk")
>>> obs, info = env.reset(seed=1)
>>> obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

try:
    import gymnasium
    from gymnasium import spaces
except ImportError as e:  # pragma: no cover - depends on the environment
    raise ImportError("sinew.gym needs Gymnasium: pip install gymnasium") from e

from sinew._sinew import Creature, Simulator

__all__ = ["CreatureEnv"]

_TASKS = ("walk", "jump", "climb")
# Bounds of the observation: positions within 20 m of the centre of mass,
# speeds within 100 m/s, angles within pi. A state outside them is clipped
# (a body that large or fast has left any believable motion far behind).
_POSITION_BOUND = 20.0
_SPEED_BOUND = 100.0


class CreatureEnv(gymnasium.Env[np.ndarray, np.ndarray]):
    """A creature (a :class:`sinew.Creature` or a path) as a Gymnasium environment.

    ``task``: ``"walk"``, ``"jump"`` or ``"climb"`` (the reward, see the
    module doc). ``seconds``: episode length in simulated seconds (default
    5, as ``sinew evolve``).
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        creature: Creature | str | os.PathLike[str],
        task: str = "walk",
        seconds: float = 5.0,
    ) -> None:
        if task not in _TASKS:
            raise ValueError(f"unknown task {task!r}: the tasks are walk, jump and climb")
        if not (seconds > 0 and np.isfinite(seconds)):
            raise ValueError(f"seconds must be a number greater than 0, not {seconds}")
        if not isinstance(creature, Creature):
            creature = Creature.from_file(os.fspath(creature))
        self.creature = creature
        self.task = task
        self.seconds = float(seconds)
        self._sim = Simulator(creature)
        parts = creature.parts
        self._n_springs = parts["springs"]
        self._n_torsions = parts["torsion_springs"]
        self._n_claws = parts["claws"]
        self._n_particles = parts["particles"]
        self._n_joints = parts["joints"]
        nvec = [3] * (self._n_springs + self._n_torsions) + [2] * self._n_claws
        if not nvec:
            raise ValueError(
                f"creature {creature.name!r} has no springs, torsion springs or claws: nothing to act on"
            )
        self.action_space = spaces.MultiDiscrete(np.array(nvec, dtype=np.int64))
        n = self._n_particles
        high = np.concatenate(
            [
                np.full(2 * n, _POSITION_BOUND),
                np.full(2 * n, _SPEED_BOUND),
                np.full(self._n_joints, np.pi),
                np.ones(n),
            ]
        )
        low = np.concatenate([-high[: 4 * n + self._n_joints], np.zeros(n)])
        self.observation_space = spaces.Box(low=low, high=high, dtype=np.float64)
        self._ticks = 0
        self._max_ticks = max(1, round(self.seconds / self._sim.opcode_seconds))
        self._best_height = 0.0
        self._last = (0.0, 0.0)

    def _observe(self) -> np.ndarray:
        pos = self._sim.positions()
        vel = self._sim.velocities()
        cx, cy = self._sim.center_of_mass()
        rel = pos - np.array([cx, cy])
        vcom = vel.mean(axis=0)
        obs = np.concatenate(
            [
                rel.ravel(),
                (vel - vcom).ravel(),
                self._sim.joint_angles(),
                np.asarray(self._sim.contacts(), dtype=np.float64),
            ]
        )
        return np.clip(obs, self.observation_space.low, self.observation_space.high)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        self._sim.reset()
        self._ticks = 0
        self._last = self._sim.center_of_mass()
        self._start = self._last
        self._best_height = 0.0
        return self._observe(), {"time": 0.0, "center_of_mass": self._last}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        a = np.asarray(action, dtype=np.int64).ravel()
        if a.shape != self.action_space.shape:
            raise ValueError(
                f"the action has {a.size} entries; this creature takes {self.action_space.shape[0]}"
                f" ({self._n_springs} springs, {self._n_torsions} torsion springs, {self._n_claws} claws)"
            )
        s, t = self._n_springs, self._n_torsions
        self._sim.set_actuators(a[:s].tolist(), a[s : s + t].tolist(), a[s + t :].tolist())
        self._sim.advance()
        self._ticks += 1
        com = self._sim.center_of_mass()
        if self.task == "walk":
            reward = com[0] - self._last[0]
        elif self.task == "climb":
            reward = com[1] - self._last[1]
        else:
            gain = com[1] - self._start[1]
            reward = max(0.0, gain - self._best_height)
            self._best_height = max(self._best_height, gain)
        self._last = com
        terminated = bool(self._sim.unstable)
        if terminated:
            reward = 0.0
        truncated = (not terminated) and self._ticks >= self._max_ticks
        info = {"time": self._sim.time, "center_of_mass": com}
        return self._observe(), float(reward), terminated, truncated, info
