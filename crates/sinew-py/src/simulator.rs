//! `sinew.Simulator`: one creature's physics under direct control, for the
//! Gymnasium environment (`sinew.gym`): set every actuator, advance one
//! op-code period, read the state.

use std::sync::{Arc, Mutex, MutexGuard};

use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use sinew_core::{Action, ClawCommand, Creature, MuscleState, Simulation};

use crate::creature::PyCreature;

/// The physics of one creature, driven directly: `set_actuators` then
/// `advance`. The same calls give the same bits on every run.
#[pyclass(module = "sinew", name = "Simulator", frozen)]
pub struct PySimulator {
    creature: Arc<Creature>,
    simulation: Mutex<Simulation>,
}

fn state(code: i64, what: &str, i: usize) -> PyResult<MuscleState> {
    match code {
        0 => Ok(MuscleState::Contracted),
        1 => Ok(MuscleState::Relaxed),
        2 => Ok(MuscleState::Stretched),
        _ => Err(PyValueError::new_err(format!(
            "{what}[{i}] is {code}; a muscle state is 0 (contracted), 1 (relaxed) or 2 (stretched)"
        ))),
    }
}

impl PySimulator {
    fn lock(&self) -> PyResult<MutexGuard<'_, Simulation>> {
        self.simulation
            .lock()
            .map_err(|_| PyRuntimeError::new_err("the simulator was poisoned"))
    }
}

#[pymethods]
impl PySimulator {
    /// A simulator of `creature` at its starting pose, every muscle relaxed.
    #[new]
    fn new(creature: &PyCreature) -> Self {
        Self {
            creature: Arc::clone(&creature.creature),
            simulation: Mutex::new(Simulation::new(&creature.creature)),
        }
    }

    /// Back to the starting pose.
    fn reset(&self) -> PyResult<()> {
        self.lock()?.reset();
        Ok(())
    }

    /// Sets every actuator: a state per spring and per torsion spring (0
    /// contracted, 1 relaxed, 2 stretched) and per claw (0 release, 1 grip),
    /// in file order.
    fn set_actuators(
        &self,
        springs: Vec<i64>,
        torsion_springs: Vec<i64>,
        claws: Vec<i64>,
    ) -> PyResult<()> {
        let c = &self.creature;
        let counts = [
            ("springs", springs.len(), c.springs().len()),
            (
                "torsion_springs",
                torsion_springs.len(),
                c.torsion_springs().len(),
            ),
            ("claws", claws.len(), c.claws().len()),
        ];
        for (what, got, want) in counts {
            if got != want {
                return Err(PyValueError::new_err(format!(
                    "{what} has {got} values but the creature has {want}"
                )));
            }
        }
        let mut actions = Vec::with_capacity(springs.len() + torsion_springs.len() + claws.len());
        for (index, &code) in springs.iter().enumerate() {
            actions.push(Action::Spring {
                index,
                state: state(code, "springs", index)?,
            });
        }
        for (index, &code) in torsion_springs.iter().enumerate() {
            actions.push(Action::TorsionSpring {
                index,
                state: state(code, "torsion_springs", index)?,
            });
        }
        for (index, &code) in claws.iter().enumerate() {
            let command = match code {
                0 => ClawCommand::Release,
                1 => ClawCommand::Grip,
                _ => {
                    return Err(PyValueError::new_err(format!(
                        "claws[{index}] is {code}; a claw is 0 (release) or 1 (grip)"
                    )));
                }
            };
            actions.push(Action::Claw { index, command });
        }
        let mut sim = self.lock()?;
        for a in actions {
            sim.apply(a);
        }
        Ok(())
    }

    /// Advances `steps` physics steps (default: one op-code period).
    #[pyo3(signature = (steps = None))]
    fn advance(&self, py: Python<'_>, steps: Option<u64>) -> PyResult<()> {
        let steps = steps.unwrap_or_else(|| u64::from(self.steps_per_opcode()));
        let mut guard = self.lock()?;
        let sim: &mut Simulation = &mut guard;
        py.detach(|| {
            for _ in 0..steps {
                sim.step();
            }
        });
        Ok(())
    }

    /// Physics steps per op-code period (physics_hz / opcode_hz).
    #[getter]
    fn steps_per_opcode(&self) -> u32 {
        let s = self.creature.simulation();
        (s.physics_hz / s.opcode_hz.max(1)).max(1)
    }

    /// The length of one op-code period, s (`steps_per_opcode / physics_hz`).
    #[getter]
    fn opcode_seconds(&self) -> f64 {
        f64::from(self.steps_per_opcode()) / f64::from(self.creature.simulation().physics_hz)
    }

    /// Simulated time, s.
    #[getter]
    fn time(&self) -> PyResult<f64> {
        Ok(self.lock()?.time())
    }

    /// `True` once the simulation has become unstable.
    #[getter]
    fn unstable(&self) -> PyResult<bool> {
        Ok(self.lock()?.is_unstable())
    }

    /// Particle positions, m: float64 array `[particles, 2]`.
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let flat: Vec<f64> = self
            .lock()?
            .positions()
            .iter()
            .flat_map(|p| [p.x, p.y])
            .collect();
        let n = flat.len() / 2;
        Ok(PyArray1::from_vec(py, flat).reshape([n, 2])?.into_any())
    }

    /// Particle velocities from the last step, m/s: float64 array `[particles, 2]`.
    fn velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let flat: Vec<f64> = self.lock()?.velocities().flat_map(|p| [p.x, p.y]).collect();
        let n = flat.len() / 2;
        Ok(PyArray1::from_vec(py, flat).reshape([n, 2])?.into_any())
    }

    /// The centre of mass, m: `(x, y)`.
    fn center_of_mass(&self) -> PyResult<(f64, f64)> {
        let c = self.lock()?.center_of_mass();
        Ok((c.x, c.y))
    }

    /// Each joint's bend, radians, in file order.
    fn joint_angles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let sim = self.lock()?;
        let angles: Vec<f64> = self
            .creature
            .joints()
            .iter()
            .map(|j| sim.bend(j.particles))
            .collect();
        Ok(PyArray1::from_vec(py, angles))
    }

    /// Per particle, `True` if it touched a surface (or a claw held it) in the last step.
    fn contacts(&self) -> PyResult<Vec<bool>> {
        Ok(self.lock()?.contacts().collect())
    }

    /// The state hash `sinew run` prints (FNV-1a over positions and states).
    #[getter]
    fn state_hash(&self) -> PyResult<u64> {
        Ok(self.lock()?.state_hash())
    }
}
