//! `sinew.Program`: a brain, a list of op-codes played looped or once.

use std::path::PathBuf;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use sinew_core::Program;

use crate::creature::PyCreature;
use crate::errors::{About, problems_error};

/// A program: op-codes (integers, one every 1/200 s by default) and whether
/// they loop (walking, climbing) or play once (jumping). See docs/programs.md.
#[pyclass(module = "sinew", name = "Program", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyProgram {
    pub program: Program,
}

#[pymethods]
impl PyProgram {
    /// A program from op-codes (each >= 0); `loop=False` plays it once.
    #[new]
    #[pyo3(signature = (opcodes, r#loop = true))]
    fn new(opcodes: Vec<i64>, r#loop: bool) -> PyResult<Self> {
        let opcodes = opcodes
            .into_iter()
            .enumerate()
            .map(|(i, op)| {
                u32::try_from(op).map_err(|_| {
                    PyValueError::new_err(format!(
                        "op-code {i} is {op}, but op-codes are integers from 0 to {}",
                        u32::MAX
                    ))
                })
            })
            .collect::<PyResult<Vec<u32>>>()?;
        Ok(Self {
            program: Program::new(opcodes, r#loop),
        })
    }

    /// Reads a program file (JSON), as `sinew run --program` does; raises
    /// `ProgramError` with the file, line and column of a mistake.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        let program =
            sinew_frontend::load_program(&path).map_err(|p| problems_error(About::Program, &p))?;
        Ok(Self { program })
    }

    /// Reads program JSON text (`{"opcodes": [...], "loop": true}`).
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>".to_owned()))]
    fn from_json(text: &str, name: String) -> PyResult<Self> {
        let program = sinew_frontend::program_from_bytes(&name, text.as_bytes().to_vec())
            .map_err(|p| problems_error(About::Program, &p))?;
        Ok(Self { program })
    }

    /// A random program for `creature`, as `sinew program random` makes it:
    /// `length` op-codes, a share `nothing_ratio` of them "nothing"; the same
    /// seed gives the same program.
    #[staticmethod]
    #[pyo3(signature = (creature, seed = 0, length = 20, nothing_ratio = 1.0 / 3.0, r#loop = true))]
    fn random(
        creature: &PyCreature,
        seed: u64,
        length: usize,
        nothing_ratio: f64,
        r#loop: bool,
    ) -> PyResult<Self> {
        let program = sinew_frontend::random_program(
            &creature.creature,
            length,
            seed,
            nothing_ratio,
            r#loop,
            sinew_frontend::Names::Keywords,
        )
        .map_err(|p| problems_error(About::Settings, &p))?;
        Ok(Self { program })
    }

    /// The op-codes.
    #[getter]
    fn opcodes(&self) -> Vec<u32> {
        self.program.opcodes.clone()
    }

    /// `True` if the program loops.
    #[getter]
    fn r#loop(&self) -> bool {
        self.program.looped
    }

    /// The JSON text `sinew run --program` reads.
    fn to_json(&self) -> String {
        self.program.to_json()
    }

    /// Writes the program to a JSON file.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        std::fs::write(&path, self.program.to_json() + "\n").map_err(|e| {
            pyo3::exceptions::PyOSError::new_err(format!(
                "could not write `{}`: {e}",
                path.display()
            ))
        })
    }

    fn __len__(&self) -> usize {
        self.program.len()
    }

    fn __repr__(&self) -> String {
        let shown: Vec<String> = self
            .program
            .opcodes
            .iter()
            .take(8)
            .map(u32::to_string)
            .collect();
        let more = if self.program.len() > 8 { ", ..." } else { "" };
        format!(
            "Program([{}{more}], loop={}) # {} op-codes",
            shown.join(", "),
            if self.program.looped { "True" } else { "False" },
            self.program.len()
        )
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let cls = py.get_type::<Self>();
        let args = (self.program.opcodes.clone(), self.program.looped).into_pyobject(py)?;
        PyTuple::new(py, [cls.into_any(), args.into_any()])
    }
}
