//! Playing programs: `run` (a report), `trace` (positions over time),
//! `evaluate` and `TaskEvaluator` (fitness of many programs on the lanes
//! and threads `sinew evolve` uses, with the GIL released).

use std::sync::{Arc, Mutex};

use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use sinew_core::{Creature, Playback, Program, Task, steps_for_seconds};
use sinew_evolve::{EvolveSettings, Grounds, thread_pool};
use sinew_frontend::Names;

use crate::creature::PyCreature;
use crate::errors::{About, evolve_error, problems_error};
use crate::program::PyProgram;
use crate::settings::{evolve_settings, settings_args};

/// Converts the JSON the command line prints into Python objects (dicts,
/// lists, floats), exactly: serde_json writes the shortest text that reads
/// back as the same f64, and Python's parser reads it back.
pub fn json_to_py<'py>(py: Python<'py>, value: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value)
        .map_err(|e| PyRuntimeError::new_err(format!("could not encode JSON: {e}")))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// Plays `program` on `creature` for `seconds` simulated seconds and returns
/// the report `sinew run --json` prints, as a dict with the same fields and
/// values. With `task`, the run is scored as that task scores it (its upright
/// gate, Froude limit, effort, speed target: the keywords `max_tilt`,
/// `max_froude`, `count_flight`, `effort`, `target_speed`) and the dict also
/// has `task` and `fitness`.
#[pyfunction]
#[pyo3(signature = (creature, program, seconds = 5.0, task = None, **scoring))]
pub fn run<'py>(
    py: Python<'py>,
    creature: &PyCreature,
    program: &PyProgram,
    seconds: f64,
    task: Option<String>,
    scoring: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let args = settings_args(scoring, sinew_evolve::OptionScope::Scoring, "run")?;
    let c = Arc::clone(&creature.creature);
    let p = program.program.clone();
    let scoring = args.options;
    let played = py
        .detach(move || {
            sinew_frontend::play(&c, &p, seconds, task.as_deref(), &scoring, Names::Keywords)
        })
        .map_err(|p| problems_error(About::Settings, &p))?;
    let json = serde_json::to_value(played.json())
        .map_err(|e| PyRuntimeError::new_err(format!("could not encode JSON: {e}")))?;
    json_to_py(py, &json)
}

/// Particle positions over time, as `sinew trace` writes them: a float64
/// array `[samples, particles, 2]` (x, y in m) and the times (s) of the
/// samples: the start, then every `every` physics steps, up to `seconds`
/// (fewer if the simulation becomes unstable).
#[pyfunction]
#[pyo3(signature = (creature, program, seconds = 5.0, every = 1))]
pub fn trace<'py>(
    py: Python<'py>,
    creature: &PyCreature,
    program: &PyProgram,
    seconds: f64,
    every: u64,
) -> PyResult<Bound<'py, PyTuple>> {
    let seconds = sinew_frontend::check_seconds(seconds, Names::Keywords)
        .map_err(|p| problems_error(About::Settings, &p))?;
    if every == 0 {
        return Err(PyValueError::new_err(
            "every must be at least 1 (1 = every physics step)",
        ));
    }
    let c = Arc::clone(&creature.creature);
    let p = program.program.clone();
    let (flat, times, n) = py.detach(move || trace_samples(&c, &p, seconds, every));
    let samples = times.len();
    let positions = PyArray1::from_vec(py, flat).reshape([samples, n, 2])?;
    let times = PyArray1::from_vec(py, times);
    PyTuple::new(py, [positions.into_any(), times.into_any()])
}

fn trace_samples(
    creature: &Creature,
    program: &Program,
    seconds: f64,
    every: u64,
) -> (Vec<f64>, Vec<f64>, usize) {
    let steps = steps_for_seconds(seconds, creature.simulation().physics_hz);
    let hz = f64::from(creature.simulation().physics_hz);
    let n = creature.particles().len();
    let mut playback = Playback::new(creature, program);
    let mut flat = Vec::new();
    let mut times = Vec::new();
    let sample = |playback: &Playback, flat: &mut Vec<f64>, times: &mut Vec<f64>| {
        times.push(playback.steps() as f64 / hz);
        for p in playback.simulation().positions() {
            flat.push(p.x);
            flat.push(p.y);
        }
    };
    sample(&playback, &mut flat, &mut times);
    for _ in 0..steps {
        playback.step();
        if playback.is_unstable() {
            break;
        }
        if playback.steps() % every == 0 {
            sample(&playback, &mut flat, &mut times);
        }
    }
    (flat, times, n)
}

/// Thread pools by thread count, built once: building a pool per call would
/// cost more than evaluating a small batch.
fn pool(threads: usize) -> PyResult<Arc<rayon::ThreadPool>> {
    static POOLS: Mutex<Vec<(usize, Arc<rayon::ThreadPool>)>> = Mutex::new(Vec::new());
    let mut pools = POOLS
        .lock()
        .map_err(|_| PyRuntimeError::new_err("the thread-pool cache was poisoned"))?;
    if let Some((_, p)) = pools.iter().find(|(t, _)| *t == threads) {
        return Ok(Arc::clone(p));
    }
    let p = Arc::new(thread_pool(threads).map_err(evolve_error)?);
    pools.push((threads, Arc::clone(&p)));
    Ok(p)
}

/// Op-code lists from a Python sequence of `Program`s or of integer lists.
pub fn opcode_lists(programs: &Bound<'_, PyAny>) -> PyResult<Vec<Vec<u32>>> {
    let mut out = Vec::new();
    for (i, item) in programs.try_iter()?.enumerate() {
        let item = item?;
        if let Ok(p) = item.cast::<PyProgram>() {
            out.push(p.get().program.opcodes.clone());
        } else {
            let ops: Vec<u32> = item.extract().map_err(|_| {
                PyTypeError::new_err(format!(
                    "programs[{i}] must be a sinew.Program or a list of op-codes (integers >= 0)"
                ))
            })?;
            out.push(ops);
        }
    }
    Ok(out)
}

/// A creature and a task, built once, that scores programs: what a Ray
/// actor holds. Pickles as the creature text and the resolved settings.
#[pyclass(module = "sinew", name = "TaskEvaluator", frozen)]
pub struct PyTaskEvaluator {
    grounds: Arc<Grounds>,
    creature_text: String,
    settings: EvolveSettings,
    task: Arc<dyn Task>,
}

impl PyTaskEvaluator {
    /// The evaluator of `creature` on the grounds of `settings` (its terrains, or its own world).
    ///
    /// # Errors
    /// `ValueError` if a terrain of `settings` is invalid or the creature starts inside it.
    pub fn from_parts(
        creature: &Creature,
        creature_text: String,
        settings: EvolveSettings,
    ) -> PyResult<Self> {
        let grounds =
            Grounds::new(creature, &settings).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(Self::from_grounds(grounds, creature_text, settings))
    }

    /// The evaluator of grounds already built (a run's).
    pub fn from_grounds(grounds: Grounds, creature_text: String, settings: EvolveSettings) -> Self {
        let task: Arc<dyn Task> = Arc::from(settings.build_task());
        Self {
            grounds: Arc::new(grounds),
            creature_text,
            settings,
            task,
        }
    }

    /// Fitness of each program, on `threads` threads, GIL released.
    pub fn evaluate_lists(
        &self,
        py: Python<'_>,
        programs: Vec<Vec<u32>>,
        threads: usize,
    ) -> PyResult<Vec<f64>> {
        let pool = pool(threads)?;
        let grounds = Arc::clone(&self.grounds);
        let task = Arc::clone(&self.task);
        Ok(py.detach(move || grounds.evaluate(&pool, task.as_ref(), &programs)))
    }
}

#[pymethods]
impl PyTaskEvaluator {
    /// An evaluator for `creature` and the task the keywords describe (`task`,
    /// `seconds`, `max_tilt`, `max_froude`, `count_flight`, `effort`,
    /// `target_speed`, `config`; defaults as `sinew evolve`).
    #[new]
    #[pyo3(signature = (creature, **settings))]
    fn new(creature: &PyCreature, settings: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let args = settings_args(settings, sinew_evolve::OptionScope::Task, "TaskEvaluator")?;
        let settings = evolve_settings(&args)?;
        Self::from_parts(
            &creature.creature,
            creature.text.clone(),
            settings.resolved(),
        )
    }

    /// An evaluator from a creature's TOML text and a run's stored settings
    /// (JSON, as `Evolution.settings_json` gives them).
    #[staticmethod]
    fn from_settings_json(creature_text: &str, settings_json: &str) -> PyResult<Self> {
        let (creature, text) =
            sinew_frontend::creature_from_bytes("<creature>", creature_text.as_bytes())
                .map_err(|p| problems_error(About::Creature, &p))?;
        let settings = EvolveSettings::from_stored_json(settings_json)
            .map_err(|e| PyValueError::new_err(format!("settings_json is not valid: {e}")))?;
        settings
            .validate()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Self::from_parts(&creature, text, settings)
    }

    /// The fitness of each program (a sequence of `Program`s or op-code
    /// lists), in order, as a float64 array; `-inf` for a program that made
    /// the simulation unstable. `threads=0` uses every core.
    #[pyo3(signature = (programs, threads = 0))]
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        programs: &Bound<'py, PyAny>,
        threads: usize,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let lists = opcode_lists(programs)?;
        let fitness = self.evaluate_lists(py, lists, threads)?;
        Ok(PyArray1::from_vec(py, fitness))
    }

    /// The task's name (`walk`, `jump`, `climb`).
    #[getter]
    fn task(&self) -> &'static str {
        self.task.name()
    }

    /// The resolved settings, as JSON.
    #[getter]
    fn settings_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.settings)
            .map_err(|e| PyRuntimeError::new_err(format!("could not encode settings: {e}")))
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let ctor = py.get_type::<Self>().getattr("from_settings_json")?;
        let args = PyTuple::new(py, [self.creature_text.clone(), self.settings_json()?])?;
        PyTuple::new(py, [ctor.into_any(), args.into_any()])
    }
}

/// The fitness of each program in `programs` (a sequence of `Program`s or
/// op-code lists) for the task the keywords describe, as a float64 array,
/// computed on the parallel lanes and threads `sinew evolve` uses with the
/// GIL released. Same keywords and defaults as `sinew evolve`'s task flags.
#[pyfunction]
#[pyo3(signature = (creature, programs, threads = 0, **settings))]
pub fn evaluate<'py>(
    py: Python<'py>,
    creature: &PyCreature,
    programs: &Bound<'py, PyAny>,
    threads: usize,
    settings: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let args = settings_args(settings, sinew_evolve::OptionScope::Task, "evaluate")?;
    let settings = evolve_settings(&args)?;
    let evaluator =
        PyTaskEvaluator::from_parts(&creature.creature, creature.text.clone(), settings)?;
    let lists = opcode_lists(programs)?;
    let fitness = evaluator.evaluate_lists(py, lists, threads)?;
    Ok(PyArray1::from_vec(py, fitness))
}
