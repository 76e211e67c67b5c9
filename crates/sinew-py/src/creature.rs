//! `sinew.Creature`: a validated creature and the text it was read from.

use std::path::PathBuf;
use std::sync::Arc;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use sinew_core::{Creature, OpcodeTable};

use crate::errors::{About, problems_error};

/// A creature: particles, bones, joints, springs, torsion springs and claws
/// (see docs/creature-format.md). Immutable; pickles as its TOML text.
#[pyclass(module = "sinew", name = "Creature", frozen)]
pub struct PyCreature {
    pub creature: Arc<Creature>,
    pub text: String,
    pub label: String,
}

impl PyCreature {
    fn build(creature: Creature, text: String, label: String) -> Self {
        Self {
            creature: Arc::new(creature),
            text,
            label,
        }
    }
}

#[pymethods]
impl PyCreature {
    /// Reads and validates a creature file (TOML). Raises `CreatureError`
    /// with the message, file, line and column `sinew check` gives.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        let label = path.display().to_string();
        let (creature, text) = sinew_frontend::load_creature(&path)
            .map_err(|p| problems_error(About::Creature, &p))?;
        Ok(Self::build(creature, text, label))
    }

    /// Validates creature text (TOML); `name` labels error messages as a file name would.
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>".to_owned()))]
    fn from_toml(text: &str, name: String) -> PyResult<Self> {
        let (creature, text) = sinew_frontend::creature_from_bytes(&name, text.as_bytes())
            .map_err(|p| problems_error(About::Creature, &p))?;
        Ok(Self::build(creature, text, name))
    }

    /// The creature's name (from its file).
    #[getter]
    fn name(&self) -> &str {
        self.creature.name()
    }

    /// The number of op-codes its programs may use (`sinew check` lists them).
    #[getter]
    fn opcode_count(&self) -> u32 {
        self.creature.opcode_count()
    }

    /// The op-code table: `(op-code, meaning)` pairs, as `sinew check` lists them.
    #[getter]
    fn opcodes(&self) -> Vec<(u32, String)> {
        OpcodeTable::new(&self.creature)
            .entries()
            .map(|(code, text)| (code, text.to_owned()))
            .collect()
    }

    /// The TOML text it was read from.
    #[getter]
    fn toml(&self) -> &str {
        &self.text
    }

    /// Particle names, in file order (the second axis of `trace` positions).
    #[getter]
    fn particle_names(&self) -> Vec<String> {
        self.creature
            .particles()
            .iter()
            .map(|p| p.name.clone())
            .collect()
    }

    /// Total mass, kg.
    #[getter]
    fn mass(&self) -> f64 {
        self.creature.total_mass()
    }

    /// Body length, m, as docs/evolution.md defines it.
    #[getter]
    fn body_length(&self) -> f64 {
        self.creature.body_length()
    }

    /// Counts of each part: particles, bones, joints, springs, torsion_springs, claws.
    #[getter]
    fn parts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = &self.creature;
        let d = PyDict::new(py);
        d.set_item("particles", c.particles().len())?;
        d.set_item("bones", c.bones().len())?;
        d.set_item("joints", c.joints().len())?;
        d.set_item("springs", c.springs().len())?;
        d.set_item("torsion_springs", c.torsion_springs().len())?;
        d.set_item("claws", c.claws().len())?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "Creature(name={:?}, particles={}, opcode_count={})",
            self.creature.name(),
            self.creature.particles().len(),
            self.creature.opcode_count()
        )
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.text == other.text
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let from_toml = py.get_type::<Self>().getattr("from_toml")?;
        let args = PyTuple::new(py, [self.text.clone(), self.label.clone()])?;
        PyTuple::new(py, [from_toml.into_any(), args.into_any()])
    }
}
