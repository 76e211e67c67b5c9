//! `sinew export`: an animation as glTF (.glb, .gltf) or sinew-animation JSON, optionally one loopable cycle.

use std::path::Path;

use sinew_export::{ExportError, ExportOptions, GltfOptions};

use super::render::load_source;
use crate::cli::ExportArgs;
use crate::error::{CliError, CliResult};
use crate::input::{check_output, check_seconds};

/// The formats, by extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    Glb,
    Gltf,
    Json,
}

/// Seconds played by default with --cycle: long enough for a steady state and a few cycles.
const CYCLE_SECONDS: f64 = 10.0;

pub fn run(args: &ExportArgs) -> CliResult {
    let format = format_of(&args.output)?;
    check_output(&args.output)?;
    if let Some(s) = args.seconds {
        check_seconds(s)?;
    }
    let (creature, program, stored, what) = load_source(
        &args.source,
        "sinew export CREATURE.toml --program PROG.json -o walk.glb",
    )?;
    let run_seconds = stored
        .as_ref()
        .map(sinew_evolve::EvolveSettings::resolved_seconds);
    let seconds = match (args.seconds, args.cycle) {
        (Some(s), _) => s,
        (None, true) => run_seconds.unwrap_or(CYCLE_SECONDS).max(CYCLE_SECONDS),
        (None, false) => run_seconds.unwrap_or(5.0),
    };
    let options = ExportOptions {
        seconds,
        fps: args.fps,
        cycle: args.cycle,
        in_place: args.in_place,
        tilt_gate: stored.as_ref().and_then(|s| s.build_task().tilt_gate()),
        allow_still: args.allow_still,
    };
    let animation = sinew_export::record(&creature, &program, &options).map_err(export_error)?;
    let gltf = GltfOptions {
        particles: args.particles,
    };
    let bytes = match format {
        Format::Glb => sinew_export::to_glb(&animation, gltf),
        Format::Gltf => sinew_export::to_gltf(&animation, gltf).map(String::into_bytes),
        Format::Json => sinew_export::to_json(&animation).map(String::into_bytes),
    }
    .map_err(export_error)?;
    std::fs::write(&args.output, &bytes).map_err(|e| {
        CliError::input(
            format!("could not write `{}`: {e}", args.output.display()),
            Some("check that the folder exists and is writable".to_owned()),
        )
    })?;
    eprintln!(
        "wrote {} ({} keyframes at {} fps, {:.3} s, {} bones{}{what}, {} KB)",
        args.output.display(),
        animation.times.len(),
        args.fps,
        animation.duration(),
        animation.bones.len(),
        if animation.in_place { ", in place" } else { "" },
        bytes.len().div_ceil(1024)
    );
    if let Some(c) = &animation.cycle {
        eprintln!(
            "  cycle: {:.3} s from t = {:.3} s ({} program period{}), loop error {:.6} m, root motion {:+.4} m per cycle",
            c.period,
            c.start,
            c.program_periods,
            if c.program_periods == 1 { "" } else { "s" },
            c.loop_error,
            c.root_motion[0]
        );
        let ratio = if c.pace > 0.0 {
            format!("{:.2}", c.speed / c.pace)
        } else {
            "-".to_owned()
        };
        eprintln!(
            "  speed: {:.4} m/s over the cycle, {:.4} m/s over the {:.3} s played (cycle / played {ratio})",
            c.speed, c.pace, c.played
        );
        if c.loop_error > 0.01 {
            eprintln!(
                "  warning: the loop error is over 1 cm, so the loop will pop; the gait may not have settled: try more --seconds"
            );
        }
    }
    Ok(())
}

fn export_error(e: ExportError) -> CliError {
    match e {
        ExportError::Encode(_) => CliError::failure(e.to_string()),
        ExportError::StandsStill { still_from, .. } => CliError::input(
            e.to_string(),
            Some(format!(
                "the body stops moving at about t = {still_from:.1} s, so its steady state is a \
                 body standing still, not a walk cycle. Evolve a gait that keeps going (`sinew \
                 evolve` scores the steady gait by default, `--steady on`; a run made with \
                 `--steady off` or before it existed may stop after the time it was scored on), export the motion without --cycle (`--seconds \
                 {still_from:.1}` ends it where the body stops), or give --allow-still for an \
                 animation that is meant to stand still"
            )),
        ),
        _ => CliError::input(e.to_string(), None),
    }
}

fn format_of(path: &Path) -> CliResult<Format> {
    super::format_by_extension(
        path,
        &[
            ("glb", Format::Glb),
            ("gltf", Format::Gltf),
            ("json", Format::Json),
        ],
        ("export", "exports"),
        "end the output file name with .glb, .gltf (glTF 2.0) or .json (sinew-animation)",
    )
}
