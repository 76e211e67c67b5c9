//! README.md's commands and docs/tutorial.md, walked through as a user
//! would: every `sh` block runs, in order, in a fresh folder, with `sinew`
//! the binary under test, and every `text` block right after one holds
//! lines that command printed.
//!
//! The documents mark the files a user writes: a `toml` block after
//! `<!-- file: NAME -->` is saved as NAME, one after `<!-- append: NAME -->`
//! is added to its end.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// One step of a document.
#[derive(Debug)]
enum Step {
    /// Save (or with `append`, extend) a file.
    Write {
        name: String,
        text: String,
        append: bool,
    },
    /// Run these shell lines; `shown` is the text block after them.
    Run {
        line: usize,
        commands: Vec<String>,
        shown: Vec<String>,
    },
}

fn steps(text: &str) -> Vec<Step> {
    let mut steps = Vec::new();
    let mut lines = text.lines().enumerate().peekable();
    let mut pending: Option<(String, bool)> = None;
    while let Some((n, line)) = lines.next() {
        let trimmed = line.trim();
        if let Some(rest) = trimmed.strip_prefix("<!-- file:") {
            pending = Some((rest.trim_end_matches("-->").trim().to_owned(), false));
            continue;
        }
        if let Some(rest) = trimmed.strip_prefix("<!-- append:") {
            pending = Some((rest.trim_end_matches("-->").trim().to_owned(), true));
            continue;
        }
        let Some(lang) = trimmed.strip_prefix("```") else {
            continue;
        };
        let lang = lang.to_owned();
        let mut body = Vec::new();
        for (_, l) in lines.by_ref() {
            if l.trim_start().starts_with("```") {
                break;
            }
            body.push(l.to_owned());
        }
        match lang.as_str() {
            "toml" => {
                if let Some((name, append)) = pending.take() {
                    steps.push(Step::Write {
                        name,
                        text: body.join("\n") + "\n",
                        append,
                    });
                }
            }
            "sh" => steps.push(Step::Run {
                line: n + 1,
                commands: commands(&body),
                shown: Vec::new(),
            }),
            "text" => {
                if let Some(Step::Run { shown, .. }) = steps.last_mut() {
                    if shown.is_empty() {
                        *shown = body;
                    }
                }
            }
            _ => {}
        }
    }
    steps
}

/// The commands of an `sh` block: comment lines dropped, `\` continuations joined.
fn commands(body: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    let mut current = String::new();
    for line in body {
        let line = line.trim();
        if current.is_empty() && (line.is_empty() || line.starts_with('#')) {
            continue;
        }
        if let Some(head) = line.strip_suffix('\\') {
            current.push_str(head);
            current.push(' ');
            continue;
        }
        current.push_str(line);
        out.push(std::mem::take(&mut current));
    }
    out
}

/// A folder where `sinew` is the binary under test.
fn bin_dir(work: &Path) -> PathBuf {
    let bin = work.join(".bin");
    std::fs::create_dir_all(&bin).expect("bin folder");
    std::os::unix::fs::symlink(env!("CARGO_BIN_EXE_sinew"), bin.join("sinew")).expect("link");
    bin
}

fn walk(doc: &str, setup: impl Fn(&Path), skip: &[(&str, &str)]) {
    let text = std::fs::read_to_string(root().join(doc)).expect("document");
    let work = tempfile::tempdir().expect("temp dir");
    setup(work.path());
    let bin = bin_dir(work.path());
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut ran = 0;
    for step in steps(&text) {
        match step {
            Step::Write { name, text, append } => {
                let file = work.path().join(&name);
                let before = if append {
                    std::fs::read_to_string(&file).expect("the file to append to")
                } else {
                    String::new()
                };
                std::fs::write(&file, before + &text).expect("written");
            }
            Step::Run {
                line,
                commands,
                shown,
            } => {
                let mut printed = String::new();
                for command in commands {
                    let command = command.replace("cargo run --release --", "sinew");
                    if let Some((_, why)) = skip.iter().find(|(p, _)| command.starts_with(p)) {
                        eprintln!("{doc}:{line}: not run here ({why}): {command}");
                        continue;
                    }
                    let out = Command::new("bash")
                        .args(["-c", &command])
                        .current_dir(work.path())
                        .env("PATH", &path)
                        .output()
                        .expect("bash runs");
                    let both = format!(
                        "{}{}",
                        String::from_utf8_lossy(&out.stdout),
                        String::from_utf8_lossy(&out.stderr)
                    );
                    assert!(
                        out.status.success(),
                        "{doc}:{line}: `{command}` exited {:?}:\n{both}",
                        out.status.code()
                    );
                    printed.push_str(&both);
                    ran += 1;
                }
                for expected in shown
                    .iter()
                    .map(|l| l.trim())
                    .filter(|l| !l.is_empty() && *l != "...")
                {
                    assert!(
                        printed.lines().any(|l| l.trim() == expected),
                        "{doc}:{line}: the document shows\n  {expected}\nbut the commands printed:\n{printed}"
                    );
                }
            }
        }
    }
    assert!(ran > 0, "{doc}: no command ran");
}

#[test]
fn the_tutorial_runs_as_written_and_prints_what_it_shows() {
    walk(
        "docs/tutorial.md",
        |_| {},
        &[("sinew serve", "a server: the web tests cover it")],
    );
}

#[test]
fn the_readme_commands_run_as_written() {
    walk(
        "README.md",
        |work| {
            std::os::unix::fs::symlink(root().join("examples"), work.join("examples"))
                .expect("link");
        },
        &[
            ("scripts/test", "the suite itself"),
            ("sinew serve", "a server: the web tests cover it"),
            ("pip install", "the Python tests install the package"),
        ],
    );
}

#[test]
fn blocks_are_read_as_documented() {
    let doc = "<!-- file: a.toml -->\n```toml\nname = \"a\"\n```\n\
               ```sh\n# a comment\nsinew check \\\n  a.toml\n```\n```text\na: ok\n...\n```\n";
    let steps = steps(doc);
    assert_eq!(steps.len(), 2, "{steps:?}");
    assert!(matches!(&steps[0], Step::Write { name, append: false, .. } if name == "a.toml"));
    match &steps[1] {
        Step::Run {
            commands, shown, ..
        } => {
            assert_eq!(commands, &["sinew check  a.toml"]);
            assert_eq!(shown, &["a: ok", "..."]);
        }
        other => panic!("{other:?}"),
    }
}
