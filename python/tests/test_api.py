"""Creatures, programs, run, trace, evaluate: the same values and messages as the CLI."""

from __future__ import annotations

import csv
import io
import json
import pickle

import numpy as np
import pytest

import sinew


def test_creature_reads_and_lists_its_opcodes(inchworm_path, cli):
    c = sinew.Creature.from_file(inchworm_path)
    assert c.name == "inchworm"
    check = json.loads(cli("check", inchworm_path, "--json").stdout)
    assert c.opcode_count == check["opcodes"]
    assert len(c.opcodes) == c.opcode_count
    assert c.opcodes[0][0] == 0 and isinstance(c.opcodes[0][1], str)
    assert c.parts["particles"] == len(c.particle_names)
    assert c.mass > 0 and c.body_length > 0


def test_creature_error_has_the_cli_message_and_place(tmp_path, cli):
    bad = tmp_path / "bad.toml"
    bad.write_text('[world]\ngravity = "down"\n')
    with pytest.raises(sinew.CreatureError) as info:
        sinew.Creature.from_file(str(bad))
    err = info.value
    assert err.file == str(bad) and err.line == 2 and err.column == 11
    assert err.help and "square brackets" in err.help
    shown = cli("check", str(bad), check=False)
    assert shown.returncode == 2
    # The CLI prints the same message, wrapped and framed by miette with a source excerpt.
    printed = " ".join(shown.stderr.replace("│", " ").split())
    assert "`gravity` in [world] must be a list in square brackets" in str(err)
    assert "`gravity` in [world] must be a list in square brackets" in printed
    assert ":2:11)" in printed
    assert isinstance(err, sinew.SinewError)
    assert err.problems[0]["line"] == 2


def test_exceptions_are_shown_as_sinew_classes_and_pickle(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[world]\ngravity = "down"\n')
    with pytest.raises(sinew.CreatureError) as info:
        sinew.Creature.from_file(str(bad))
    for cls in (sinew.SinewError, sinew.CreatureError, sinew.ProgramError,
                sinew.StoreError, sinew.EvolutionError):
        assert cls.__module__ == "sinew", cls
        assert repr(cls) == f"<class 'sinew.{cls.__name__}'>"
    import traceback
    shown = "".join(traceback.format_exception_only(type(info.value), info.value))
    assert shown.startswith("sinew.CreatureError: "), shown
    again = pickle.loads(pickle.dumps(info.value))
    assert type(again) is sinew.CreatureError and str(again) == str(info.value)


def test_creature_from_toml_labels_errors(inchworm_path):
    text = open(inchworm_path).read()
    c = sinew.Creature.from_toml(text)
    assert c.toml == text
    with pytest.raises(sinew.CreatureError, match=r"mine\.toml"):
        sinew.Creature.from_toml(text + "\n[[bone]]\na = 'nowhere'\n", name="mine.toml")


def test_program_errors_have_file_line_column(tmp_path):
    bad = tmp_path / "p.json"
    bad.write_text('{"opcodes": [1, 2,\n  "x"], "loop": true}')
    with pytest.raises(sinew.ProgramError) as info:
        sinew.Program.from_file(str(bad))
    assert info.value.file == str(bad) and info.value.line == 2
    with pytest.raises(ValueError, match="op-code 1 is -3"):
        sinew.Program([1, -3])


def test_program_round_trips_and_random_matches_the_cli(inchworm_path, cli):
    p = sinew.Program.random(sinew.Creature.from_file(inchworm_path), seed=7, length=12)
    shown = json.loads(cli("program", "random", inchworm_path, "--length", "12", "--seed", "7").stdout)
    assert p.opcodes == shown["opcodes"] and p.loop is True
    q = sinew.Program.from_json(p.to_json())
    assert q == p and len(q) == 12
    assert sinew.Program([1, 2], loop=False) != sinew.Program([1, 2])


def test_run_report_equals_sinew_run_json(inchworm_path, inchworm_program_path, cli):
    c = sinew.Creature.from_file(inchworm_path)
    p = sinew.Program.from_file(inchworm_program_path)
    assert sinew.run(c, p, seconds=3.0) == json.loads(
        cli("run", inchworm_path, "-p", inchworm_program_path, "--seconds", "3", "--json").stdout
    )
    scored = sinew.run(c, p, seconds=3.0, task="walk", max_tilt=30, effort=0.2)
    shown = json.loads(
        cli(
            "run", inchworm_path, "-p", inchworm_program_path, "--seconds", "3", "--json",
            "--task", "walk", "--max-tilt", "30", "--effort", "0.2",
        ).stdout
    )
    assert scored == shown and scored["task"] == "walk" and "fitness" in scored
    assert set(scored["motion"]) >= {"max_tilt_deg", "turns", "froude", "cost_of_transport"}


def test_bad_run_arguments_raise_value_error(inchworm_path, inchworm_program_path):
    c = sinew.Creature.from_file(inchworm_path)
    p = sinew.Program.from_file(inchworm_program_path)
    with pytest.raises(ValueError, match="seconds must be") as info:
        sinew.run(c, p, seconds=-1.0)
    # The keyword, as the caller wrote it: no flag.
    assert "--" not in str(info.value) and "for example seconds=5" in str(info.value)
    with pytest.raises(ValueError, match="^max_tilt"):
        sinew.run(c, p, task="walk", max_tilt="sideways")
    with pytest.raises(ValueError, match="need task") as info:
        sinew.run(c, p, max_tilt=30)
    assert "--" not in str(info.value) and 'task="walk" max_tilt=60' in str(info.value)
    with pytest.raises(TypeError, match="unexpected keyword argument 'population'"):
        sinew.run(c, p, population=3)
    with pytest.raises(ValueError, match="^length must be at most 1000000"):
        sinew.Program.random(c, length=2_000_000)
    with pytest.raises(ValueError, match="^nothing_ratio") as info:
        sinew.Program.random(c, nothing_ratio=1.5)
    assert "nothing_ratio=0.3333" in str(info.value)


def test_trace_equals_sinew_trace_bit_for_bit(inchworm_path, inchworm_program_path, cli, tmp_path):
    c = sinew.Creature.from_file(inchworm_path)
    p = sinew.Program.from_file(inchworm_program_path)
    t = sinew.trace(c, p, seconds=1.0, every=7)
    out = tmp_path / "t.csv"
    cli("trace", inchworm_path, "-p", inchworm_program_path, "--seconds", "1", "--every", "7", "-o", str(out))
    rows = list(csv.DictReader(io.StringIO(out.read_text())))
    n = len(c.particle_names)
    assert t.positions.shape == (len(rows) // n, n, 2) and t.positions.dtype == np.float64
    for k, row in enumerate(rows):
        i, j = divmod(k, n)
        assert row["particle"] == t.particles[j]
        assert float(row["t"]) == t.times[i]
        assert float(row["x"]) == t.positions[i, j, 0] and float(row["y"]) == t.positions[i, j, 1]


def test_evaluate_matches_each_run_and_ignores_threads(inchworm_path):
    c = sinew.Creature.from_file(inchworm_path)
    programs = [sinew.Program.random(c, seed=s, length=40) for s in range(9)]
    f1 = sinew.evaluate(c, programs, task="walk", threads=1)
    f2 = sinew.evaluate(c, [p.opcodes for p in programs], task="walk", threads=2)
    assert f1.dtype == np.float64 and f1.shape == (9,)
    assert np.array_equal(f1, f2)
    for p, f in zip(programs, f1):
        assert sinew.run(c, p, seconds=5.0, task="walk")["fitness"] == f
    with pytest.raises(TypeError, match=r"programs\[0\]"):
        sinew.evaluate(c, ["not a program"])


def test_objects_pickle(inchworm_path):
    c = sinew.Creature.from_file(inchworm_path)
    p = sinew.Program.random(c, seed=1)
    ev = sinew.TaskEvaluator(c, task="walk", max_tilt="off")
    c2, p2, ev2 = pickle.loads(pickle.dumps((c, p, ev)))
    assert c2 == c and p2 == p
    assert ev2.settings_json == ev.settings_json
    assert np.array_equal(ev2.evaluate([p]), ev.evaluate([p]))
    with pytest.raises(ValueError, match="cannot be pickled"):
        pickle.dumps(sinew.Evolution(c, population=4, generations=1))


def test_evaluate_on_terrains_is_the_binary_run_on_each(inchworm_path, cli, tmp_path):
    step = tmp_path / "step.toml"
    step.write_text('name = "step"\n[[terrain]]\nkind = "step"\nat = 0.6\nheight = 0.02\n')
    c = sinew.Creature.from_file(inchworm_path)
    programs = [sinew.Program.random(c, seed=s, length=30) for s in range(4)]
    on_step = sinew.evaluate(c, programs, task="walk", terrains=[step])
    flat = sinew.evaluate(c, programs, task="walk")
    both = sinew.evaluate(c, programs, task="walk", terrains=["flat", str(step)], terrain_score="min")
    assert np.array_equal(both, np.minimum(on_step, flat))
    for i, p in enumerate(programs):
        path = tmp_path / f"p{i}.json"
        path.write_text(p.to_json())
        out = cli("run", inchworm_path, "--program", str(path), "--task", "walk",
                  "--terrain", str(step), "--json")
        assert json.loads(out.stdout)["fitness"] == on_step[i]
    with pytest.raises(ValueError, match="unknown terrain kind"):
        bad = tmp_path / "bad.toml"
        bad.write_text('[[terrain]]\nkind = "stair"\nat = 1.0\n')
        sinew.evaluate(c, programs, task="walk", terrains=[bad])
