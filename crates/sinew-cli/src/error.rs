//! Command errors: what went wrong, rendered for people on stderr, and which exit code it maps to.

use std::process::ExitCode;

/// Why a command failed.
#[derive(Debug)]
pub enum CliError {
    /// Bad input from the user (arguments, files): exit code 2. Holds one or more diagnostics.
    Input(Vec<miette::Report>),
    /// Anything else (I/O while writing, internal errors): exit code 1.
    Failure(miette::Report),
    /// Nothing more to print (it was printed already): exit with this code.
    Exit(u8),
}

/// Exit code for bad input.
pub const EXIT_INPUT: u8 = 2;
/// Exit code for other failures.
pub const EXIT_FAILURE: u8 = 1;

impl CliError {
    /// A bad-input error from a message and an optional hint.
    pub fn input(message: impl Into<String>, help: Option<String>) -> Self {
        let mut d = miette::MietteDiagnostic::new(message.into());
        if let Some(h) = help {
            d = d.with_help(h);
        }
        Self::Input(vec![miette::Report::new(d)])
    }

    /// A failure (exit 1) from a message.
    pub fn failure(message: impl Into<String>) -> Self {
        Self::Failure(miette::Report::new(miette::MietteDiagnostic::new(
            message.into(),
        )))
    }

    /// Prints the diagnostics to stderr and returns the exit code.
    pub fn report_and_exit_code(self) -> ExitCode {
        ExitCode::from(self.report_and_exit_code_u8())
    }

    /// Prints the diagnostics to stderr and returns the exit code as a number.
    pub fn report_and_exit_code_u8(self) -> u8 {
        match self {
            Self::Input(reports) => {
                for r in reports {
                    eprintln!("{r:?}");
                }
                EXIT_INPUT
            }
            Self::Failure(r) => {
                eprintln!("{r:?}");
                EXIT_FAILURE
            }
            Self::Exit(code) => code,
        }
    }
}

/// Command result.
pub type CliResult<T = ()> = Result<T, CliError>;
