//! Errors found while reading a creature file, each with the place it was found.

use core::fmt;
use core::ops::Range;

/// What kind of mistake a [`Problem`] describes; stable, for tools and tests to match on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ProblemKind {
    /// The bytes are not UTF-8 text.
    NotText,
    /// The text is not valid TOML.
    Syntax,
    /// A key that the format does not have (often a typo).
    UnknownKey,
    /// A required key is absent.
    MissingKey,
    /// A value of the wrong type (a string where a number belongs, and so on).
    WrongType,
    /// Two parts of the same kind share a name.
    DuplicateName,
    /// A reference to a particle that the file does not define.
    UnknownParticle,
    /// A bone, spring or joint that uses the same particle twice.
    SelfReference,
    /// A bone or spring whose two particles start at the same place.
    ZeroLength,
    /// A mass of zero or less.
    NonPositiveMass,
    /// NaN or an infinite number.
    NotFinite,
    /// A number outside its allowed range (negative stiffness, friction above 1, ...).
    OutOfRange,
    /// A joint whose minimum angle exceeds its maximum.
    JointRange,
    /// A list with the wrong number of entries (a joint naming two particles, a position of three numbers).
    WrongCount,
    /// The creature has no particles.
    Empty,
}

/// One mistake in a creature file: what, where (a byte span into the source) and how to fix it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// The category of the mistake.
    pub kind: ProblemKind,
    /// A one-line description of what is wrong.
    pub message: String,
    /// Byte range in the source text that the problem points at, if known.
    pub span: Option<Range<usize>>,
    /// A short label for the span ("defined here", "unknown particle").
    pub label: String,
    /// How to fix it, when there is something useful to say.
    pub help: Option<String>,
}

impl Problem {
    pub(crate) fn new(kind: ProblemKind, message: impl Into<String>) -> Self {
        Self {
            kind,
            message: message.into(),
            span: None,
            label: String::new(),
            help: None,
        }
    }

    #[must_use]
    pub(crate) fn at(mut self, span: Range<usize>, label: impl Into<String>) -> Self {
        self.span = Some(span);
        self.label = label.into();
        self
    }

    #[must_use]
    pub(crate) fn help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// The 1-based line and column of the start of the span in `source`, if there is a span.
    #[must_use]
    pub fn line_column(&self, source: &str) -> Option<(usize, usize)> {
        let start = self.span.as_ref()?.start.min(source.len());
        Some(line_column(source.get(..start)?))
    }
}

/// The 1-based line and column (in characters) of the position just after
/// `before`, where `before` is the start of a text up to that position.
#[must_use]
pub fn line_column(before: &str) -> (usize, usize) {
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

/// Everything wrong with a creature file. Never empty.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{}", summary(.problems))]
pub struct CreatureError {
    /// The problems, in the order they appear in the file.
    pub problems: Vec<Problem>,
}

fn summary(problems: &[Problem]) -> String {
    match problems {
        [one] => one.message.clone(),
        [first, rest @ ..] => format!("{} (and {} more problems)", first.message, rest.len()),
        [] => "invalid creature".to_owned(),
    }
}

impl CreatureError {
    pub(crate) fn single(problem: Problem) -> Self {
        Self {
            problems: vec![problem],
        }
    }

    /// `true` if any problem is of this kind.
    #[must_use]
    pub fn has(&self, kind: ProblemKind) -> bool {
        self.problems.iter().any(|p| p.kind == kind)
    }
}
