//! `sinew.Evolution`: the genetic algorithm driven by `ask()` and `tell()`,
//! recorded in the run store exactly as `sinew evolve` records it.

use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard};

use numpy::PyArray1;
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sinew_evolve::Driver;
use sinew_store::{RunId, Store};

use crate::creature::PyCreature;
use crate::errors::{evolve_error, store_error};
use crate::play::{PyTaskEvaluator, json_to_py};
use crate::program::PyProgram;
use crate::settings::{evolve_settings, settings_args};

/// An evolution run, one generation at a time: `ask()` gives the programs
/// of the current generation, `tell(fitness)` takes one fitness per program
/// (higher is better; NaN or infinite counts as unstable), records the
/// generation with a checkpoint in the store and breeds the next one.
///
/// With `sinew.evaluate` (or `evaluate()` here) as the fitness, the run is
/// the run `sinew evolve` makes with the same settings and seed, bit for bit;
/// any other fitness works too. Every keyword of `sinew evolve` is a keyword
/// here, by the same name and default. `store=None` keeps the run in
/// memory; with a path it is recorded there, where `sinew runs list`,
/// `sinew serve` and `sinew evolve --resume` find it.
#[pyclass(module = "sinew", name = "Evolution", frozen)]
pub struct PyEvolution {
    driver: Mutex<Driver<Store>>,
    evaluator: PyTaskEvaluator,
    store_path: Option<PathBuf>,
}

fn open_store(store: Option<&PathBuf>) -> PyResult<Store> {
    match store {
        Some(path) => Store::open(path).map_err(store_error),
        None => Store::in_memory().map_err(store_error),
    }
}

impl PyEvolution {
    fn lock(&self) -> PyResult<MutexGuard<'_, Driver<Store>>> {
        self.driver
            .lock()
            .map_err(|_| PyRuntimeError::new_err("the run was poisoned by an earlier failure"))
    }

    fn build(driver: Driver<Store>, store_path: Option<PathBuf>) -> Self {
        let evaluator = PyTaskEvaluator::from_grounds(
            driver.grounds().clone(),
            driver.creature_text().to_owned(),
            driver.settings().clone(),
        );
        Self {
            driver: Mutex::new(driver),
            evaluator,
            store_path,
        }
    }
}

#[pymethods]
impl PyEvolution {
    /// Starts a new run on `creature` (a `Creature`) with the settings the
    /// keywords give (see `sinew evolve --help`; e.g. `task="walk"`,
    /// `population=480`, `generations=50`, `seed=1`, `max_tilt=60` or
    /// `"off"`, `config="run.toml"`), recorded in `store` (a path, or None
    /// for memory).
    #[new]
    #[pyo3(signature = (creature, store = None, **settings))]
    fn new(
        py: Python<'_>,
        creature: &PyCreature,
        store: Option<PathBuf>,
        settings: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let args = settings_args(settings, sinew_evolve::OptionScope::Machine, "Evolution")?;
        let settings = evolve_settings(&args)?;
        let text = creature.text.clone();
        let path = store.clone();
        let driver = py.detach(move || {
            let store = open_store(path.as_ref())?;
            Driver::start(store, &text, &settings).map_err(evolve_error)
        })?;
        Ok(Self::build(driver, store))
    }

    /// Continues stored run `run_id` of `store` (for instance one that
    /// `sinew evolve` started and Ctrl-C stopped) from its last checkpoint,
    /// with its stored settings; `threads` only changes the speed.
    #[staticmethod]
    #[pyo3(signature = (run_id, store, threads = None))]
    fn resume(
        py: Python<'_>,
        run_id: i64,
        store: PathBuf,
        threads: Option<usize>,
    ) -> PyResult<Self> {
        let path = store.clone();
        let driver = py.detach(move || {
            let store = open_store(Some(&path))?;
            Driver::resume(store, RunId(run_id), threads).map_err(evolve_error)
        })?;
        Ok(Self::build(driver, Some(store)))
    }

    /// The programs of the current generation, to evaluate and `tell` in this order.
    fn ask(&self) -> PyResult<Vec<PyProgram>> {
        let mut driver = self.lock()?;
        let looped = driver.task().looped();
        let programs = driver.ask().map_err(evolve_error)?;
        Ok(programs
            .iter()
            .map(|ops| PyProgram {
                program: sinew_core::Program::new(ops.clone(), looped),
            })
            .collect())
    }

    /// Takes one fitness per program of `ask()` (a sequence or array of
    /// floats), records the generation and breeds the next. Returns the
    /// generation's statistics (a dict, as in `history`).
    fn tell<'py>(
        &self,
        py: Python<'py>,
        fitness: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let values: Vec<f64> = fitness.extract().map_err(|_| {
            PyTypeError::new_err("fitness must be a sequence of numbers, one per program of ask()")
        })?;
        let mut guard = self.lock()?;
        let driver: &mut Driver<Store> = &mut guard;
        let told = py.detach(|| driver.tell(&values)).map_err(evolve_error)?;
        let record = driver
            .store()
            .generation(driver.run_id(), told.stats.generation)
            .map_err(store_error)?;
        let json = serde_json::to_value(&record.stats)
            .map_err(|e| PyRuntimeError::new_err(format!("could not encode: {e}")))?;
        json_to_py(py, &json)
    }

    /// The fitness of `programs` for this run's task (its stored settings),
    /// as `sinew evolve` computes it: pass `ask()`'s programs and give the
    /// result to `tell`.
    #[pyo3(signature = (programs, threads = None))]
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        programs: &Bound<'py, PyAny>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let threads = match threads {
            Some(t) => t,
            None => self.lock()?.settings().threads,
        };
        let lists = crate::play::opcode_lists(programs)?;
        let fitness = self.evaluator.evaluate_lists(py, lists, threads)?;
        Ok(PyArray1::from_vec(py, fitness))
    }

    /// Runs the remaining generations with `evaluate()` and returns `self`.
    fn run(slf: Bound<'_, Self>) -> PyResult<Bound<'_, Self>> {
        let py = slf.py();
        let this = slf.get();
        loop {
            if this.lock()?.is_finished() {
                break;
            }
            // As `sinew evolve`: a program scored the generation before is not played again.
            let to_score = {
                let mut driver = this.lock()?;
                driver.ask().map_err(evolve_error)?;
                driver.unscored()
            };
            let threads = this.lock()?.settings().threads;
            let scored = this.evaluator.evaluate_lists(py, to_score, threads)?;
            let mut guard = this.lock()?;
            let driver: &mut Driver<Store> = &mut guard;
            let fitness = driver.with_known(scored).map_err(evolve_error)?;
            py.detach(|| driver.tell(&fitness)).map_err(evolve_error)?;
            drop(guard);
            py.check_signals()?;
        }
        Ok(slf)
    }

    /// Marks the run interrupted (if it has not finished), so that
    /// `Evolution.resume` or `sinew evolve --resume` can continue it.
    fn interrupt(&self) -> PyResult<()> {
        self.lock()?.interrupt().map_err(evolve_error)
    }

    /// `True` once the last generation has been told.
    #[getter]
    fn done(&self) -> PyResult<bool> {
        Ok(self.lock()?.is_finished())
    }

    /// The number of the generation `ask()` gives (0 is the random one).
    #[getter]
    fn generation(&self) -> PyResult<u32> {
        Ok(self.lock()?.generation())
    }

    /// The fitness already known of each program `ask()` gives, in order:
    /// a float for a program the generation before scored (an elite, or a
    /// copy left unchanged), `None` for one to evaluate. Fitness is a pure
    /// function of the program, so you may pass these values back to
    /// `tell` instead of evaluating those programs again; they are not
    /// counted in `evaluations`.
    #[getter]
    fn known(&self) -> PyResult<Vec<Option<f64>>> {
        Ok(self.lock()?.known_fitness())
    }

    /// Fitness evaluations so far: programs scored, not counting those
    /// whose fitness was already `known`.
    #[getter]
    fn evaluations(&self) -> PyResult<u64> {
        Ok(self.lock()?.evaluations())
    }

    /// The run's id in the store.
    #[getter]
    fn run_id(&self) -> PyResult<i64> {
        Ok(self.lock()?.run_id().0)
    }

    /// The store's path, or None for a run kept in memory.
    #[getter]
    fn store(&self) -> Option<PathBuf> {
        self.store_path.clone()
    }

    /// The task's name.
    #[getter]
    fn task(&self) -> PyResult<&'static str> {
        Ok(self.lock()?.task().name())
    }

    /// The run's settings, resolved, as stored (JSON text).
    #[getter]
    fn settings_json(&self) -> PyResult<String> {
        serde_json::to_string(self.lock()?.settings())
            .map_err(|e| PyRuntimeError::new_err(format!("could not encode settings: {e}")))
    }

    /// The run's settings, resolved, as a dict.
    #[getter]
    fn settings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let json = serde_json::to_value(self.lock()?.settings())
            .map_err(|e| PyRuntimeError::new_err(format!("could not encode settings: {e}")))?;
        json_to_py(py, &json)
    }

    /// The creature's TOML text, as stored with the run.
    #[getter]
    fn creature_toml(&self) -> PyResult<String> {
        Ok(self.lock()?.creature_text().to_owned())
    }

    /// Every recorded generation's statistics (list of dicts: generation,
    /// best, mean, median, worst, std_dev, mean_length, diversity,
    /// evaluations, non_finite, wall_seconds), as `sinew evolve --json`
    /// prints them.
    #[getter]
    fn history<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let outcome = self.lock()?.outcome().map_err(evolve_error)?;
        let entries: Vec<_> = outcome.history.iter().map(|g| &g.stats).collect();
        let json = serde_json::to_value(entries)
            .map_err(|e| PyRuntimeError::new_err(format!("could not encode: {e}")))?;
        json_to_py(py, &json)
    }

    /// The best program of any recorded generation (None before the first `tell`).
    #[getter]
    fn best_program(&self) -> PyResult<Option<PyProgram>> {
        let outcome = self.lock()?.outcome().map_err(evolve_error)?;
        Ok((!outcome.history.is_empty()).then_some(PyProgram {
            program: outcome.best_program,
        }))
    }

    /// Its fitness (None before the first `tell`).
    #[getter]
    fn best_fitness(&self) -> PyResult<Option<f64>> {
        let outcome = self.lock()?.outcome().map_err(evolve_error)?;
        Ok((!outcome.history.is_empty()).then_some(outcome.best_fitness))
    }

    fn __repr__(&self) -> PyResult<String> {
        let d = self.lock()?;
        Ok(format!(
            "Evolution(run_id={}, task={:?}, generation={}, done={})",
            d.run_id().0,
            d.task().name(),
            d.generation(),
            if d.is_finished() { "True" } else { "False" }
        ))
    }

    fn __reduce__(&self) -> PyResult<()> {
        Err(PyValueError::new_err(
            "an Evolution holds an open run store and cannot be pickled; send its creature and settings_json (a TaskEvaluator) to workers instead, or resume it by run_id and store",
        ))
    }
}
