//! The random creature generator: every draw is a valid creature that stands
//! at rest and is stable, the same seed gives the same text, different seeds
//! different bodies, the options are honoured and refused out of range, the
//! op-codes are the muscles' and the muscles move the body.

use sinew_core::creature::bend_angle;
use sinew_core::creature::{
    BodyKind, MAX_LEGS, MAX_SEGMENTS, MAX_SIZE, MIN_LEGS, MIN_SEGMENTS, MIN_SIZE, RandomCreature,
    RandomCreatureError, RandomOptions, random_creature, random_creature_from_seed,
};
use sinew_core::{Creature, Program, Simulation, play};
use sinew_rng::SinewRng;

const KINDS: [BodyKind; 3] = [BodyKind::Legged, BodyKind::Segmented, BodyKind::Crab];

fn options(kind: BodyKind) -> RandomOptions {
    RandomOptions {
        kind,
        ..RandomOptions::default()
    }
}

fn draw(seed: u64, options: &RandomOptions) -> RandomCreature {
    random_creature_from_seed(seed, options)
        .unwrap_or_else(|e| panic!("seed {seed}, {options:?}: {e}"))
}

/// The text without its comments and its name: the body alone.
fn body_of(text: &str) -> String {
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("name = \"random"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Stands at rest: checked here independently of the generator's own check,
/// with `play` and the empty program.
#[track_caller]
fn assert_stands(c: &Creature, what: &str) {
    let start = Simulation::new(c).center_of_mass();
    let report = play(c, &Program::new(Vec::new(), false), 3.0);
    assert!(
        !report.unstable,
        "{what}: unstable at {:?}",
        report.unstable_at
    );
    let end = report.final_center_of_mass;
    assert!(
        end.y >= 0.5 * start.y,
        "{what}: the centre of mass fell from {:.4} m to {:.4} m",
        start.y,
        end.y
    );
    assert!(
        (end.x - start.x).abs() <= 0.1 * c.body_length(),
        "{what}: slid {:.4} m standing still",
        end.x - start.x
    );
}

#[test]
fn two_hundred_seeds_of_every_kind_are_valid_and_stand_at_rest() {
    for kind in KINDS {
        for seed in 0..200 {
            let what = format!("{} seed {seed}", kind.name());
            let r = draw(seed, &options(kind));
            assert_eq!(r.plan.kind, kind, "{what}");
            // The same validation as `sinew check`, on the text itself.
            let c = Creature::from_toml(&r.text).unwrap_or_else(|e| panic!("{what}: {e}"));
            assert_stands(&c, &what);
            // Feet on the floor, nothing below it, the body above it.
            let lowest = c
                .particles()
                .iter()
                .map(|p| p.position.y)
                .fold(f64::INFINITY, f64::min);
            assert_eq!(
                lowest, 0.0,
                "{what}: the lowest particle is not on the floor"
            );
            let feet = c
                .particles()
                .iter()
                .filter(|p| p.name.starts_with("foot_"))
                .collect::<Vec<_>>();
            assert!(!feet.is_empty(), "{what}: no feet");
            assert!(
                feet.iter().all(|p| p.position.y == 0.0),
                "{what}: a foot is off the floor"
            );
            if kind.has_legs() {
                let hips = c.particles().iter().filter(|p| p.name.starts_with("hip_"));
                assert!(
                    hips.clone().all(|p| p.position.y > 0.1 * c.body_length()),
                    "{what}: the trunk is not above the floor"
                );
            }
            // Masses in a sensible range: 3.6 to 9 kg per cubic metre of body
            // length, no particle lighter than 0.1 % of the whole.
            let l = c.body_length();
            let m = c.total_mass();
            assert!(
                (3.5 * l * l * l..=9.1 * l * l * l).contains(&m),
                "{what}: {m} kg for {l} m"
            );
            assert!(
                c.particles().iter().all(|p| p.mass >= 0.001 * m),
                "{what}: a particle is too light"
            );
            // Every joint that is a knee or an ankle bends one way only.
            for j in c.joints() {
                let middle = &c.particles()[j.particles[1]].name;
                if middle.starts_with("knee_") || middle.starts_with("ankle_") {
                    assert!(
                        j.min_angle >= 0.0 || j.max_angle <= 0.0,
                        "{what}: joint at {middle} bends both ways ({}..{})",
                        j.min_angle,
                        j.max_angle
                    );
                }
            }
        }
    }
}

#[test]
fn the_generator_checks_what_it_reports() {
    for kind in KINDS {
        for seed in 0..20 {
            let r = draw(seed, &options(kind));
            assert!(r.standing.stands(), "{} seed {seed}", kind.name());
            assert!((1..=sinew_core::creature::MAX_ATTEMPTS).contains(&r.attempt));
            assert!(
                r.text.contains(&format!("draw {}.", r.attempt)),
                "the header names the draw"
            );
        }
    }
}

#[test]
fn the_same_seed_gives_the_identical_text() {
    for kind in BodyKind::ALL {
        for seed in [0, 1, 77, u64::MAX] {
            let a = draw(seed, &options(kind));
            let b = draw(seed, &options(kind));
            assert_eq!(a.text, b.text, "{} seed {seed}", kind.name());
        }
    }
    // And a stream passed in: the same state, the same body.
    let o = options(BodyKind::Any);
    let a = random_creature(&mut SinewRng::from_seed(5), &o).expect("draws");
    let b = random_creature(&mut SinewRng::from_seed(5), &o).expect("draws");
    assert_eq!(a.text, b.text);
    assert!(a.text.contains("caller's random stream"));
    assert_eq!(
        body_of(&a.text),
        body_of(&draw(5, &o).text),
        "from_seed is the stream of SinewRng::from_seed"
    );
}

#[test]
fn the_header_says_how_to_make_it_again() {
    let o = RandomOptions {
        kind: BodyKind::Legged,
        legs: Some(4),
        segments: None,
        size: Some(0.75),
    };
    let r = draw(12, &o);
    assert!(
        r.text
            .starts_with("# A random legged body, drawn by sinew's generator.\n# Made with: sinew creature random --seed 12 --kind legged --legs 4 --size 0.75\n"),
        "{}",
        &r.text[..300]
    );
    assert_eq!(r.creature.name(), "random-legged-12");
}

#[test]
fn different_seeds_give_different_bodies() {
    for kind in BodyKind::ALL {
        let mut bodies: Vec<String> = (0..60)
            .map(|seed| body_of(&draw(seed, &options(kind)).text))
            .collect();
        bodies.sort();
        bodies.dedup();
        assert_eq!(bodies.len(), 60, "{}: two seeds gave one body", kind.name());
    }
    // `any` draws every kind.
    let kinds: Vec<BodyKind> = (0..30)
        .map(|seed| draw(seed, &options(BodyKind::Any)).plan.kind)
        .collect();
    for kind in KINDS {
        assert!(kinds.contains(&kind), "any never drew {}", kind.name());
    }
}

#[test]
fn legs_segments_and_size_are_honoured() {
    for kind in [BodyKind::Legged, BodyKind::Crab, BodyKind::Any] {
        for legs in MIN_LEGS..=MAX_LEGS {
            for seed in 0..3 {
                let o = RandomOptions {
                    kind,
                    legs: Some(legs),
                    ..RandomOptions::default()
                };
                let r = draw(seed, &o);
                let feet = r
                    .creature
                    .particles()
                    .iter()
                    .filter(|p| p.name.starts_with("foot_"))
                    .count();
                assert_eq!((r.plan.legs, feet), (legs, legs as usize), "{o:?}");
                assert!(r.plan.kind.has_legs());
            }
        }
    }
    for kind in [BodyKind::Segmented, BodyKind::Any] {
        for segments in MIN_SEGMENTS..=MAX_SEGMENTS {
            let o = RandomOptions {
                kind,
                segments: Some(segments),
                ..RandomOptions::default()
            };
            let r = draw(u64::from(segments), &o);
            let humps = r
                .creature
                .particles()
                .iter()
                .filter(|p| p.name.starts_with("hump_"))
                .count();
            assert_eq!(r.plan.kind, BodyKind::Segmented);
            assert_eq!((r.plan.segments, humps), (segments, segments as usize));
        }
    }
    for kind in KINDS {
        for (seed, size) in [MIN_SIZE, 0.25, 0.6, 1.0, 2.5, MAX_SIZE]
            .into_iter()
            .enumerate()
        {
            let o = RandomOptions {
                kind,
                size: Some(size),
                ..RandomOptions::default()
            };
            let r = draw(seed as u64, &o);
            let length = r.creature.body_length();
            assert!(
                (length - size).abs() <= 1.0e-4 + 1e-12,
                "{} asked {size} m, got {length} m",
                kind.name()
            );
            assert_stands(&r.creature, &format!("{} of {size} m", kind.name()));
        }
    }
}

#[test]
fn defaults_are_drawn_within_their_documented_ranges() {
    for seed in 0..100 {
        let legged = draw(seed, &options(BodyKind::Legged)).plan;
        assert!((2..=6).contains(&legged.legs), "{legged:?}");
        assert!((0.3..=1.2).contains(&legged.size), "{legged:?}");
        assert!((2..=3).contains(&legged.leg_segments), "{legged:?}");
        let crab = draw(seed, &options(BodyKind::Crab)).plan;
        assert!([4, 6].contains(&crab.legs), "{crab:?}");
        assert!((0.3..=1.2).contains(&crab.size), "{crab:?}");
        let worm = draw(seed, &options(BodyKind::Segmented)).plan;
        assert!((3..=8).contains(&worm.segments), "{worm:?}");
        assert!((0.3..=1.5).contains(&worm.size), "{worm:?}");
    }
}

#[test]
fn the_opcodes_are_the_muscles() {
    for kind in KINDS {
        for seed in 0..40 {
            let r = draw(seed, &options(kind));
            let (c, p) = (&r.creature, &r.plan);
            assert_eq!(c.springs().len(), p.spring_count() as usize);
            assert_eq!(c.torsion_springs().len(), p.torsion_spring_count() as usize);
            assert_eq!(c.claws().len(), p.claw_count() as usize);
            assert_eq!(c.opcode_count(), p.opcode_count());
            assert_eq!(
                c.opcode_count() as usize,
                3 * c.springs().len() + 3 * c.torsion_springs().len() + 2 * c.claws().len()
            );
            if kind.has_legs() {
                // A swing torsion spring per leg, a spring per leg segment after the first.
                assert_eq!(c.opcode_count(), 3 * p.legs * p.leg_segments);
            } else {
                assert!(c.opcode_count() >= 3 * p.segments, "a muscle per segment");
            }
        }
    }
}

/// Each muscle spans a joint and moves the body: contracting it alone (the
/// program of its contract op-code, played once) shortens a spring by at
/// least 5 % of its rest length, or turns a torsion spring's bend by at least 5°, at some time in 0.5 s.
#[test]
fn every_muscle_moves_the_body() {
    for kind in KINDS {
        for seed in 0..12 {
            let r = draw(seed, &options(kind));
            let c = &r.creature;
            // The largest change over 0.5 s of playing `opcode` alone, of `measure(positions)`.
            let change = |opcode: u32, measure: &dyn Fn(&[sinew_core::Vec2]) -> f64| {
                let mut playback = sinew_core::Playback::new(c, &Program::new(vec![opcode], false));
                let rest = measure(playback.simulation().positions());
                let mut most: f64 = 0.0;
                for _ in 0..250 {
                    playback.step();
                    most = most.max((measure(playback.simulation().positions()) - rest).abs());
                }
                most
            };
            for (i, s) in c.springs().iter().enumerate() {
                let shortened = change(3 * i as u32, &|p| (p[s.a] - p[s.b]).length());
                assert!(
                    shortened >= 0.05 * s.rest_length,
                    "{} seed {seed}: spring {} changed {shortened:.4} of {:.4} m",
                    kind.name(),
                    s.name,
                    s.rest_length
                );
            }
            for (i, t) in c.torsion_springs().iter().enumerate() {
                let [a, b, m] = t.particles;
                let opcode = 3 * (c.springs().len() + i) as u32;
                let turned = change(opcode, &|p| bend_angle(p[a], p[b], p[m])).to_degrees();
                assert!(
                    turned >= 5.0,
                    "{} seed {seed}: torsion spring {} turned {turned:.2} deg",
                    kind.name(),
                    t.name
                );
            }
        }
    }
}

#[test]
fn options_out_of_range_or_out_of_place_are_refused() {
    let with = |kind, legs, segments, size| RandomOptions {
        kind,
        legs,
        segments,
        size,
    };
    let cases = [
        (
            with(BodyKind::Legged, Some(0), None, None),
            RandomCreatureError::Legs(0),
        ),
        (
            with(BodyKind::Legged, Some(1), None, None),
            RandomCreatureError::Legs(1),
        ),
        (
            with(BodyKind::Crab, Some(40), None, None),
            RandomCreatureError::Legs(40),
        ),
        (
            with(BodyKind::Segmented, None, Some(1), None),
            RandomCreatureError::Segments(1),
        ),
        (
            with(BodyKind::Any, None, Some(17), None),
            RandomCreatureError::Segments(17),
        ),
        (
            with(BodyKind::Any, None, None, Some(-1.0)),
            RandomCreatureError::Size(-1.0),
        ),
        (
            with(BodyKind::Any, None, None, Some(0.0)),
            RandomCreatureError::Size(0.0),
        ),
        (
            with(BodyKind::Any, None, None, Some(11.0)),
            RandomCreatureError::Size(11.0),
        ),
        (
            with(BodyKind::Segmented, Some(4), None, None),
            RandomCreatureError::DoesNotApply {
                option: "legs",
                kind: "segmented",
            },
        ),
        (
            with(BodyKind::Legged, None, Some(4), None),
            RandomCreatureError::DoesNotApply {
                option: "segments",
                kind: "legged",
            },
        ),
        (
            with(BodyKind::Any, Some(4), Some(4), None),
            RandomCreatureError::LegsAndSegments,
        ),
    ];
    for (o, expected) in cases {
        let got = random_creature_from_seed(1, &o).expect_err("refused");
        assert_eq!(got, expected, "{o:?}");
    }
    let nan = random_creature_from_seed(1, &with(BodyKind::Any, None, None, Some(f64::NAN)));
    assert!(matches!(nan, Err(RandomCreatureError::Size(s)) if s.is_nan()));
}

#[test]
fn options_read_from_json_refuse_unknown_keys() {
    let o: RandomOptions = serde_json::from_str(r#"{"kind": "crab", "legs": 6}"#).expect("reads");
    assert_eq!((o.kind, o.legs, o.size), (BodyKind::Crab, Some(6), None));
    let typo = serde_json::from_str::<RandomOptions>(r#"{"kind": "crab", "leg": 6}"#);
    assert!(typo.is_err(), "an unknown key is an error");
}

/// A pinned golden: the FNV-1a hash of one seed's text. It guards the
/// determinism of the generator across machines and platforms (libm, fixed
/// decimals, SinewRng). A deliberate change to the generator moves it: update
/// it, regenerate the benchmark set (scripts/generate-bodies) and say why in
/// the commit.
#[test]
fn golden_text_hash_of_one_seed() {
    let text = draw(2024, &options(BodyKind::Any)).text;
    let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    assert_eq!(hash, 0x09bc_5651_961c_e028, "text of seed 2024:\n{text}");
}
