//! Op-code decoding: the table that maps each integer op-code to a command for one actuator.
//!
//! The table is built from the creature, so that later op-code kinds (sensor
//! conditions, new actuators) extend it without touching playback. Numbering,
//! zero-based, in file order: each spring takes three op-codes (contract,
//! relax, stretch), then each torsion spring three (same order), then each
//! claw two (grip, release). Every integer at or above the table's length is a
//! "nothing" op-code.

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

const MUSCLE_ORDER: [MuscleState; 3] = [
    MuscleState::Contracted,
    MuscleState::Relaxed,
    MuscleState::Stretched,
];

/// The op-code table of one creature: `table.decode(op)` gives the op-code's action.
#[derive(Clone, Debug, PartialEq)]
pub struct OpcodeTable {
    actions: Vec<Action>,
    labels: Vec<String>,
}

impl OpcodeTable {
    /// Builds the table for a creature.
    #[must_use]
    pub fn new(creature: &Creature) -> Self {
        let mut actions = Vec::new();
        let mut labels = Vec::new();
        for (index, s) in creature.springs().iter().enumerate() {
            for state in MUSCLE_ORDER {
                actions.push(Action::Spring { index, state });
                labels.push(format!("spring {}: {}", s.name, state.verb()));
            }
        }
        for (index, t) in creature.torsion_springs().iter().enumerate() {
            for state in MUSCLE_ORDER {
                actions.push(Action::TorsionSpring { index, state });
                labels.push(format!("torsion spring {}: {}", t.name, state.verb()));
            }
        }
        for (index, c) in creature.claws().iter().enumerate() {
            for (command, verb) in [
                (ClawCommand::Grip, "grip"),
                (ClawCommand::Release, "release"),
            ] {
                actions.push(Action::Claw { index, command });
                labels.push(format!("claw {}: {verb}", c.name));
            }
        }
        Self { actions, labels }
    }

    /// Number of valid op-codes `N`; every op-code `>= N` is "nothing".
    #[must_use]
    pub fn len(&self) -> u32 {
        u32::try_from(self.actions.len()).unwrap_or(u32::MAX)
    }

    /// `true` when the creature has no actuators (every op-code is "nothing").
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.actions.is_empty()
    }

    /// The action of an op-code, or `None` for "nothing".
    #[must_use]
    pub fn decode(&self, opcode: u32) -> Option<Action> {
        self.actions.get(opcode as usize).copied()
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
