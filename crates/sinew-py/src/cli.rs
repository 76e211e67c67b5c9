//! `python -m sinew`: the `sinew` command line, hosted in Python, with
//! `evolve --ray ADDRESS [--ray-actors N]` evaluating generations on a Ray
//! cluster through a Python evaluator.

use std::ffi::OsString;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use sinew_cli::embed::{self, EvolveHost, HostOption};
use sinew_core::Task;
use sinew_evolve::{EvolveError, EvolveSettings, Grounds, PopulationEvaluator};

/// The host: the options it adds and the Python factory that makes a Ray evaluator.
struct PythonHost {
    factory: Option<Py<PyAny>>,
}

impl EvolveHost for PythonHost {
    fn program_name(&self) -> &'static str {
        "python -m sinew"
    }

    fn options(&self) -> Vec<HostOption> {
        if self.factory.is_none() {
            return Vec::new();
        }
        vec![
            HostOption {
                long: "ray",
                value_name: "ADDRESS",
                help: "Evaluate on a Ray cluster: `auto` (the cluster `ray start` made on this machine), `local` (start one here), or HEAD_IP:6379. The run is bit-identical to one without --ray.",
            },
            HostOption {
                long: "ray-actors",
                value_name: "N",
                help: "Ray actors evaluating sub-batches of each generation (default: one per CPU of the cluster).",
            },
        ]
    }

    fn evaluator(
        &mut self,
        values: &[(String, String)],
    ) -> Result<Option<Box<dyn PopulationEvaluator>>, String> {
        let Some(factory) = &self.factory else {
            return Ok(None);
        };
        if !values.iter().any(|(k, _)| k == "ray") {
            if values.iter().any(|(k, _)| k == "ray-actors") {
                return Err("--ray-actors needs --ray ADDRESS".to_owned());
            }
            return Ok(None);
        }
        Python::attach(|py| {
            let options = PyDict::new(py);
            for (k, v) in values {
                options
                    .set_item(k.replace('-', "_"), v)
                    .map_err(|e| e.to_string())?;
            }
            let object = factory
                .call1(py, (options,))
                .map_err(|e| python_message(py, &e))?;
            Ok(Some(
                Box::new(PythonEvaluator { object }) as Box<dyn PopulationEvaluator>
            ))
        })
    }
}

/// A Python object with `begin(creature_text, settings_json)` and
/// `evaluate(programs) -> list[float]`, called with the GIL held.
struct PythonEvaluator {
    object: Py<PyAny>,
}

fn python_message(py: Python<'_>, e: &PyErr) -> String {
    let kind = e
        .get_type(py)
        .name()
        .map_or_else(|_| "Exception".to_owned(), |n| n.to_string());
    format!("{kind}: {}", e.value(py))
}

impl PopulationEvaluator for PythonEvaluator {
    fn begin(&mut self, creature_text: &str, settings: &EvolveSettings) -> Result<(), EvolveError> {
        let settings_json = serde_json::to_string(settings)
            .map_err(|e| EvolveError::Evaluator(format!("could not encode settings: {e}")))?;
        Python::attach(|py| {
            self.object
                .call_method1(py, "begin", (creature_text, settings_json))
                .map(|_| ())
                .map_err(|e| EvolveError::Evaluator(python_message(py, &e)))
        })
    }

    fn evaluate(
        &mut self,
        _grounds: &Grounds,
        _task: &dyn Task,
        programs: &[Vec<u32>],
    ) -> Result<Vec<f64>, EvolveError> {
        Python::attach(|py| {
            let result = self
                .object
                .call_method1(py, "evaluate", (programs.to_vec(),))
                .map_err(|e| EvolveError::Evaluator(python_message(py, &e)))?;
            let fitness: Vec<f64> = result.extract(py).map_err(|e| {
                EvolveError::Evaluator(format!(
                    "the evaluator did not return a list of floats: {}",
                    python_message(py, &e)
                ))
            })?;
            if fitness.len() == programs.len() {
                Ok(fitness)
            } else {
                Err(EvolveError::Evaluator(format!(
                    "the evaluator returned {} fitness values for {} programs",
                    fitness.len(),
                    programs.len()
                )))
            }
        })
    }
}

/// Runs the `sinew` command line with `argv` (without the program name)
/// and returns its exit code; output and messages go to stdout and stderr
/// as the binary's do. `ray_factory`, if given, adds `evolve --ray` and is
/// called with the ray options (a dict) to make the evaluator.
#[pyfunction]
#[pyo3(signature = (argv, ray_factory = None))]
pub fn cli_main(py: Python<'_>, argv: Vec<String>, ray_factory: Option<Py<PyAny>>) -> u8 {
    let mut full: Vec<OsString> = vec![OsString::from("sinew")];
    full.extend(argv.into_iter().map(OsString::from));
    let mut host = PythonHost {
        factory: ray_factory,
    };
    py.detach(move || embed::main(full, Some(&mut host)))
}
