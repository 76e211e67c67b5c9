//! One CLI convention in every command's `--help`: `-o/--output` for the file
//! written, `--run RUN_ID` for a stored run, `-p/--program` for a program,
//! defaults as `[default: …]`, and the older spellings still accepted.

use std::process::Command;

fn help(command: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_sinew"))
        .args(command)
        .arg("--help")
        .output()
        .expect("runs");
    assert!(out.status.success(), "{command:?} --help");
    String::from_utf8(out.stdout).expect("utf-8")
}

const COMMANDS: &[&[&str]] = &[
    &["check"],
    &["run"],
    &["trace"],
    &["evolve"],
    &["render"],
    &["export"],
    &["plot"],
    &["bench"],
    &["serve"],
    &["runs", "list"],
    &["runs", "show"],
    &["runs", "export"],
    &["program", "random"],
    &["program", "explain"],
    &["creature", "random"],
];

#[test]
fn every_command_writes_with_output_reads_runs_with_run_and_programs_with_p() {
    for command in COMMANDS {
        let text = help(command);
        let options: Vec<&str> = text
            .lines()
            .map(str::trim_start)
            .filter(|l| l.starts_with('-'))
            .collect();
        let writes = options.iter().any(|l| l.contains("--output"));
        let wrote_otherwise = options
            .iter()
            .any(|l| l.contains("--out ") || l.contains("--out <") || l.contains("--out,"));
        assert!(!wrote_otherwise, "{command:?} shows `--out`:\n{text}");
        if writes {
            assert!(
                options.iter().any(|l| l.starts_with("-o, --output")),
                "{command:?}: the output is -o/--output:\n{text}"
            );
        }
        let usage = text.lines().find(|l| l.starts_with("Usage:")).unwrap_or("");
        assert!(
            !usage.contains("RUN_ID>") || usage.contains("--run"),
            "{command:?}: a run id is --run, not positional: {usage}"
        );
        if text.contains("RUN_ID") {
            assert!(
                options.iter().any(|l| l.contains("--run <RUN_ID>")) || command == &["evolve"],
                "{command:?}: --run <RUN_ID>:\n{text}"
            );
        }
        if options.iter().any(|l| l.contains("--program")) {
            assert!(
                options.iter().any(|l| l.starts_with("-p, --program")),
                "{command:?}: -p/--program:\n{text}"
            );
        }
        for line in text.lines() {
            assert!(
                !line.contains("Default ") && !line.contains("Default:"),
                "{command:?}: defaults are written [default: …]: {line}"
            );
        }
    }
}

#[test]
fn evolve_help_groups_its_options_under_five_headings() {
    let text = help(&["evolve"]);
    let headings: Vec<&str> = text
        .lines()
        .filter(|l| !l.starts_with(' ') && l.ends_with(':'))
        .collect();
    for heading in [
        "Task and scoring:",
        "Budget:",
        "GA:",
        "Terrain:",
        "Store and output:",
    ] {
        assert!(
            headings.contains(&heading),
            "{heading} missing: {headings:?}"
        );
    }
    assert!(text.contains("--target-fitness <F>"), "{text}");
    assert!(text.contains("[default: 50]"), "{text}");
}

#[test]
fn the_older_spellings_still_work() {
    let dir = tempfile::tempdir().expect("temp dir");
    let inchworm = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/creatures/inchworm.toml"
    );
    let program = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/programs/inchworm.json"
    );
    let store = dir.path().join("runs.db");
    let best = dir.path().join("best.json");
    let status = Command::new(env!("CARGO_BIN_EXE_sinew"))
        .args([
            "evolve", inchworm, "-n", "8", "-g", "2", "-s", "0.5", "-q", "--target", "100",
        ])
        .arg("--out")
        .arg(&best)
        .arg("--store")
        .arg(&store)
        .status()
        .expect("runs");
    assert!(status.success(), "--out and --target are aliases");
    assert!(best.exists());
    for old in [
        vec!["runs", "show", "1"],
        vec!["plot", "1", "-o", "chart.svg"],
        vec!["program", "explain", inchworm, program],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_sinew"))
            .args(&old)
            .arg("--store")
            .arg(&store)
            .current_dir(dir.path())
            .output()
            .expect("runs");
        // `program explain` has no --store: the old form is checked without it.
        let out = if old[0] == "program" {
            Command::new(env!("CARGO_BIN_EXE_sinew"))
                .args(&old)
                .output()
                .expect("runs")
        } else {
            out
        };
        assert!(
            out.status.success(),
            "{old:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn a_bad_run_id_is_explained_once() {
    let out = Command::new(env!("CARGO_BIN_EXE_sinew"))
        .args([
            "runs",
            "show",
            "--run",
            "0",
            "--store",
            "/nonexistent/never.db",
        ])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    let text = String::from_utf8_lossy(&out.stderr);
    assert_eq!(text.matches("is not a run id").count(), 1, "{text}");
    assert!(text.contains("sinew runs list"), "{text}");
}
