//! Command errors: what went wrong, rendered for people on stderr, and which exit code it maps to.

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

impl From<sinew_frontend::Problems> for CliError {
    /// The front end's problems as miette diagnostics: each message with its
    /// code, fix, and the part of the file it points at quoted under it.
    fn from(p: sinew_frontend::Problems) -> Self {
        let reports: Vec<miette::Report> = p.problems.into_iter().map(report).collect();
        match p.fault {
            sinew_frontend::Fault::Input => Self::Input(reports),
            sinew_frontend::Fault::Failure => reports
                .into_iter()
                .next()
                .map_or(Self::Exit(EXIT_FAILURE), Self::Failure),
        }
    }
}

fn report(p: sinew_frontend::Problem) -> miette::Report {
    let mut d = miette::MietteDiagnostic::new(p.message);
    if let Some(code) = p.code {
        d = d.with_code(code);
    }
    if let Some(help) = p.help {
        d = d.with_help(help);
    }
    match p.quote {
        Some(q) => {
            let d = d.with_label(miette::LabeledSpan::new(q.label, q.offset, q.len));
            miette::Report::new(d)
                .with_source_code(miette::NamedSource::new(q.name, q.text.to_string()))
        }
        None => miette::Report::new(d),
    }
}

/// Command result.
pub type CliResult<T = ()> = Result<T, CliError>;
