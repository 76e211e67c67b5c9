//! `sinew run`: play a program on a creature and report the measures.

use std::path::Path;

use serde::Serialize;
use sinew_core::{RunReport, play};

use super::{json_line, print_out};
use crate::error::CliResult;
use crate::input::{check_seconds, load_creature, load_program};

/// The JSON form of a run report (the state hash as a 16-digit hex string).
#[derive(Serialize)]
pub struct ReportJson {
    pub seconds: f64,
    pub steps: u64,
    pub opcodes_issued: u64,
    pub displacement: f64,
    pub max_height: f64,
    pub height_gain: f64,
    pub unstable: bool,
    pub unstable_at: Option<f64>,
    pub state_hash: String,
    pub final_center_of_mass: [f64; 2],
}

impl From<&RunReport> for ReportJson {
    fn from(r: &RunReport) -> Self {
        Self {
            seconds: r.seconds,
            steps: r.steps,
            opcodes_issued: r.opcodes_issued,
            displacement: r.displacement,
            max_height: r.max_height,
            height_gain: r.height_gain,
            unstable: r.unstable,
            unstable_at: r.unstable_at,
            state_hash: format!("{:016x}", r.state_hash),
            final_center_of_mass: [r.final_center_of_mass.x, r.final_center_of_mass.y],
        }
    }
}

pub fn run(creature: &Path, program: &Path, seconds: f64, json: bool) -> CliResult {
    let seconds = check_seconds(seconds)?;
    let (creature, _) = load_creature(creature)?;
    let program = load_program(program)?;
    let report = play(&creature, &program, seconds);
    if json {
        return print_out(&json_line(&ReportJson::from(&report))?);
    }
    let mut out = format!(
        "{}: {} s, {} steps, {} op-codes ({})\n  displacement {:+.4} m\n  peak height gain {:.4} m\n  state hash {:016x}\n",
        creature.name(),
        report.seconds,
        report.steps,
        report.opcodes_issued,
        if program.looped { "looped" } else { "once" },
        report.displacement,
        report.max_height,
        report.state_hash,
    );
    if let Some(t) = report.unstable_at {
        out.push_str(&format!(
            "  UNSTABLE: the simulation blew up at t = {t} s; the measures above are from the last stable step\n  hint: lower spring stiffness, raise masses, or add [simulation] iterations\n"
        ));
    }
    print_out(&out)
}
