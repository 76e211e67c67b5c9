//! The real `sinew` binary on bad input: every case exits with code 2, prints
//! nothing on stdout, and explains itself on stderr (the file, the line and
//! column, what is wrong and a hint) without a panic or a backtrace.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;
use common::flat;

/// The workspace root (where `examples/` lives).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The inchworm example, a valid creature.
fn inchworm() -> PathBuf {
    root().join("examples/creatures/inchworm.toml")
}

/// Runs `sinew` with `args`, without colours or backtrace settings from the caller's environment.
fn sinew<I, S>(args: I) -> Output
where
    I: IntoIterator<Item = S>,
    S: AsRef<std::ffi::OsStr>,
{
    Command::new(env!("CARGO_BIN_EXE_sinew"))
        .args(args)
        .current_dir(root())
        .env("NO_COLOR", "1")
        .env_remove("RUST_BACKTRACE")
        .env_remove("RUST_LIB_BACKTRACE")
        .output()
        .expect("the sinew binary runs")
}

/// Asserts the shape every bad-input run shares: exit code 2, empty stdout,
/// no panic, no backtrace; returns the flattened stderr.
#[track_caller]
fn assert_refused(out: &Output) -> String {
    let err = flat(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "exit code; stderr:\n{err}");
    assert!(
        out.stdout.is_empty(),
        "stdout should be empty, got {:?}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(!err.contains("panicked"), "panic in stderr:\n{err}");
    assert!(
        !err.contains("RUST_BACKTRACE"),
        "backtrace hint in stderr:\n{err}"
    );
    assert!(!err.is_empty(), "stderr should explain the problem");
    err
}

/// Asserts that `err` contains every one of `parts`.
#[track_caller]
fn assert_says(err: &str, parts: &[&str]) {
    for p in parts {
        assert!(err.contains(p), "stderr should contain {p:?}:\n{err}");
    }
}

/// The 1-based line and column of the first occurrence of `needle` in `text`.
fn place(text: &str, needle: &str) -> (usize, usize) {
    let offset = text
        .find(needle)
        .unwrap_or_else(|| panic!("test text has no {needle:?}"));
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().unwrap_or("").chars().count() + 1;
    (line, column)
}

/// A file in a fresh temporary folder; the folder lives as long as the returned guard.
fn temp_file(name: &str, contents: &[u8]) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let path = dir.path().join(name);
    std::fs::write(&path, contents).expect("write the test file");
    (dir, path)
}

/// A small valid creature body that the cases below extend.
const BASE: &str = r#"name = "test"

[[particle]]
name = "tail"
position = [0.0, 0.0]

[[particle]]
name = "head"
position = [1.0, 0.0]

[[particle]]
name = "top"
position = [1.0, 1.0]
"#;

/// Runs `sinew check` on `BASE` + `rest` and asserts the refusal: the path
/// with the line and column of `at`, the message parts `says` and the hint.
#[track_caller]
fn check_refuses(rest: &str, at: &str, says: &[&str], hint: &str) -> String {
    let text = format!("{BASE}\n{rest}");
    let (_dir, path) = temp_file("creature.toml", text.as_bytes());
    let err = assert_refused(&sinew([Path::new("check"), &path]));
    let (line, column) = place(&text, at);
    assert_says(&err, &[&format!("{}:{line}:{column}", path.display())]);
    assert_says(&err, says);
    assert_says(&err, &["help:", hint]);
    err
}

// ---------------------------------------------------------------- creature files

#[test]
fn syntax_error() {
    let err = check_refuses(
        "[[spring]]\nbetween = [\"tail\", \"head\"]\nstiffness = = 3.0\n",
        "= 3.0",
        &["TOML syntax error"],
        "docs/creature-format.md",
    );
    assert_says(&err, &["sinew::creature::syntax"]);
}

#[test]
fn unknown_key_names_the_key_and_suggests_the_close_one() {
    let err = check_refuses(
        "[[spring]]\nbetween = [\"tail\", \"head\"]\nstifness = 3.0\n",
        "stifness",
        &["unknown key `stifness`"],
        "did you mean `stiffness`?",
    );
    assert_says(&err, &["sinew::creature::unknownkey"]);
}

#[test]
fn unknown_key_in_world_segment() {
    check_refuses(
        "[[world.segment]]\nfrom = [0.0, 0.0]\nto = [1.0, 0.0]\nfrction = 0.3\n",
        "frction",
        &["unknown key `frction`", "[[world.segment]]"],
        "did you mean `friction`?",
    );
}

#[test]
fn missing_key() {
    check_refuses(
        "[[particle]]\nname = \"foot\"\n",
        "[[particle]]\nname = \"foot\"",
        &["missing required key `position`"],
        "add `position = ...`",
    );
}

#[test]
fn wrong_type() {
    check_refuses(
        "[[particle]]\nname = \"foot\"\nposition = [2.0, 0.0]\nmass = \"heavy\"\n",
        "\"heavy\"",
        &["`mass`", "must be a number", "\"heavy\""],
        "as a number",
    );
}

#[test]
fn duplicate_name() {
    let text = format!("{BASE}\n[[particle]]\nname = \"head\"\nposition = [2.0, 0.0]\n");
    let first_line = place(&text, "\"head\"").0;
    check_refuses(
        "[[particle]]\nname = \"head\"\nposition = [2.0, 0.0]\n",
        "\"head\"\nposition = [2.0",
        &["duplicate particle name `head`"],
        &format!("first defined on line {first_line}"),
    );
}

#[test]
fn unknown_particle() {
    check_refuses(
        "[[bone]]\nbetween = [\"tail\", \"haed\"]\n",
        "\"haed\"",
        &["unknown particle `haed`"],
        "did you mean `head`?",
    );
}

#[test]
fn bone_from_a_particle_to_itself() {
    check_refuses(
        "[[bone]]\nbetween = [\"tail\", \"tail\"]\n",
        "\"tail\"]",
        &["bone uses particle `tail` twice"],
        "different particles",
    );
}

#[test]
fn zero_length_spring() {
    check_refuses(
        "[[particle]]\nname = \"twin\"\nposition = [1.0, 1.0]\n\n[[spring]]\nbetween = [\"top\", \"twin\"]\nstiffness = 1.0\n",
        "[\"top\", \"twin\"]",
        &["spring from `top` to `twin` has zero length"],
        "move one of the particles",
    );
}

#[test]
fn non_positive_mass() {
    check_refuses(
        "[[particle]]\nname = \"foot\"\nposition = [2.0, 0.0]\nmass = -1.0\n",
        "-1.0",
        &["particle `foot` has mass -1"],
        "positive mass",
    );
}

#[test]
fn nan_number() {
    check_refuses(
        "[[particle]]\nname = \"foot\"\nposition = [nan, 0.0]\n",
        "nan",
        &["position of particle `foot` is NaN"],
        "nan and inf are not allowed",
    );
}

#[test]
fn infinite_number() {
    check_refuses(
        "[world]\nground = -inf\n",
        "-inf",
        &["ground is -inf"],
        "nan and inf are not allowed",
    );
}

#[test]
fn negative_stiffness() {
    check_refuses(
        "[[spring]]\nbetween = [\"tail\", \"head\"]\nstiffness = -5.0\n",
        "-5.0",
        &["stiffness is -5", "greater than 0"],
        "set stiffness",
    );
}

#[test]
fn negative_damping() {
    check_refuses(
        "[[spring]]\nbetween = [\"tail\", \"head\"]\nstiffness = 5.0\ndamping = -0.5\n",
        "-0.5",
        &["damping is -0.5"],
        "set damping",
    );
}

#[test]
fn joint_min_above_max() {
    check_refuses(
        "[[joint]]\nparticles = [\"tail\", \"head\", \"top\"]\nmin_angle = 20.0\nmax_angle = -20.0\n",
        "20.0",
        &["min_angle (20°) is greater than max_angle (-20°)"],
        "swap the two values",
    );
}

#[test]
fn joint_with_two_particles() {
    check_refuses(
        "[[joint]]\nparticles = [\"tail\", \"head\"]\nmin_angle = -20.0\nmax_angle = 20.0\n",
        "[\"tail\", \"head\"]",
        &["a joint names exactly three particles, but this one names 2"],
        "particles = [\"a\", \"b\", \"c\"]",
    );
}

#[test]
fn torsion_spring_with_two_particles() {
    check_refuses(
        "[[torsion_spring]]\nparticles = [\"tail\", \"head\"]\nstiffness = 1.0\n",
        "[\"tail\", \"head\"]",
        &["a torsion spring names exactly three particles"],
        "particles = [\"a\", \"b\", \"c\"]",
    );
}

#[test]
fn position_that_is_not_two_numbers() {
    check_refuses(
        "[[particle]]\nname = \"foot\"\nposition = [1.0, 2.0, 3.0]\n",
        "[1.0, 2.0, 3.0]",
        &["position of particle `foot` must be two numbers [x, y], but it has 3"],
        "[x, y]",
    );
}

#[test]
fn several_problems_are_all_printed_in_file_order() {
    let rest = "[[particle]]\nname = \"foot\"\nposition = [2.0, 0.0]\nmass = 0.0\n\n[[bone]]\nbetween = [\"tail\", \"nobody\"]\n";
    let text = format!("{BASE}\n{rest}");
    let (_dir, path) = temp_file("many.toml", text.as_bytes());
    let err = assert_refused(&sinew([Path::new("check"), &path]));
    let (l1, c1) = place(&text, "0.0\n");
    let (l2, c2) = place(&text, "\"nobody\"");
    let p = path.display();
    let first = err
        .find(&format!("{p}:{l1}:{c1}"))
        .unwrap_or_else(|| panic!("mass problem missing:\n{err}"));
    let second = err
        .find(&format!("{p}:{l2}:{c2}"))
        .unwrap_or_else(|| panic!("bone problem missing:\n{err}"));
    assert!(first < second, "problems out of order:\n{err}");
    assert_says(&err, &["has mass 0", "unknown particle `nobody`"]);
}

#[test]
fn binary_creature_file() {
    let mut bytes = b"name = \"x\"\n# a comment, then garbage: ".to_vec();
    bytes.extend_from_slice(&[0xC3, 0x28, 0x00, 0xFF]);
    let (_dir, path) = temp_file("picture.toml", &bytes);
    let err = assert_refused(&sinew([Path::new("check"), &path]));
    let column = "# a comment, then garbage: ".chars().count() + 1;
    assert_says(
        &err,
        &[
            &format!("{}:2:{column}", path.display()),
            "not text",
            "0xC3",
            "help:",
            "text file",
        ],
    );
}

#[test]
fn missing_creature_file() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let path = dir.path().join("nowhere.toml");
    let err = assert_refused(&sinew([Path::new("check"), &path]));
    assert_says(
        &err,
        &[
            &format!("`{}`", path.display()),
            "could not read creature file",
            "help:",
            "check the path",
        ],
    );
}

#[test]
fn directory_instead_of_creature_file() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let err = assert_refused(&sinew([Path::new("check"), dir.path()]));
    assert_says(
        &err,
        &[
            &format!("`{}`", dir.path().display()),
            "could not read creature file",
            "help:",
            "not a folder",
        ],
    );
}

#[test]
fn bad_creature_is_refused_by_every_command() {
    let text = format!("{BASE}\n[world]\nfriction = 3.0\n");
    let (_dir, path) = temp_file("slippery.toml", text.as_bytes());
    let program = root().join("examples/programs/inchworm.json");
    let (_pdir, ok_program) = temp_file("ok.json", b"{\"opcodes\": [0, 1, 2]}");
    let program = if program.exists() {
        program
    } else {
        ok_program
    };
    let (line, column) = place(&text, "3.0");
    let runs = [
        sinew([Path::new("run"), &path, Path::new("--program"), &program]),
        sinew([Path::new("program"), Path::new("random"), &path]),
        sinew([Path::new("program"), Path::new("explain"), &path, &program]),
    ];
    for out in &runs {
        let err = assert_refused(out);
        assert_says(
            &err,
            &[
                &format!("{}:{line}:{column}", path.display()),
                "friction is 3",
                "help:",
            ],
        );
    }
}

// ---------------------------------------------------------------- program files

/// Runs `sinew run` on the inchworm with a program of `text`, and asserts the
/// refusal: the path with the line and column of `at`, `says` and a hint.
#[track_caller]
fn program_refused(text: &str, line_column: (usize, usize), says: &[&str], hint: &str) {
    let (_dir, path) = temp_file("program.json", text.as_bytes());
    let runs = [
        sinew([Path::new("run"), &inchworm(), Path::new("--program"), &path]),
        sinew([
            Path::new("program"),
            Path::new("explain"),
            &inchworm(),
            &path,
        ]),
    ];
    for out in &runs {
        let err = assert_refused(out);
        let (line, column) = line_column;
        assert_says(&err, &[&format!("{}:{line}:{column}", path.display())]);
        assert_says(&err, &["invalid program"]);
        assert_says(&err, says);
        assert_says(&err, &["help:", hint]);
    }
}

#[test]
fn negative_opcode() {
    let text = "{\"opcodes\": [1,\n  -2, 3]}";
    let (line, column) = place(text, "-2");
    // serde_json places the error on the last character of the number.
    program_refused(
        text,
        (line, column + 1),
        &["op-code -2 is not a whole number"],
        "whole numbers from 0 to 4294967295",
    );
}

#[test]
fn fractional_opcode() {
    let text = "{\"opcodes\": [2.5]}";
    let (line, column) = place(text, "2.5");
    program_refused(text, (line, column + 2), &["op-code 2.5"], "whole numbers");
}

#[test]
fn opcode_too_large_for_u32() {
    let text = "{\"opcodes\": [4294967296]}";
    let (line, column) = place(text, "4294967296");
    program_refused(
        text,
        (line, column + "4294967296".len() - 1),
        &["op-code 4294967296"],
        "4294967295",
    );
}

#[test]
fn opcode_of_the_wrong_type() {
    let text = "{\"opcodes\": [\"three\"]}";
    let (line, column) = place(text, "\"three\"");
    program_refused(
        text,
        (line, column + "\"three\"".len() - 1),
        &["op-code \"three\""],
        "whole numbers",
    );
}

#[test]
fn loop_of_the_wrong_type() {
    let text = "{\"opcodes\": [1],\n \"loop\": 1}";
    let (line, column) = place(text, "1}");
    program_refused(
        text,
        (line, column),
        &["`loop` must be true or false"],
        "\"loop\": false",
    );
}

#[test]
fn program_that_is_not_json() {
    program_refused(
        "opcodes = [1, 2]\n",
        (1, 1),
        &["not valid JSON"],
        "{\"opcodes\": [0, 1, 2], \"loop\": true}",
    );
}

#[test]
fn program_that_is_a_bare_list() {
    program_refused(
        "[0, 1, 2]",
        (1, 1),
        &["a program must be a JSON object, not a list"],
        "\"opcodes\"",
    );
}

#[test]
fn empty_program_file() {
    program_refused("", (1, 1), &["not valid JSON"], "must be JSON");
}

#[test]
fn binary_program_file() {
    let (_dir, path) = temp_file("program.json", b"{\"opcodes\": [\xFF]}");
    let out = sinew([Path::new("run"), &inchworm(), Path::new("--program"), &path]);
    let err = assert_refused(&out);
    let column = "{\"opcodes\": [".len() + 1;
    assert_says(
        &err,
        &[
            &format!("{}:1:{column}", path.display()),
            "not text",
            "0xFF",
            "help:",
            "JSON text file",
        ],
    );
}

#[test]
fn missing_program_file() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let path = dir.path().join("none.json");
    let out = sinew([Path::new("run"), &inchworm(), Path::new("--program"), &path]);
    let err = assert_refused(&out);
    assert_says(
        &err,
        &[
            &format!("`{}`", path.display()),
            "could not read program file",
            "help:",
            "check the path",
        ],
    );
}

// ---------------------------------------------------------------- flags

/// A valid program file for the flag tests.
fn ok_program() -> (tempfile::TempDir, PathBuf) {
    temp_file("ok.json", b"{\"opcodes\": [0, 1, 2], \"loop\": true}")
}

#[test]
fn negative_seconds_as_a_separate_argument() {
    let (_dir, program) = ok_program();
    let out = sinew([
        Path::new("run"),
        &inchworm(),
        Path::new("--program"),
        &program,
        Path::new("--seconds"),
        Path::new("-1"),
    ]);
    let err = assert_refused(&out);
    assert_says(
        &err,
        &[
            "--seconds must be a number greater than 0",
            "not -1",
            "help:",
        ],
    );
}

#[test]
fn negative_seconds_with_equals() {
    let (_dir, program) = ok_program();
    let out = sinew([
        Path::new("run"),
        &inchworm(),
        Path::new("--program"),
        &program,
        Path::new("--seconds=-1"),
    ]);
    let err = assert_refused(&out);
    assert_says(
        &err,
        &[
            "--seconds must be a number greater than 0",
            "not -1",
            "help:",
            "--seconds 5",
        ],
    );
}

#[test]
fn nan_seconds() {
    let (_dir, program) = ok_program();
    let out = sinew([
        Path::new("run"),
        &inchworm(),
        Path::new("--program"),
        &program,
        Path::new("--seconds"),
        Path::new("nan"),
    ]);
    let err = assert_refused(&out);
    assert_says(
        &err,
        &["--seconds must be a number", "NaN", "help:", "--seconds 5"],
    );
}

#[test]
fn seconds_that_are_not_a_number() {
    let (_dir, program) = ok_program();
    let out = sinew([
        Path::new("trace"),
        &inchworm(),
        Path::new("--program"),
        &program,
        Path::new("--seconds"),
        Path::new("soon"),
        Path::new("-o"),
        Path::new("unused.csv"),
    ]);
    let err = assert_refused(&out);
    assert_says(&err, &["'soon'", "--seconds"]);
}

#[test]
fn unknown_subcommand() {
    let err = assert_refused(&sinew(["frobnicate"]));
    assert_says(&err, &["unrecognized subcommand 'frobnicate'", "--help"]);
}

#[test]
fn no_arguments_at_all() {
    let out = sinew(std::iter::empty::<&str>());
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    let err = flat(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_says(&err, &["Usage"]);
}

// ---------------------------------------------------------------- good input

#[test]
fn check_accepts_the_inchworm() {
    let out = sinew(["check", "examples/creatures/inchworm.toml"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("inchworm: ok"), "{stdout}");
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
