//! The settings example in docs/evolution.md is valid and really holds the defaults.

use sinew_evolve::EvolveSettings;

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
