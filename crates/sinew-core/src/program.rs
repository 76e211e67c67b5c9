//! Programs: the creature's brain, a variable-length list of op-codes played looped or once.

use core::fmt;

use serde::de::value::MapAccessDeserializer;
use serde::de::{MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize};

/// An animation program.
///
/// As JSON: `{"opcodes": [3, 17, 0, 5], "loop": true}`; `loop` is optional and
/// defaults to `true` (a walking cycle). See `docs/programs.md`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Program {
    /// The op-codes, in playing order. May be empty (the body then only falls).
    pub opcodes: Vec<u32>,
    /// `true`: restart from the first op-code after the last (walking). `false`: play once, then do nothing (jumping).
    #[serde(rename = "loop", default = "default_loop")]
    pub looped: bool,
}

fn default_loop() -> bool {
    true
}

/// Why a program file was refused, with the line and column of the mistake.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message} (line {line}, column {column}){}", help.as_ref().map(|h| format!("; {h}")).unwrap_or_default())]
pub struct ProgramError {
    /// What is wrong.
    pub message: String,
    /// 1-based line of the mistake (0 when the input ended early).
    pub line: usize,
    /// 1-based column of the mistake.
    pub column: usize,
    /// How to fix it.
    pub help: Option<String>,
}

/// The example every program hint shows.
const EXAMPLE: &str = r#"{"opcodes": [0, 1, 2], "loop": true}"#;

/// Reads a program only from a JSON object: serde's derived `Deserialize`
/// would also take a bare array such as `[[1, 2], true]`, which is never what
/// the user meant.
struct ProgramObject;

impl<'de> Visitor<'de> for ProgramObject {
    type Value = Program;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a program object")
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Program, A::Error> {
        Program::deserialize(MapAccessDeserializer::new(map))
    }
}

/// Turns serde_json's error into a [`ProgramError`] in the words of the format.
fn program_error(e: &serde_json::Error) -> ProgramError {
    let raw = e.to_string();
    // serde_json appends " at line L column C"; we report those separately.
    let message = raw
        .rsplit_once(" at line ")
        .map_or(raw.as_str(), |(m, _)| m)
        .to_owned();
    // "invalid type: string \"a\", expected u32" -> ("string \"a\"", "u32").
    let found_expected = message
        .strip_prefix("invalid type: ")
        .or_else(|| message.strip_prefix("invalid value: "))
        .and_then(|rest| rest.rsplit_once(", expected "))
        .map(|(found, expected)| (json_value(found), expected.to_owned()));
    let (message, help) = match found_expected {
        Some((found, expected)) if expected == "u32" => (
            format!(
                "op-code {found} is not a whole number from 0 to {}",
                u32::MAX
            ),
            format!(
                "op-codes are whole numbers from 0 to {}; anything at or above the creature's op-code count means \"nothing\"",
                u32::MAX
            ),
        ),
        Some((found, expected)) if expected == "a sequence" => (
            format!("`opcodes` must be a list of whole numbers, not {found}"),
            "write the op-codes in square brackets, e.g. \"opcodes\": [0, 1, 2]".to_owned(),
        ),
        Some((found, expected)) if expected == "a boolean" => (
            format!("`loop` must be true or false, not {found}"),
            "write \"loop\": true to repeat the program, or \"loop\": false to play it once"
                .to_owned(),
        ),
        Some((found, _)) => {
            let help = if found == "a list" {
                format!("put the op-codes in an object under \"opcodes\": {EXAMPLE}")
            } else {
                format!("write the program as {EXAMPLE}")
            };
            (
                format!("a program must be a JSON object, not {found}"),
                help,
            )
        }
        None if message.contains("unknown field") => (
            message.replace("unknown field", "unknown key"),
            "a program has only the keys `opcodes` and `loop`".to_owned(),
        ),
        None if message.contains("missing field") => (
            message.replace("missing field", "missing required key"),
            format!("write the program as {EXAMPLE}"),
        ),
        None if message.contains("duplicate field") => (
            message.replace("duplicate field", "duplicate key"),
            "each key may appear only once; remove one of them".to_owned(),
        ),
        None => (
            format!("not valid JSON: {message}"),
            format!("the file must be JSON, e.g. {EXAMPLE}"),
        ),
    };
    ProgramError {
        message,
        line: e.line(),
        // serde_json reports column 0 when the input ends before any character.
        column: e.column().max(1),
        help: Some(help),
    }
}

/// serde_json's description of a value found, as the user wrote it (`integer `-3`` → `-3`).
fn json_value(found: &str) -> String {
    let plain = found.replace('`', "");
    for prefix in ["integer ", "floating point ", "boolean "] {
        if let Some(rest) = plain.strip_prefix(prefix) {
            return rest.to_owned();
        }
    }
    match plain.as_str() {
        "sequence" => "a list".to_owned(),
        "map" => "an object".to_owned(),
        _ => plain.strip_prefix("string ").unwrap_or(&plain).to_owned(),
    }
}

impl Program {
    /// A program from op-codes.
    #[must_use]
    pub fn new(opcodes: Vec<u32>, looped: bool) -> Self {
        Self { opcodes, looped }
    }

    /// Reads a program from its JSON text.
    ///
    /// # Errors
    /// [`ProgramError`] for anything that is not a program object: not JSON,
    /// not an object, unknown or repeated keys, op-codes that are negative,
    /// fractional or above `u32::MAX`.
    pub fn from_json(text: &str) -> Result<Self, ProgramError> {
        let mut de = serde_json::Deserializer::from_str(text);
        de.deserialize_map(ProgramObject)
            .and_then(|p| de.end().map(|()| p))
            .map_err(|e| program_error(&e))
    }

    /// The program as compact JSON text.
    #[must_use]
    pub fn to_json(&self) -> String {
        // Serializing a struct of integers and a bool cannot fail.
        serde_json::to_string(self).unwrap_or_default()
    }

    /// Number of op-codes.
    #[must_use]
    pub fn len(&self) -> usize {
        self.opcodes.len()
    }

    /// `true` when the program has no op-codes.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.opcodes.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_round_trip_and_default_loop() {
        let p = Program::from_json(r#"{"opcodes": [3, 17, 0, 5], "loop": false}"#).expect("valid");
        assert_eq!(p.opcodes, vec![3, 17, 0, 5]);
        assert!(!p.looped);
        assert_eq!(Program::from_json(&p.to_json()).expect("round trip"), p);
        let q = Program::from_json(r#"{"opcodes": []}"#).expect("valid");
        assert!(q.looped && q.is_empty());
    }

    #[test]
    fn bad_programs_are_refused_with_place() {
        let cases = [
            (r#"{"opcodes": [1, -2]}"#, "-2"),
            (r#"{"opcodes": [1.5]}"#, "1.5"),
            (r#"{"opcodes": [4294967296]}"#, "4294967296"),
            (r#"{"opcodes": ["a"]}"#, "op-code \"a\""),
            (r#"{"opcodes": [1], "loop": 1}"#, "must be true or false"),
            (r#"{"opcodes": [1], "speed": 2}"#, "unknown key `speed`"),
            (r#"{"loop": true}"#, "missing required key `opcodes`"),
            ("opcodes: [1, 2]", "expected value"),
            ("42", "must be a JSON object"),
            ("[[1, 2], true]", "must be a JSON object"),
        ];
        for (text, needle) in cases {
            let e = Program::from_json(text).expect_err(text);
            assert!(e.message.contains(needle), "{text}: {e}");
            assert_eq!(e.line, 1, "{text}");
            assert!(e.column >= 1, "{text}");
        }
    }

    #[test]
    fn a_value_of_the_wrong_kind_is_named_as_the_user_wrote_it() {
        let message = |text: &str| Program::from_json(text).expect_err(text).message;
        let help = |text: &str| {
            Program::from_json(text)
                .expect_err(text)
                .help
                .unwrap_or_default()
        };
        assert_eq!(
            message("[[1, 2], true]"),
            "a program must be a JSON object, not a list"
        );
        assert!(help("[[1, 2], true]").starts_with("put the op-codes in an object under"));
        assert_eq!(message("42"), "a program must be a JSON object, not 42");
        assert!(help("42").starts_with("write the program as"));
        assert_eq!(
            message(r#"{"opcodes": {"a": 1}}"#),
            "`opcodes` must be a list of whole numbers, not an object"
        );
        assert_eq!(
            message(r#"{"opcodes": "1 2"}"#),
            "`opcodes` must be a list of whole numbers, not \"1 2\""
        );
    }

    #[test]
    fn length_counts_op_codes() {
        let p = Program::new(vec![4, 0, 4], true);
        assert_eq!(p.len(), 3);
        assert!(!p.is_empty());
        assert_eq!(Program::new(vec![7], false).len(), 1);
    }
}
