//! `sinew plot`: a chart of a run's best, mean and worst fitness per generation (SVG or PNG).

use std::path::Path;

use sinew_render::ChartData;

use super::render::{parse_size, render_error};
use super::runs::{open_store, parse_run_id, store_error};
use crate::error::{CliError, CliResult};

pub fn run(run_id: &str, store: &Path, output: &Path, size: &str) -> CliResult {
    let ext = output
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let png = match ext.as_deref() {
        Some("svg") => false,
        Some("png") => true,
        _ => {
            return Err(CliError::input(
                format!("cannot tell the chart format of `{}`", output.display()),
                Some("end the output file name with .svg or .png".to_owned()),
            ));
        }
    };
    let size = parse_size(size)?;
    let run_id = parse_run_id(run_id)?;
    let store = open_store(store, true)?;
    let detail = store.run(run_id).map_err(store_error)?;
    let history = store.history(run_id).map_err(store_error)?;
    let s = &detail.summary;
    let data = ChartData::new(
        format!("run {}: {} ({})", s.run_id, s.creature_name, s.task),
        history
            .iter()
            .map(|g| (g.generation, g.best, g.mean, g.worst))
            .collect(),
    );
    let bytes = if png {
        sinew_render::chart_png(&data, size).map_err(render_error)?
    } else {
        sinew_render::chart_svg_sized(&data, size)
            .map_err(render_error)?
            .into_bytes()
    };
    std::fs::write(output, &bytes).map_err(|e| {
        CliError::input(
            format!("could not write `{}`: {e}", output.display()),
            Some("check that the folder exists and is writable".to_owned()),
        )
    })?;
    eprintln!(
        "wrote {} ({} generations of run {})",
        output.display(),
        history.len(),
        s.run_id
    );
    Ok(())
}
