//! The settings example in docs/evolution.md is valid and really holds the defaults, and
//! docs/paper.md's table of `--preset paper` is exactly what the preset changes.

use std::collections::BTreeMap;

use sinew_evolve::{EvolveSettings, SettingsOptions};

#[test]
fn the_documented_config_is_the_default() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/evolution.md");
    let doc = std::fs::read_to_string(path).expect("docs/evolution.md exists");
    let start = doc.find("```toml\n").expect("a toml block") + "```toml\n".len();
    let end = start + doc[start..].find("```").expect("closed block");
    let settings =
        EvolveSettings::from_toml(&doc[start..end]).expect("the documented config parses");
    // The block writes every default out, as a run stores its settings.
    assert_eq!(settings, EvolveSettings::default().resolved());
    assert_eq!(settings.seconds, Some(5.0));
}

/// Every leaf of a JSON object by its dotted path (`ga.crossover_rate`).
fn leaves(value: &serde_json::Value, path: &str, out: &mut BTreeMap<String, serde_json::Value>) {
    match value {
        serde_json::Value::Object(map) => {
            for (k, v) in map {
                let key = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                leaves(v, &key, out);
            }
        }
        other => {
            out.insert(path.to_owned(), other.clone());
        }
    }
}

#[test]
fn the_paper_preset_table_is_what_the_preset_changes() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/paper.md");
    let doc = std::fs::read_to_string(path).expect("docs/paper.md exists");
    let start = doc
        .find("<!-- preset paper: begin -->")
        .expect("the table's start");
    let end = doc
        .find("<!-- preset paper: end -->")
        .expect("the table's end");
    // Each row: `key` | flag | `value` | default | row.
    let documented: BTreeMap<String, serde_json::Value> = doc[start..end]
        .lines()
        .filter(|l| l.starts_with("| `"))
        .map(|row| {
            let cells: Vec<&str> = row.split('|').map(str::trim).collect();
            let key = cells[1].trim_matches('`').to_owned();
            let value: toml::Value =
                toml::from_str::<toml::Table>(&format!("v = {}", cells[3].trim_matches('`')))
                    .expect("a TOML value")["v"]
                    .clone();
            (key, serde_json::to_value(value).expect("as JSON"))
        })
        .collect();
    assert!(documented.len() >= 10, "{documented:?}");

    let mut paper = EvolveSettings::default();
    SettingsOptions {
        preset: Some("paper".to_owned()),
        ..SettingsOptions::default()
    }
    .apply(&mut paper)
    .expect("valid");
    let mut default = BTreeMap::new();
    leaves(
        &serde_json::to_value(EvolveSettings::default().resolved()).expect("JSON"),
        "",
        &mut default,
    );
    let mut preset = BTreeMap::new();
    leaves(
        &serde_json::to_value(paper.resolved()).expect("JSON"),
        "",
        &mut preset,
    );
    let changed: BTreeMap<String, serde_json::Value> = preset
        .into_iter()
        .filter(|(k, v)| k != "preset" && default.get(k) != Some(v))
        .collect();
    assert_eq!(changed, documented);
}
