//! `sinew export` end to end: every format from files and from a stored run, a cycle, and bad
//! input refused with exit code 2. (The glTF validator, the JSON Schema and three.js check the
//! files themselves in tests/browser.)

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn sinew<I, S>(args: I) -> Output
where
    I: IntoIterator<Item = S>,
    S: AsRef<std::ffi::OsStr>,
{
    Command::new(env!("CARGO_BIN_EXE_sinew"))
        .args(args)
        .current_dir(root())
        .env("NO_COLOR", "1")
        .output()
        .expect("the sinew binary runs")
}

#[track_caller]
fn refused(out: &Output, says: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr:\n{err}");
    let flat: String = err
        .lines()
        .map(|l| l.trim_start_matches([' ', '│', '·', '×']).trim())
        .collect::<Vec<_>>()
        .join(" ");
    assert!(flat.contains(says), "stderr should say {says:?}:\n{err}");
    assert!(!err.contains("panicked"), "{err}");
}

const QUAD: [&str; 3] = [
    "examples/creatures/quadruped.toml",
    "-p",
    "examples/programs/quadruped.json",
];

#[test]
fn every_format_is_written_from_files() {
    let dir = tempfile::tempdir().unwrap();
    for file in ["walk.glb", "walk.gltf", "walk.json"] {
        let out_path = dir.path().join(file);
        let out = sinew([
            "export",
            QUAD[0],
            QUAD[1],
            QUAD[2],
            "--seconds",
            "1",
            "-o",
            out_path.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let said = String::from_utf8_lossy(&out.stderr);
        assert!(said.contains("61 keyframes at 60 fps"), "{said}");
        assert!(std::fs::metadata(&out_path).unwrap().len() > 1000);
    }
    let glb = std::fs::read(dir.path().join("walk.glb")).unwrap();
    assert_eq!(&glb[..4], b"glTF");
}

#[test]
fn a_cycle_reports_its_loop_error() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("cycle.glb");
    let out = sinew([
        "export",
        QUAD[0],
        QUAD[1],
        QUAD[2],
        "--cycle",
        "-o",
        out_path.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let said = String::from_utf8_lossy(&out.stderr);
    let error: f64 = said
        .split("loop error ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no loop error in: {said}"));
    assert!(
        error < 0.01,
        "the quadruped's cycle loops within 1 cm: {error} m"
    );
    assert!(said.contains("in place"), "{said}");
    // Its speed, beside the pace over the time played, and their ratio.
    let number_after = |text: &str, key: &str| -> f64 {
        text.split(key)
            .nth(1)
            .and_then(|s| s.split([' ', ')']).next())
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("no {key:?} in: {text}"))
    };
    let speed = number_after(&said, "speed: ");
    let pace = number_after(&said, "m/s over the cycle, ");
    let ratio = number_after(&said, "(cycle / played ");
    let motion = number_after(&said, "root motion ");
    let period = number_after(&said, "cycle: ");
    assert!(speed > 0.1, "the quadruped walks: {said}");
    assert!((speed - motion.abs() / period).abs() < 0.01, "{said}");
    assert!(said.contains("over the 10.000 s played"), "{said}");
    assert!((ratio - speed / pace).abs() < 0.01, "{said}");
}

#[test]
fn a_cycle_that_stands_still_is_refused_with_when_the_body_stopped() {
    let dir = tempfile::tempdir().unwrap();
    let out_of = |name: &str| dir.path().join(name).to_str().unwrap().to_owned();
    // All "nothing" op-codes (the quadruped has 24), and the empty program.
    for (name, opcodes) in [("nothing.json", "[24, 30, 35, 26]"), ("empty.json", "[]")] {
        let program = out_of(name);
        std::fs::write(
            &program,
            format!("{{\"opcodes\": {opcodes}, \"loop\": true}}\n"),
        )
        .unwrap();
        let out = sinew([
            "export",
            QUAD[0],
            "-p",
            &program,
            "--cycle",
            "-o",
            &out_of("still.glb"),
        ]);
        refused(&out, "the cycle stands still");
        refused(&out, "the body stands still from t = ");
        refused(&out, "--allow-still");
        refused(&out, "without --cycle");
        assert!(!Path::new(&out_of("still.glb")).exists(), "nothing written");
        // The escape hatch for idle animations.
        let out = sinew([
            "export",
            QUAD[0],
            "-p",
            &program,
            "--cycle",
            "--allow-still",
            "-o",
            &out_of("idle.glb"),
        ]);
        let said = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{said}");
        assert!(said.contains("speed: 0.0000 m/s over the cycle"), "{said}");
    }
    // --allow-still means nothing without --cycle.
    let out = sinew([
        "export",
        QUAD[0],
        QUAD[1],
        QUAD[2],
        "--allow-still",
        "-o",
        &out_of("a.glb"),
    ]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn a_stored_run_exports_its_best_program() {
    let dir = tempfile::tempdir().unwrap();
    let store = dir.path().join("runs.db");
    let store = store.to_str().unwrap();
    let out = sinew([
        "evolve",
        "examples/creatures/inchworm.toml",
        "-n",
        "8",
        "-g",
        "2",
        "--seconds",
        "1",
        "--store",
        store,
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json = dir.path().join("best.json");
    let out = sinew([
        "export",
        "--run",
        "1",
        "--store",
        store,
        "-o",
        json.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(said.contains("run 1 generation "), "{said}");
    let doc: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    // The run's evaluation time (1 s) is the default.
    assert_eq!(doc["duration"], 1.0);
    let out = sinew([
        "export",
        "--run",
        "1",
        "--generation",
        "0",
        "--store",
        store,
        "-o",
        json.to_str().unwrap(),
    ]);
    assert!(out.status.success());
}

#[test]
fn bad_input_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out_of = |name: &str| dir.path().join(name).to_str().unwrap().to_owned();
    refused(
        &sinew([
            "export",
            QUAD[0],
            QUAD[1],
            QUAD[2],
            "-o",
            &out_of("walk.fbx"),
        ]),
        "`.fbx` is not a format sinew exports",
    );
    refused(
        &sinew([
            "export",
            QUAD[0],
            QUAD[1],
            QUAD[2],
            "--fps",
            "0",
            "-o",
            &out_of("a.glb"),
        ]),
        "--fps must be from 1 to 500",
    );
    refused(
        &sinew([
            "export",
            QUAD[0],
            QUAD[1],
            QUAD[2],
            "--seconds",
            "0",
            "-o",
            &out_of("a.glb"),
        ]),
        "--seconds must be",
    );
    refused(
        &sinew([
            "export",
            "examples/creatures/hopper.toml",
            "-p",
            "examples/programs/hopper.json",
            "--cycle",
            "-o",
            &out_of("a.glb"),
        ]),
        "--cycle needs a looped program",
    );
    refused(
        &sinew([
            "export",
            QUAD[0],
            QUAD[1],
            QUAD[2],
            "--cycle",
            "--seconds",
            "0.5",
            "-o",
            &out_of("a.glb"),
        ]),
        "no cycle found",
    );
    refused(
        &sinew([
            "export",
            "--run",
            "7",
            "--store",
            &out_of("none.db"),
            "-o",
            &out_of("a.glb"),
        ]),
        "",
    );
    assert!(
        !dir.path().join("a.glb").exists(),
        "nothing is written on bad input"
    );
}
