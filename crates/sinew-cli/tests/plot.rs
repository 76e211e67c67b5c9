//! `sinew plot --kind ...` end to end: every kind as SVG and PNG from a stored run, the
//! histogram's generation, the measures' spacing, runs recorded without a distribution, and bad
//! input refused with exit code 2.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use sinew_store::{Checkpoint, GenerationRecord, NewRun, Store};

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
        .env("NO_COLOR", "1")
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("the sinew binary runs")
}

#[track_caller]
fn assert_ok(out: &Output) -> String {
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        out.status.success(),
        "exit {:?}\nstderr: {err}",
        out.status.code()
    );
    err
}

#[track_caller]
fn assert_refused(out: &Output, says: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "exit code; stderr:\n{err}");
    assert!(!err.contains("panicked"), "{err}");
    let flat: String = err
        .lines()
        .map(|l| l.trim_start_matches([' ', '│', '·', '×']).trim())
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ");
    assert!(flat.contains(says), "stderr should say {says:?}:\n{err}");
}

fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "a PNG");
    let be =
        |at: usize| u32::from_be_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]);
    (be(16), be(20))
}

#[track_caller]
fn svg_text(path: &Path) -> String {
    let text = std::fs::read_to_string(path).expect("svg written");
    assert!(
        text.starts_with("<?xml") && text.trim_end().ends_with("</svg>"),
        "an SVG"
    );
    assert!(!text.contains("NaN"), "no NaN in {}", path.display());
    text
}

/// A store with run 1: the example inchworm, 3 generations of 12.
fn evolved(dir: &Path) -> PathBuf {
    let store = dir.join("runs.db");
    let out = sinew([
        "evolve".as_ref(),
        root().join("examples/creatures/inchworm.toml").as_os_str(),
        "--population".as_ref(),
        "12".as_ref(),
        "--generations".as_ref(),
        "3".as_ref(),
        "--seconds".as_ref(),
        "1".as_ref(),
        "--quiet".as_ref(),
        "--store".as_ref(),
        store.as_os_str(),
    ]);
    assert_ok(&out);
    store
}

fn plot(store: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args: Vec<std::ffi::OsString> = vec![
        "plot".into(),
        "1".into(),
        "--store".into(),
        store.into(),
        "-o".into(),
        out.into(),
    ];
    args.extend(extra.iter().map(Into::into));
    sinew(args)
}

#[test]
fn every_kind_is_written_as_svg_and_png() {
    let dir = tempfile::tempdir().expect("temp dir");
    let store = evolved(dir.path());
    let at = |name: &str| dir.path().join(name);

    // The default is today's fitness chart, unchanged.
    assert_ok(&plot(&store, &at("default.svg"), &[]));
    assert_ok(&plot(&store, &at("fitness.svg"), &["--kind", "fitness"]));
    assert_eq!(
        std::fs::read(at("default.svg")).expect("default"),
        std::fs::read(at("fitness.svg")).expect("fitness")
    );

    let err = assert_ok(&plot(&store, &at("p.svg"), &["--kind", "percentiles"]));
    assert!(
        err.contains("fitness percentiles of 3 generations of run 1"),
        "{err}"
    );
    let svg = svg_text(&at("p.svg"));
    assert!(svg.contains(">run 1: inchworm (walk): fitness percentiles</text>"));
    assert_eq!(svg.matches("<polygon class=\"10-90\"").count(), 1);
    for line in ["best", "median", "mean", "worst"] {
        assert_eq!(
            svg.matches(&format!("<polyline class=\"{line}\"")).count(),
            1,
            "{line}"
        );
    }

    let err = assert_ok(&plot(&store, &at("h.svg"), &["--kind", "histogram"]));
    assert!(
        err.contains("histogram of generation 2"),
        "the latest by default: {err}"
    );
    let svg = svg_text(&at("h.svg"));
    assert!(svg.contains(">run 1: inchworm (walk), generation 2</text>"));
    assert!(svg.contains(">12 individuals, p10 "), "{svg}");
    assert!(svg.matches("<rect class=\"bar\"").count() >= 1);
    assert_ok(&plot(
        &store,
        &at("h0.svg"),
        &["--kind", "histogram", "--generation", "0"],
    ));
    assert!(svg_text(&at("h0.svg")).contains(", generation 0</text>"));

    assert_ok(&plot(&store, &at("l.svg"), &["--kind", "length"]));
    let svg = svg_text(&at("l.svg"));
    assert!(svg.contains(">op-codes</text>"));
    assert_eq!(svg.matches("<polygon class=\"min-max\"").count(), 1);

    let err = assert_ok(&plot(&store, &at("m.svg"), &["--kind", "measures"]));
    assert!(
        err.contains("motion measures of 3 generations' best"),
        "{err}"
    );
    let svg = svg_text(&at("m.svg"));
    assert_eq!(svg.matches("<g class=\"panel ").count(), 5);
    assert!(
        svg.contains("width=\"640\" height=\"720\""),
        "the taller default"
    );
    for name in [
        "max tilt",
        "turns",
        "airborne share",
        "Froude number",
        "cost of transport",
    ] {
        assert!(svg.contains(&format!(">{name}</text>")), "{name}");
    }
    let err = assert_ok(&plot(
        &store,
        &at("m2.svg"),
        &["--kind", "measures", "--every", "2"],
    ));
    assert!(
        err.contains("motion measures of 2 generations' best"),
        "0 and 2: {err}"
    );

    for kind in ["fitness", "percentiles", "histogram", "length", "measures"] {
        let png = at(&format!("{kind}.png"));
        assert_ok(&plot(&store, &png, &["--kind", kind, "--size", "480x270"]));
        assert_eq!(
            png_size(&std::fs::read(&png).expect("png")),
            (480, 270),
            "{kind}"
        );
    }
    assert_ok(&plot(&store, &at("tall.png"), &["--kind", "measures"]));
    assert_eq!(
        png_size(&std::fs::read(at("tall.png")).expect("png")),
        (640, 720)
    );
}

#[test]
fn a_run_recorded_without_distributions_is_charted_with_a_note() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("old.db");
    {
        let mut store = Store::open(&path).expect("store");
        let text = std::fs::read_to_string(root().join("examples/creatures/inchworm.toml"))
            .expect("inchworm");
        let run = store
            .create_run(&NewRun {
                creature_name: "inchworm".to_owned(),
                creature_text: text,
                creature_hash: "0".to_owned(),
                task: "walk".to_owned(),
                seed: 1,
                sinew_version: "0.1.0".to_owned(),
                settings_json: "{}".to_owned(),
            })
            .expect("run");
        for g in 0..2 {
            let record = GenerationRecord {
                stats: sinew_store::GenerationStats {
                    generation: g,
                    best: 0.1,
                    mean: 0.05,
                    median: 0.05,
                    worst: 0.0,
                    std_dev: 0.01,
                    mean_length: 10.0,
                    diversity: 5,
                    evaluations: 10,
                    wall_seconds: 0.1,
                    non_finite: 0,
                },
                best_program_json: r#"{"opcodes": [5, 4, 0, 7], "loop": true}"#.to_owned(),
                distribution: None,
            };
            let checkpoint = Checkpoint {
                generation: g,
                data: vec![0],
            };
            store
                .record_generation(run, &record, &checkpoint)
                .expect("recorded");
        }
    }
    let out = dir.path().join("h.svg");
    let err = assert_ok(&plot(&path, &out, &["--kind", "histogram"]));
    assert!(err.contains("not recorded for generation 1"), "{err}");
    let svg = svg_text(&out);
    assert!(
        svg.contains("not recorded for generation 1</text>"),
        "{svg}"
    );
    let out = dir.path().join("p.svg");
    let err = assert_ok(&plot(&path, &out, &["--kind", "percentiles"]));
    assert!(err.contains("not recorded for this run"), "{err}");
    let svg = svg_text(&out);
    assert!(
        svg.contains("<polyline class=\"best\""),
        "best, mean, worst are still drawn"
    );
    assert!(svg.contains("not recorded for this run"));
    // The measures need only the best programs (and the task's defaults: no settings here).
    assert_ok(&plot(
        &path,
        &dir.path().join("m.svg"),
        &["--kind", "measures"],
    ));
}

#[test]
fn bad_kinds_generations_and_spacings_are_refused_with_exit_code_2() {
    let dir = tempfile::tempdir().expect("temp dir");
    let store = evolved(dir.path());
    let out = dir.path().join("x.svg");
    assert_refused(
        &plot(&store, &out, &["--kind", "pie"]),
        "invalid value 'pie'",
    );
    assert_refused(
        &plot(&store, &out, &["--kind", "histogram", "--generation", "9"]),
        "run 1 has no generation 9; generations 0 to 2 are recorded",
    );
    assert_refused(
        &plot(&store, &out, &["--kind", "histogram", "--generation", "-1"]),
        "",
    );
    assert_refused(
        &plot(&store, &out, &["--generation", "0"]),
        "--generation picks the generation of a histogram",
    );
    assert_refused(
        &plot(&store, &out, &["--kind", "length", "--every", "2"]),
        "--every thins the generations of the measures chart",
    );
    assert_refused(
        &plot(&store, &out, &["--kind", "measures", "--every", "0"]),
        "--every 0 is not a number of generations",
    );
    assert_refused(
        &plot(&store, &dir.path().join("x.pdf"), &["--kind", "histogram"]),
        "cannot tell the chart format",
    );
    assert!(!out.exists(), "nothing was written");
}
