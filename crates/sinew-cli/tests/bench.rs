//! `sinew bench --json` reports the documented figures.

use std::process::Command;

/// `sinew bench --json` (short samples) run in `dir`, with `extra` flags; its JSON.
fn bench_json(dir: &std::path::Path, extra: &[&str]) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_sinew"))
        .current_dir(dir)
        .args([
            "bench",
            "--json",
            "--repeats",
            "1",
            "--sample-seconds",
            "0.05",
        ])
        .args(extra)
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON")
}

fn root() -> &'static std::path::Path {
    std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

#[test]
fn bench_json_has_the_documented_keys() {
    let v = bench_json(root(), &["--threads", "2"]);
    assert_eq!(v["creature"], "quadruped");
    assert_eq!(v["threads"], 2);
    for key in [
        "steps_per_second_per_core",
        "evaluations_per_second",
        "evaluations_per_second_1_thread",
    ] {
        assert!(
            v[key].as_f64().is_some_and(|x| x > 0.0),
            "{key}: {}",
            v[key]
        );
    }
    let bad = Command::new(env!("CARGO_BIN_EXE_sinew"))
        .current_dir(root())
        .args(["bench", "--sample-seconds", "0"])
        .output()
        .expect("runs");
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn bench_with_no_arguments_measures_the_built_in_quadruped_anywhere() {
    let elsewhere = tempfile::tempdir().expect("temp dir");
    let v = bench_json(elsewhere.path(), &[]);
    assert_eq!(v["creature"], "quadruped");
    // The built-in body is the example file: the same body.
    let w = bench_json(root(), &[]);
    assert_eq!(v["particles"], w["particles"]);
    assert_eq!(v["constraints"], w["constraints"], "{v}\n{w}");
}
