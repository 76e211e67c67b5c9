//! Command-line arguments (clap derive). Help texts here are the user's first documentation.

use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// sinew animates any creature by evolution: a body of particles, bones,
/// joints, springs and claws learns to move through an evolved program of
/// op-codes, simulated bit-identically on every run and every machine.
#[derive(Debug, Parser)]
#[command(name = "sinew", version, propagate_version = true)]
#[command(after_help = "Examples:
  sinew check examples/creatures/inchworm.toml
  sinew run examples/creatures/inchworm.toml --program examples/programs/inchworm.json
  sinew program random examples/creatures/inchworm.toml --length 12 --seed 7

Docs: docs/creature-format.md, docs/programs.md, docs/physics.md.
Exit codes: 0 success, 1 failure, 2 bad input.")]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Validate a creature file and summarise it (parts, op-codes).
    #[command(after_help = "Example:\n  sinew check examples/creatures/inchworm.toml --json")]
    Check {
        /// The creature file (TOML); see docs/creature-format.md.
        creature: PathBuf,
        /// Print one JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Play a program on a creature and report how far it moved.
    #[command(
        after_help = "Example:\n  sinew run examples/creatures/inchworm.toml --program examples/programs/inchworm.json --seconds 10"
    )]
    Run {
        /// The creature file (TOML).
        creature: PathBuf,
        /// The program file (JSON): {"opcodes": [...], "loop": true}.
        #[arg(long, short = 'p')]
        program: PathBuf,
        /// Simulated time to play, in seconds (0 < S <= 1000000).
        #[arg(long, short = 's', default_value_t = 5.0)]
        seconds: f64,
        /// Print one JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Write particle positions over time to a CSV file (t,particle,x,y).
    #[command(
        after_help = "Example:\n  sinew trace examples/creatures/inchworm.toml --program examples/programs/inchworm.json --every 10 -o trace.csv"
    )]
    Trace {
        /// The creature file (TOML).
        creature: PathBuf,
        /// The program file (JSON).
        #[arg(long, short = 'p')]
        program: PathBuf,
        /// Simulated time to play, in seconds.
        #[arg(long, short = 's', default_value_t = 5.0)]
        seconds: f64,
        /// Write a row every N physics steps (1 = every step). The start (t = 0) is always written.
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
        every: u64,
        /// The CSV file to write.
        #[arg(long, short = 'o')]
        output: PathBuf,
    },
    /// Make or explain programs.
    #[command(subcommand)]
    Program(ProgramCommand),
}

/// `sinew program ...`
#[derive(Debug, Subcommand)]
pub enum ProgramCommand {
    /// Print a random program for a creature (about a third "nothing" op-codes).
    #[command(
        after_help = "Example:\n  sinew program random examples/creatures/inchworm.toml --length 16 --seed 3 > random.json"
    )]
    Random {
        /// The creature file (TOML).
        creature: PathBuf,
        /// Number of op-codes.
        #[arg(long, short = 'l', default_value_t = 20)]
        length: usize,
        /// Random seed; the same seed gives the same program.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Fraction of "nothing" op-codes, 0 <= R < 1 (the paper's one third by default).
        #[arg(long, default_value_t = sinew_core::DEFAULT_NOTHING_RATIO)]
        nothing_ratio: f64,
        /// Play once instead of looping (for jumps).
        #[arg(long)]
        once: bool,
    },
    /// List a program in words, with the time each op-code is issued.
    #[command(
        after_help = "Example:\n  sinew program explain examples/creatures/inchworm.toml examples/programs/inchworm.json"
    )]
    Explain {
        /// The creature file (TOML).
        creature: PathBuf,
        /// The program file (JSON).
        program: PathBuf,
    },
}
