//! Problem reports: what the user is told when input is wrong or a command
//! fails, as plain data that each front end renders its own way (the CLI
//! with miette, Python as exceptions).

use std::sync::Arc;

/// Whose fault a problem is: the user's input (the command line exits 2,
/// Python raises `ValueError` or a `sinew` input error), or something else
/// (exit 1, `sinew.SinewError`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fault {
    /// Bad input: arguments, settings, creature, program or terrain files.
    Input,
    /// Anything else: I/O while writing, a store that cannot be read.
    Failure,
}

/// How the messages name an option: by the command line's flag
/// (`--max-tilt`, the default) or by Python's keyword (`max_tilt`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Names {
    /// `--max-tilt`, `--seconds 5`, "see `sinew evolve --help`".
    #[default]
    Flags,
    /// `max_tilt`, `seconds=5`, "see help(sinew.Evolution)".
    Keywords,
}

impl Names {
    /// The option `name` (snake case, as [`sinew_evolve::SettingsOptions`]
    /// spells it) as the user gave it.
    #[must_use]
    pub fn option(self, name: &str) -> String {
        match self {
            Self::Flags => format!("--{}", name.replace('_', "-")),
            Self::Keywords => name.to_owned(),
        }
    }

    /// An example of the option with a value, given as the command line
    /// writes it: `--seconds 5`, `--task walk`; or `seconds=5`,
    /// `task="walk"` (a value that is not a number is quoted).
    #[must_use]
    pub fn example(self, name: &str, value: &str) -> String {
        match self {
            Self::Flags => format!("{} {value}", self.option(name)),
            Self::Keywords if value.parse::<f64>().is_ok() => format!("{name}={value}"),
            Self::Keywords => format!("{name}=\"{value}\""),
        }
    }

    /// Where every evolution option is described.
    #[must_use]
    pub fn options_help(self) -> &'static str {
        match self {
            Self::Flags => "see `sinew evolve --help`",
            Self::Keywords => "see help(sinew.Evolution)",
        }
    }
}

/// The part of a file a problem points at, to be quoted under the message.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Quote {
    /// The file's name as the message gives it (a path).
    pub name: String,
    /// The whole text of the file.
    pub text: Arc<str>,
    /// The byte offset the problem points at.
    pub offset: usize,
    /// The length in bytes of the part pointed at (0 for a point).
    pub len: usize,
    /// A short label for that part ("unknown particle", "here"), if any.
    pub label: Option<String>,
}

/// One message, with its fix and place when they are known.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// The message. Messages about a file start with its name and end with
    /// `(at FILE:LINE:COLUMN)` when the place is known.
    pub message: String,
    /// How to fix it, if known.
    pub help: Option<String>,
    /// A stable code naming the kind of problem (`sinew::creature::syntax`), if any.
    pub code: Option<String>,
    /// The file, line and column (1-based, columns in characters) it points at, if any.
    pub place: Option<(String, usize, usize)>,
    /// The text to quote under the message, if any.
    pub quote: Option<Quote>,
}

impl Problem {
    /// A message with an optional fix and no place.
    #[must_use]
    pub fn new(message: impl Into<String>, help: Option<String>) -> Self {
        Self {
            message: message.into(),
            help,
            code: None,
            place: None,
            quote: None,
        }
    }
}

/// Everything a front end tells the user about a failed request: one or
/// more problems, and whose fault they are.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{}", render(.problems))]
pub struct Problems {
    /// Input or failure.
    pub fault: Fault,
    /// The messages, in order (at least one).
    pub problems: Vec<Problem>,
}

fn render(problems: &[Problem]) -> String {
    let mut out = String::new();
    for (i, p) in problems.iter().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        out.push_str(&p.message);
        if let Some(h) = &p.help {
            out.push_str("\n  help: ");
            out.push_str(h);
        }
    }
    out
}

impl Problems {
    /// One bad-input message with an optional fix.
    #[must_use]
    pub fn input(message: impl Into<String>, help: Option<String>) -> Self {
        Self {
            fault: Fault::Input,
            problems: vec![Problem::new(message, help)],
        }
    }

    /// One failure (not the user's input) from a message.
    #[must_use]
    pub fn failure(message: impl Into<String>) -> Self {
        Self {
            fault: Fault::Failure,
            problems: vec![Problem::new(message, None)],
        }
    }

    /// Adds a message after the others.
    #[must_use]
    pub fn with(mut self, problem: Problem) -> Self {
        self.problems.push(problem);
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_spell_options_as_the_user_gave_them() {
        assert_eq!(Names::Flags.option("max_tilt"), "--max-tilt");
        assert_eq!(Names::Keywords.option("max_tilt"), "max_tilt");
        assert_eq!(Names::Flags.example("seconds", "5"), "--seconds 5");
        assert_eq!(Names::Keywords.example("seconds", "5"), "seconds=5");
        assert_eq!(Names::Keywords.example("task", "walk"), "task=\"walk\"");
        assert_ne!(Names::Flags.options_help(), Names::Keywords.options_help());
    }

    #[test]
    fn problems_print_each_message_with_its_help() {
        let p =
            Problems::input("first", Some("fix it".to_owned())).with(Problem::new("second", None));
        assert_eq!(p.to_string(), "first\n  help: fix it\nsecond");
        assert_eq!(p.fault, Fault::Input);
        assert_eq!(Problems::failure("x").fault, Fault::Failure);
    }
}
