"""Evolution by ask/tell: the run `sinew evolve` makes, in the same store."""

from __future__ import annotations

import json

import numpy as np
import pytest

import sinew
from conftest import without_wall_time

SETTINGS = {"population": 16, "generations": 4, "seed": 5}


def cli_evolve(cli, creature: str, store: str, *extra: str) -> dict:
    args = ["evolve", creature, "--store", store, "--json", "--quiet"]
    for k, v in SETTINGS.items():
        args += [f"--{k}", str(v)]
    return json.loads(cli(*args, *extra).stdout)


def test_ask_tell_gives_the_cli_run(inchworm_path, cli, tmp_path):
    store = str(tmp_path / "runs.db")
    c = sinew.Creature.from_file(inchworm_path)
    evo = sinew.Evolution(c, store=store, task="walk", max_tilt=45, **SETTINGS)
    while not evo.done:
        programs = evo.ask()
        assert len(programs) == 16 and all(p.loop for p in programs)
        evo.tell(sinew.evaluate(c, programs, task="walk", max_tilt=45))
    shown = cli_evolve(cli, inchworm_path, store, "--max-tilt", "45")
    assert evo.best_fitness == shown["best_fitness"]
    assert evo.best_program.opcodes == shown["best_program"]["opcodes"]
    assert without_wall_time(evo.history) == without_wall_time(shown["history"])
    runs = json.loads(cli("runs", "list", "--store", store, "--json").stdout)
    assert sorted(r["run_id"] for r in runs) == [1, 2]
    assert evo.settings["ga"]["population_size"] == 16


def test_run_and_evaluate_use_the_stored_settings(inchworm_path, cli, tmp_path):
    c = sinew.Creature.from_file(inchworm_path)
    evo = sinew.Evolution(c, **SETTINGS).run()
    assert evo.done and evo.store is None
    shown = cli_evolve(cli, inchworm_path, str(tmp_path / "s.db"))
    assert evo.best_fitness == shown["best_fitness"]


def test_clones_are_mutated_unless_kept_and_the_choice_is_stored(inchworm_path):
    c = sinew.Creature.from_file(inchworm_path)
    mutated = sinew.Evolution(c, **SETTINGS).run()
    kept = sinew.Evolution(c, clones="keep", **SETTINGS).run()
    assert mutated.settings["ga"]["clones"] == "mutate"
    assert kept.settings["ga"]["clones"] == "keep"
    assert [g["mean"] for g in kept.history] != [g["mean"] for g in mutated.history]


def test_resume_continues_a_run_either_way(inchworm_path, cli, tmp_path):
    store = str(tmp_path / "runs.db")
    c = sinew.Creature.from_file(inchworm_path)
    whole = cli_evolve(cli, inchworm_path, str(tmp_path / "whole.db"))
    # Python starts, stops after two generations; the CLI finishes it.
    evo = sinew.Evolution(c, store=store, **SETTINGS)
    for _ in range(2):
        evo.tell(evo.evaluate(evo.ask()))
    evo.interrupt()
    run_id = evo.run_id
    del evo
    resumed = json.loads(cli("evolve", "--resume", str(run_id), "--store", store, "--json", "--quiet").stdout)
    assert without_wall_time(resumed["history"]) == without_wall_time(whole["history"])
    # And the other way round: a stored interrupted run continued from Python.
    evo = sinew.Evolution(c, store=store, **SETTINGS)
    evo.tell(evo.evaluate(evo.ask()))
    evo.interrupt()
    again = sinew.Evolution.resume(evo.run_id, store=store)
    assert again.generation == 1
    again.run()
    assert without_wall_time(again.history) == without_wall_time(whole["history"])


def test_any_fitness_can_be_told(inchworm_path):
    c = sinew.Creature.from_file(inchworm_path)
    evo = sinew.Evolution(c, population=10, generations=6, seed=2)
    while not evo.done:
        programs = evo.ask()
        # A fitness of our own: shorter programs are better.
        evo.tell([-float(len(p)) for p in programs])
    best = [g["best"] for g in evo.history]
    assert best == sorted(best) and evo.best_fitness == best[-1]


def test_bad_use_raises_typed_errors(inchworm_path, tmp_path):
    c = sinew.Creature.from_file(inchworm_path)
    evo = sinew.Evolution(c, population=4, generations=1)
    with pytest.raises(RuntimeError, match="before ask"):
        evo.tell([1.0] * 4)
    evo.ask()
    with pytest.raises(ValueError, match="has 4 programs but was told 3"):
        evo.tell([1.0, 2.0, 3.0])
    with pytest.raises(sinew.EvolutionError, match="unstable"):
        evo.tell([float("nan")] * 4)
    with pytest.raises(ValueError, match="selection"):
        sinew.Evolution(c, selection="best")
    with pytest.raises(ValueError, match=r"clones.*\"sometimes\""):
        sinew.Evolution(c, clones="sometimes")
    # A bad value names the keyword the caller gave, not a flag or a setting.
    with pytest.raises(ValueError) as info:
        sinew.Evolution(c, population=1)
    assert "population must be >= 2, got 1" in str(info.value), str(info.value)
    assert "--" not in str(info.value) and "population_size" not in str(info.value)
    with pytest.raises(ValueError, match=r"max_tilt is -5 degrees"):
        sinew.Evolution(c, max_tilt=-5)
    with pytest.raises(ValueError, match="target_fitness"):
        sinew.Evolution(c, target=float("nan"))
    with pytest.raises(TypeError, match="unexpected keyword argument 'populaton'"):
        sinew.Evolution(c, populaton=4)
    with pytest.raises(ValueError, match="config"):
        sinew.Evolution(c, config=str(tmp_path / "missing.toml"))
    with pytest.raises(sinew.StoreError):
        sinew.Evolution.resume(99, store=str(tmp_path / "new.db"))
    not_a_store = tmp_path / "x.db"
    not_a_store.write_text("hello")
    with pytest.raises(sinew.StoreError):
        sinew.Evolution(c, store=str(not_a_store))
    assert not_a_store.read_text() == "hello"


def test_config_files_are_read_as_the_cli_reads_them(inchworm_path, tmp_path):
    cfg = tmp_path / "run.toml"
    cfg.write_text("[ga]\npopulation_size = 6\n")
    c = sinew.Creature.from_file(inchworm_path)
    evo = sinew.Evolution(c, config=str(cfg), generations=1)
    assert len(evo.ask()) == 6
    cfg.write_text("[ga]\npopulaton_size = 6\n")
    with pytest.raises(ValueError, match=r"run\.toml:2:1"):
        sinew.Evolution(c, config=str(cfg))
    assert np.isfinite(evo.evaluate(evo.ask())).all()


def test_the_paper_preset_gives_the_cli_run(inchworm_path, cli, tmp_path):
    c = sinew.Creature.from_file(inchworm_path)
    evo = sinew.Evolution(c, preset="paper", **SETTINGS).run()
    shown = cli_evolve(cli, inchworm_path, str(tmp_path / "p.db"), "--preset", "paper")
    assert evo.best_fitness == shown["best_fitness"]
    assert evo.best_program.opcodes == shown["best_program"]["opcodes"]
    assert without_wall_time(evo.history) == without_wall_time(shown["history"])
    assert evo.settings["preset"] == "paper"
    assert evo.settings["contraction_time"] == 0.0
    assert evo.settings["force_caps"] == "off"
    assert shown["max_tilt"] == "off"
    # Not the default run, and an unknown preset is refused by the same rule as the CLI's.
    plain = sinew.Evolution(c, **SETTINGS).run()
    assert plain.settings["preset"] == "default"
    assert [g["mean"] for g in plain.history] != [g["mean"] for g in evo.history]
    with pytest.raises(ValueError, match="unknown preset `galib`: use `default` or `paper`"):
        sinew.Evolution(c, preset="galib", **SETTINGS)
