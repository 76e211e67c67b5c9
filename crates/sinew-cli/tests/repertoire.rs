//! `sinew repertoire` end to end: the table, the JSON file and its programs, and refusals before any work.

use std::path::PathBuf;
use std::process::Command;

use serde_json::Value;

fn sinew() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sinew"))
}

fn quadruped() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/creatures/quadruped.toml")
}

const SMALL: &[&str] = &["--population", "40", "--generations", "10", "--seed", "7"];

#[test]
fn a_repertoire_prints_its_cells_and_writes_programs_that_play_as_listed() {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("gaits.json");
    let out = sinew()
        .arg("repertoire")
        .arg(quadruped())
        .args(SMALL)
        .arg("-o")
        .arg(&file)
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("gen 9 of 0..9"),
        "progress per generation: {stderr}"
    );
    assert!(stderr.contains("cells filled"), "{stderr}");
    assert!(stdout.starts_with("cell"), "a table: {stdout}");
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(&file).expect("written")).expect("JSON");
    assert_eq!(report["creature"], "quadruped");
    assert_eq!(report["evaluations"], 10 * 40);
    assert_eq!(report["history"].as_array().expect("history").len(), 10);
    assert_eq!(report["axes"][0]["name"], "speed");
    let cells = report["cells"].as_array().expect("cells");
    assert!(cells.len() >= 2, "{cells:?}");
    // One table row per cell.
    assert_eq!(stdout.lines().count(), cells.len() + 1, "{stdout}");
    // Every cell's program plays back with `sinew run` at the fitness listed.
    let cell = &cells[cells.len() - 1];
    let program = dir.path().join("cell.json");
    std::fs::write(
        &program,
        serde_json::json!({"opcodes": cell["opcodes"], "loop": true}).to_string(),
    )
    .expect("program written");
    let run = sinew()
        .arg("run")
        .arg(quadruped())
        .arg("-p")
        .arg(&program)
        .args(["--task", "walk", "--json"])
        .output()
        .expect("runs");
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let played: Value = serde_json::from_slice(&run.stdout).expect("JSON");
    let fitness = played["fitness"].as_f64().expect("a fitness");
    assert_eq!(fitness, cell["fitness"].as_f64().expect("cell fitness"));
}

#[test]
fn the_same_seed_gives_the_same_repertoire_at_one_and_two_threads() {
    let run = |threads: &str| {
        let out = sinew()
            .arg("repertoire")
            .arg(quadruped())
            .args(SMALL)
            .args(["--threads", threads, "--json", "--style", "height"])
            .output()
            .expect("runs");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let mut v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
        v["cells"].take()
    };
    assert_eq!(run("1"), run("2"));
}

#[test]
fn bad_input_is_refused_before_any_work_with_exit_2() {
    let dir = tempfile::tempdir().expect("temp dir");
    let missing = dir.path().join("no-such-folder").join("out.json");
    let missing = missing.to_str().expect("utf-8 path");
    for (args, needle) in [
        (vec!["--task", "jump"], "walk"),
        (vec!["--speed-cells", "0"], "speed_cells is 0"),
        (vec!["--max-speed", "-1"], "max_speed"),
        (vec!["--style", "speed"], "invalid value"),
        (vec!["--terrain", "flat"], "--terrain"),
        (vec!["--population", "1"], "population"),
        (vec!["-o", missing], "no-such-folder"),
    ] {
        let out = sinew()
            .arg("repertoire")
            .arg(quadruped())
            .args(&args)
            .output()
            .expect("runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains(needle),
            "{args:?}: stderr lacks {needle:?}: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(
            !stderr.contains("gen 0"),
            "{args:?}: refused before any work: {stderr}"
        );
    }
}
