//! Helpers shared by the command line's tests.

/// stderr with miette's line wrapping undone: gutters removed, wrapped lines
/// joined (without a space after a hyphen break), whitespace collapsed.
pub fn flat(stderr: &[u8]) -> String {
    let text = String::from_utf8_lossy(stderr);
    let mut out = String::new();
    for line in text.lines() {
        let line = line.trim_start_matches([' ', '│', '·']).trim();
        if line.is_empty() {
            continue;
        }
        if !out.is_empty() && !out.ends_with('-') {
            out.push(' ');
        }
        out.push_str(line);
    }
    out
}
