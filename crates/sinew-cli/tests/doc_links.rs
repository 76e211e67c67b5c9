//! Every relative link of the documentation (README.md, BENCHMARKS.md, DEVELOPERS.md, docs/,
//! examples/README.md, the experiment records) leads to a file that exists,
//! and every `#anchor` to a heading of that file, as GitHub makes anchors.

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// GitHub's anchor of a heading: lower case, punctuation dropped (but `-`
/// and `_`), spaces to `-`.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// The anchors of a Markdown file's headings (outside code blocks), with
/// GitHub's `-1`, `-2` for repeats.
fn anchors(text: &str) -> Vec<String> {
    let mut seen: Vec<String> = Vec::new();
    let mut fenced = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced || !line.starts_with('#') {
            continue;
        }
        let base = slug(line.trim_start_matches('#'));
        let repeats = seen
            .iter()
            .filter(|s| **s == base || s.starts_with(&format!("{base}-")))
            .count();
        seen.push(if repeats == 0 {
            base
        } else {
            format!("{base}-{repeats}")
        });
    }
    seen
}

/// The `(target)` of every inline Markdown link outside code, with its line.
fn links(text: &str) -> Vec<(usize, String)> {
    let mut found = Vec::new();
    let mut fenced = false;
    for (n, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        // Inline code spans hold examples, not links.
        let prose: String = line
            .split('`')
            .enumerate()
            .filter(|(i, _)| i % 2 == 0)
            .map(|(_, s)| s)
            .collect::<Vec<_>>()
            .join(" ");
        let mut rest = prose.as_str();
        while let Some(at) = rest.find("](") {
            let after = &rest[at + 2..];
            let Some(end) = after.find(')') else { break };
            found.push((n + 1, after[..end].to_owned()));
            rest = &after[end..];
        }
    }
    found
}

fn documents() -> Vec<PathBuf> {
    let root = root();
    let mut files = vec![
        root.join("README.md"),
        root.join("examples/README.md"),
        root.join("BENCHMARKS.md"),
        root.join("DEVELOPERS.md"),
    ];
    for dir in ["docs", "experiments"] {
        let mut stack = vec![root.join(dir)];
        while let Some(d) = stack.pop() {
            for entry in std::fs::read_dir(&d).expect("readable folder") {
                let path = entry.expect("entry").path();
                if path.is_dir() {
                    stack.push(path);
                } else if path.extension().is_some_and(|e| e == "md") {
                    files.push(path);
                }
            }
        }
    }
    files.sort();
    files
}

#[test]
fn every_relative_link_and_anchor_of_the_docs_resolves() {
    let mut broken = Vec::new();
    let docs = documents();
    assert!(docs.len() > 20, "found only {} documents", docs.len());
    for doc in &docs {
        let text = std::fs::read_to_string(doc).expect("utf-8");
        for (line, target) in links(&text) {
            if target.contains("://") || target.starts_with("mailto:") {
                continue;
            }
            let (file, anchor) = match target.split_once('#') {
                Some((f, a)) => (f, Some(a)),
                None => (target.as_str(), None),
            };
            let path: &Path = if file.is_empty() {
                doc
            } else {
                &doc.parent().expect("parent").join(file)
            };
            let shown = doc
                .strip_prefix(root())
                .unwrap_or(doc)
                .display()
                .to_string();
            if !path.exists() {
                broken.push(format!("{shown}:{line}: no file {target}"));
                continue;
            }
            if let Some(anchor) = anchor {
                let is_md = path.extension().is_some_and(|e| e == "md");
                let text = std::fs::read_to_string(path).unwrap_or_default();
                if is_md && !anchors(&text).iter().any(|a| a == anchor) {
                    broken.push(format!("{shown}:{line}: no heading for {target}"));
                }
            }
        }
    }
    assert!(broken.is_empty(), "broken links:\n{}", broken.join("\n"));
}

#[test]
fn slugs_follow_githubs_rule() {
    assert_eq!(slug(" Why these defaults"), "why-these-defaults");
    assert_eq!(
        slug(" Choosing the GA's defaults"),
        "choosing-the-gas-defaults"
    );
    assert_eq!(
        slug(" 17. Islands and aligned crossover"),
        "17-islands-and-aligned-crossover"
    );
    assert_eq!(anchors("# A\n## A\n```\n# A\n```\n"), vec!["a", "a-1"]);
}
