//! The op-code table in words and numbers: what each op-code decodes to,
//! how `sinew check` lists it, and the "nothing" past the table.

use sinew_core::{Action, ClawCommand, Creature, Decoded, MuscleState, OpcodeTable};

/// One spring, one torsion spring and one claw: 3 + 3 + 2 actuator op-codes.
const BODY: &str = r#"
name = "table"
[[particle]]
name = "a"
position = [0.0, 0.1]
[[particle]]
name = "b"
position = [0.2, 0.1]
[[particle]]
name = "c"
position = [0.4, 0.1]
[[bone]]
between = ["a", "b"]
[[bone]]
between = ["b", "c"]
[[spring]]
name = "belly"
between = ["a", "c"]
stiffness = 100.0
[[torsion_spring]]
name = "hinge"
particles = ["a", "b", "c"]
stiffness = 1.0
[[claw]]
name = "hook"
particle = "c"
"#;

#[test]
fn every_op_code_decodes_to_its_listed_action_and_past_the_table_is_nothing() {
    let table = OpcodeTable::new(&Creature::from_toml(BODY).expect("valid"));
    assert_eq!(table.len(), 8);
    assert!(!table.is_empty());
    let expected = [
        (
            Action::Spring {
                index: 0,
                state: MuscleState::Contracted,
            },
            "spring belly: contract",
        ),
        (
            Action::Spring {
                index: 0,
                state: MuscleState::Relaxed,
            },
            "spring belly: relax",
        ),
        (
            Action::Spring {
                index: 0,
                state: MuscleState::Stretched,
            },
            "spring belly: stretch",
        ),
        (
            Action::TorsionSpring {
                index: 0,
                state: MuscleState::Contracted,
            },
            "torsion spring hinge: contract",
        ),
        (
            Action::TorsionSpring {
                index: 0,
                state: MuscleState::Relaxed,
            },
            "torsion spring hinge: relax",
        ),
        (
            Action::TorsionSpring {
                index: 0,
                state: MuscleState::Stretched,
            },
            "torsion spring hinge: stretch",
        ),
        (
            Action::Claw {
                index: 0,
                command: ClawCommand::Grip,
            },
            "claw hook: grip",
        ),
        (
            Action::Claw {
                index: 0,
                command: ClawCommand::Release,
            },
            "claw hook: release",
        ),
    ];
    let entries: Vec<(u32, &str)> = table.entries().collect();
    assert_eq!(entries.len(), expected.len());
    for (op, (action, label)) in (0u32..).zip(expected) {
        assert_eq!(table.decode(op), Some(action), "op-code {op}");
        assert_eq!(table.decode_any(op), Decoded::Act(action), "op-code {op}");
        assert_eq!(table.describe(op), label, "op-code {op}");
        assert_eq!(entries[op as usize], (op, label));
    }
    for op in [8, 9, 1000, u32::MAX] {
        assert_eq!(table.decode(op), None, "op-code {op}");
        assert_eq!(table.decode_any(op), Decoded::Nothing, "op-code {op}");
        assert_eq!(table.describe(op), "nothing");
    }
}

#[test]
fn the_listing_names_every_op_code_then_nothing() {
    let table = OpcodeTable::new(&Creature::from_toml(BODY).expect("valid"));
    let listing = table.to_string();
    let lines: Vec<&str> = listing.lines().collect();
    assert_eq!(lines.len(), 9, "{listing}");
    assert_eq!(lines[0], "   0  spring belly: contract");
    assert_eq!(lines[7], "   7  claw hook: release");
    assert_eq!(lines[8], ">= 8  nothing");
}

#[test]
fn a_creature_without_muscles_claws_or_senses_has_an_empty_table() {
    let bare =
        Creature::from_toml("name = \"bare\"\n[[particle]]\nname = \"a\"\nposition = [0.0, 0.1]\n")
            .expect("valid");
    let table = OpcodeTable::new(&bare);
    assert!(table.is_empty());
    assert_eq!(table.len(), 0);
    assert_eq!(table.entries().count(), 0);
    assert_eq!(table.decode(0), None);
}
