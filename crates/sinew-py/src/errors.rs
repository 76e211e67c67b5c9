//! The Python exceptions, and the conversion of the front end's messages
//! ([`Problems`]) and of run errors into them.

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use sinew_evolve::EvolveError;
use sinew_frontend::{Fault, Problems};

create_exception!(
    sinew,
    SinewError,
    PyException,
    "The base of every sinew error."
);
create_exception!(
    sinew,
    CreatureError,
    SinewError,
    "A creature file or text is invalid (the message `sinew check` prints; attributes file, line, column, help, problems)."
);
create_exception!(
    sinew,
    ProgramError,
    SinewError,
    "A program file or text is invalid (attributes file, line, column, help)."
);
create_exception!(
    sinew,
    StoreError,
    SinewError,
    "The run store cannot be opened, read or written, or a run is not in it."
);
create_exception!(
    sinew,
    EvolutionError,
    SinewError,
    "A run cannot go on: every program was unstable, it has finished, or a stored run cannot be resumed."
);

/// Adds the exception classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("SinewError", py.get_type::<SinewError>())?;
    m.add("CreatureError", py.get_type::<CreatureError>())?;
    m.add("ProgramError", py.get_type::<ProgramError>())?;
    m.add("StoreError", py.get_type::<StoreError>())?;
    m.add("EvolutionError", py.get_type::<EvolutionError>())?;
    Ok(())
}

/// What kind of input a message is about, which picks the exception class.
#[derive(Clone, Copy, Debug)]
pub enum About {
    /// A creature: `CreatureError`.
    Creature,
    /// A program: `ProgramError`.
    Program,
    /// Settings or arguments: `ValueError`.
    Settings,
}

/// The exception for the front end's messages about `about` (the text
/// `sinew` prints, options named by their keywords), with `file`, `line`, `column` and `help` of the first message and
/// `problems` (a list of dicts) for all of them.
pub fn problems_error(about: About, problems: &Problems) -> PyErr {
    let message = problems.to_string();
    let err = match (problems.fault, about) {
        (Fault::Failure, _) => SinewError::new_err(message),
        (Fault::Input, About::Creature) => CreatureError::new_err(message),
        (Fault::Input, About::Program) => ProgramError::new_err(message),
        (Fault::Input, About::Settings) => PyValueError::new_err(message),
    };
    Python::attach(|py| {
        let value = err.value(py);
        let first = problems.problems.first();
        let place = first.and_then(|p| p.place.clone());
        // Attributes are a convenience; the message already says everything.
        let _ = value.setattr("file", place.as_ref().map(|(f, _, _)| f.clone()));
        let _ = value.setattr("line", place.as_ref().map(|(_, l, _)| *l));
        let _ = value.setattr("column", place.as_ref().map(|(_, _, c)| *c));
        let _ = value.setattr("help", first.and_then(|p| p.help.clone()));
        let list: Vec<_> = problems
            .problems
            .iter()
            .filter_map(|p| {
                let d = pyo3::types::PyDict::new(py);
                d.set_item("message", &p.message).ok()?;
                d.set_item("help", p.help.clone()).ok()?;
                d.set_item("file", p.place.as_ref().map(|(f, _, _)| f.clone()))
                    .ok()?;
                d.set_item("line", p.place.as_ref().map(|(_, l, _)| *l))
                    .ok()?;
                d.set_item("column", p.place.as_ref().map(|(_, _, c)| *c))
                    .ok()?;
                Some(d)
            })
            .collect();
        let _ = value.setattr("problems", list);
    });
    err
}

/// The exception for a run error.
pub fn evolve_error(e: EvolveError) -> PyErr {
    let message = e.to_string();
    match e {
        EvolveError::Settings(_) | EvolveError::FitnessCount { .. } => {
            PyValueError::new_err(message)
        }
        EvolveError::Creature(_) | EvolveError::NothingToEvolve { .. } => {
            CreatureError::new_err(message)
        }
        EvolveError::Store(_) => StoreError::new_err(message),
        EvolveError::OutOfTurn(_) => PyRuntimeError::new_err(message),
        EvolveError::Threads { .. } => PyRuntimeError::new_err(message),
        _ => EvolutionError::new_err(message),
    }
}

/// The exception for a store error.
pub fn store_error(e: sinew_store::StoreError) -> PyErr {
    StoreError::new_err(e.to_string())
}
