"""Evolution over a Ray cluster, bit-identical to ``sinew evolve``.

Each generation is split into sub-batches that Ray actors evaluate through
the Rust evaluator (each actor builds the creature and task once). Results
carry their index, so the order in which batches come back never matters,
and a batch whose actor dies is evaluated again by another actor: a lost
worker costs time, never correctness. The driver (this process) owns the
run store and writes it exactly as ``sinew evolve`` does, so a killed
driver resumes with ``sinew evolve --resume`` or :meth:`Evolution.resume`.

>>> import sinew, sinew.ray                                  # doctest: +SKIP
>>> c = sinew.Creature.from_file("examples/creatures/inchworm.toml")
>>> evo = sinew.ray.evolve(c, task="walk", generations=20, address="auto")
>>> evo.best_fitness
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable, Sequence
from typing import Any

from sinew._sinew import Creature, Evolution, TaskEvaluator

__all__ = ["RayEvaluator", "evolve"]

# Programs per sub-batch are a multiple of the Rust evaluator's lane width
# (four programs step side by side), so no lane runs half empty.
_LANE_WIDTH = 4


def _ray() -> Any:
    try:
        import ray
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            "sinew.ray needs Ray: pip install 'ray[default]' (see docs/python.md)"
        ) from e
    return ray


class _Worker:
    """One actor: a creature and a task built once, evaluating sub-batches."""

    def __init__(self, creature_text: str, settings_json: str) -> None:
        self._evaluator = TaskEvaluator.from_settings_json(creature_text, settings_json)

    def evaluate(self, start: int, programs: list[list[int]]) -> tuple[int, list[float]]:
        return start, self._evaluator.evaluate(programs, threads=1).tolist()

    def pid(self) -> int:
        return os.getpid()


class RayEvaluator:
    """Evaluates generations on Ray actors.

    ``address``: ``None`` or ``"local"`` starts (or reuses) a Ray instance in
    this process; ``"auto"`` joins the cluster ``ray start`` made on this
    machine; ``"HOST:PORT"`` joins a cluster's head. ``num_actors`` defaults
    to one per CPU of the cluster. ``batches_per_actor`` splits each
    generation finer, so a slow or lost actor delays less. A batch whose
    actor dies is given to a new actor, up to ``max_retries`` times.

    ``begin(creature_text, settings_json)`` starts the actors;
    ``evaluate(programs)`` returns the fitness list in program order.
    """

    def __init__(
        self,
        address: str | None = None,
        num_actors: int | None = None,
        batches_per_actor: int = 2,
        max_retries: int = 3,
    ) -> None:
        if num_actors is not None and num_actors < 1:
            raise ValueError(f"num_actors must be at least 1, not {num_actors}")
        if batches_per_actor < 1:
            raise ValueError(f"batches_per_actor must be at least 1, not {batches_per_actor}")
        self.address = address
        self.num_actors = num_actors
        self.batches_per_actor = batches_per_actor
        self.max_retries = max_retries
        self.retried_batches = 0
        self.generation_overhead: list[float] = []
        self._actors: list[Any] = []
        self._spec: tuple[str, str] | None = None

    # -- cluster -----------------------------------------------------------
    def _connect(self) -> None:
        ray = _ray()
        if ray.is_initialized():
            return
        kwargs: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False}
        if self.address not in (None, "local"):
            kwargs["address"] = self.address
        ray.init(**kwargs)

    def _new_actor(self) -> Any:
        ray = _ray()
        assert self._spec is not None
        remote = ray.remote(num_cpus=1, max_restarts=0)(_Worker)
        return remote.remote(*self._spec)

    def begin(self, creature_text: str, settings_json: str) -> None:
        """Connects to the cluster and starts the actors for this run."""
        ray = _ray()
        self._connect()
        self._spec = (creature_text, settings_json)
        n = self.num_actors
        if n is None:
            n = max(1, int(ray.cluster_resources().get("CPU", 1)))
        self._actors = [self._new_actor() for _ in range(n)]
        # Wait until every actor is up, so start-up time is not charged to generation 0.
        ray.get([a.pid.remote() for a in self._actors])

    def actor_pids(self) -> list[int]:
        """The process id of each live actor (for tests and monitoring)."""
        ray = _ray()
        return list(ray.get([a.pid.remote() for a in self._actors]))

    def shutdown(self) -> None:
        """Stops the actors (the cluster stays up)."""
        ray = _ray()
        for a in self._actors:
            ray.kill(a)
        self._actors = []

    # -- evaluation --------------------------------------------------------
    def evaluate(self, programs: Sequence[Sequence[int]]) -> list[float]:
        """The fitness of each program, in order, evaluated on the actors."""
        ray = _ray()
        if not self._actors:
            raise RuntimeError("RayEvaluator.evaluate before begin(): start the actors first")
        started = time.perf_counter()
        programs = [list(p) for p in programs]
        n = len(programs)
        pieces = max(1, len(self._actors) * self.batches_per_actor)
        size = max(_LANE_WIDTH, math.ceil(n / pieces / _LANE_WIDTH) * _LANE_WIDTH)
        batches = [(s, programs[s : s + size]) for s in range(0, n, size)]
        result: list[float | None] = [None] * n
        attempts = dict.fromkeys(range(len(batches)), 0)
        pending: dict[Any, tuple[int, int]] = {}  # ref -> (batch index, actor index)

        def submit(b: int, actor: int) -> None:
            start, chunk = batches[b]
            ref = self._actors[actor].evaluate.remote(start, chunk)
            pending[ref] = (b, actor)

        for b in range(len(batches)):
            submit(b, b % len(self._actors))
        busy_seconds = 0.0
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            ref = done[0]
            b, actor = pending.pop(ref)
            try:
                t0 = time.perf_counter()
                start, values = ray.get(ref)
                busy_seconds += time.perf_counter() - t0
            except (ray.exceptions.RayActorError, ray.exceptions.WorkerCrashedError):
                attempts[b] += 1
                if attempts[b] > self.max_retries:
                    raise RuntimeError(
                        f"a batch of {len(batches[b][1])} programs failed on {attempts[b]} actors in a row; "
                        "check the cluster (ray status)"
                    ) from None
                self.retried_batches += 1
                # Replace the dead actor and give the batch to it.
                self._actors[actor] = self._new_actor()
                submit(b, actor)
                continue
            result[start : start + len(values)] = values
        self.generation_overhead.append(time.perf_counter() - started)
        if any(v is None for v in result):  # pragma: no cover - a bug, not a user error
            raise RuntimeError("some programs were not evaluated")
        return [float(v) for v in result]  # type: ignore[arg-type]


def evolve(
    creature: Creature,
    *,
    address: str | None = None,
    num_actors: int | None = None,
    store: str | os.PathLike[str] | None = None,
    on_generation: Callable[[Evolution, dict[str, Any], RayEvaluator], None] | None = None,
    **settings: Any,
) -> Evolution:
    """Evolves a program for ``creature`` with its generations evaluated on Ray.

    Takes every keyword of :class:`sinew.Evolution` (the options of ``sinew
    evolve``: ``task``, ``population``, ``generations``, ``seed``,
    ``max_tilt``, ...) and gives the same run, bit for bit, as ``sinew
    evolve`` with them. ``store`` records the run (a path) or keeps it in
    memory (``None``). ``on_generation(evolution, stats, evaluator)`` is
    called after each generation. Returns the finished :class:`Evolution`.
    """
    evo = Evolution(creature, store=store, **settings)
    evaluator = RayEvaluator(address=address, num_actors=num_actors)
    evaluator.begin(evo.creature_toml, evo.settings_json)
    try:
        while not evo.done:
            # As `sinew evolve`: a program scored the generation before is not played again.
            known = evo.known
            todo = [p.opcodes for p, k in zip(evo.ask(), known) if k is None]
            scored = iter(evaluator.evaluate(todo) if todo else [])
            fitness = [k if k is not None else next(scored) for k in known]
            stats = evo.tell(fitness)
            if on_generation is not None:
                on_generation(evo, stats, evaluator)
    except BaseException:
        evo.interrupt()
        raise
    finally:
        evaluator.shutdown()
    return evo
