"""Type stubs of the compiled module ``sinew._sinew`` (re-exported by ``sinew``)."""

from collections.abc import Sequence
from os import PathLike
from typing import Any, Literal, TypeAlias, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "Creature",
    "CreatureError",
    "Evolution",
    "EvolutionError",
    "Program",
    "ProgramError",
    "SCORING_SETTINGS",
    "SETTINGS",
    "Simulator",
    "SinewError",
    "StoreError",
    "TASK_SETTINGS",
    "TaskEvaluator",
    "__version__",
    "evaluate",
    "run",
    "trace",
]
__version__: str
SETTINGS: list[str]
TASK_SETTINGS: list[str]
SCORING_SETTINGS: list[str]

# Type aliases of the stub only (stubtest's allowlist names them).
Task: TypeAlias = Literal["walk", "jump", "climb"]
Limit: TypeAlias = float | Literal["off"] | None
ProgramLike: TypeAlias = Program | Sequence[int]

class SinewError(Exception): ...

class CreatureError(SinewError):
    file: str | None
    line: int | None
    column: int | None
    help: str | None
    problems: list[dict[str, Any]]

class ProgramError(SinewError):
    file: str | None
    line: int | None
    column: int | None
    help: str | None
    problems: list[dict[str, Any]]

class StoreError(SinewError): ...
class EvolutionError(SinewError): ...

@final
class Creature:
    @staticmethod
    def from_file(path: str | PathLike[str]) -> Creature: ...
    @staticmethod
    def from_toml(text: str, name: str = ...) -> Creature: ...
    @property
    def name(self) -> str: ...
    @property
    def opcode_count(self) -> int: ...
    @property
    def opcodes(self) -> list[tuple[int, str]]: ...
    @property
    def toml(self) -> str: ...
    @property
    def particle_names(self) -> list[str]: ...
    @property
    def mass(self) -> float: ...
    @property
    def body_length(self) -> float: ...
    @property
    def parts(self) -> dict[str, int]: ...

@final
class Program:
    def __new__(cls, opcodes: Sequence[int], loop: bool = True) -> Program: ...
    @staticmethod
    def from_file(path: str | PathLike[str]) -> Program: ...
    @staticmethod
    def from_json(text: str, name: str = ...) -> Program: ...
    @staticmethod
    def random(
        creature: Creature, seed: int = 0, length: int = 20, nothing_ratio: float = ..., loop: bool = True
    ) -> Program: ...
    @property
    def opcodes(self) -> list[int]: ...
    @property
    def loop(self) -> bool: ...
    def to_json(self) -> str: ...
    def save(self, path: str | PathLike[str]) -> None: ...
    def __len__(self) -> int: ...

def run(
    creature: Creature,
    program: Program,
    seconds: float = 5.0,
    task: Task | None = None,
    *,
    max_tilt: Limit = None,
    max_froude: Limit = None,
    count_flight: bool = False,
    effort: float | None = None,
    target_speed: float | None = None,
    steady: bool | None = None,
) -> dict[str, Any]: ...
def trace(
    creature: Creature, program: Program, seconds: float = 5.0, every: int = 1
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
def evaluate(
    creature: Creature,
    programs: Sequence[ProgramLike],
    threads: int = 0,
    *,
    preset: Literal["default", "paper"] | None = None,
    task: Task | None = None,
    seconds: float | None = None,
    max_tilt: Limit = None,
    max_froude: Limit = None,
    count_flight: bool = False,
    effort: float | None = None,
    target_speed: float | None = None,
    steady: bool | None = None,
    terrains: Sequence[str | PathLike[str]] | None = None,
    terrain_score: Literal["mean", "min"] | None = None,
    contraction_time: float | None = None,
    force_caps: Literal["creature", "off"] | None = None,
    config: str | PathLike[str] | None = None,
) -> npt.NDArray[np.float64]: ...

@final
class TaskEvaluator:
    def __new__(
        cls,
        creature: Creature,
        *,
        preset: Literal["default", "paper"] | None = None,
        task: Task | None = None,
        seconds: float | None = None,
        max_tilt: Limit = None,
        max_froude: Limit = None,
        count_flight: bool = False,
        effort: float | None = None,
        target_speed: float | None = None,
        steady: bool | None = None,
        terrains: Sequence[str | PathLike[str]] | None = None,
        terrain_score: Literal["mean", "min"] | None = None,
        contraction_time: float | None = None,
        force_caps: Literal["creature", "off"] | None = None,
        config: str | PathLike[str] | None = None,
    ) -> TaskEvaluator: ...
    @staticmethod
    def from_settings_json(creature_text: str, settings_json: str) -> TaskEvaluator: ...
    def evaluate(self, programs: Sequence[ProgramLike], threads: int = 0) -> npt.NDArray[np.float64]: ...
    @property
    def task(self) -> Task: ...
    @property
    def settings_json(self) -> str: ...

@final
class Evolution:
    def __new__(
        cls,
        creature: Creature,
        store: str | PathLike[str] | None = None,
        *,
        preset: Literal["default", "paper"] | None = None,
        task: Task | None = None,
        population: int | None = None,
        generations: int | None = None,
        target_fitness: float | None = None,
        seconds: float | None = None,
        max_tilt: Limit = None,
        max_froude: Limit = None,
        count_flight: bool = False,
        effort: float | None = None,
        target_speed: float | None = None,
        steady: bool | None = None,
        terrains: Sequence[str | PathLike[str]] | None = None,
        terrain_score: Literal["mean", "min"] | None = None,
        seed: int | None = None,
        threads: int | None = None,
        crossover: float | None = None,
        clones: Literal["mutate", "keep"] | None = None,
        mutation: float | None = None,
        selection: Literal["tournament", "roulette", "rank"] | None = None,
        elitism: int | None = None,
        islands: int | None = None,
        crossover_kind: Literal["one-point", "aligned"] | None = None,
        local_search: bool | None = None,
        contraction_time: float | None = None,
        force_caps: Literal["creature", "off"] | None = None,
        config: str | PathLike[str] | None = None,
    ) -> Evolution: ...
    @staticmethod
    def resume(run_id: int, store: str | PathLike[str], threads: int | None = None) -> Evolution: ...
    def ask(self) -> list[Program]: ...
    def tell(self, fitness: Sequence[float] | npt.NDArray[np.float64]) -> dict[str, Any]: ...
    def evaluate(self, programs: Sequence[ProgramLike], threads: int | None = None) -> npt.NDArray[np.float64]: ...
    def run(self) -> Evolution: ...
    def interrupt(self) -> None: ...
    @property
    def done(self) -> bool: ...
    @property
    def generation(self) -> int: ...
    @property
    def evaluations(self) -> int: ...
    @property
    def known(self) -> list[float | None]: ...
    @property
    def run_id(self) -> int: ...
    @property
    def store(self) -> str | None: ...
    @property
    def task(self) -> Task: ...
    @property
    def settings(self) -> dict[str, Any]: ...
    @property
    def settings_json(self) -> str: ...
    @property
    def creature_toml(self) -> str: ...
    @property
    def history(self) -> list[dict[str, Any]]: ...
    @property
    def best_program(self) -> Program | None: ...
    @property
    def best_fitness(self) -> float | None: ...

@final
class Simulator:
    def __new__(cls, creature: Creature) -> Simulator: ...
    def reset(self) -> None: ...
    def set_actuators(self, springs: Sequence[int], torsion_springs: Sequence[int], claws: Sequence[int]) -> None: ...
    def advance(self, steps: int | None = None) -> None: ...
    @property
    def steps_per_opcode(self) -> int: ...
    @property
    def opcode_seconds(self) -> float: ...
    @property
    def time(self) -> float: ...
    @property
    def unstable(self) -> bool: ...
    @property
    def state_hash(self) -> int: ...
    def positions(self) -> npt.NDArray[np.float64]: ...
    def velocities(self) -> npt.NDArray[np.float64]: ...
    def center_of_mass(self) -> tuple[float, float]: ...
    def joint_angles(self) -> npt.NDArray[np.float64]: ...
    def contacts(self) -> list[bool]: ...

