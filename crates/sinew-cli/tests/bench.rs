//! `sinew bench --json` reports the documented figures.

use std::process::Command;

#[test]
fn bench_json_has_the_documented_keys() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let out = Command::new(env!("CARGO_BIN_EXE_sinew"))
        .current_dir(root)
        .args([
            "bench",
            "--json",
            "--repeats",
            "1",
            "--sample-seconds",
            "0.05",
            "--threads",
            "2",
        ])
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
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
        .current_dir(root)
        .args(["bench", "--sample-seconds", "0"])
        .output()
        .expect("runs");
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn bench_with_no_arguments_measures_the_built_in_quadruped_anywhere() {
    let elsewhere = tempfile::tempdir().expect("temp dir");
    let out = Command::new(env!("CARGO_BIN_EXE_sinew"))
        .current_dir(elsewhere.path())
        .args([
            "bench",
            "--json",
            "--repeats",
            "1",
            "--sample-seconds",
            "0.05",
        ])
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["creature"], "quadruped");
    // The built-in body is the example file: the same body.
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let inside = Command::new(env!("CARGO_BIN_EXE_sinew"))
        .current_dir(root)
        .args([
            "bench",
            "--json",
            "--repeats",
            "1",
            "--sample-seconds",
            "0.05",
        ])
        .output()
        .expect("runs");
    let w: serde_json::Value = serde_json::from_slice(&inside.stdout).expect("JSON");
    assert_eq!(v["particles"], w["particles"]);
    assert_eq!(v["constraints"], w["constraints"], "{v}\n{w}");
}
