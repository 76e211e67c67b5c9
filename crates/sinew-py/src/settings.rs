//! Keyword arguments to run settings: each keyword is an option of
//! [`sinew_evolve::SettingsOptions`] (the `sinew evolve` flag of the same
//! name: `max_tilt` for `--max-tilt`), turned into settings by the front
//! end's rules ([`sinew_frontend::SettingsInput`]), with messages that name
//! the keywords.

use std::path::PathBuf;

use pyo3::exceptions::{PyRuntimeError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use sinew_evolve::{EvolveSettings, OptionScope, SettingsOptions};
use sinew_frontend::{Names, SettingsInput};

use crate::errors::{About, problems_error};

fn opt<'py, T: FromPyObjectOwned<'py>>(
    value: Option<Bound<'py, PyAny>>,
    name: &str,
    what: &str,
) -> PyResult<Option<T>> {
    match value {
        None => Ok(None),
        Some(v) if v.is_none() => Ok(None),
        Some(v) => v.extract::<T>().map(Some).map_err(|_| {
            PyTypeError::new_err(format!(
                "{name} must be {what}, not {}",
                v.get_type()
                    .name()
                    .map_or_else(|_| "?".to_owned(), |n| n.to_string())
            ))
        }),
    }
}

/// A limit that may be a number or "off" (`max_tilt`, `max_froude`), as the flag's text.
fn limit(value: Option<Bound<'_, PyAny>>, name: &str) -> PyResult<Option<String>> {
    match value {
        None => Ok(None),
        Some(v) if v.is_none() => Ok(None),
        Some(v) if v.is_instance_of::<PyString>() => Ok(Some(v.extract::<String>()?)),
        Some(v) if v.is_instance_of::<pyo3::types::PyBool>() => Err(PyTypeError::new_err(format!(
            "{name} must be a number of degrees or \"off\", not a bool"
        ))),
        Some(v) => {
            let x: f64 = v
                .extract()
                .map_err(|_| PyTypeError::new_err(format!("{name} must be a number or \"off\"")))?;
            // Rust's shortest round-trip formatting: the flag parser reads back the same f64.
            Ok(Some(format!("{x:?}")))
        }
    }
}

/// Reads the keywords of `scope` ([`SettingsInput::names`]) from `kwargs`
/// into the front end's settings input.
///
/// # Errors
/// `TypeError` for an unknown keyword (with the list of known ones) or a value of the wrong type.
pub fn settings_args(
    kwargs: Option<&Bound<'_, PyDict>>,
    scope: OptionScope,
    function: &str,
) -> PyResult<SettingsInput> {
    let allowed = SettingsInput::names(scope);
    let mut input = SettingsInput::default();
    let Some(kwargs) = kwargs else {
        return Ok(input);
    };
    for (key, value) in kwargs.iter() {
        let key: String = key.extract()?;
        // An older name (`target`) reads as the option's own.
        let key = SettingsOptions::spec(&key).map_or(key, |o| o.name.to_owned());
        if !allowed.contains(&key.as_str()) {
            return Err(PyTypeError::new_err(format!(
                "{function}() got an unexpected keyword argument '{key}'; it takes {}",
                allowed.join(", ")
            )));
        }
        let v = Some(value);
        match key.as_str() {
            "preset" => input.options.preset = opt(v, "preset", "\"default\" or \"paper\"")?,
            "task" => input.options.task = opt(v, "task", "\"walk\", \"jump\" or \"climb\"")?,
            "population" => input.options.population = opt(v, "population", "an integer >= 2")?,
            "generations" => input.options.generations = opt(v, "generations", "an integer >= 1")?,
            "target_fitness" => {
                input.options.target_fitness = opt(v, "target_fitness", "a number")?
            }
            "seconds" => input.options.seconds = opt(v, "seconds", "a number of seconds")?,
            "max_tilt" => input.options.max_tilt = limit(v, "max_tilt")?,
            "max_froude" => input.options.max_froude = limit(v, "max_froude")?,
            "count_flight" => {
                // As the flag: given and true counts flight; false is the default.
                input.options.count_flight =
                    opt::<bool>(v, "count_flight", "True or False")?.filter(|&on| on);
            }
            "effort" => input.options.effort = opt(v, "effort", "a number >= 0")?,
            "target_speed" => input.options.target_speed = opt(v, "target_speed", "a speed, m/s")?,
            "steady" => {
                let on: Option<bool> = opt(v, "steady", "True or False")?;
                input.options.steady = on.map(|b| if b { "on" } else { "off" }.to_owned());
            }
            "seed" => input.options.seed = opt(v, "seed", "an integer >= 0")?,
            "threads" => {
                input.options.threads = opt(v, "threads", "an integer >= 0 (0: one per core)")?
            }
            "crossover" => input.options.crossover = opt(v, "crossover", "a probability")?,
            "clones" => input.options.clones = opt(v, "clones", "\"mutate\" or \"keep\"")?,
            "mutation" => input.options.mutation = opt(v, "mutation", "a probability")?,
            "selection" => {
                input.options.selection =
                    opt(v, "selection", "\"tournament\", \"roulette\" or \"rank\"")?;
            }
            "elitism" => input.options.elitism = opt(v, "elitism", "an integer >= 0")?,
            "islands" => input.options.islands = opt(v, "islands", "an integer >= 1")?,
            "local_search" => {
                let on: Option<bool> = opt(v, "local_search", "True or False")?;
                input.options.local_search = on.map(|b| if b { "on" } else { "off" }.to_owned());
            }
            "crossover_kind" => {
                input.options.crossover_kind =
                    opt(v, "crossover_kind", "\"one-point\" or \"aligned\"")?;
            }
            "terrains" => {
                let paths: Option<Vec<PathBuf>> =
                    opt(v, "terrains", "a list of terrain file paths (or \"flat\")")?;
                input.terrains = paths
                    .unwrap_or_default()
                    .into_iter()
                    .map(|p| p.to_string_lossy().into_owned())
                    .collect();
            }
            "terrain_score" => {
                input.options.terrain_score = opt(v, "terrain_score", "\"mean\" or \"min\"")?;
            }
            "contraction_time" => {
                input.options.contraction_time = opt(v, "contraction_time", "a number of seconds")?;
            }
            "force_caps" => {
                input.options.force_caps = opt(v, "force_caps", "\"creature\" or \"off\"")?
            }
            "config" => input.config = opt::<PathBuf>(v, "config", "a path to a TOML file")?,
            other => {
                return Err(PyRuntimeError::new_err(format!(
                    "sinew bug: the keyword {other} is listed but not read; please report it"
                )));
            }
        }
    }
    Ok(input)
}

/// The settings `sinew evolve` would use with the same flags (`ValueError` for a bad one).
pub fn evolve_settings(input: &SettingsInput) -> PyResult<EvolveSettings> {
    input
        .resolve(Names::Keywords)
        .map_err(|p| problems_error(About::Settings, &p))
}
