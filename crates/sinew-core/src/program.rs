//! Programs: the creature's brain, a variable-length list of op-codes played looped or once.

use serde::{Deserialize, Serialize};
use sinew_rng::SinewRng;

/// The paper's share of "nothing" op-codes in random programs: one third.
pub const DEFAULT_NOTHING_RATIO: f64 = 1.0 / 3.0;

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
    /// unknown keys, op-codes that are negative, fractional or above `u32::MAX`.
    pub fn from_json(text: &str) -> Result<Self, ProgramError> {
        serde_json::from_str(text).map_err(|e| {
            let raw = e.to_string();
            // serde_json appends " at line L column C"; we report those separately.
            let message = raw
                .rsplit_once(" at line ")
                .map_or(raw.as_str(), |(m, _)| m)
                .to_owned();
            let help = if message.contains("expected u32") {
                Some(format!(
                    "op-codes are whole numbers from 0 to {}; anything at or above the creature's op-code count means \"nothing\"",
                    u32::MAX
                ))
            } else if message.contains("unknown field") {
                Some("a program has only the keys `opcodes` and `loop`".to_owned())
            } else if message.contains("missing field") {
                Some("write the program as {\"opcodes\": [0, 1, 2], \"loop\": true}".to_owned())
            } else if e.is_syntax() || e.is_eof() {
                Some("the file must be JSON, e.g. {\"opcodes\": [0, 1, 2], \"loop\": true}".to_owned())
            } else {
                None
            };
            ProgramError {
                message,
                line: e.line(),
                column: e.column(),
                help,
            }
        })
    }

    /// The program as compact JSON text.
    #[must_use]
    pub fn to_json(&self) -> String {
        // Serializing a struct of integers and a bool cannot fail.
        serde_json::to_string(self).unwrap_or_default()
    }

    /// A random program of `length` op-codes drawn by [`random_opcode`].
    #[must_use]
    pub fn random(
        rng: &mut SinewRng,
        valid: u32,
        nothing_ratio: f64,
        length: usize,
        looped: bool,
    ) -> Self {
        let opcodes = (0..length)
            .map(|_| random_opcode(rng, valid, nothing_ratio))
            .collect();
        Self { opcodes, looped }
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

/// The exclusive upper bound of random op-codes: `⌈valid / (1 − nothing_ratio)⌉`, at least 1.
///
/// With the paper's ratio of one third this is `⌈1.5·valid⌉`, so about a third
/// of uniform draws from `0..bound` are "nothing". `nothing_ratio` is clamped
/// to `[0, 0.999]`.
#[must_use]
pub fn opcode_bound(valid: u32, nothing_ratio: f64) -> u32 {
    if valid == 0 {
        return 1;
    }
    let ratio = if nothing_ratio.is_nan() {
        0.0
    } else {
        nothing_ratio.clamp(0.0, 0.999)
    };
    let bound = libm::ceil(f64::from(valid) / (1.0 - ratio));
    // The bound is at most 1000 × u32::MAX; saturate rather than wrap.
    if bound >= f64::from(u32::MAX) {
        u32::MAX
    } else {
        bound as u32
    }
}

/// The paper's `MakeRandomOpCode`: uniform over `0..opcode_bound(valid, nothing_ratio)`.
///
/// The paper's pseudo-code reads `return 1.5 * (3*NS + 2*NC)`, which lost the
/// word *random*: the intent, and what sinew does, is a uniform integer below
/// that bound.
pub fn random_opcode(rng: &mut SinewRng, valid: u32, nothing_ratio: f64) -> u32 {
    // below() returns a value < bound <= u32::MAX.
    rng.below(u64::from(opcode_bound(valid, nothing_ratio))) as u32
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
            (r#"{"opcodes": ["a"]}"#, "string"),
            (r#"{"opcodes": [1], "loop": 1}"#, "expected a boolean"),
            (r#"{"opcodes": [1], "speed": 2}"#, "unknown field `speed`"),
            (r#"{"loop": true}"#, "missing field `opcodes`"),
            ("opcodes: [1, 2]", "expected value"),
            ("42", "expected struct Program"),
        ];
        for (text, needle) in cases {
            let e = Program::from_json(text).expect_err(text);
            assert!(e.message.contains(needle), "{text}: {e}");
            assert_eq!(e.line, 1, "{text}");
            assert!(e.column >= 1, "{text}");
        }
    }

    #[test]
    fn bound_matches_paper() {
        // The paper's example: 2 springs and 3 claws give 12 op-codes; 1.5 × 12 = 18.
        assert_eq!(opcode_bound(12, DEFAULT_NOTHING_RATIO), 18);
        assert_eq!(opcode_bound(5, DEFAULT_NOTHING_RATIO), 8);
        assert_eq!(opcode_bound(0, DEFAULT_NOTHING_RATIO), 1);
        assert_eq!(opcode_bound(7, 0.0), 7);
    }

    #[test]
    fn random_programs_have_a_third_nothing() {
        let mut rng = SinewRng::from_seed(3);
        let p = Program::random(&mut rng, 12, DEFAULT_NOTHING_RATIO, 30_000, true);
        assert_eq!(p.len(), 30_000);
        assert!(p.opcodes.iter().all(|&o| o < 18));
        let nothing = p.opcodes.iter().filter(|&&o| o >= 12).count();
        // Expected 10,000 (6/18); the binomial sigma is about 82.
        assert!(
            (9_600..10_400).contains(&nothing),
            "nothing count {nothing}"
        );
    }
}
