"""sinew: animate any creature by evolution.

The same engine as the ``sinew`` command line, bit for bit: a creature
(particles, bones, joints, springs, torsion springs, claws) is moved by a
program of op-codes, and a genetic algorithm evolves the program for a task.

>>> import sinew
>>> c = sinew.Creature.from_file("examples/creatures/inchworm.toml")
>>> p = sinew.Program.from_file("examples/programs/inchworm.json")
>>> sinew.run(c, p, seconds=5.0)["displacement"]  # doctest: +SKIP
0.83...

See docs/python.md for the whole API, the Gymnasium environment
(``sinew.gym``) and evolution on a Ray cluster (``sinew.ray``).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from sinew._sinew import (
    SCORING_SETTINGS,
    SETTINGS,
    TASK_SETTINGS,
    Creature,
    CreatureError,
    Evolution,
    EvolutionError,
    Program,
    ProgramError,
    SinewError,
    Simulator,
    StoreError,
    TaskEvaluator,
    __version__,
    evaluate,
    run,
)
from sinew._sinew import trace as _trace

__all__ = [
    "SCORING_SETTINGS",
    "SETTINGS",
    "TASK_SETTINGS",
    "Creature",
    "CreatureError",
    "Evolution",
    "EvolutionError",
    "Program",
    "ProgramError",
    "SinewError",
    "Simulator",
    "StoreError",
    "TaskEvaluator",
    "Trace",
    "__version__",
    "evaluate",
    "run",
    "trace",
]


class Trace(NamedTuple):
    """Particle positions over time: what ``sinew trace`` writes as CSV."""

    positions: np.ndarray
    """float64 array ``[samples, particles, 2]``: x and y of every particle, m."""
    times: np.ndarray
    """float64 array ``[samples]``: the time of each sample, s."""
    particles: list[str]
    """The particle names, in file order (the second axis of ``positions``)."""


def trace(creature: Creature, program: Program, seconds: float = 5.0, every: int = 1) -> Trace:
    """Particle positions over time, as ``sinew trace`` writes them.

    Samples the start, then every ``every`` physics steps up to ``seconds``
    (fewer if the simulation becomes unstable). Returns a :class:`Trace`
    ``(positions, times, particles)``; ``positions[i, j]`` is particle ``j``
    at ``times[i]``, bit-identical to the CSV of ``sinew trace``.
    """
    positions, times = _trace(creature, program, seconds, every)
    return Trace(positions, times, creature.particle_names)
