//! `sinew creature random` on the real binary: TOML that `sinew check`
//! accepts, the same for the same seed, `-o`, help, refused flags (exit 2,
//! naming the flag), and the committed benchmark set of generated bodies
//! equal to what the generator makes now.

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
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("the sinew binary runs")
}

#[track_caller]
fn ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout.clone()).expect("UTF-8")
}

#[test]
fn prints_a_creature_that_sinew_check_accepts_and_the_same_for_the_same_seed() {
    let dir = tempfile::tempdir().expect("temp dir");
    for kind in ["legged", "segmented", "crab", "any"] {
        let args = ["creature", "random", "--seed", "9", "--kind", kind];
        let text = ok(&sinew(args));
        assert_eq!(
            text,
            ok(&sinew(args)),
            "{kind}: the same seed, the same text"
        );
        assert!(text.starts_with("# A random "), "{kind}: a header");
        assert!(
            text.contains(&format!(
                "# Made with: sinew creature random --seed 9 --kind {kind}"
            )),
            "{kind}: the header says how to make it again"
        );
        let path = dir.path().join(format!("{kind}.toml"));
        let mut with_o: Vec<std::ffi::OsString> = args.iter().map(Into::into).collect();
        with_o.extend(["-o".into(), path.clone().into_os_string()]);
        let out = sinew(with_o);
        assert_eq!(ok(&out), "", "-o prints nothing");
        assert_eq!(std::fs::read_to_string(&path).expect("written"), text);
        let check = ok(&sinew(["check".into(), path.into_os_string()]));
        assert!(check.contains(": ok"), "{check}");
    }
    let other = ok(&sinew([
        "creature", "random", "--seed", "10", "--kind", "legged",
    ]));
    assert_ne!(
        other,
        ok(&sinew([
            "creature", "random", "--seed", "9", "--kind", "legged"
        ]))
    );
}

#[test]
fn legs_segments_and_size_reach_the_creature() {
    let text = ok(&sinew([
        "creature", "random", "--seed", "4", "--kind", "crab", "--legs", "6", "--size", "0.8",
    ]));
    assert_eq!(text.matches("name = \"foot_").count(), 6);
    assert!(text.contains("body length 0.800 m"), "{}", &text[..400]);
    let text = ok(&sinew([
        "creature",
        "random",
        "--seed",
        "4",
        "--segments",
        "5",
    ]));
    assert_eq!(text.matches("name = \"hump_").count(), 5);
}

#[test]
fn help_has_examples_and_defaults() {
    // Wrapped lines joined: clap wraps to the terminal width.
    let help = ok(&sinew(["creature", "random", "--help"]))
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    for needle in [
        "Examples:",
        "sinew creature random --seed 3 --kind legged --legs 4",
        "[default: 0]",
        "[default: any]",
        "[possible values: legged, segmented, crab, any]",
        "--legs <N>",
        "--size <M>",
        "-o, --output <FILE.toml>",
    ] {
        assert!(help.contains(needle), "help lacks {needle:?}:\n{help}");
    }
}

#[test]
fn bad_values_exit_2_naming_the_flag() {
    for (args, flag, words) in [
        (vec!["--legs", "0"], "--legs", "from 2 to 8, not 0"),
        (vec!["--legs", "40"], "--legs", "from 2 to 8, not 40"),
        (vec!["--size", "-1"], "--size", "from 0.1 to 10 m, not -1"),
        (vec!["--size", "0"], "--size", "not 0"),
        (vec!["--segments", "1"], "--segments", "from 2 to 16, not 1"),
        (
            vec!["--kind", "segmented", "--legs", "4"],
            "--legs",
            "does not apply to a segmented body",
        ),
        (
            vec!["--kind", "crab", "--segments", "4"],
            "--segments",
            "does not apply to a crab body",
        ),
        (
            vec!["--legs", "4", "--segments", "4"],
            "--legs, --segments",
            "fit no kind",
        ),
        (vec!["--kind", "worm"], "--kind", "invalid value 'worm'"),
        (vec!["--legs", "four"], "--legs", "invalid value 'four'"),
    ] {
        let out = sinew(
            ["creature", "random"]
                .into_iter()
                .chain(args.iter().copied()),
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}: nothing on stdout");
        assert!(err.contains(flag) && err.contains(words), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

/// The committed benchmark set (tests/creatures/generated/): 8 training and
/// 8 held-out bodies, each equal to what its header's command makes now.
#[test]
fn the_committed_generated_bodies_are_what_the_generator_makes() {
    let base = root().join("tests/creatures/generated");
    assert!(base.join("README.md").is_file(), "the set has a README");
    for half in ["train", "held-out"] {
        let mut files: Vec<PathBuf> = std::fs::read_dir(base.join(half))
            .unwrap_or_else(|e| panic!("{half}: {e}"))
            .map(|e| e.expect("entry").path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .collect();
        files.sort();
        assert_eq!(files.len(), 8, "{half} holds 8 bodies");
        for file in files {
            let text = std::fs::read_to_string(&file).expect("reads");
            let command = text
                .lines()
                .find_map(|l| l.strip_prefix("# Made with: sinew "))
                .unwrap_or_else(|| panic!("{}: no `# Made with:` line", file.display()));
            let made = ok(&sinew(command.split_whitespace()));
            assert!(
                made == text,
                "{} differs from `sinew {command}`: run scripts/generate-bodies and commit the files with the reason",
                file.display()
            );
        }
    }
}
