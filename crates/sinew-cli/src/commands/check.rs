//! `sinew check`: validate a creature file and summarise it.

use std::path::Path;

use serde::Serialize;
use sinew_core::OpcodeTable;

use super::{json_line, print_out};
use crate::error::CliResult;
use crate::input::load_creature;

#[derive(Serialize)]
struct Summary<'a> {
    name: &'a str,
    particles: usize,
    bones: usize,
    joints: usize,
    springs: usize,
    torsion_springs: usize,
    claws: usize,
    segments: usize,
    /// Each terrain feature in words, in file order.
    terrain: Vec<String>,
    /// Senses (each gives two conditional op-codes); 0 for a blind creature.
    senses: usize,
    /// The particles whose touch the program senses.
    touch: Vec<&'a str>,
    /// Actuator op-codes; the conditional ones follow them.
    actuator_opcodes: u32,
    opcodes: u32,
    total_mass: f64,
    body_length: f64,
    physics_hz: u32,
    opcode_hz: u32,
    iterations: u32,
    /// What is valid but probably not what the author meant, each a sentence.
    warnings: Vec<String>,
}

/// What is valid but probably not meant: no muscles, or a joint whose range
/// does not hold the starting pose (the first step snaps it into range).
fn warnings(creature: &sinew_core::Creature, table: &OpcodeTable) -> Vec<String> {
    let mut out = Vec::new();
    if table.actuator_count() == 0 {
        out.push(
            "no springs, torsion springs or claws: every op-code is \"nothing\", so no program \
             can move the body and `sinew evolve` refuses it; add a [[spring]] across a joint \
             (docs/creature-format.md)"
                .to_owned(),
        );
    }
    let particles = creature.particles();
    for (i, joint) in creature.joints().iter().enumerate() {
        let [a, b, c] = joint.particles.map(|p| particles[p].position);
        let bend = sinew_core::creature::bend_angle(a, b, c);
        if bend < joint.min_angle || bend > joint.max_angle {
            let name = |p: usize| particles[joint.particles[p]].name.as_str();
            out.push(format!(
                "[[joint]] number {} (at `{}`) starts bent {:.1}°, outside its range \
                 {:.1}..{:.1}°: the first step snaps it into range, a jolt the body starts with; \
                 draw `{}` so that the bend is inside the range, or widen the range",
                i + 1,
                name(1),
                bend.to_degrees(),
                joint.min_angle.to_degrees(),
                joint.max_angle.to_degrees(),
                name(1),
            ));
        }
    }
    out
}

pub fn run(path: &Path, json: bool) -> CliResult {
    let (creature, _) = load_creature(path)?;
    let table = OpcodeTable::new(&creature);
    let s = creature.simulation();
    let summary = Summary {
        name: creature.name(),
        particles: creature.particles().len(),
        bones: creature.bones().len(),
        joints: creature.joints().len(),
        springs: creature.springs().len(),
        torsion_springs: creature.torsion_springs().len(),
        claws: creature.claws().len(),
        segments: creature.world().segments.len(),
        terrain: creature
            .world()
            .terrain
            .iter()
            .map(sinew_core::terrain::TerrainFeature::describe)
            .collect(),
        senses: creature.sense_count(),
        touch: creature.senses().map_or_else(Vec::new, |s| {
            s.touch
                .iter()
                .map(|&i| creature.particles()[i].name.as_str())
                .collect()
        }),
        actuator_opcodes: table.actuator_count(),
        opcodes: table.len(),
        total_mass: creature.total_mass(),
        body_length: creature.body_length(),
        physics_hz: s.physics_hz,
        opcode_hz: s.opcode_hz,
        iterations: s.iterations,
        warnings: warnings(&creature, &table),
    };
    for warning in &summary.warnings {
        eprintln!("warning: {}: {warning}", path.display());
    }
    if json {
        return print_out(&json_line(&summary)?);
    }
    let senses = match creature.senses() {
        None => {
            "  blind: no [senses] (the program cannot react to touch or joint angles)\n".to_owned()
        }
        Some(_) => format!(
            "  {} senses (touch: {}): {} conditional op-codes after the {} actuator op-codes\n",
            summary.senses,
            if summary.touch.is_empty() {
                "none".to_owned()
            } else {
                summary.touch.join(", ")
            },
            summary.opcodes - summary.actuator_opcodes,
            summary.actuator_opcodes
        ),
    };
    let terrain: String = summary
        .terrain
        .iter()
        .map(|t| format!("  terrain: {t}\n"))
        .collect();
    let mut out = format!(
        "{}: ok\n  {} particles, {} bones, {} joints, {} springs, {} torsion springs, {} claws, {} segments\n{terrain}  mass {:.3} kg, body length {:.3} m\n  physics {} Hz, op-codes {} Hz, {} relaxation passes\n{senses}  {} valid op-codes:\n",
        summary.name,
        summary.particles,
        summary.bones,
        summary.joints,
        summary.springs,
        summary.torsion_springs,
        summary.claws,
        summary.segments,
        summary.total_mass,
        summary.body_length,
        summary.physics_hz,
        summary.opcode_hz,
        summary.iterations,
        summary.opcodes,
    );
    for line in table.to_string().lines() {
        out.push_str("    ");
        out.push_str(line);
        out.push('\n');
    }
    print_out(&out)
}
