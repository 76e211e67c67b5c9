//! `sinew render`: a GIF animation or a PNG/SVG strobe of a program, from files or a stored run.

use std::path::Path;

use sinew_core::{Creature, Program};
use sinew_evolve::EvolveSettings;
use sinew_render::{DEFAULT_SECONDS, RenderError, RenderOptions, Scene};

use super::runs::{open_store, parse_run_id, store_error};
use crate::cli::{RenderArgs, SourceArgs};
use crate::error::{CliError, CliResult};
use crate::input::{check_output, check_seconds, load_creature, load_program_for, on_terrain};

/// The output formats, chosen by the file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    Gif,
    Png,
    Svg,
}

pub fn run(args: &RenderArgs) -> CliResult {
    let format = format_of(&args.output)?;
    check_output(&args.output)?;
    let (width, height) = parse_size(&args.size)?;
    if let Some(s) = args.seconds {
        check_seconds(s)?;
    }
    // Check the picture options before reading anything, with the final seconds filled in later.
    let mut options = RenderOptions::default()
        .size(width, height)
        .fps(args.fps)
        .poses(args.poses)
        .seconds(args.seconds.unwrap_or(DEFAULT_SECONDS));
    options.validate().map_err(render_error)?;

    let (creature, program, settings, what) = load_source(
        &args.source,
        "sinew render CREATURE.toml --program PROG.json -o out.gif",
    )?;
    if let Some(settings) = settings {
        options = options.seconds(args.seconds.unwrap_or(settings.resolved_seconds()));
    }
    options.validate().map_err(render_error)?;

    let scene =
        Scene::new(&creature, &program, options.seconds, options.fps).map_err(render_error)?;
    let bytes = match format {
        Format::Gif => sinew_render::scene_gif(&creature, &scene, &options),
        Format::Png => sinew_render::scene_png(&creature, &scene, &options),
        Format::Svg => sinew_render::scene_svg(&creature, &scene, &options).map(String::into_bytes),
    }
    .map_err(render_error)?;
    std::fs::write(&args.output, &bytes).map_err(|e| {
        CliError::input(
            format!("could not write `{}`: {e}", args.output.display()),
            Some("check that the folder exists and is writable".to_owned()),
        )
    })?;
    let content = match format {
        Format::Gif => format!("{} frames at {} fps", scene.poses().len(), options.fps),
        Format::Png | Format::Svg => format!(
            "strobe of {} poses",
            options.poses.min(scene.poses().len() as u32)
        ),
    };
    eprintln!(
        "wrote {} ({}x{}, {}, {} s{what}, {} KB)",
        args.output.display(),
        options.width,
        options.height,
        content,
        options.seconds,
        bytes.len().div_ceil(1024)
    );
    if let Some(t) = scene.report().unstable_at {
        eprintln!(
            "warning: the simulation became unstable at t = {t} s; the picture stops at the last stable pose"
        );
    }
    Ok(())
}

/// The creature and program of `source`, with the run's settings and words saying which
/// program it is when it comes from a run. `example` is the command line shown when neither
/// files nor a run were given.
pub fn load_source(
    source: &SourceArgs,
    example: &str,
) -> CliResult<(Creature, Program, Option<EvolveSettings>, String)> {
    if let Some(run_id) = source.run.as_deref() {
        let (c, program, settings, what) = from_store(run_id, source.generation, &source.store)?;
        return Ok((
            on_terrain(c, source.terrain.as_deref())?,
            program,
            settings,
            what,
        ));
    }
    let (Some(creature), Some(program)) = (source.creature.as_deref(), source.program.as_deref())
    else {
        return Err(CliError::input(
            "give a creature and --program, or --run RUN_ID",
            Some(format!("for example: {example}")),
        ));
    };
    let (c, _) = load_creature(creature)?;
    let c = on_terrain(c, source.terrain.as_deref())?;
    let program = load_program_for(program, &c)?;
    Ok((c, program, None, String::new()))
}

/// The creature, the best program of a generation (default: the best generation), the run's
/// settings (if readable), and words saying which program it is.
fn from_store(
    run_id: &str,
    generation: Option<u32>,
    store: &Path,
) -> CliResult<(Creature, Program, Option<EvolveSettings>, String)> {
    let run_id = parse_run_id(run_id)?;
    let store = open_store(store, true)?;
    let detail = store.run(run_id).map_err(store_error)?;
    let record = match generation {
        Some(g) => store.generation(run_id, g).map_err(store_error)?,
        None => {
            let history = store.history(run_id).map_err(store_error)?;
            sinew_evolve::best_generation(&history)
                .cloned()
                .ok_or_else(|| {
                    CliError::input(
                        format!("run {run_id} has no generations yet"),
                        Some("wait for its first generation, or give another run".to_owned()),
                    )
                })?
        }
    };
    let creature = sinew_evolve::stored_creature(&detail).map_err(|e| {
        CliError::failure(format!(
            "the creature stored with run {run_id} is not valid: {e}"
        ))
    })?;
    let program = Program::from_json(&record.best_program_json).map_err(|e| {
        CliError::failure(format!(
            "the best program of generation {} of run {run_id} is not valid: {e}",
            record.stats.generation
        ))
    })?;
    let settings = serde_json::from_str::<EvolveSettings>(&detail.settings_json).ok();
    let what = format!(
        ", run {run_id} generation {} best {:.4} m",
        record.stats.generation, record.stats.best
    );
    Ok((creature, program, settings, what))
}

fn format_of(path: &Path) -> CliResult<Format> {
    super::format_by_extension(
        path,
        &[
            ("gif", Format::Gif),
            ("png", Format::Png),
            ("svg", Format::Svg),
        ],
        ("picture", "writes"),
        "end the output file name with .gif (animation), .png or .svg (strobe)",
    )
}

/// Parses `WIDTHxHEIGHT` (e.g. `640x360`).
pub fn parse_size(text: &str) -> CliResult<(u32, u32)> {
    let bad = || {
        CliError::input(
            format!("--size `{text}` is not WIDTHxHEIGHT"),
            Some("give the size in pixels as WIDTHxHEIGHT, for example --size 640x360".to_owned()),
        )
    };
    let (w, h) = text.trim().split_once(['x', 'X']).ok_or_else(bad)?;
    let w = w.trim().parse::<u32>().map_err(|_| bad())?;
    let h = h.trim().parse::<u32>().map_err(|_| bad())?;
    sinew_render::RenderOptions::default()
        .size(w, h)
        .validate()
        .map_err(render_error)?;
    Ok((w, h))
}

/// Bad options are the user's input (exit 2); encoder failures are failures (exit 1).
pub fn render_error(e: RenderError) -> CliError {
    if e.is_invalid_input() {
        CliError::input(e.to_string(), None)
    } else {
        CliError::failure(e.to_string())
    }
}
