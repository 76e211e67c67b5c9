//! The simulation commands do what their docs say: check, run, trace, program random and explain.

use std::path::PathBuf;
use std::process::{Command, Output};

use serde_json::Value;

fn example(kind: &str, name: &str) -> PathBuf {
    let ext = if kind == "creatures" { "toml" } else { "json" };
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../../examples/{kind}/{name}.{ext}"))
}

fn sinew(args: &[&std::ffi::OsStr]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_sinew"))
        .args(args)
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn os(s: &str) -> &std::ffi::OsStr {
    std::ffi::OsStr::new(s)
}

#[test]
fn check_json_summarises_the_creature() {
    let c = example("creatures", "inchworm");
    let v: Value =
        serde_json::from_slice(&sinew(&[os("check"), c.as_os_str(), os("--json")]).stdout)
            .expect("JSON");
    assert_eq!(v["name"], "inchworm");
    assert_eq!(
        (
            v["particles"].as_u64(),
            v["bones"].as_u64(),
            v["joints"].as_u64()
        ),
        (Some(3), Some(2), Some(1))
    );
    assert_eq!(
        (
            v["springs"].as_u64(),
            v["torsion_springs"].as_u64(),
            v["claws"].as_u64()
        ),
        (Some(1), Some(0), Some(2))
    );
    assert_eq!(v["opcodes"], 7, "3 per spring + 2 per claw");
}

#[test]
fn run_json_reports_the_documented_measures_and_is_repeatable() {
    let (c, p) = (
        example("creatures", "quadruped"),
        example("programs", "quadruped"),
    );
    let args = [
        os("run"),
        c.as_os_str(),
        os("--program"),
        p.as_os_str(),
        os("--seconds"),
        os("2"),
        os("--json"),
    ];
    let first: Value = serde_json::from_slice(&sinew(&args).stdout).expect("JSON");
    let second: Value = serde_json::from_slice(&sinew(&args).stdout).expect("JSON");
    assert_eq!(first, second, "the same inputs give the same bits");
    assert_eq!(first["seconds"], 2.0);
    assert_eq!(first["steps"], 1000);
    assert_eq!(first["unstable"], false);
    assert!(first["displacement"].is_f64() && first["max_height"].is_f64());
    let hash = first["state_hash"].as_str().expect("hex string");
    assert_eq!(hash.len(), 16);
    assert!(hash.chars().all(|ch| ch.is_ascii_hexdigit()));
}

#[test]
fn trace_writes_one_row_per_particle_per_sample() {
    let dir = tempfile::tempdir().expect("temp dir");
    let csv = dir.path().join("t.csv");
    let (c, p) = (
        example("creatures", "inchworm"),
        example("programs", "inchworm"),
    );
    sinew(&[
        os("trace"),
        c.as_os_str(),
        os("-p"),
        p.as_os_str(),
        os("--seconds"),
        os("1"),
        os("--every"),
        os("50"),
        os("-o"),
        csv.as_os_str(),
    ]);
    let text = std::fs::read_to_string(&csv).expect("written");
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,particle,x,y"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // 500 steps sampled every 50 plus the start: 11 samples of 3 particles.
    assert_eq!(rows.len(), 11 * 3);
    assert_eq!(
        (rows[0][0], rows[0][1], rows[0][2], rows[0][3]),
        ("0", "tail", "0", "0.05")
    );
    assert_eq!(rows[3][0], "0.1");
    assert_eq!(rows.last().map(|r| r[0]), Some("1"));
    assert!(
        rows.iter()
            .all(|r| r.len() == 4 && r[2].parse::<f64>().is_ok() && r[3].parse::<f64>().is_ok())
    );
}

#[test]
fn random_programs_are_seeded_and_follow_the_papers_rule() {
    let c = example("creatures", "inchworm");
    let make = |seed: &str| -> Value {
        serde_json::from_slice(
            &sinew(&[
                os("program"),
                os("random"),
                c.as_os_str(),
                os("--length"),
                os("300"),
                os("--seed"),
                os(seed),
            ])
            .stdout,
        )
        .expect("JSON")
    };
    let (a, b, other) = (make("4"), make("4"), make("5"));
    assert_eq!(a, b);
    assert_ne!(a, other);
    let ops: Vec<u64> = a["opcodes"]
        .as_array()
        .expect("array")
        .iter()
        .filter_map(Value::as_u64)
        .collect();
    assert_eq!(ops.len(), 300);
    // 7 valid op-codes: uniform below ⌈1.5 × 7⌉ = 11, so about 4/11 are "nothing".
    assert!(ops.iter().all(|&o| o < 11));
    let nothing = ops.iter().filter(|&&o| o >= 7).count();
    assert!(
        (70..150).contains(&nothing),
        "{nothing} nothing op-codes of 300"
    );
    assert_eq!(a["loop"], true);
}

#[test]
fn explain_lists_each_opcode_at_its_time() {
    let dir = tempfile::tempdir().expect("temp dir");
    let p = dir.path().join("p.json");
    std::fs::write(&p, r#"{"opcodes": [0, 99, 5], "loop": false}"#).expect("written");
    let c = example("creatures", "inchworm");
    let out = String::from_utf8(
        sinew(&[os("program"), os("explain"), c.as_os_str(), p.as_os_str()]).stdout,
    )
    .expect("utf-8");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "t=0.005 s  spring belly: contract");
    assert_eq!(lines[1], "t=0.010 s  nothing");
    assert_eq!(lines[2], "t=0.015 s  claw front_foot: grip");
    assert!(lines[3].contains("plays once"));
}

#[test]
fn run_reports_the_motion_measures_and_with_a_task_its_fitness() {
    let (c, p) = (
        example("creatures", "quadruped"),
        example("programs", "quadruped"),
    );
    let plain: Value = serde_json::from_slice(
        &sinew(&[
            os("run"),
            c.as_os_str(),
            os("-p"),
            p.as_os_str(),
            os("--json"),
        ])
        .stdout,
    )
    .expect("JSON");
    for key in [
        "max_tilt_deg",
        "turns",
        "airborne_share",
        "flight_distance",
        "peak_rise",
        "speed",
        "body_lengths_per_second",
        "froude",
        "muscle_work",
        "muscle_work_per_weight",
        "cost_of_transport",
        "peak_muscle_force",
    ] {
        assert!(plain["motion"][key].is_number(), "motion.{key}: {plain}");
    }
    assert!(plain.get("fitness").is_none(), "no task, no fitness");
    // A gate tight enough to trip stops the run where the body tilts past it.
    let gated: Value = serde_json::from_slice(
        &sinew(&[
            os("run"),
            c.as_os_str(),
            os("-p"),
            p.as_os_str(),
            os("--task"),
            os("walk"),
            os("--max-tilt"),
            os("2"),
            os("--json"),
        ])
        .stdout,
    )
    .expect("JSON");
    assert_eq!(gated["task"], "walk");
    let tilted_at = gated["tilted_at"].as_f64().expect("the trot tilts past 2°");
    assert_eq!(gated["seconds"].as_f64(), Some(tilted_at));
    assert!(gated["fitness"].is_number());
    // Scoring flags without a task are refused.
    let out = Command::new(env!("CARGO_BIN_EXE_sinew"))
        .args([
            os("run"),
            c.as_os_str(),
            os("-p"),
            p.as_os_str(),
            os("--effort"),
            os("1"),
        ])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("need --task"));
}

#[test]
fn explain_takes_the_program_with_p_and_puts_a_run_of_nothing_on_one_line() {
    let dir = tempfile::tempdir().expect("temp dir");
    let p = dir.path().join("p.json");
    std::fs::write(&p, r#"{"opcodes": [0, 9, 12, 30, 5, 8], "loop": true}"#).expect("written");
    let c = example("creatures", "inchworm");
    let out = sinew(&[
        os("program"),
        os("explain"),
        c.as_os_str(),
        os("-p"),
        p.as_os_str(),
    ]);
    let text = String::from_utf8(out.stdout).expect("utf-8");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "t=0.005 s  spring belly: contract");
    assert_eq!(lines[1], "t=0.010 to 0.020 s  nothing (3 op-codes)");
    assert_eq!(lines[2], "t=0.025 s  claw front_foot: grip");
    assert_eq!(lines[3], "t=0.030 s  nothing");
    assert!(lines[4].contains("repeats every 0.030 s"), "{text}");
    // Op-codes 9 to 30 are "nothing" the way sinew draws them: no warning.
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn programs_that_silently_do_nothing_are_warned_about() {
    let dir = tempfile::tempdir().expect("temp dir");
    let c = example("creatures", "inchworm");
    let far = dir.path().join("far.json");
    std::fs::write(&far, r#"{"opcodes": [0, 999, 5]}"#).expect("written");
    let out = sinew(&[os("run"), c.as_os_str(), os("-p"), far.as_os_str()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("1 of its 3 op-codes (the first: 999 at position 1) are far outside"),
        "{stderr}"
    );
    let empty = dir.path().join("empty.json");
    std::fs::write(&empty, r#"{"opcodes": []}"#).expect("written");
    let out = sinew(&[os("run"), c.as_os_str(), os("-p"), empty.as_os_str()]);
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("has no op-codes"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("from a program of 0 (looped)"),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
}

#[test]
fn a_creature_without_muscles_is_warned_about_and_not_evolved() {
    let dir = tempfile::tempdir().expect("temp dir");
    let c = dir.path().join("rock.toml");
    std::fs::write(
        &c,
        "name = \"rock\"\n[[particle]]\nname = \"a\"\nposition = [0.0, 0.1]\n\
         [[particle]]\nname = \"b\"\nposition = [0.3, 0.1]\n[[bone]]\nbetween = [\"a\", \"b\"]\n",
    )
    .expect("written");
    let out = sinew(&[os("check"), c.as_os_str(), os("--json")]);
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["warnings"].as_array().map(Vec::len), Some(1), "{v}");
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("warning:"),
        "the warning is on stderr too"
    );
    let store = dir.path().join("runs.db");
    let refused = Command::new(env!("CARGO_BIN_EXE_sinew"))
        .arg("evolve")
        .arg(&c)
        .arg("--store")
        .arg(&store)
        .output()
        .expect("runs");
    assert_eq!(refused.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&refused.stderr).contains("nothing to evolve"),
        "{}",
        String::from_utf8_lossy(&refused.stderr)
    );
}

#[test]
fn a_joint_whose_range_misses_the_starting_pose_is_warned_about() {
    let dir = tempfile::tempdir().expect("temp dir");
    let c = dir.path().join("leg.toml");
    // A straight leg (bend 0°) with a knee that may only bend -120..-5°.
    std::fs::write(
        &c,
        "name = \"leg\"\n\
         [[particle]]\nname = \"hip\"\nposition = [0.0, 0.3]\n\
         [[particle]]\nname = \"knee\"\nposition = [0.0, 0.15]\n\
         [[particle]]\nname = \"foot\"\nposition = [0.0, 0.0]\n\
         [[bone]]\nbetween = [\"hip\", \"knee\"]\n[[bone]]\nbetween = [\"knee\", \"foot\"]\n\
         [[spring]]\nbetween = [\"hip\", \"foot\"]\nstiffness = 200.0\n\
         [[joint]]\nparticles = [\"hip\", \"knee\", \"foot\"]\nmin_angle = -120.0\nmax_angle = -5.0\n",
    )
    .expect("written");
    let out = sinew(&[os("check"), c.as_os_str(), os("--json")]);
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let warnings = v["warnings"].as_array().expect("warnings");
    assert_eq!(warnings.len(), 1, "{v}");
    let w = warnings[0].as_str().expect("text");
    assert!(
        w.contains(
            "[[joint]] number 1 (at `knee`) starts bent 0.0°, outside its range -120.0..-5.0°"
        ),
        "{w}"
    );
    // Inside its range: no warning.
    let bent = std::fs::read_to_string(&c)
        .expect("read")
        .replace("position = [0.0, 0.15]", "position = [0.04, 0.15]");
    std::fs::write(&c, bent).expect("written");
    let out = sinew(&[os("check"), c.as_os_str(), os("--json")]);
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["warnings"].as_array().map(Vec::len), Some(0), "{v}");
}
