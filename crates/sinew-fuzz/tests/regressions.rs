//! Every fuzz target on its seed corpus (the examples, the test creatures, the bad-input files
//! of the tests) and on every input that once broke it (`tests/regressions/TARGET/`).

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The files of `dir` (not recursive), sorted; none if it does not exist.
fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| {
            d.filter_map(Result::ok)
                .map(|e| e.path())
                .filter(|p| p.is_file())
                .collect()
        })
        .unwrap_or_default();
    out.sort();
    out
}

#[test]
fn every_target_holds_on_its_seeds_and_regressions() {
    let root = root();
    let mut checked = 0;
    for (name, target) in sinew_fuzz::TARGETS {
        let mut inputs = files(&root.join("fuzz/seeds").join(name));
        inputs.extend(files(&root.join("tests/regressions").join(name)));
        assert!(!inputs.is_empty(), "no seeds for {name}");
        for input in inputs {
            let data = std::fs::read(&input).expect("input reads");
            let result = std::panic::catch_unwind(|| target(&data));
            assert!(result.is_ok(), "{name} broke on {}", input.display());
            checked += 1;
        }
    }
    assert!(checked > 20, "{checked} inputs");
}

#[test]
fn every_target_holds_on_empty_and_tiny_inputs() {
    for (_, target) in sinew_fuzz::TARGETS {
        for data in [
            &b""[..],
            b"\0",
            b"\xff\xfe",
            b"[",
            b"{",
            b"name = ",
            b"\"\"\"",
            &[7u8; 64],
        ] {
            target(data);
        }
    }
}

#[test]
fn most_playback_seeds_describe_a_creature_that_plays() {
    let seeds = files(&root().join("fuzz/seeds/playback"));
    let valid = seeds
        .iter()
        .filter(|p| {
            let data = std::fs::read(p).expect("seed reads");
            sinew_core::Creature::from_toml(&sinew_fuzz::playback_creature(&data)).is_ok()
        })
        .count();
    assert!(
        valid * 2 >= seeds.len(),
        "{valid} of {} seeds play",
        seeds.len()
    );
}
