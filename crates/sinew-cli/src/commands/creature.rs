//! `sinew creature random`: a random, plausible creature that stands at rest.

use std::path::Path;

use sinew_core::creature::{
    BodyKind, RandomCreatureError, RandomOptions, random_creature_from_seed,
};

use super::print_out;
use crate::error::{CliError, CliResult};

/// The flags of `sinew creature random`.
pub struct RandomArgs<'a> {
    pub seed: u64,
    pub kind: &'a str,
    pub legs: Option<u32>,
    pub segments: Option<u32>,
    pub size: Option<f64>,
    pub output: Option<&'a Path>,
}

pub fn random(args: &RandomArgs<'_>) -> CliResult {
    let kind = BodyKind::from_name(args.kind).ok_or_else(|| {
        CliError::input(
            format!("--kind: `{}` is not a kind of body", args.kind),
            Some("use legged, segmented, crab or any".to_owned()),
        )
    })?;
    let options = RandomOptions {
        kind,
        legs: args.legs,
        segments: args.segments,
        size: args.size,
    };
    let made = random_creature_from_seed(args.seed, &options).map_err(option_error)?;
    match args.output {
        None => print_out(&made.text),
        Some(path) => std::fs::write(path, &made.text).map_err(|e| {
            CliError::input(
                format!("could not write `{}`: {e}", path.display()),
                Some("check that the folder exists and is writable".to_owned()),
            )
        }),
    }
}

/// The generator's refusal, worded with the flag it came from.
fn option_error(e: RandomCreatureError) -> CliError {
    let (flag, help) = match &e {
        RandomCreatureError::Legs(_) => ("--legs", "leave --legs out to draw 2 to 6"),
        RandomCreatureError::Segments(_) => ("--segments", "leave --segments out to draw 3 to 8"),
        RandomCreatureError::Size(_) => (
            "--size",
            "the size is the body length in metres, e.g. --size 0.6",
        ),
        RandomCreatureError::DoesNotApply { option: "legs", .. } => (
            "--legs",
            "--legs is for --kind legged or crab; a segmented body takes --segments",
        ),
        RandomCreatureError::DoesNotApply { .. } => (
            "--segments",
            "--segments is for --kind segmented; legged bodies and crabs take --legs",
        ),
        RandomCreatureError::LegsAndSegments => (
            "--legs, --segments",
            "give --legs (legged or crab) or --segments (segmented), not both",
        ),
        RandomCreatureError::NoneStood { .. } | RandomCreatureError::Invalid(_) => {
            return CliError::failure(e.to_string());
        }
    };
    CliError::input(format!("{flag}: {e}"), Some(help.to_owned()))
}
