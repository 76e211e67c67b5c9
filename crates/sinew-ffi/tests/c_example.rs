//! The C example `examples/c/play.c`, compiled with the system C compiler
//! against libsinew (static), played at a jittery frame rate: every row it
//! prints equals, bit for bit, the positions the scalar playback (what
//! `sinew trace` writes) has at that step. And the C API's errors.

use std::path::{Path, PathBuf};
use std::process::Command;

use sinew_core::{Creature, Playback, Program};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The folder cargo put this build's libsinew.a in (next to the test executable's deps/).
fn library_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    exe.parent()
        .and_then(Path::parent)
        .expect("target/<profile>")
        .to_path_buf()
}

/// Builds libsinew.a as a user would (`cargo build -p sinew-ffi`): `cargo test` builds the
/// library only as a dependency of the tests, so its static archive is not put in place.
fn build_library() -> PathBuf {
    static BUILT: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    BUILT
        .get_or_init(|| {
            let dir = library_dir();
            let target = dir.parent().expect("the target folder");
            let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
            let mut command = Command::new(cargo);
            command
                .args([
                    "build",
                    "--quiet",
                    "--lib",
                    "-p",
                    "sinew-ffi",
                    "--target-dir",
                ])
                .arg(target)
                .current_dir(root());
            if dir.file_name().is_some_and(|n| n == "release") {
                command.arg("--release");
            }
            let status = command.status().expect("run cargo build -p sinew-ffi");
            assert!(status.success(), "cargo build -p sinew-ffi failed");
            dir.join("libsinew.a")
        })
        .clone()
}

fn compile(source: &Path, out: &Path) {
    let lib = build_library();
    assert!(lib.exists(), "{} was not built", lib.display());
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".to_owned());
    let status = Command::new(&cc)
        .arg("-std=c99")
        .arg("-Wall")
        .arg("-Wextra")
        .arg("-Werror")
        .arg(source)
        .arg("-I")
        .arg(root().join("crates/sinew-ffi/include"))
        .arg(&lib)
        .args(["-lm", "-lpthread", "-ldl", "-o"])
        .arg(out)
        .status()
        .unwrap_or_else(|e| panic!("could not run the C compiler `{cc}`: {e}"));
    assert!(status.success(), "{cc} failed on {}", source.display());
}

fn reference(creature: &Path, program: &Path, steps: u64) -> Vec<Vec<[f64; 2]>> {
    let c = Creature::from_toml(&std::fs::read_to_string(creature).unwrap()).unwrap();
    let p = Program::from_json(&std::fs::read_to_string(program).unwrap()).unwrap();
    let mut playback = Playback::new(&c, &p);
    let mut rows = vec![
        playback
            .simulation()
            .positions()
            .iter()
            .map(|v| [v.x, v.y])
            .collect(),
    ];
    for _ in 0..steps {
        playback.step();
        rows.push(
            playback
                .simulation()
                .positions()
                .iter()
                .map(|v| [v.x, v.y])
                .collect(),
        );
    }
    rows
}

#[test]
fn the_c_example_reproduces_the_trace_at_a_jittery_frame_rate() {
    let dir = tempfile::tempdir().unwrap();
    let exe = dir.path().join("play");
    compile(&root().join("examples/c/play.c"), &exe);
    for (name, seed) in [("inchworm", "1"), ("quadruped", "7")] {
        let creature = root().join(format!("examples/creatures/{name}.toml"));
        let program = root().join(format!("examples/programs/{name}.json"));
        let out = Command::new(&exe)
            .arg(&creature)
            .arg(&program)
            .arg("2")
            .arg(seed)
            .output()
            .expect("run the C example");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8(out.stdout).unwrap();
        let rows: Vec<(u64, usize, f64, f64)> = text
            .lines()
            .skip(1)
            .map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                (
                    f[0].parse().unwrap(),
                    f[1].parse().unwrap(),
                    f[2].parse().unwrap(),
                    f[3].parse().unwrap(),
                )
            })
            .collect();
        let last = rows.last().expect("rows").0;
        assert!(
            last >= 1000,
            "2 s at 500 Hz is 1000 steps, the C loop ran {last}"
        );
        let expected = reference(&creature, &program, last);
        let mut frames = std::collections::BTreeSet::new();
        for (step, i, x, y) in rows {
            frames.insert(step);
            let [ex, ey] = expected[step as usize][i];
            assert!(
                x.to_bits() == ex.to_bits() && y.to_bits() == ey.to_bits(),
                "{name}: particle {i} at step {step}: C has ({x}, {y}), the trace ({ex}, {ey})"
            );
        }
        // The frames were irregular: different numbers of steps between them.
        let gaps: std::collections::BTreeSet<u64> = frames
            .iter()
            .zip(frames.iter().skip(1))
            .map(|(a, b)| b - a)
            .collect();
        assert!(
            gaps.len() > 5,
            "{name}: the frame times were not jittery: {gaps:?}"
        );
    }
}

#[test]
fn errors_come_back_as_codes_and_messages() {
    let dir = tempfile::tempdir().unwrap();
    let source = dir.path().join("errors.c");
    std::fs::write(
        &source,
        r#"
#include <stdio.h>
#include <string.h>
#include "sinew.h"
int main(void) {
    SinewCreature *c = NULL;
    SinewStatus s = sinew_creature_from_toml("[world]\ngravity = \"down\"\n", &c);
    printf("%d|%s\036", (int)s, sinew_last_error());
    s = sinew_creature_from_toml(NULL, &c);
    printf("%d|%s\036", (int)s, sinew_last_error());
    s = sinew_creature_from_file("/no/such/file.toml", &c);
    printf("%d|%s\036", (int)s, sinew_last_error());
    SinewProgram *p = NULL;
    s = sinew_program_from_json("{\"opcodes\": [1, -2]}", &p);
    printf("%d|%s\036", (int)s, sinew_last_error());
    s = sinew_player_tick(NULL, 0.016, NULL);
    printf("%d|%s\036", (int)s, sinew_last_error());
    s = sinew_creature_from_file("INCHWORM", &c);
    SinewProgram *q = NULL;
    unsigned ops[2] = {0, 1};
    sinew_program_from_opcodes(ops, 2, true, &q);
    SinewPlayer *pl = NULL;
    sinew_player_new(c, q, &pl);
    s = sinew_player_tick(pl, -1.0, NULL);
    printf("%d|%s\036", (int)s, sinew_last_error());
    double one[1];
    s = sinew_player_positions(pl, one, 1);
    printf("%d|%s\036", (int)s, sinew_last_error());
    sinew_player_free(pl); sinew_program_free(q); sinew_creature_free(c);
    sinew_creature_free(NULL);
    return 0;
}
"#
        .replace(
            "INCHWORM",
            &root()
                .join("examples/creatures/inchworm.toml")
                .display()
                .to_string(),
        ),
    )
    .unwrap();
    let exe = dir.path().join("errors");
    compile(&source, &exe);
    let out = Command::new(&exe).output().expect("run");
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    // Messages may span lines (a help line); records end with ASCII RS (036).
    let lines: Vec<(i32, &str)> = text
        .split('\u{1e}')
        .filter(|r| !r.is_empty())
        .map(|l| {
            let (code, msg) = l.split_once('|').unwrap();
            (code.parse().unwrap(), msg)
        })
        .collect();
    assert_eq!(lines[0].0, 2);
    assert!(
        lines[0].1.contains("(at <creature>:2:11)"),
        "{}",
        lines[0].1
    );
    assert_eq!(
        lines[1],
        (1, "toml is null: pass a NUL-terminated UTF-8 string")
    );
    assert_eq!(lines[2].0, 4);
    assert!(lines[2].1.contains("/no/such/file.toml"));
    assert_eq!(lines[3].0, 3);
    assert!(lines[3].1.contains("<program>:1:"), "{}", lines[3].1);
    assert_eq!(lines[4].0, 1);
    assert_eq!(lines[5].0, 6);
    assert!(lines[5].1.contains("frame_seconds"));
    assert_eq!(lines[6].0, 5);
    assert!(lines[6].1.contains("3 particles need 6"), "{}", lines[6].1);
}
