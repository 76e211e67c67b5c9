//! Op-code decoding: the table that maps each integer op-code to a command for one actuator, or to a condition on a sense.
//!
//! The table is built from the creature. Numbering, zero-based, in file
//! order: each spring takes three op-codes (contract, relax, stretch), then
//! each torsion spring three (same order), then each claw two (grip,
//! release); then, for a creature with `[senses]`, each sense two
//! conditional op-codes ("if it holds", "if it does not"): the touch
//! particles in `touch` order, then the joints, then the torsion springs.
//! Every integer at or above the table's length is a "nothing" op-code.
//!
//! A conditional op-code does nothing itself: it makes the next
//! non-conditional op-code play only if its condition holds when that op-code
//! is issued (see `playback.rs` and `docs/programs.md`).

use core::fmt;

use crate::creature::Creature;

/// The natural length or angle a muscle is set to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum MuscleState {
    /// Shorter than rest: a spring at `contracted × rest length`, a torsion spring at its contracted angle.
    Contracted,
    /// At rest: the initial length or angle. Every muscle starts relaxed.
    #[default]
    Relaxed,
    /// Longer than rest: a spring at `stretched × rest length`, a torsion spring at its stretched angle.
    Stretched,
}

impl MuscleState {
    /// The word used in listings: `contract`, `relax` or `stretch`.
    #[must_use]
    pub fn verb(self) -> &'static str {
        match self {
            Self::Contracted => "contract",
            Self::Relaxed => "relax",
            Self::Stretched => "stretch",
        }
    }

    /// A small integer for hashing: 0, 1, 2.
    #[must_use]
    pub(crate) fn code(self) -> u64 {
        match self {
            Self::Contracted => 0,
            Self::Relaxed => 1,
            Self::Stretched => 2,
        }
    }
}

/// What a claw is told to do.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ClawCommand {
    /// Become sticky: anchor where it touches a surface.
    Grip,
    /// Stop being sticky and let go.
    Release,
}

/// The command one op-code carries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// Set spring `index` (file order) to a state.
    Spring {
        /// Index into [`Creature::springs`].
        index: usize,
        /// The new natural-length state.
        state: MuscleState,
    },
    /// Set torsion spring `index` (file order) to a state.
    TorsionSpring {
        /// Index into [`Creature::torsion_springs`].
        index: usize,
        /// The new natural-angle state.
        state: MuscleState,
    },
    /// Command claw `index` (file order).
    Claw {
        /// Index into [`Creature::claws`].
        index: usize,
        /// Grip or release.
        command: ClawCommand,
    },
}

/// Something a program can sense, read from the simulation at the moment an op-code is issued.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sense {
    /// Particle `particle` (file order) touches the ground, the terrain or a
    /// segment: a surface pushed it out in the last step, or a claw holds it
    /// ([`Simulation::contacts`](crate::Simulation::contacts)).
    Touch {
        /// Index into [`Creature::particles`].
        particle: usize,
    },
    /// Joint `index` (file order) is bent above the middle of its range:
    /// its bend exceeds `(min_angle + max_angle) / 2`.
    JointAbove {
        /// Index into [`Creature::joints`].
        index: usize,
    },
    /// Torsion spring `index` is bent above its relaxed (starting) angle.
    TorsionAbove {
        /// Index into [`Creature::torsion_springs`].
        index: usize,
    },
}

/// A conditional op-code: play the next op-code only if `sense` is `holds`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Condition {
    /// What is sensed.
    pub sense: Sense,
    /// `true`: "if the sense holds"; `false`: "if it does not".
    pub holds: bool,
}

/// What one op-code is: a command, a condition on the next one, or nothing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Decoded {
    /// Carry out a command.
    Act(Action),
    /// Play the next non-conditional op-code only if this holds (several in a row: all of them).
    If(Condition),
    /// Do nothing: every op-code past the table.
    Nothing,
}

const MUSCLE_ORDER: [MuscleState; 3] = [
    MuscleState::Contracted,
    MuscleState::Relaxed,
    MuscleState::Stretched,
];

/// The op-code table of one creature: `table.decode(op)` gives the op-code's action.
#[derive(Clone, Debug, PartialEq)]
pub struct OpcodeTable {
    entries: Vec<Decoded>,
    labels: Vec<String>,
    actuators: u32,
}

impl OpcodeTable {
    /// Builds the table for a creature.
    #[must_use]
    pub fn new(creature: &Creature) -> Self {
        let mut actions: Vec<Decoded> = Vec::new();
        let mut labels = Vec::new();
        for (index, s) in creature.springs().iter().enumerate() {
            for state in MUSCLE_ORDER {
                actions.push(Decoded::Act(Action::Spring { index, state }));
                labels.push(format!("spring {}: {}", s.name, state.verb()));
            }
        }
        for (index, t) in creature.torsion_springs().iter().enumerate() {
            for state in MUSCLE_ORDER {
                actions.push(Decoded::Act(Action::TorsionSpring { index, state }));
                labels.push(format!("torsion spring {}: {}", t.name, state.verb()));
            }
        }
        for (index, c) in creature.claws().iter().enumerate() {
            for (command, verb) in [
                (ClawCommand::Grip, "grip"),
                (ClawCommand::Release, "release"),
            ] {
                actions.push(Decoded::Act(Action::Claw { index, command }));
                labels.push(format!("claw {}: {verb}", c.name));
            }
        }
        let actuators = u32::try_from(actions.len()).unwrap_or(u32::MAX);
        if let Some(senses) = creature.senses() {
            let mut sense = |sense: Sense, yes: String, no: String| {
                for (holds, label) in [(true, yes), (false, no)] {
                    actions.push(Decoded::If(Condition { sense, holds }));
                    labels.push(label);
                }
            };
            let particle = |i: usize| &creature.particles()[i].name;
            for &p in &senses.touch {
                sense(
                    Sense::Touch { particle: p },
                    format!("if {} touches", particle(p)),
                    format!("if {} does not touch", particle(p)),
                );
            }
            if senses.joints {
                for (index, j) in creature.joints().iter().enumerate() {
                    let name = particle(j.particles[1]);
                    sense(
                        Sense::JointAbove { index },
                        format!("if joint {name} is bent above mid-range"),
                        format!("if joint {name} is not bent above mid-range"),
                    );
                }
            }
            if senses.torsion_springs {
                for (index, t) in creature.torsion_springs().iter().enumerate() {
                    sense(
                        Sense::TorsionAbove { index },
                        format!("if torsion spring {} is bent above rest", t.name),
                        format!("if torsion spring {} is not bent above rest", t.name),
                    );
                }
            }
        }
        Self {
            entries: actions,
            labels,
            actuators,
        }
    }

    /// Number of valid op-codes `N`; every op-code `>= N` is "nothing".
    #[must_use]
    pub fn len(&self) -> u32 {
        u32::try_from(self.entries.len()).unwrap_or(u32::MAX)
    }

    /// Number of actuator op-codes: the conditional ones (if any) are numbered from here.
    #[must_use]
    pub fn actuator_count(&self) -> u32 {
        self.actuators
    }

    /// `true` when the creature has no actuators and no senses (every op-code is "nothing").
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// What an op-code is: a command, a condition, or nothing.
    #[must_use]
    pub fn decode_any(&self, opcode: u32) -> Decoded {
        self.entries
            .get(opcode as usize)
            .copied()
            .unwrap_or(Decoded::Nothing)
    }

    /// The action of an op-code, or `None` for a conditional op-code or "nothing".
    #[must_use]
    pub fn decode(&self, opcode: u32) -> Option<Action> {
        match self.decode_any(opcode) {
            Decoded::Act(action) => Some(action),
            Decoded::If(_) | Decoded::Nothing => None,
        }
    }

    /// The condition of a conditional op-code, or `None` for any other.
    #[must_use]
    pub fn condition(&self, opcode: u32) -> Option<Condition> {
        match self.decode_any(opcode) {
            Decoded::If(c) => Some(c),
            Decoded::Act(_) | Decoded::Nothing => None,
        }
    }

    /// The op-code in words: `"spring belly: contract"`, or `"nothing"`.
    #[must_use]
    pub fn describe(&self, opcode: u32) -> &str {
        self.labels
            .get(opcode as usize)
            .map_or("nothing", String::as_str)
    }

    /// Every valid op-code with its description, in numbering order.
    pub fn entries(&self) -> impl Iterator<Item = (u32, &str)> {
        (0u32..).zip(self.labels.iter().map(String::as_str))
    }
}

impl fmt::Display for OpcodeTable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (op, label) in self.entries() {
            writeln!(f, "{op:>4}  {label}")?;
        }
        write!(f, ">={:>2}  nothing", self.len())
    }
}
