//! What several integration tests of sinew-core share.

use sinew_core::{Creature, Program};

/// The example creature `name` and its hand-made program, from `examples/`.
pub fn example(name: &str) -> (Creature, Program) {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples");
    let read = |path: String| std::fs::read_to_string(&path).expect("example exists");
    let creature =
        Creature::from_toml(&read(format!("{dir}/creatures/{name}.toml"))).expect("valid");
    let program = Program::from_json(&read(format!("{dir}/programs/{name}.json"))).expect("valid");
    (creature, program)
}
