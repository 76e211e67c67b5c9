//! Property tests: random valid creatures and random programs never panic and never yield NaN.

use proptest::prelude::*;
use sinew_core::{Creature, Program, play};

/// A random creature as TOML text: `n` particles on a jittered grid (so no two
/// coincide), random bones, springs, joints, torsion springs and claws.
fn creature_text(
    n: usize,
    masses: &[f64],
    jitter: &[(f64, f64)],
    links: &[(usize, usize, f64, f64)],
    triples: &[(usize, f64, f64)],
    claws: &[usize],
) -> String {
    let mut t = String::from("name = \"random\"\n[world]\nfriction = 0.7\n");
    for i in 0..n {
        let (jx, jy) = jitter[i % jitter.len()];
        let x = (i % 4) as f64 * 0.3 + jx;
        let y = (i / 4) as f64 * 0.3 + 0.05 + jy;
        t.push_str(&format!(
            "[[particle]]\nname = \"p{i}\"\nposition = [{x}, {y}]\nmass = {}\n",
            masses[i % masses.len()]
        ));
    }
    for (k, &(a, b, stiffness, damping)) in links.iter().enumerate() {
        let (a, b) = (a % n, b % n);
        if a == b {
            continue;
        }
        if k % 2 == 0 {
            t.push_str(&format!("[[bone]]\nbetween = [\"p{a}\", \"p{b}\"]\n"));
        } else {
            t.push_str(&format!(
                "[[spring]]\nbetween = [\"p{a}\", \"p{b}\"]\nstiffness = {stiffness}\ndamping = {damping}\n"
            ));
        }
    }
    for (k, &(start, lo, stiffness)) in triples.iter().enumerate() {
        if n < 3 {
            break;
        }
        let (a, b, c) = (start % n, (start + 1) % n, (start + 2) % n);
        if k % 2 == 0 {
            t.push_str(&format!(
                "[[joint]]\nparticles = [\"p{a}\", \"p{b}\", \"p{c}\"]\nmin_angle = {lo}\nmax_angle = {}\n",
                lo + 90.0
            ));
        } else {
            t.push_str(&format!(
                "[[torsion_spring]]\nparticles = [\"p{a}\", \"p{b}\", \"p{c}\"]\nstiffness = {stiffness}\n"
            ));
        }
    }
    let mut used = Vec::new();
    for &c in claws {
        let c = c % n;
        if !used.contains(&c) {
            used.push(c);
            t.push_str(&format!("[[claw]]\nparticle = \"p{c}\"\n"));
        }
    }
    t
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn random_creatures_and_programs_never_panic_or_yield_nan(
        n in 1usize..9,
        masses in prop::collection::vec(0.05f64..5.0, 1..9),
        jitter in prop::collection::vec((-0.1f64..0.1, -0.1f64..0.1), 1..9),
        links in prop::collection::vec((0usize..9, 0usize..9, 1.0f64..5000.0, 0.0f64..5.0), 0..14),
        triples in prop::collection::vec((0usize..9, -180.0f64..90.0, 0.5f64..200.0), 0..4),
        claws in prop::collection::vec(0usize..9, 0..4),
        opcodes in prop::collection::vec(0u32..40, 0..60),
        looped in any::<bool>(),
    ) {
        let text = creature_text(n, &masses, &jitter, &links, &triples, &claws);
        let creature = match Creature::from_toml(&text) {
            Ok(c) => c,
            Err(e) => return Err(TestCaseError::fail(format!("generator made an invalid creature: {e}\n{text}"))),
        };
        let report = play(&creature, &Program::new(opcodes, looped), 1.0);
        prop_assert!(report.displacement.is_finite(), "displacement {}", report.displacement);
        prop_assert!(report.max_height.is_finite() && report.max_height >= 0.0);
        prop_assert!(report.final_center_of_mass.is_finite());
        prop_assert!(report.seconds.is_finite() && report.seconds <= 1.0);
        prop_assert_eq!(report.unstable, report.unstable_at.is_some());
    }

    #[test]
    fn arbitrary_text_never_panics_the_parser(text in "\\PC{0,200}") {
        // Any input gives a creature or a list of problems, never a panic.
        if let Err(e) = Creature::from_toml(&text) {
            prop_assert!(!e.problems.is_empty());
        }
    }

    #[test]
    fn arbitrary_json_never_panics_the_program_parser(text in "\\PC{0,80}") {
        match Program::from_json(&text) {
            Ok(p) => prop_assert_eq!(Program::from_json(&p.to_json()), Ok(p)),
            Err(e) => prop_assert!(!e.message.is_empty()),
        }
    }
}
