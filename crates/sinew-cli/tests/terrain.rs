//! Terrain files and senses from the command line: errors with their place,
//! `check` and `program explain` of sensing creatures, `run --terrain`.

use std::path::PathBuf;
use std::process::{Command, Output};

use serde_json::Value;

fn sinew() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sinew"))
}

fn example(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> PathBuf {
    let path = dir.path().join(name);
    std::fs::write(&path, text).expect("writes");
    path
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn run_json(extra: &[&str]) -> Value {
    let out = sinew()
        .arg("run")
        .arg(example("examples/creatures/quadruped.toml"))
        .arg("--program")
        .arg(example("examples/programs/quadruped.json"))
        .args(["--json", "--seconds", "3"])
        .args(extra)
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", stderr(&out));
    serde_json::from_slice(&out.stdout).expect("JSON")
}

#[test]
fn bad_terrain_files_are_refused_with_file_line_and_column() {
    let dir = tempfile::tempdir().expect("temp dir");
    let cases = [
        (
            "[[terrain]]\nkind = \"stairz\"\nat = 1.0\n",
            "unknown terrain kind `stairz`",
            ":2:8",
            "did you mean `stairs`?",
        ),
        (
            "[[terrain]]\nkind = \"slope\"\nat = 1.0\nlength = 2.0\nangle = 10.0\ncount = 3\n",
            "a `slope` terrain has no key `count`",
            ":6:9",
            "a `slope` takes: at, length, angle",
        ),
        (
            "[[terrain]]\nkind = \"stairs\"\nat = 1.0\nstep_height = 0.1\nstep_depth = 0.3\n",
            "a `stairs` terrain needs `count`",
            ":1:1",
            "add `count = ...`",
        ),
        (
            "[[terrain]]\nkind = \"slope\"\nat = 1.0\nlength = 2.0\nangle = 75.0\n",
            "terrain `angle` is 75",
            ":5:9",
            "from -60",
        ),
        (
            "[[terrain]]\nkind = \"ledges\"\nat = 1.0\nlength = 5.0\nstep_height = 0.1\nheight = 0.15\n",
            "terrain `height` is 0.15, less than twice",
            ":6:10",
            "set `height` to 0.2 or more",
        ),
        (
            "[[terrain]]\nkind = \"ledges\"\nat = 1.0\nlength = 5.0\namplitude = 0.1\n",
            "a `ledges` terrain has no key `amplitude`",
            ":5:13",
            "a `ledges` takes: at, length, width, step_height, height, seed",
        ),
        (
            "[[terrain]]\nkind = \"ledges\"\nat = 1.0\nlength = 5.0\nseed = -3\n",
            "terrain `seed` is -3, but it must be 0 or more",
            ":5:8",
            "use a whole number 0 or more",
        ),
        (
            "[[terrain]]\nkind = \"ledges\"\nat = 1.0\nlength = 100.0\nwidth = 0.002\n",
            "ledges 100 m long and as narrow as 0.001 m may",
            ":1:1",
            "use a larger `width` or a shorter `length`",
        ),
        (
            "[[terrain]]\nkind = \"gap\"\nat = 1.0\nwidht = 0.2\n",
            "unknown key `widht`",
            ":4:1",
            "did you mean `width`?",
        ),
    ];
    for (i, (text, message, place, help)) in cases.iter().enumerate() {
        let path = write(&dir, &format!("bad{i}.toml"), text);
        let out = sinew()
            .arg("run")
            .arg(example("examples/creatures/quadruped.toml"))
            .arg("--program")
            .arg(example("examples/programs/quadruped.json"))
            .arg("--terrain")
            .arg(&path)
            .output()
            .expect("runs");
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains(message), "case {i}: {err}");
        assert!(
            err.contains(&format!("bad{i}.toml{place}")),
            "case {i}: {err}"
        );
        assert!(err.contains(help), "case {i}: {err}");
    }
    // A creature that would start inside the terrain.
    let path = write(
        &dir,
        "wall.toml",
        "[[terrain]]\nkind = \"wall\"\nat = -1.0\nheight = 1.0\nthickness = 5.0\n",
    );
    let out = sinew()
        .arg("evolve")
        .arg(example("examples/creatures/quadruped.toml"))
        .arg("--terrain")
        .arg(&path)
        .arg("--store")
        .arg(dir.path().join("runs.db"))
        .output()
        .expect("runs");
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("starts inside terrain `wall`"), "{err}");
}

#[test]
fn run_on_a_terrain_differs_from_the_flat_floor_and_flat_is_the_floor() {
    let dir = tempfile::tempdir().expect("temp dir");
    let step = write(
        &dir,
        "step.toml",
        "name = \"a step\"\n[[terrain]]\nkind = \"step\"\nat = 0.7\nheight = 0.04\n",
    );
    let ledges = write(
        &dir,
        "ledges.toml",
        "name = \"ledges\"\n[[terrain]]\nkind = \"ledges\"\nat = 0.7\nlength = 5.0\nstep_height = 0.03\nseed = 4\n",
    );
    let plain = run_json(&[]);
    let flat = run_json(&["--terrain", "flat"]);
    assert_eq!(plain["state_hash"], flat["state_hash"]);
    let on_step = run_json(&["--terrain", step.to_str().expect("utf-8 path")]);
    assert_ne!(on_step["state_hash"], plain["state_hash"]);
    assert!(
        on_step["displacement"].as_f64() < plain["displacement"].as_f64(),
        "a 4 cm step holds the hand-written shuffle back: {} vs {}",
        on_step["displacement"],
        plain["displacement"]
    );
    let on_ledges = run_json(&["--terrain", ledges.to_str().expect("utf-8 path")]);
    assert!(
        on_ledges["displacement"].as_f64() < plain["displacement"].as_f64(),
        "ledges of 1 to 3 cm hold the hand-written shuffle back: {} vs {}",
        on_ledges["displacement"],
        plain["displacement"]
    );
}

#[test]
fn check_and_explain_show_senses_and_terrain() {
    let dir = tempfile::tempdir().expect("temp dir");
    let text = std::fs::read_to_string(example("examples/creatures/inchworm.toml")).expect("reads");
    let creature = write(
        &dir,
        "inchworm.toml",
        &format!(
            "{text}\n[senses]\ntouch = [\"head\"]\n\n[[world.terrain]]\nkind = \"slope\"\nat = 1.0\nlength = 2.0\nangle = 5.0\n"
        ),
    );
    let out = sinew()
        .arg("check")
        .arg(&creature)
        .arg("--json")
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", stderr(&out));
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    // Touch of the head, one joint; no torsion springs.
    assert_eq!(v["senses"], 2);
    assert_eq!(v["touch"], serde_json::json!(["head"]));
    assert_eq!(v["actuator_opcodes"], 7);
    assert_eq!(v["opcodes"], 11);
    assert_eq!(v["terrain"][0], "slope at 1 m: 5° over 2 m");
    let out = sinew().arg("check").arg(&creature).output().expect("runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("7  if head touches"), "{text}");
    assert!(
        text.contains("10  if joint middle is not bent above mid-range"),
        "{text}"
    );
    let program = write(
        &dir,
        "p.json",
        "{\"opcodes\": [7, 9, 0, 3, 8], \"loop\": true}",
    );
    let out = sinew()
        .args(["program", "explain"])
        .arg(&creature)
        .arg(&program)
        .output()
        .expect("runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(text.contains("t=0.005 s  if head touches, then:"), "{text}");
    assert!(
        text.contains("t=0.010 s    if joint middle is bent above mid-range, then:"),
        "{text}"
    );
    assert!(
        text.contains(
            "t=0.015 s      spring belly: contract (only if all the conditions above hold)"
        ),
        "{text}"
    );
    assert!(
        text.contains("guard the first op-code of the next loop"),
        "{text}"
    );
}
