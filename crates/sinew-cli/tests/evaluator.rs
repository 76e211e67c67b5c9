//! `sinew evolve --evaluator COMMAND` against `sinew evaluator`, the real
//! other end of its protocol, and against evaluators that fail: same bits
//! as a run on this machine, clear messages, and a store left resumable.

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use serde_json::Value;

mod common;
use common::flat;

const SINEW: &str = env!("CARGO_BIN_EXE_sinew");

fn inchworm() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/creatures/inchworm.toml")
}

const SMALL: &[&str] = &[
    "-n",
    "12",
    "-g",
    "5",
    "--seconds",
    "1",
    "--seed",
    "7",
    "--json",
    "-q",
];

fn evolve(store: &Path, extra: &[&str]) -> Output {
    Command::new(SINEW)
        .arg("evolve")
        .arg(inchworm())
        .args(SMALL)
        .arg("--store")
        .arg(store)
        .args(extra)
        .output()
        .expect("sinew runs")
}

/// A run's result without its wall-clock times.
fn result(out: &Output) -> Value {
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status.code(),
        flat(&out.stderr)
    );
    let mut v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    for g in v["history"].as_array_mut().expect("a history") {
        g.as_object_mut().expect("an entry").remove("wall_seconds");
    }
    v.as_object_mut().expect("an object").remove("run_id");
    v
}

#[test]
fn a_run_evaluated_by_sinew_evaluator_is_the_run_evaluated_here() {
    let dir = tempfile::tempdir().unwrap();
    let here = result(&evolve(&dir.path().join("a.db"), &[]));
    for threads in ["1", "2"] {
        let command = format!("'{SINEW}' evaluator --threads {threads}");
        let store = dir.path().join(format!("b{threads}.db"));
        let there = result(&evolve(&store, &["--evaluator", &command]));
        assert_eq!(here, there, "with {threads} evaluator threads");
    }
    assert!(here["best_fitness"].as_f64().is_some());
}

#[test]
fn an_evaluator_that_cannot_start_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let store = dir.path().join("s.db");
    let out = evolve(
        &store,
        &[
            "--evaluator",
            r#"echo '{"error": "no cluster at 10.0.0.9"}'"#,
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(flat(&out.stderr).contains("no cluster at 10.0.0.9"));
    assert!(
        !store.exists(),
        "nothing is written before the evaluator is ready"
    );
    let out = evolve(&store, &["--evaluator", "echo hello"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = flat(&out.stderr);
    assert!(stderr.contains("not a protocol line"), "{stderr}");
    assert!(!store.exists());
}

#[test]
fn an_evaluator_lost_mid_run_leaves_a_run_that_resumes_to_the_same_result() {
    let dir = tempfile::tempdir().unwrap();
    let whole = result(&evolve(&dir.path().join("whole.db"), &[]));
    // A real `sinew evaluator` that gets begin and two generations, then its input ends.
    let store = dir.path().join("cut.db");
    let command = format!(
        "i=0; while [ $i -lt 3 ] && IFS= read -r line; do printf '%s\\n' \"$line\"; i=$((i+1)); done | '{SINEW}' evaluator"
    );
    let out = evolve(&store, &["--evaluator", &command]);
    assert!(!out.status.success());
    let stderr = flat(&out.stderr);
    assert!(stderr.contains("is gone"), "{stderr}");
    let resumed = Command::new(SINEW)
        .args(["evolve", "--resume", "1", "--json", "-q", "--store"])
        .arg(&store)
        .output()
        .unwrap();
    assert_eq!(whole, result(&resumed));
}

#[test]
fn a_wrong_answer_stops_the_run_with_what_was_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let short =
        r#"echo '{"ready": true}'; read b; echo '{"ok": true}'; read e; echo '{"fitness": [0]}'"#;
    let out = evolve(&dir.path().join("s.db"), &["--evaluator", short]);
    assert!(!out.status.success());
    let stderr = flat(&out.stderr);
    assert!(
        stderr.contains("returned 1 fitness values for 12 programs"),
        "{stderr}"
    );
    let refused = r#"echo '{"ready": true}'; read b; echo '{"error": "bad creature"}'"#;
    let out = evolve(&dir.path().join("t.db"), &["--evaluator", refused]);
    assert!(flat(&out.stderr).contains("bad creature"));
}

#[test]
fn sinew_evaluator_answers_every_line_and_refuses_what_is_not_a_request() {
    let mut child = Command::new(SINEW)
        .arg("evaluator")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    // The ready line comes before any request.
    let mut ready = String::new();
    stdout.read_line(&mut ready).unwrap();
    assert_eq!(
        serde_json::from_str::<Value>(&ready).unwrap()["ready"],
        Value::Bool(true)
    );
    let mut answer = |request: &str| -> Value {
        writeln!(stdin, "{request}").unwrap();
        stdin.flush().unwrap();
        let mut line = String::new();
        stdout.read_line(&mut line).unwrap();
        serde_json::from_str(&line).unwrap()
    };
    let not_yet = answer(r#"{"evaluate": [[1, 2, 3]]}"#);
    assert_eq!(not_yet["error"], "evaluate came before begin");
    let garbage = answer("hello");
    assert!(garbage["error"].as_str().unwrap().contains("not a request"));
    let text = std::fs::read_to_string(inchworm()).unwrap();
    let settings = r#"{"task": "walk"}"#;
    let begin = serde_json::json!({"begin": {"creature": text, "settings_json": settings}});
    let bad =
        answer(r#"{"begin": {"creature": "[[particle]]\nname = 1\n", "settings_json": "{}"}}"#);
    assert!(
        bad["error"].as_str().unwrap().contains("<creature>"),
        "{bad}"
    );
    assert_eq!(answer(&begin.to_string())["ok"], Value::Bool(true));
    let fitness = answer(r#"{"evaluate": [[1, 2, 3], [], [4]]}"#);
    assert_eq!(fitness["fitness"].as_array().unwrap().len(), 3);
    drop(stdin);
    assert!(
        child.wait().unwrap().success(),
        "it exits when its input closes"
    );
}
