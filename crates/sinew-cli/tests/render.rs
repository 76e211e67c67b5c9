//! `sinew render` and `sinew plot` end to end: every format from files and from a stored run, and
//! bad input refused with exit code 2.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn inchworm() -> PathBuf {
    root().join("examples/creatures/inchworm.toml")
}

fn inchworm_program() -> PathBuf {
    root().join("examples/programs/inchworm.json")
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
fn assert_ok(out: &Output) {
    assert!(
        out.status.success(),
        "exit {:?}\nstderr: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[track_caller]
fn assert_refused(out: &Output, says: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "exit code; stderr:\n{err}");
    assert!(
        out.stdout.is_empty(),
        "stdout: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(!err.contains("panicked"), "{err}");
    // miette wraps long lines behind a gutter: undo that before searching.
    let flat: String = err
        .lines()
        .map(|l| l.trim_start_matches([' ', '│', '·', '×']).trim())
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ");
    assert!(flat.contains(says), "stderr should say {says:?}:\n{err}");
}

/// Width and height from a PNG's IHDR chunk.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "a PNG");
    let be =
        |at: usize| u32::from_be_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]);
    (be(16), be(20))
}

/// Width and height from a GIF's logical screen descriptor.
fn gif_size(bytes: &[u8]) -> (u16, u16) {
    assert_eq!(&bytes[..6], b"GIF89a", "a GIF");
    (
        u16::from_le_bytes([bytes[6], bytes[7]]),
        u16::from_le_bytes([bytes[8], bytes[9]]),
    )
}

fn render(out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "render".into(),
        inchworm().into_os_string(),
        "--program".into(),
        inchworm_program().into_os_string(),
        "-o".into(),
        out.as_os_str().to_owned(),
    ];
    args.extend(extra.iter().map(Into::into));
    sinew(args)
}

#[test]
fn render_writes_each_format_from_files() {
    let dir = tempfile::tempdir().expect("temp dir");

    let gif = dir.path().join("walk.gif");
    let out = render(&gif, &["--seconds", "1", "--size", "320x180"]);
    assert_ok(&out);
    let bytes = std::fs::read(&gif).expect("gif written");
    assert_eq!(gif_size(&bytes), (320, 180));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("31 frames at 30 fps"),
        "ceil(500 / 17) + 1 frames: {err}"
    );
    assert!(out.stdout.is_empty(), "messages go to stderr");

    let png = dir.path().join("walk.png");
    assert_ok(&render(&png, &["--poses", "5"]));
    assert_eq!(
        png_size(&std::fs::read(&png).expect("png written")),
        (640, 360)
    );

    let svg = dir.path().join("walk.SVG");
    assert_ok(&render(&svg, &["--size", "800x300", "--poses", "3"]));
    let text = std::fs::read_to_string(&svg).expect("svg written");
    assert!(text.contains("width=\"800\" height=\"300\""));
    assert_eq!(text.matches("<g class=\"pose\"").count(), 3);
    assert_eq!(
        text.matches("<line class=\"bone\"").count(),
        3 * 2,
        "two bones per pose"
    );
    assert!(text.contains(">claw gripping</text>"));
}

#[test]
fn render_and_plot_read_a_stored_run() {
    let dir = tempfile::tempdir().expect("temp dir");
    let store = dir.path().join("tmp.db");
    let out = sinew([
        "evolve".as_ref(),
        inchworm().as_os_str(),
        "--population".as_ref(),
        "8".as_ref(),
        "--generations".as_ref(),
        "2".as_ref(),
        "--seconds".as_ref(),
        "0.5".as_ref(),
        "--quiet".as_ref(),
        "--store".as_ref(),
        store.as_os_str(),
    ]);
    assert_ok(&out);

    let first = dir.path().join("first.png");
    let out = sinew([
        "render".as_ref(),
        "--run".as_ref(),
        "1".as_ref(),
        "--generation".as_ref(),
        "0".as_ref(),
        "--store".as_ref(),
        store.as_os_str(),
        "-o".as_ref(),
        first.as_os_str(),
    ]);
    assert_ok(&out);
    assert_eq!(png_size(&std::fs::read(&first).expect("png")), (640, 360));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("0.5 s, run 1 generation 0"),
        "the run's seconds by default: {err}"
    );

    // Without --generation: the best generation; a GIF this time.
    let best = dir.path().join("best.gif");
    let out = sinew([
        "render".as_ref(),
        "--run".as_ref(),
        "1".as_ref(),
        "--store".as_ref(),
        store.as_os_str(),
        "-o".as_ref(),
        best.as_os_str(),
        "--size".as_ref(),
        "200x100".as_ref(),
    ]);
    assert_ok(&out);
    assert_eq!(gif_size(&std::fs::read(&best).expect("gif")), (200, 100));

    let svg = dir.path().join("x.svg");
    assert_ok(&sinew([
        "plot".as_ref(),
        "1".as_ref(),
        "--store".as_ref(),
        store.as_os_str(),
        "-o".as_ref(),
        svg.as_os_str(),
    ]));
    let text = std::fs::read_to_string(&svg).expect("chart svg");
    assert_eq!(text.matches("<polyline").count(), 3);
    assert!(text.contains(">run 1: inchworm (walk)</text>"));
    assert!(text.contains(">generation</text>") && text.contains(">fitness (m)</text>"));

    let png = dir.path().join("x.png");
    assert_ok(&sinew([
        "plot".as_ref(),
        "1".as_ref(),
        "--store".as_ref(),
        store.as_os_str(),
        "-o".as_ref(),
        png.as_os_str(),
    ]));
    assert_eq!(
        png_size(&std::fs::read(&png).expect("chart png")),
        (640, 360)
    );

    // A run that does not exist, and a generation that was not recorded.
    let nowhere = dir.path().join("none.png");
    let out = sinew([
        "render".as_ref(),
        "--run".as_ref(),
        "99".as_ref(),
        "--store".as_ref(),
        store.as_os_str(),
        "-o".as_ref(),
        nowhere.as_os_str(),
    ]);
    assert_refused(&out, "has no run 99");
    let out = sinew([
        "plot".as_ref(),
        "99".as_ref(),
        "--store".as_ref(),
        store.as_os_str(),
        "-o".as_ref(),
        nowhere.as_os_str(),
    ]);
    assert_refused(&out, "has no run 99");
    let out = sinew([
        "render".as_ref(),
        "--run".as_ref(),
        "1".as_ref(),
        "--generation".as_ref(),
        "7".as_ref(),
        "--store".as_ref(),
        store.as_os_str(),
        "-o".as_ref(),
        nowhere.as_os_str(),
    ]);
    assert_refused(&out, "has no generation 7");
    assert!(!nowhere.exists());
}

#[test]
fn render_refuses_bad_input_with_exit_code_2() {
    let dir = tempfile::tempdir().expect("temp dir");
    let at = |name: &str| dir.path().join(name);

    assert_refused(
        &render(&at("walk.jpg"), &[]),
        "`.jpg` is not a format sinew writes",
    );
    assert_refused(&render(&at("walk"), &[]), "cannot tell the picture format");
    assert_refused(
        &render(&at("a.gif"), &["--size", "0x0"]),
        "0x0 is out of range",
    );
    assert_refused(
        &render(&at("a.gif"), &["--size", "big"]),
        "is not WIDTHxHEIGHT",
    );
    assert_refused(
        &render(&at("a.gif"), &["--fps", "0"]),
        "0 fps is out of range",
    );
    assert_refused(&render(&at("a.gif"), &["--fps", "-1"]), "");
    assert_refused(
        &render(&at("a.png"), &["--seconds", "0"]),
        "--seconds must be",
    );
    assert_refused(
        &render(&at("a.png"), &["--poses", "0"]),
        "pose count 0 is out of range",
    );
    assert_refused(
        &render(&at("a.png"), &["--seconds", "3600", "--fps", "50"]),
        "frames is too many",
    );
    let out = sinew([
        "render",
        "missing.toml",
        "--program",
        "missing.json",
        "-o",
        "x.gif",
    ]);
    assert_refused(&out, "could not read creature file");
    let out = sinew(["render".as_ref(), "-o".as_ref(), at("x.gif").as_os_str()]);
    assert_refused(&out, "");
    let missing_store = at("no.db");
    let out = sinew([
        "render".as_ref(),
        "--run".as_ref(),
        "1".as_ref(),
        "--store".as_ref(),
        missing_store.as_os_str(),
        "-o".as_ref(),
        at("x.gif").as_os_str(),
    ]);
    assert_refused(&out, "does not exist");
    let out = sinew([
        "plot".as_ref(),
        "one".as_ref(),
        "--store".as_ref(),
        missing_store.as_os_str(),
        "-o".as_ref(),
        at("x.svg").as_os_str(),
    ]);
    assert_refused(&out, "`one` is not a run id");
    let out = sinew([
        "plot".as_ref(),
        "1".as_ref(),
        "-o".as_ref(),
        at("x.pdf").as_os_str(),
    ]);
    assert_refused(&out, "cannot tell the chart format");
    // Nothing was written by any refused command.
    assert_eq!(std::fs::read_dir(dir.path()).expect("dir").count(), 0);
}
