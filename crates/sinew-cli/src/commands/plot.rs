//! `sinew plot`: a chart of a run (SVG or PNG): its fitness per generation (the default), the
//! percentile bands and histograms of its populations, program length, and the motion
//! measures of each generation's best, from the statistics the web app shows
//! (`sinew_evolve::RunStats`, `measure_generations`).

use std::path::Path;

use sinew_evolve::{RunStats, measure_generations, pick_generations, steps_per_replay};
use sinew_render::{
    Band, CHART_BEST, CHART_LENGTH, CHART_MEAN, CHART_MEDIAN, CHART_WORST, ChartData,
    HistogramChart, Line, LineChart, PanelsChart, StatsChart,
};
use sinew_store::{GenerationRecord, RunDetail};

use super::render::{parse_size, render_error};
use super::runs::{open_store, parse_run_id, store_error};
use crate::error::{CliError, CliResult};
use crate::input::check_output;

/// The chart size when `--size` is not given, pixels.
const DEFAULT_SIZE: &str = "640x360";
/// The size of the measures chart (five panels) when `--size` is not given, pixels.
const DEFAULT_PANELS_SIZE: &str = "640x720";

/// The arguments of `sinew plot`.
pub struct PlotArgs<'a> {
    pub run_id: &'a str,
    pub store: &'a Path,
    pub output: &'a Path,
    /// `fitness`, `histogram`, `percentiles`, `length` or `measures` (checked by clap).
    pub kind: &'a str,
    pub generation: Option<u32>,
    pub every: Option<u32>,
    pub size: Option<&'a str>,
}

pub fn run(args: &PlotArgs<'_>) -> CliResult {
    let ext = args
        .output
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let png = match ext.as_deref() {
        Some("svg") => false,
        Some("png") => true,
        _ => {
            return Err(CliError::input(
                format!(
                    "cannot tell the chart format of `{}`",
                    args.output.display()
                ),
                Some("end the output file name with .svg or .png".to_owned()),
            ));
        }
    };
    check_output(args.output)?;
    let size = parse_size(args.size.unwrap_or(if args.kind == "measures" {
        DEFAULT_PANELS_SIZE
    } else {
        DEFAULT_SIZE
    }))?;
    if args.generation.is_some() && args.kind != "histogram" {
        return Err(CliError::input(
            format!(
                "--generation picks the generation of a histogram, not of a {} chart",
                args.kind
            ),
            Some("add --kind histogram, or leave out --generation".to_owned()),
        ));
    }
    if args.every.is_some() && args.kind != "measures" {
        return Err(CliError::input(
            format!(
                "--every thins the generations of the measures chart, not of a {} chart",
                args.kind
            ),
            Some("add --kind measures, or leave out --every".to_owned()),
        ));
    }
    if args.every == Some(0) {
        return Err(CliError::input(
            "--every 0 is not a number of generations",
            Some("give 1 (every generation) or more, for example --every 5".to_owned()),
        ));
    }
    let run_id = parse_run_id(args.run_id)?;
    let store = open_store(args.store, true)?;
    let detail = store.run(run_id).map_err(store_error)?;
    let history = store.history(run_id).map_err(store_error)?;
    let s = &detail.summary;
    let name = format!("run {}: {} ({})", s.run_id, s.creature_name, s.task);

    let (chart, what) = match args.kind {
        "histogram" => histogram(&name, &history, args.generation, run_id)?,
        "percentiles" => (
            percentiles(&name, &history),
            format!("fitness percentiles of {} generations", history.len()),
        ),
        "length" => (
            length(&name, &history),
            format!("program length of {} generations", history.len()),
        ),
        "measures" => measures(&name, &detail, &history, args.every)?,
        _ => {
            let data = ChartData::new(
                name,
                history
                    .iter()
                    .map(|g| {
                        (
                            g.stats.generation,
                            g.stats.best,
                            g.stats.mean,
                            g.stats.worst,
                        )
                    })
                    .collect(),
            );
            let bytes = if png {
                sinew_render::chart_png(&data, size).map_err(render_error)?
            } else {
                sinew_render::chart_svg_sized(&data, size)
                    .map_err(render_error)?
                    .into_bytes()
            };
            write(args.output, &bytes)?;
            eprintln!(
                "wrote {} ({} generations of run {})",
                args.output.display(),
                history.len(),
                s.run_id
            );
            return Ok(());
        }
    };
    if matches!(args.kind, "percentiles" | "length") {
        if let Some(note) = RunStats::new(&history).missing_note() {
            eprintln!("note: {note}");
        }
    }
    let bytes = if png {
        sinew_render::stats_chart_png(&chart, size).map_err(render_error)?
    } else {
        sinew_render::stats_chart_svg(&chart, size)
            .map_err(render_error)?
            .into_bytes()
    };
    write(args.output, &bytes)?;
    eprintln!(
        "wrote {} ({what} of run {})",
        args.output.display(),
        s.run_id
    );
    Ok(())
}

fn write(output: &Path, bytes: &[u8]) -> CliResult {
    std::fs::write(output, bytes).map_err(|e| {
        CliError::input(
            format!("could not write `{}`: {e}", output.display()),
            Some("check that the folder exists and is writable".to_owned()),
        )
    })
}

/// The short note a chart carries when some generations have no distribution.
fn chart_note(stats: &RunStats) -> Option<String> {
    let total = stats.generations.len();
    if total == 0 || stats.recorded == total {
        None
    } else if stats.recorded == 0 {
        Some("per-individual fitness not recorded for this run (an older sinew)".to_owned())
    } else {
        Some(format!(
            "per-individual fitness recorded for {} of {total} generations",
            stats.recorded
        ))
    }
}

/// A fitness with three decimals, `0.000` rather than `-0.000` for a tiny negative value.
fn metres(v: f64) -> String {
    let s = format!("{v:.3}");
    if s == "-0.000" { "0.000".to_owned() } else { s }
}

fn or_nan(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::NAN)
}

fn percentiles(name: &str, history: &[GenerationRecord]) -> StatsChart {
    let stats = RunStats::new(history);
    let g = &stats.generations;
    let line = |label: &str, color, value: &dyn Fn(&sinew_evolve::PopulationStats) -> f64| Line {
        label: label.to_owned(),
        color,
        points: g.iter().map(|p| (p.generation, value(p))).collect(),
    };
    StatsChart::Lines(LineChart {
        title: format!("{name}: fitness percentiles"),
        y_label: "fitness (m)".to_owned(),
        bands: vec![Band {
            label: "10-90%".to_owned(),
            color: CHART_MEDIAN,
            points: g
                .iter()
                .map(|p| (p.generation, or_nan(p.p10), or_nan(p.p90)))
                .collect(),
        }],
        lines: vec![
            line("worst", CHART_WORST, &|p| p.worst),
            line("mean", CHART_MEAN, &|p| p.mean),
            line("median", CHART_MEDIAN, &|p| or_nan(p.p50)),
            line("best", CHART_BEST, &|p| p.best),
        ],
        note: chart_note(&stats),
    })
}

fn length(name: &str, history: &[GenerationRecord]) -> StatsChart {
    let stats = RunStats::new(history);
    let g = &stats.generations;
    StatsChart::Lines(LineChart {
        title: format!("{name}: program length"),
        y_label: "op-codes".to_owned(),
        bands: vec![Band {
            label: "min-max".to_owned(),
            color: CHART_LENGTH,
            points: g
                .iter()
                .map(|p| {
                    (
                        p.generation,
                        or_nan(p.length_min.map(f64::from)),
                        or_nan(p.length_max.map(f64::from)),
                    )
                })
                .collect(),
        }],
        lines: vec![
            Line {
                label: "mean".to_owned(),
                color: CHART_MEAN,
                points: g.iter().map(|p| (p.generation, p.length_mean)).collect(),
            },
            Line {
                label: "median".to_owned(),
                color: CHART_LENGTH,
                points: g
                    .iter()
                    .map(|p| (p.generation, or_nan(p.length_median)))
                    .collect(),
            },
        ],
        note: chart_note(&stats),
    })
}

fn histogram(
    name: &str,
    history: &[GenerationRecord],
    generation: Option<u32>,
    run_id: sinew_store::RunId,
) -> CliResult<(StatsChart, String)> {
    let stats = RunStats::new(history);
    let picked = match generation {
        Some(g) => stats
            .generations
            .iter()
            .find(|p| p.generation == g)
            .ok_or_else(|| {
                let range = match (history.first(), history.last()) {
                    (Some(a), Some(b)) => {
                        format!(
                            "generations {} to {} are recorded",
                            a.stats.generation, b.stats.generation
                        )
                    }
                    _ => "no generation is recorded yet".to_owned(),
                };
                CliError::input(
                    format!("run {run_id} has no generation {g}; {range}"),
                    Some(format!(
                        "give one of them with --generation, or leave it out for the latest; \
                         `sinew runs show --run {run_id}` lists them"
                    )),
                )
            })?,
        None => stats.generations.last().ok_or_else(|| {
            CliError::input(
                format!("run {run_id} has no generations yet"),
                Some("wait for its first generation, or give another run".to_owned()),
            )
        })?,
    };
    let bins = stats.bins.clone();
    let cut = bins.as_ref().is_some_and(|b| b.cut_below);
    let (edges, counts, below) = match (&bins, &picked.histogram) {
        (Some(b), Some(h)) => (b.edges.clone(), h.counts.clone(), cut.then_some(h.below)),
        _ => (Vec::new(), Vec::new(), None),
    };
    let note = if picked.recorded {
        let mut parts = vec![format!(
            "{} individuals",
            picked.population.unwrap_or_default()
        )];
        if let (Some(p10), Some(p50), Some(p90)) = (picked.p10, picked.p50, picked.p90) {
            parts.push(format!(
                "p10 {}, median {}, p90 {} m",
                metres(p10),
                metres(p50),
                metres(p90)
            ));
        }
        if let Some(u) = picked.unstable.filter(|&u| u > 0) {
            parts.push(format!("{u} unstable (not shown)"));
        }
        if let (Some(b), Some(first)) = (below.filter(|&b| b > 0), edges.first()) {
            parts.push(format!("{b} below {first}"));
        }
        Some(parts.join(", "))
    } else {
        eprintln!(
            "note: the fitness of every individual was not recorded for generation {} of run \
             {run_id} (it was recorded by an older sinew); the chart says so",
            picked.generation
        );
        Some(format!(
            "fitness of each individual not recorded for generation {}",
            picked.generation
        ))
    };
    let chart = StatsChart::Histogram(HistogramChart {
        title: format!("{name}, generation {}", picked.generation),
        x_label: "fitness (m)".to_owned(),
        edges,
        counts,
        below,
        // Each generation on its own scale: the random first one would flatten the rest.
        y_max: 0,
        note,
    });
    Ok((
        chart,
        format!("histogram of generation {}", picked.generation),
    ))
}

fn measures(
    name: &str,
    detail: &RunDetail,
    history: &[GenerationRecord],
    every: Option<u32>,
) -> CliResult<(StatsChart, String)> {
    let creature =
        sinew_evolve::stored_creature(detail).map_err(|e| CliError::failure(e.to_string()))?;
    let task = sinew_evolve::stored_task(detail).map_err(|e| CliError::failure(e.to_string()))?;
    let picked = pick_generations(
        history,
        Some(every.unwrap_or(1)),
        steps_per_replay(&creature, task.as_ref()),
        false,
    )
    .map_err(|e| CliError::input(e.to_string(), None))?;
    let measured = measure_generations(&creature, task.as_ref(), history, &picked)
        .map_err(|e| CliError::failure(e.to_string()))?;
    let panel = |title: &str,
                 unit: &str,
                 value: &dyn Fn(&sinew_evolve::GenerationMeasures) -> Option<f64>| {
        LineChart {
            title: title.to_owned(),
            y_label: unit.to_owned(),
            bands: Vec::new(),
            lines: vec![Line {
                label: "best".to_owned(),
                color: CHART_BEST,
                points: measured
                    .iter()
                    .map(|m| (m.generation, or_nan(value(m))))
                    .collect(),
            }],
            note: Some("none: no weight or no displacement".to_owned()),
        }
    };
    let panels = vec![
        panel("max tilt", "degrees", &|m| Some(m.motion.max_tilt_deg)),
        panel("turns", "full turns", &|m| Some(m.motion.turns)),
        panel("airborne share", "of the steps", &|m| {
            Some(m.motion.airborne_share)
        }),
        panel("Froude number", "speed^2 / (g h0)", &|m| m.motion.froude),
        panel("cost of transport", "work / (m g d)", &|m| {
            m.motion.cost_of_transport
        }),
    ];
    let unstable = measured.iter().filter(|m| m.unstable).count();
    let chart = StatsChart::Panels(PanelsChart {
        title: format!("{name}: motion of each generation's best"),
        panels,
        note: (unstable > 0).then(|| format!("{unstable} replays became unstable")),
    });
    Ok((
        chart,
        format!("motion measures of {} generations' best", measured.len()),
    ))
}
