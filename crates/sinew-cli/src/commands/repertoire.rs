//! `sinew repertoire`: the best walk of each speed (MAP-Elites), with progress, a table and a JSON file.

use std::time::Instant;

use serde::Serialize;
use sinew_evolve::{
    Cell, Descriptor, EvolveError, Grid, PLAY_SECONDS, Repertoire, RepertoireGeneration,
};
use sinew_ga::Axis;

use super::{json_line, print_out};
use crate::cli::RepertoireArgs;
use crate::commands::evolve::settings_from_args;
use crate::error::{CliError, CliResult};
use crate::input::{check_output, load_creature};
use sinew_frontend::{Names, settings_problem};

/// `sinew repertoire`.
pub fn run(args: &RepertoireArgs) -> CliResult {
    // Everything the user gave is checked before any work or any write.
    let settings = settings_from_args(&args.settings)?;
    let (creature, _) = load_creature(&args.creature)?;
    if let Some(output) = &args.output {
        check_output(output)?;
    }
    let defaults = Grid::default();
    let grid = Grid {
        speed_cells: args.speed_cells.unwrap_or(defaults.speed_cells),
        max_speed: args.max_speed,
        style: args
            .style
            .as_deref()
            .map(str::parse::<Descriptor>)
            .transpose()
            .map_err(|e| CliError::input(e, None))?,
        style_cells: args.style_cells.unwrap_or(defaults.style_cells),
    };
    let mut repertoire = Repertoire::new(&creature, &settings, &grid).map_err(repertoire_error)?;
    let pool = sinew_evolve::thread_pool(settings.threads)
        .map_err(|e| CliError::failure(e.to_string()))?;
    let last = repertoire.generations() - 1;
    let cells = repertoire.archive().cell_count();
    let started = Instant::now();
    if !args.quiet {
        eprintln!(
            "repertoire of {}: {cells} cells, {} programs a generation, generations 0 to {last}",
            creature.name(),
            repertoire.settings().ga.population_size,
        );
    }
    while !repertoire.is_finished() {
        let g = repertoire.step(&pool).map_err(repertoire_error)?;
        if !args.quiet {
            let rate = g.evaluations as f64 / started.elapsed().as_secs_f64().max(1e-9);
            eprintln!(
                "gen {} of 0..{last}  filled {} of {cells}  QD-score {:.3}  best {:+.4}  {rate:.0} evals/s  evaluations {}",
                g.generation, g.filled, g.qd_score, g.best, g.evaluations
            );
        }
    }
    let played = repertoire.cells();
    let report = RepertoireJson {
        creature: creature.name(),
        seconds: repertoire.settings().resolved_seconds(),
        played_seconds: PLAY_SECONDS,
        grid: repertoire.grid(),
        axes: repertoire.archive().axes(),
        evaluations: repertoire.history().last().map_or(0, |g| g.evaluations),
        history: repertoire.history(),
        cells: &played,
    };
    let json = json_line(&report)?;
    if let Some(out) = &args.output {
        std::fs::write(out, &json)
            .map_err(|e| CliError::failure(format!("could not write `{}`: {e}", out.display())))?;
    }
    if args.json {
        return print_out(&json);
    }
    eprintln!("{}", summary_line(&report));
    print_out(&table(&report))?;
    if let Some(out) = &args.output {
        eprintln!("wrote {}", out.display());
    }
    Ok(())
}

/// What `-o` and `--json` write.
#[derive(Serialize)]
struct RepertoireJson<'a> {
    creature: &'a str,
    /// The scored playback's length, s.
    seconds: f64,
    /// How long each elite was played again for its `long_motion`, s.
    played_seconds: f64,
    grid: &'a Grid,
    axes: &'a [Axis],
    evaluations: u64,
    history: &'a [RepertoireGeneration],
    cells: &'a [Cell],
}

/// One line: cells filled, the speed range covered, the QD-score.
fn summary_line(r: &RepertoireJson<'_>) -> String {
    let total: usize = r.axes.iter().map(|a| a.cells).product();
    let paces: Vec<f64> = r
        .cells
        .iter()
        .map(|c| c.pace)
        .filter(|p| p.is_finite() && *p > 0.0)
        .collect();
    let range = match (
        paces.iter().copied().reduce(f64::min),
        paces.iter().copied().reduce(f64::max),
    ) {
        (Some(low), Some(high)) => {
            format!(
                ", steady paces {low:.2} to {high:.2} m/s ({:.1}x)",
                high / low
            )
        }
        _ => String::new(),
    };
    let qd = r.history.last().map_or(0.0, |g| g.qd_score);
    format!(
        "repertoire of {}: {} of {total} cells filled{range}, QD-score {qd:.3}, {} evaluations",
        r.creature,
        r.cells.len(),
        r.evaluations
    )
}

/// The filled cells, one row each, slowest first.
fn table(r: &RepertoireJson<'_>) -> String {
    let optional = |v: Option<f64>| v.map_or_else(|| "-".to_owned(), |v| format!("{v:.2}"));
    let style = r.axes.get(1);
    let mut out = format!(
        "{:>4}  {:>11}  {:>8}  {:>6}  {:>6}  {:>7}  {:>9}  {:>6}  {:>5}  {:>6}  {:>8}{}\n",
        "cell",
        "speed",
        "pace m/s",
        "BL/s",
        "Froude",
        "fitness",
        "keep 20 s",
        "height",
        "tilt",
        "turns",
        "airborne",
        style.map_or(String::new(), |a| format!("  {:>11}", a.name)),
    );
    for c in r.cells {
        let range = |axis: &Axis, at: usize| {
            let width = (axis.high - axis.low) / axis.cells as f64;
            let low = axis.low + at as f64 * width;
            format!("{low:.2}-{:.2}", low + width)
        };
        let m = &c.motion;
        out.push_str(&format!(
            "{:>4}  {:>11}  {:>8.3}  {:>6.2}  {:>6}  {:>7.3}  {:>9}  {:>6}  {:>4.0}°  {:>+6.2}  {:>7.0} %{}\n",
            c.index,
            range(&r.axes[0], c.coordinates[0]),
            c.pace,
            m.body_lengths_per_second,
            optional(m.froude),
            c.fitness,
            optional(c.long_motion.persistence),
            optional(c.long_motion.height_mean),
            m.max_tilt_deg,
            m.turns,
            100.0 * m.airborne_share,
            style.map_or(String::new(), |a| format!("  {:>11}", range(a, c.coordinates[1]))),
        ));
    }
    out
}

fn repertoire_error(e: EvolveError) -> CliError {
    match e {
        EvolveError::Settings(s) => settings_problem(&s, None, Names::Flags).into(),
        EvolveError::Repertoire(_) | EvolveError::NothingToEvolve { .. } => CliError::input(
            e.to_string(),
            Some("see `sinew repertoire --help`".to_owned()),
        ),
        EvolveError::Creature(_) | EvolveError::Terrain { .. } => {
            CliError::input(e.to_string(), None)
        }
        other => CliError::failure(other.to_string()),
    }
}
