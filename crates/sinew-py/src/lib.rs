//! `sinew._sinew`, the compiled half of the Python package `sinew`: the
//! same engine as the `sinew` binary, bit for bit, behind a Pythonic API.
//!
//! Every rule (reading creatures and programs, their messages, turning
//! keyword arguments into run settings) is the front end's
//! (`sinew-frontend`), the same the command line uses; this crate only
//! converts between Python and Rust, and carries no command line, web app
//! or renderer (`python -m sinew` runs the `sinew` binary). Long calls release the GIL; no panic crosses into Python (PyO3
//! turns one into `pyo3_runtime.PanicException`, and the code below returns
//! typed errors instead of panicking on anything a user supplied).

mod creature;
mod errors;
mod evolution;
mod play;
mod program;
mod settings;
mod simulator;

use pyo3::prelude::*;
use sinew_evolve::OptionScope;
use sinew_frontend::SettingsInput;

/// The compiled module; `python/sinew/__init__.py` re-exports it.
#[pymodule]
fn _sinew(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<creature::PyCreature>()?;
    m.add_class::<program::PyProgram>()?;
    m.add_class::<play::PyTaskEvaluator>()?;
    m.add_class::<evolution::PyEvolution>()?;
    m.add_class::<simulator::PySimulator>()?;
    m.add_function(wrap_pyfunction!(play::run, m)?)?;
    m.add_function(wrap_pyfunction!(play::trace, m)?)?;
    m.add_function(wrap_pyfunction!(play::evaluate, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("SETTINGS", SettingsInput::names(OptionScope::Machine))?;
    m.add("TASK_SETTINGS", SettingsInput::names(OptionScope::Task))?;
    m.add(
        "SCORING_SETTINGS",
        SettingsInput::names(OptionScope::Scoring),
    )?;
    Ok(())
}
