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
    size_t need = 0;
    s = sinew_player_positions(pl, one, 1, &need);
    printf("%d|%s (needed %zu)\036", (int)s, sinew_last_error(), need);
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
    assert!(
        lines[6]
            .1
            .contains("holds 1 doubles but 6 are needed (needed 6)"),
        "{}",
        lines[6].1
    );
}

/// Compiles and runs a C program, returning its stdout.
fn run_c(source_text: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let source = dir.path().join("probe.c");
    std::fs::write(&source, source_text).unwrap();
    let exe = dir.path().join("probe");
    compile(&source, &exe);
    let out = Command::new(&exe).output().expect("run");
    assert!(
        out.status.success(),
        "exit {:?}: {}{}",
        out.status.code(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn failures_leave_out_null_and_buffers_say_what_they_need() {
    let text = run_c(
        r#"
#include <stdio.h>
#include "sinew.h"
int main(void) {
    /* A failed constructor sets *out to NULL, whatever it held. */
    SinewCreature *c = (SinewCreature *)0x1;
    SinewStatus s = sinew_creature_from_toml("name = 3\n", &c);
    printf("creature %d %s\n", (int)s, c == NULL ? "null" : "kept");
    SinewProgram *p = (SinewProgram *)0x1;
    s = sinew_program_from_json("{", &p);
    printf("program %d %s\n", (int)s, p == NULL ? "null" : "kept");
    SinewPlayer *pl = (SinewPlayer *)0x1;
    s = sinew_player_new(NULL, NULL, &pl);
    printf("player %d %s\n", (int)s, pl == NULL ? "null" : "kept");
    /* A creature without bones needs no bone buffer: NULL and 0 are fine. */
    s = sinew_creature_from_toml("name = \"dot\"\n[[particle]]\nname = \"p\"\nposition = [0.0, 1.0]\n", &c);
    unsigned none = 7;
    s = sinew_program_from_opcodes(&none, 1, true, &p);
    s = sinew_player_new(c, p, &pl);
    size_t need = 99;
    s = sinew_player_bone_transforms(pl, NULL, 0, &need);
    printf("bones %d %zu\n", (int)s, need);
    s = sinew_player_positions(pl, NULL, 0, &need);
    printf("asked %d %zu\n", (int)s, need);
    s = sinew_player_positions(pl, NULL, 2, &need);
    printf("positions %d %zu\n", (int)s, need);
    printf("version %d %d\n", SINEW_VERSION == (int)sinew_version(), SINEW_VERSION_MAJOR * 10000 + SINEW_VERSION_MINOR * 100 + SINEW_VERSION_PATCH == SINEW_VERSION);
    sinew_player_free(pl); sinew_program_free(p); sinew_creature_free(c);
    return 0;
}
"#,
    );
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "creature 2 null");
    assert_eq!(lines[1], "program 3 null");
    assert_eq!(lines[2], "player 1 null");
    assert_eq!(
        lines[3], "bones 0 0",
        "no bones: nothing needed, a null buffer is fine"
    );
    assert_eq!(
        lines[4], "asked 0 2",
        "a null buffer of capacity 0 asks the size"
    );
    assert_eq!(
        lines[5], "positions 1 2",
        "a null buffer said to hold 2: reported, size given"
    );
    assert_eq!(lines[6], "version 1 1");
}

#[test]
fn a_game_reads_names_bones_rates_and_draws_between_steps() {
    let quadruped = root().join("examples/creatures/quadruped.toml");
    let text = run_c(
        &r#"
#include <stdio.h>
#include "sinew.h"
int main(void) {
    SinewCreature *c = NULL; SinewProgram *p = NULL; SinewPlayer *pl = NULL;
    if (sinew_creature_from_file("CREATURE", &c) != SINEW_STATUS_OK) return 1;
    unsigned ops[3] = {0, 3, 9};
    sinew_program_from_opcodes(ops, 3, true, &p);
    sinew_player_new(c, p, &pl);
    printf("name0 %s\n", sinew_creature_particle_name(c, 0));
    printf("name11 %s\n", sinew_creature_particle_name(c, 11));
    printf("name12 %s\n", sinew_creature_particle_name(c, 12) == NULL ? "null" : "?");
    size_t a = 0, b = 0;
    SinewStatus s = sinew_creature_bone_particles(c, 6, &a, &b);
    printf("bone6 %d %zu %zu\n", (int)s, a, b);
    s = sinew_creature_bone_particles(c, 14, &a, &b);
    printf("bone14 %d\n", (int)s);
    printf("rates %u %u %u\n", sinew_creature_opcode_count(c), sinew_creature_physics_hz(c), sinew_creature_opcode_hz(c));
    /* A frame that ends a third of the way into a step. */
    uint64_t ran = 0;
    sinew_player_tick(pl, 0.0509, &ran);
    double alpha = sinew_player_alpha(pl);
    double now[24], before[24], half[24], zero[24], one[24];
    sinew_player_positions(pl, now, 24, NULL);
    sinew_player_previous_positions(pl, before, 24, NULL);
    sinew_player_interpolated_positions(pl, 0.5, half, 24, NULL);
    sinew_player_interpolated_positions(pl, 0.0, zero, 24, NULL);
    sinew_player_interpolated_positions(pl, 1.0, one, 24, NULL);
    int ends = 1, middle = 1, moved = 0;
    for (int i = 0; i < 24; i++) {
        ends = ends && zero[i] == before[i] && one[i] == now[i];
        middle = middle && half[i] == before[i] + (now[i] - before[i]) * 0.5;
        moved = moved || now[i] != before[i];
    }
    printf("steps %llu alpha %.3f ends %d middle %d moved %d\n", (unsigned long long)ran, alpha, ends, middle, moved);
    s = sinew_player_interpolated_positions(pl, 1.5, half, 24, NULL);
    printf("alpha15 %d\n", (int)s);
    double bones[42];
    size_t need = 0;
    s = sinew_player_interpolated_bone_transforms(pl, alpha, bones, 42, &need);
    printf("ibones %d %zu\n", (int)s, need);
    /* The cap: a 60 s hitch runs half a second of steps by default, all of them without a cap. */
    printf("cap %llu\n", (unsigned long long)sinew_player_max_steps_per_tick(pl));
    sinew_player_tick(pl, 60.0, &ran);
    printf("hitch %llu\n", (unsigned long long)ran);
    sinew_player_set_max_steps_per_tick(pl, 0);
    sinew_player_tick(pl, 60.0, &ran);
    printf("uncapped %llu\n", (unsigned long long)ran);
    sinew_player_free(pl); sinew_program_free(p); sinew_creature_free(c);
    return 0;
}
"#
        .replace("CREATURE", &quadruped.display().to_string()),
    );
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "name0 back_top");
    assert_eq!(lines[1], "name11 front_foot_2");
    assert_eq!(lines[2], "name12 null");
    // The seventh bone is the first thigh: back_hip (2) to back_knee_1 (4).
    assert_eq!(lines[3], "bone6 0 2 4");
    assert_eq!(lines[4], "bone14 6", "14 bones: index 14 is out of range");
    assert_eq!(lines[5], "rates 24 500 200");
    assert_eq!(lines[6], "steps 25 alpha 0.450 ends 1 middle 1 moved 1");
    assert_eq!(lines[7], "alpha15 6");
    assert_eq!(lines[8], "ibones 0 42");
    assert_eq!(lines[9], "cap 250");
    assert_eq!(lines[10], "hitch 250");
    assert_eq!(lines[11], "uncapped 30000");
}

#[test]
fn an_installed_libsinew_builds_the_example_through_pkg_config() {
    let lib = build_library();
    let prefix = tempfile::tempdir().unwrap();
    let status = Command::new("bash")
        .arg(root().join("scripts/install-libsinew"))
        .arg("--from")
        .arg(lib.parent().expect("library folder"))
        .arg(prefix.path())
        .status()
        .expect("run scripts/install-libsinew");
    assert!(status.success());
    let pc = std::fs::read_to_string(prefix.path().join("lib/pkgconfig/sinew.pc")).unwrap();
    assert!(
        pc.contains(&format!("Version: {}", env!("CARGO_PKG_VERSION"))),
        "{pc}"
    );
    let flags = Command::new("pkg-config")
        .args(["--cflags", "--libs", "--static", "sinew"])
        .env("PKG_CONFIG_PATH", prefix.path().join("lib/pkgconfig"))
        .output()
        .expect("pkg-config runs");
    assert!(
        flags.status.success(),
        "{}",
        String::from_utf8_lossy(&flags.stderr)
    );
    let flags = String::from_utf8(flags.stdout).unwrap();
    let exe = prefix.path().join("play");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".to_owned());
    // Static: the archive is picked over the shared library by naming it.
    let static_lib = prefix.path().join("lib/libsinew.a");
    let mut args: Vec<String> = flags
        .split_whitespace()
        .filter(|f| *f != "-lsinew")
        .map(str::to_owned)
        .collect();
    args.insert(0, static_lib.display().to_string());
    let status = Command::new(&cc)
        .arg("-std=c99")
        .arg(root().join("examples/c/play.c"))
        .args(&args)
        .arg("-o")
        .arg(&exe)
        .status()
        .expect("cc runs");
    assert!(status.success(), "{cc} with {flags}");
    let out = Command::new(&exe)
        .arg(root().join("examples/creatures/inchworm.toml"))
        .arg(root().join("examples/programs/inchworm.json"))
        .arg("0.1")
        .output()
        .expect("run play");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("step,particle,x,y"));
}
