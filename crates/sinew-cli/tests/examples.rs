//! The example creatures and programs in `examples/`, checked through the `sinew` binary.
//!
//! Every creature in `examples/creatures` must validate, agree with its own
//! header comment, have a program in `examples/programs` with the same stem,
//! and do what `EXPECTATIONS` says when that program plays for 5 s.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

/// What an example's program must achieve in 5 s of simulated time.
#[derive(Clone, Copy, Debug)]
enum Goal {
    /// A walker or roller: displacement of the centre of mass greater than this (m).
    Forward(f64),
    /// A jumper or climber: peak height gain of the centre of mass greater than this (m).
    Up(f64),
}

/// One row of the table: the file stem, whether its program loops, and its goal.
///
/// The thresholds are about half of the measured figures (in the comment),
/// so small changes in the physics do not break the test but a creature
/// that stops working does.
const EXPECTATIONS: &[(&str, bool, Goal)] = &[
    ("biped", true, Goal::Forward(0.3)),        // measured +0.651 m
    ("caterpillar", true, Goal::Forward(0.15)), // measured +0.325 m
    ("hopper", false, Goal::Up(0.07)),          // measured 0.134 m
    ("inchworm", true, Goal::Forward(0.4)),     // measured +0.870 m
    ("quadruped", true, Goal::Forward(1.5)),    // measured +2.795 m
    ("star", true, Goal::Forward(1.0)),         // measured +2.244 m
    ("torsion_crawler", true, Goal::Forward(0.7)), // measured +1.499 m
    ("wall_climber", true, Goal::Up(0.5)),      // measured 0.874 m
];

fn examples_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// Every `*.toml` in `examples/creatures`, sorted by file name.
fn creature_files() -> Vec<PathBuf> {
    let dir = examples_dir().join("creatures");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .map(|entry| entry.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

fn stem(path: &Path) -> String {
    path.file_stem()
        .and_then(|s| s.to_str())
        .expect("UTF-8 file name")
        .to_owned()
}

fn program_for(creature: &Path) -> PathBuf {
    examples_dir()
        .join("programs")
        .join(format!("{}.json", stem(creature)))
}

/// Runs `sinew ARGS`, asserts exit code 0, and parses its standard output as JSON.
fn sinew_json(args: &[&str]) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_sinew"))
        .args(args)
        .output()
        .expect("the sinew binary runs");
    assert!(
        out.status.success(),
        "sinew {args:?} exited with {:?}\nstdout: {}\nstderr: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "sinew {args:?} did not print JSON ({e}): {}",
            String::from_utf8_lossy(&out.stdout)
        )
    })
}

/// Counts the `[[table]]` headers of one kind in TOML text, ignoring comments.
fn count_tables(text: &str, table: &str) -> u64 {
    let header = format!("[[{table}]]");
    let n = text.lines().filter(|l| l.trim() == header).count();
    u64::try_from(n).expect("small count")
}

/// The value of the top-level `name = "..."` line.
fn declared_name(text: &str) -> Option<&str> {
    text.lines().find_map(|l| {
        let rest = l
            .trim()
            .strip_prefix("name")?
            .trim_start()
            .strip_prefix('=')?;
        rest.trim().strip_prefix('"')?.strip_suffix('"')
    })
}

fn number(report: &Value, key: &str) -> f64 {
    report[key]
        .as_f64()
        .unwrap_or_else(|| panic!("`{key}` missing or not a number in {report}"))
}

fn run_report(creature: &Path, seconds: &str) -> Value {
    let program = program_for(creature);
    sinew_json(&[
        "run",
        creature.to_str().expect("UTF-8 path"),
        "--program",
        program.to_str().expect("UTF-8 path"),
        "--seconds",
        seconds,
        "--json",
    ])
}

#[test]
fn there_are_at_least_eight_examples_and_each_has_a_program_and_an_expectation() {
    let files = creature_files();
    assert!(
        files.len() >= 8,
        "expected at least 8 example creatures, found {}",
        files.len()
    );
    for file in &files {
        let s = stem(file);
        assert!(
            program_for(file).is_file(),
            "{s}: no program at {}",
            program_for(file).display()
        );
        assert!(
            EXPECTATIONS.iter().any(|(name, _, _)| *name == s),
            "{s}: add a row to EXPECTATIONS in this test"
        );
    }
    for (name, _, _) in EXPECTATIONS {
        assert!(
            files.iter().any(|f| stem(f) == *name),
            "EXPECTATIONS names `{name}`, but examples/creatures/{name}.toml does not exist"
        );
    }
}

#[test]
fn every_example_creature_checks_and_matches_its_file() {
    for file in creature_files() {
        let s = stem(&file);
        let text = std::fs::read_to_string(&file).expect("readable creature file");
        let summary = sinew_json(&["check", "--json", file.to_str().expect("UTF-8 path")]);

        let name = summary["name"].as_str().expect("name is a string");
        assert_eq!(Some(name), declared_name(&text), "{s}: name");
        assert_eq!(name, s, "{s}: the creature's name should be its file stem");

        let particles = summary["particles"]
            .as_u64()
            .expect("particles is a number");
        assert_eq!(particles, count_tables(&text, "particle"), "{s}: particles");

        let expected_opcodes = 3 * count_tables(&text, "spring")
            + 3 * count_tables(&text, "torsion_spring")
            + 2 * count_tables(&text, "claw");
        let opcodes = summary["opcodes"].as_u64().expect("opcodes is a number");
        assert_eq!(opcodes, expected_opcodes, "{s}: opcodes");

        // The header comment lists the op-codes; its count must be right.
        let documented = format!("# Op-codes ({opcodes};");
        assert!(
            text.contains(&documented),
            "{s}: the header comment should say `{documented} ...`"
        );
    }
}

#[test]
fn every_example_program_does_what_its_creature_promises() {
    for file in creature_files() {
        let s = stem(&file);
        let &(_, looped, goal) = EXPECTATIONS
            .iter()
            .find(|(name, _, _)| *name == s)
            .unwrap_or_else(|| panic!("{s}: no row in EXPECTATIONS"));

        let program: Value = serde_json::from_str(
            &std::fs::read_to_string(program_for(&file)).expect("readable program file"),
        )
        .expect("program is JSON");
        assert_eq!(
            program["loop"].as_bool(),
            Some(looped),
            "{s}: the program's \"loop\" flag"
        );

        let report = run_report(&file, "5");
        assert_eq!(
            report["unstable"],
            Value::Bool(false),
            "{s}: unstable in 5 s: {report}"
        );
        match goal {
            Goal::Forward(min) => {
                let d = number(&report, "displacement");
                assert!(
                    d > min,
                    "{s}: displacement {d} m, expected more than {min} m"
                );
            }
            Goal::Up(min) => {
                let h = number(&report, "max_height");
                assert!(
                    h > min,
                    "{s}: height gain {h} m, expected more than {min} m"
                );
            }
        }
    }
}

#[test]
fn no_example_becomes_unstable_in_ten_seconds() {
    for file in creature_files() {
        let s = stem(&file);
        let report = run_report(&file, "10");
        assert_eq!(
            report["unstable"],
            Value::Bool(false),
            "{s}: unstable in 10 s: {report}"
        );
        assert!(
            (number(&report, "seconds") - 10.0).abs() < 1e-9,
            "{s}: the run stopped early: {report}"
        );
    }
}
