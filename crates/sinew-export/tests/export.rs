//! Recording, cycles and the two writers, on the example creatures.

use std::path::Path;

use sinew_core::{Creature, Playback, Program};
use sinew_export::{ExportError, ExportOptions, GltfOptions, record, to_glb, to_gltf, to_json};

fn example(name: &str) -> (Creature, Program) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let c = std::fs::read_to_string(root.join(format!("creatures/{name}.toml"))).unwrap();
    let p = std::fs::read_to_string(root.join(format!("programs/{name}.json"))).unwrap();
    (
        Creature::from_toml(&c).unwrap(),
        Program::from_json(&p).unwrap(),
    )
}

#[test]
fn keyframes_fall_on_simulated_states() {
    let (c, p) = example("quadruped");
    let a = record(
        &c,
        &p,
        &ExportOptions {
            seconds: 1.0,
            fps: 60,
            ..ExportOptions::default()
        },
    )
    .unwrap();
    assert_eq!(a.times.len(), 61);
    assert_eq!(a.steps[..4], [0, 8, 16, 25]);
    assert_eq!(*a.steps.last().unwrap(), 500);
    let mut playback = Playback::new(&c, &p);
    let mut k = 0;
    for step in 0..=500u64 {
        if a.steps[k] == step {
            for (i, v) in playback.simulation().positions().iter().enumerate() {
                assert_eq!(
                    (a.particles[i].x[k], a.particles[i].y[k]),
                    (v.x, v.y),
                    "particle {i} at step {step}"
                );
            }
            assert_eq!(a.times[k], step as f64 / 500.0);
            k += 1;
        }
        playback.step();
    }
    assert_eq!(k, a.times.len());
}

#[test]
fn bone_angles_are_unwrapped_and_midpoints_exact() {
    let (c, p) = example("biped");
    let a = record(&c, &p, &ExportOptions::default()).unwrap();
    for b in &a.bones {
        for k in 0..a.times.len() {
            let [i, j] = b.particles;
            assert_eq!(b.x[k], 0.5 * (a.particles[i].x[k] + a.particles[j].x[k]));
        }
        for w in b.angle.windows(2) {
            assert!(
                (w[1] - w[0]).abs() < std::f64::consts::PI,
                "{} jumps by {}",
                b.name,
                w[1] - w[0]
            );
        }
    }
}

#[test]
fn a_cycle_is_in_place_and_closes() {
    let (c, p) = example("quadruped");
    let options = ExportOptions {
        seconds: 10.0,
        cycle: true,
        ..ExportOptions::default()
    };
    let a = record(&c, &p, &options).unwrap();
    let cycle = a.cycle.clone().expect("a cycle");
    assert!(
        cycle.start >= 5.0,
        "the steady state is the second half: {}",
        cycle.start
    );
    assert!(cycle.loop_error < 0.01, "loop error {} m", cycle.loop_error);
    assert!((a.duration() - cycle.period).abs() < 1e-12);
    assert!(a.in_place && a.root_motion_track);
    assert!(cycle.root_motion[0] > 0.0);
    // In place: every x is relative to the centre of mass, so the first keyframe's x average is near 0.
    let mean: f64 = a.particles.iter().map(|p| p.x[0]).sum::<f64>() / a.particles.len() as f64;
    assert!(mean.abs() < 0.5, "mean relative x {mean}");
    // Too short to hold a cycle in its steady state: a clear error.
    let short = ExportOptions {
        seconds: 0.5,
        cycle: true,
        ..ExportOptions::default()
    };
    assert!(matches!(
        record(&c, &p, &short),
        Err(ExportError::NoCycle { .. })
    ));
    // A program played once has none.
    let once = Program::new(p.opcodes.clone(), false);
    assert!(matches!(
        record(&c, &once, &options),
        Err(ExportError::NotLooped)
    ));
}

#[test]
fn options_are_checked() {
    let (c, p) = example("inchworm");
    for bad in [
        ExportOptions {
            fps: 0,
            ..ExportOptions::default()
        },
        ExportOptions {
            fps: 501,
            ..ExportOptions::default()
        },
        ExportOptions {
            seconds: f64::NAN,
            ..ExportOptions::default()
        },
        ExportOptions {
            seconds: -1.0,
            ..ExportOptions::default()
        },
    ] {
        assert!(
            matches!(record(&c, &p, &bad), Err(ExportError::Options(_))),
            "{bad:?}"
        );
    }
}

#[test]
fn glb_is_a_well_formed_container_and_gltf_embeds_the_same_buffer() {
    let (c, p) = example("inchworm");
    let a = record(
        &c,
        &p,
        &ExportOptions {
            seconds: 1.0,
            ..ExportOptions::default()
        },
    )
    .unwrap();
    let glb = to_glb(&a, GltfOptions { particles: true }).unwrap();
    assert_eq!(&glb[0..4], b"glTF");
    let word = |at: usize| u32::from_le_bytes(glb[at..at + 4].try_into().unwrap()) as usize;
    assert_eq!(word(4), 2);
    assert_eq!(word(8), glb.len());
    let json_len = word(12);
    assert_eq!(&glb[16..20], b"JSON");
    assert_eq!(json_len % 4, 0);
    let doc: serde_json::Value = serde_json::from_slice(&glb[20..20 + json_len]).unwrap();
    let bin_at = 20 + json_len;
    assert_eq!(&glb[bin_at + 4..bin_at + 8], b"BIN\0");
    assert_eq!(
        word(bin_at),
        doc["buffers"][0]["byteLength"].as_u64().unwrap() as usize
    );
    // One node per bone and per particle, under the root named after the creature.
    assert_eq!(doc["nodes"][0]["name"], "inchworm");
    let nodes = doc["nodes"].as_array().unwrap();
    assert_eq!(nodes.len(), 1 + a.bones.len() + a.particles.len());
    assert_eq!(
        doc["animations"][0]["channels"].as_array().unwrap().len(),
        2 * a.bones.len() + a.particles.len()
    );
    let text: serde_json::Value =
        serde_json::from_str(&to_gltf(&a, GltfOptions { particles: true }).unwrap()).unwrap();
    assert!(
        text["buffers"][0]["uri"]
            .as_str()
            .unwrap()
            .starts_with("data:application/octet-stream;base64,")
    );
    assert_eq!(text["nodes"], doc["nodes"]);
    // Pure: the same input gives the same bytes.
    assert_eq!(to_glb(&a, GltfOptions { particles: true }).unwrap(), glb);
}

#[test]
fn json_is_versioned_and_carries_the_measures() {
    let (c, p) = example("inchworm");
    let a = record(
        &c,
        &p,
        &ExportOptions {
            seconds: 2.0,
            fps: 20,
            ..ExportOptions::default()
        },
    )
    .unwrap();
    let doc: serde_json::Value = serde_json::from_str(&to_json(&a).unwrap()).unwrap();
    assert_eq!(doc["format"], "sinew-animation");
    assert_eq!(doc["version"], 1);
    assert_eq!(doc["times"].as_array().unwrap().len(), 41);
    assert_eq!(doc["cycle"], serde_json::Value::Null);
    let report = sinew_core::play(&c, &p, 2.0);
    assert_eq!(
        doc["measures"],
        // Both through text: serde_json's default parser is not correctly rounded.
        serde_json::from_str::<serde_json::Value>(&serde_json::to_string(&report.motion).unwrap())
            .unwrap()
    );
    assert!(doc["actuators"].as_array().unwrap().len() >= 399);
}

/// A bar dropped from `height` (m) with a looped program of "nothing" op-codes.
fn dropped_bar(height: f64) -> (Creature, Program) {
    let text = format!(
        "name = \"bar\"\n[[particle]]\nname = \"a\"\nposition = [0.0, {height}]\n\
         [[particle]]\nname = \"b\"\nposition = [0.5, {height}]\n\
         [[bone]]\nbetween = [\"a\", \"b\"]\n"
    );
    (
        Creature::from_toml(&text).unwrap(),
        Program::new(vec![5, 7, 9], true),
    )
}

#[test]
fn a_cycle_that_stands_still_is_an_error_that_says_when_the_body_stopped() {
    let cycle = ExportOptions {
        seconds: 6.0,
        cycle: true,
        ..ExportOptions::default()
    };
    let still_from = |height: f64| -> f64 {
        let (c, p) = dropped_bar(height);
        match record(&c, &p, &cycle) {
            Err(ExportError::StandsStill {
                still_from,
                moved,
                size,
                played,
                ..
            }) => {
                assert!(moved < 1e-6, "{moved}");
                assert_eq!(size, 0.5);
                assert_eq!(played, 6.0);
                still_from
            }
            other => panic!("expected StandsStill, got {other:?}"),
        }
    };
    // Resting on the floor it is still at once; dropped from 1 m it falls for
    // √(2 × 1 / 9.81) = 0.45 s first (and stops within 5 % of 0.5 m of the floor).
    let on_floor = still_from(0.0);
    let dropped = still_from(1.0);
    assert!(on_floor < 0.05, "{on_floor}");
    let fall = libm::sqrt(2.0 * (1.0 - 0.025) / 9.81);
    assert!((fall..fall + 0.1).contains(&dropped), "{dropped} vs {fall}");
    // The message carries the time; `allow_still` takes the still cycle.
    let (c, p) = dropped_bar(1.0);
    let e = record(&c, &p, &cycle).unwrap_err().to_string();
    assert!(
        e.contains(&format!(
            "the body stands still from t = {dropped:.3} s of the 6.000 s played"
        )),
        "{e}"
    );
    let idle = record(
        &c,
        &p,
        &ExportOptions {
            allow_still: true,
            ..cycle
        },
    )
    .expect("allowed");
    let found = idle.cycle.expect("a cycle");
    assert_eq!(found.speed, 0.0);
}

#[test]
fn a_walking_cycle_has_its_speed_and_the_pace_of_the_playback() {
    let (c, p) = example("quadruped");
    let a = record(
        &c,
        &p,
        &ExportOptions {
            seconds: 10.0,
            cycle: true,
            ..ExportOptions::default()
        },
    )
    .expect("the quadruped walks");
    let cycle = a.cycle.expect("a cycle");
    let [dx, dy] = cycle.root_motion;
    assert_eq!(cycle.speed, libm::sqrt(dx * dx + dy * dy) / cycle.period);
    assert!(cycle.speed > sinew_export::STILL_FRACTION * c.body_length() * 10.0);
    assert_eq!(cycle.played, 10.0);
    // Its pace over the 10 s is the same walk: within 20 % of the cycle's speed.
    assert!((cycle.speed / cycle.pace - 1.0).abs() < 0.2, "{cycle:?}");
}
