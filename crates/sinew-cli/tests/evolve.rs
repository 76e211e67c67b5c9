//! `sinew evolve` and `sinew runs` end to end: crash (SIGKILL) and Ctrl-C (SIGINT) recovery,
//! playback of the result, concurrent readers, and refusal of bad settings.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;
use sinew_store::Store;

fn sinew() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sinew"))
}

fn inchworm() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/creatures/inchworm.toml")
}

/// Settings small enough to run in a second or two, big enough to be interrupted mid-run.
const SMALL: &[&str] = &[
    "--population",
    "16",
    "--generations",
    "60",
    "--seconds",
    "0.5",
    "--seed",
    "5",
];

fn run_ok(cmd: &mut Command) -> Output {
    let out = cmd.output().expect("sinew runs");
    assert!(
        out.status.success(),
        "exit {:?}\nstderr: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn json(out: &Output) -> Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is not JSON ({e}): {}",
            String::from_utf8_lossy(&out.stdout)
        )
    })
}

fn evolve_json(store: &Path, extra: &[&str]) -> Value {
    let out = run_ok(
        sinew()
            .arg("evolve")
            .arg(inchworm())
            .args(SMALL)
            .args(extra)
            .arg("--store")
            .arg(store)
            .args(["--json", "--quiet"]),
    );
    json(&out)
}

/// The parts of a result that must be identical between an interrupted-and-resumed run and an uninterrupted one.
fn essence(v: &Value) -> Value {
    let history: Vec<Value> = v["history"]
        .as_array()
        .expect("history")
        .iter()
        .map(|g| {
            serde_json::json!([
                g["generation"],
                g["best"],
                g["mean"],
                g["median"],
                g["worst"],
                g["diversity"],
                g["evaluations"]
            ])
        })
        .collect();
    serde_json::json!({
        "generations": v["generations"],
        "evaluations": v["evaluations"],
        "best_fitness": v["best_fitness"],
        "best_program": v["best_program"],
        "history": history,
    })
}

/// Waits until the store shows at least `n` generations of run 1, polling read-only.
fn wait_for_generations(store: &Path, n: u32, child: &mut std::process::Child) {
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        if let Ok(s) = Store::open_read_only(store) {
            if let Ok(runs) = s.list_runs() {
                if runs.first().is_some_and(|r| r.generations_done >= n) {
                    return;
                }
            }
        }
        if let Ok(Some(status)) = child.try_wait() {
            panic!("sinew evolve ended ({status}) before reaching generation {n}");
        }
        assert!(Instant::now() < deadline, "no progress within 120 s");
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn spawn_evolve(store: &Path, extra: &[&str]) -> std::process::Child {
    sinew()
        .arg("evolve")
        .arg(inchworm())
        .args(SMALL)
        .args(extra)
        .arg("--store")
        .arg(store)
        .args(["--json", "--quiet"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawns")
}

#[test]
fn sigkill_loses_at_most_one_generation_and_resume_is_bit_identical() {
    let dir = tempfile::tempdir().expect("temp dir");
    let reference = evolve_json(&dir.path().join("reference.db"), &[]);

    let store = dir.path().join("killed.db");
    let mut child = spawn_evolve(&store, &[]);
    wait_for_generations(&store, 3, &mut child);
    child.kill().expect("SIGKILL");
    let _ = child.wait();

    let before = Store::open_read_only(&store)
        .expect("store survives")
        .list_runs()
        .expect("runs");
    assert_eq!(before.len(), 1);
    let done = before[0].generations_done;
    assert!(
        (3..60).contains(&done),
        "killed mid-run, at {done} generations"
    );
    assert_eq!(
        before[0].status.to_string(),
        "running",
        "a killed run is left as running"
    );

    let resumed = json(&run_ok(
        sinew()
            .args([
                "evolve",
                "--resume",
                "1",
                "--json",
                "--quiet",
                "--threads",
                "1",
                "--store",
            ])
            .arg(&store),
    ));
    assert_eq!(resumed["status"], "finished");
    assert_eq!(essence(&resumed), essence(&reference));
}

#[test]
fn ctrl_c_stops_after_the_generation_marks_the_run_interrupted_and_resumes() {
    let dir = tempfile::tempdir().expect("temp dir");
    let reference = evolve_json(&dir.path().join("reference.db"), &[]);
    let store = dir.path().join("interrupted.db");
    let mut child = spawn_evolve(&store, &[]);
    wait_for_generations(&store, 2, &mut child);
    let pid = child.id().to_string();
    let sent = Command::new("kill")
        .args(["-INT", &pid])
        .status()
        .expect("kill runs");
    assert!(sent.success());
    let status = child.wait().expect("exits");
    assert_eq!(status.code(), Some(130), "Ctrl-C exits with 130");
    let runs = Store::open_read_only(&store)
        .expect("store")
        .list_runs()
        .expect("runs");
    assert_eq!(runs[0].status.to_string(), "interrupted");
    assert!(runs[0].generations_done < 60);

    let resumed = json(&run_ok(
        sinew()
            .args(["evolve", "--resume", "1", "--json", "--quiet", "--store"])
            .arg(&store),
    ));
    assert_eq!(essence(&resumed), essence(&reference));
}

#[test]
fn the_best_program_plays_back_to_the_reported_fitness_and_exports() {
    let dir = tempfile::tempdir().expect("temp dir");
    let store = dir.path().join("s.db");
    let best = dir.path().join("best.json");
    let result = evolve_json(&store, &["--out", best.to_str().expect("utf-8 path")]);
    assert!(result["run_id"].as_i64().is_some());
    assert_eq!(result["history"].as_array().map(Vec::len), Some(60));
    for key in ["generation", "best", "mean", "worst"] {
        assert!(result["history"][0][key].is_number(), "history has {key}");
    }
    let played = json(&run_ok(
        sinew()
            .arg("run")
            .arg(inchworm())
            .arg("--program")
            .arg(&best)
            .args(["--seconds", "0.5", "--task", "walk", "--json"]),
    ));
    assert_eq!(
        played["fitness"], result["best_fitness"],
        "sinew run --task reproduces the fitness exactly"
    );
    assert_eq!(
        played["motion"], result["best_motion"],
        "and the motion measures"
    );

    // runs list / show / export.
    let list = json(&run_ok(
        sinew()
            .args(["runs", "list", "--json", "--store"])
            .arg(&store),
    ));
    let row = &list[0];
    assert_eq!(row["run_id"], result["run_id"]);
    assert_eq!(row["status"], "finished");
    assert_eq!(row["generations_done"], 60);
    assert_eq!(row["creature"], "inchworm");
    assert_eq!(row["task"], "walk");
    assert_eq!(row["best_fitness"], result["best_fitness"]);

    let show = json(&run_ok(
        sinew()
            .args(["runs", "show", "--run", "1", "--json", "--store"])
            .arg(&store),
    ));
    assert_eq!(show["settings"]["ga"]["population_size"], 16);
    assert_eq!(show["history"].as_array().map(Vec::len), Some(60));
    // One statistics type: `runs show` gives each generation's statistics
    // flat, as `evolve --json` does, beside its program and distribution.
    let stored = &show["history"][59];
    let shown = &result["history"][59];
    for key in [
        "generation",
        "best",
        "mean",
        "median",
        "worst",
        "std_dev",
        "diversity",
    ] {
        assert_eq!(stored[key], shown[key], "{key}");
    }
    assert_eq!(stored["non_finite"], shown["non_finite"]);
    assert!(stored["best_program_json"].is_string() && stored["distribution"].is_object());
    assert_eq!(
        row["best_fitness"].as_f64(),
        result["history"]
            .as_array()
            .and_then(|h| h.iter().filter_map(|g| g["best"].as_f64()).reduce(f64::max)),
        "a run's best fitness is the best of any generation"
    );

    let exported = dir.path().join("exported.json");
    run_ok(
        sinew()
            .args(["runs", "export", "--run", "1", "-o"])
            .arg(&exported)
            .arg("--store")
            .arg(&store),
    );
    assert_eq!(
        std::fs::read_to_string(&exported).expect("written").trim(),
        std::fs::read_to_string(&best).expect("written").trim()
    );
    let csv = dir.path().join("history.csv");
    run_ok(
        sinew()
            .args(["runs", "export", "1", "--history", "-o"])
            .arg(&csv)
            .arg("--store")
            .arg(&store),
    );
    let text = std::fs::read_to_string(&csv).expect("written");
    assert!(text.starts_with("generation,best,mean,median,worst"));
    assert_eq!(text.lines().count(), 61);
}

#[test]
fn a_reader_can_list_while_a_run_evolves() {
    let dir = tempfile::tempdir().expect("temp dir");
    let store = dir.path().join("shared.db");
    let mut child = spawn_evolve(&store, &[]);
    wait_for_generations(&store, 1, &mut child);
    let list = json(&run_ok(
        sinew()
            .args(["runs", "list", "--json", "--store"])
            .arg(&store),
    ));
    assert_eq!(list[0]["run_id"], 1);
    let status = child.wait().expect("finishes");
    assert!(status.success());
}

fn expect_refusal(args: &[&str], needle: &str) {
    let dir = tempfile::tempdir().expect("temp dir");
    let store = dir.path().join("never.db");
    let out = sinew()
        .arg("evolve")
        .arg(inchworm())
        .args(args)
        .arg("--store")
        .arg(&store)
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(
        stderr.contains(needle),
        "{args:?}: stderr lacks {needle:?}: {stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(
        !store.exists(),
        "{args:?}: nothing may be written before the settings are checked"
    );
}

#[test]
fn bad_settings_are_refused_before_any_work() {
    // A flag's problem names the flag the user typed, not the setting it sets.
    expect_refusal(&["--population", "0"], "--population must be >= 2, got 0");
    expect_refusal(&["--generations", "0"], "--generations");
    expect_refusal(&["--generations", "-3"], "-3");
    expect_refusal(&["--crossover", "1.5"], "--crossover must be in 0..=1");
    expect_refusal(
        &["--mutation", "-0.1"],
        "--mutation must be in 0..=1, got -0.1",
    );
    expect_refusal(&["--task", "swim"], "swim");
    expect_refusal(&["--selection", "lottery"], "lottery");
    expect_refusal(&["--clones", "sometimes"], "sometimes");
    expect_refusal(&["--elitism", "60"], "elitism");
    expect_refusal(&["--elitism", "240"], "elitism");
    expect_refusal(
        &["--local-search", "on", "--islands", "1"],
        "--local-search must be off with one island",
    );
    expect_refusal(&["--local-search", "maybe"], "maybe");
    expect_refusal(&["--seconds", "0"], "seconds");
    expect_refusal(&["--max-tilt", "sideways"], "--max-tilt");
    expect_refusal(&["--max-tilt", "-5"], "--max-tilt is -5 degrees");
    expect_refusal(&["--max-froude", "0"], "--max-froude");
    expect_refusal(&["--effort", "-1"], "--effort is -1");
    expect_refusal(&["--target-speed", "0"], "--target-speed is 0 m/s");
    expect_refusal(&["--elitism", "60"], "--elitism (60, per island)");
    expect_refusal(&["--task", "jump", "--target-speed", "1"], "not to jump");
    expect_refusal(&["--task", "climb", "--max-froude", "1"], "walk only");
    expect_refusal(&["--task", "jump", "--count-flight"], "walk only");
    expect_refusal(&["--preset", "galib"], "--preset: unknown preset `galib`");
    expect_refusal(&["--preset", "galib"], "use `default` or `paper`");
    expect_refusal(&["--contraction-time", "61"], "--contraction-time is 61 s");
    expect_refusal(&["--force-caps", "some"], "--force-caps");
    expect_refusal(
        &["--config", "/nonexistent/run.toml"],
        "could not read config file",
    );
    let dir = tempfile::tempdir().expect("temp dir");
    let config = dir.path().join("run.toml");
    std::fs::write(&config, "task = \"walk\"\n[ga]\npopulaton_size = 10\n").expect("written");
    expect_refusal(
        &["--config", config.to_str().expect("utf-8")],
        "populaton_size",
    );
    expect_refusal(
        &["--config", config.to_str().expect("utf-8")],
        "run.toml:3:1",
    );
    // A bad value from the config file keeps the config's own key.
    std::fs::write(&config, "[ga]\npopulation_size = 1\n").expect("written");
    expect_refusal(
        &["--config", config.to_str().expect("utf-8")],
        "`population_size` must be >= 2",
    );
    // An unwritable output is refused before any work, and nothing is stored.
    expect_refusal(
        &["--output", "/nonexistent/folder/best.json"],
        "cannot write the output",
    );
}

#[test]
fn a_file_that_is_not_a_store_is_refused_and_left_untouched() {
    let dir = tempfile::tempdir().expect("temp dir");
    let notes = dir.path().join("notes.txt");
    std::fs::write(&notes, "my notes, not a database\n").expect("written");
    let out = sinew()
        .arg("evolve")
        .arg(inchworm())
        .args(SMALL)
        .arg("--store")
        .arg(&notes)
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        std::fs::read_to_string(&notes).expect("still there"),
        "my notes, not a database\n"
    );
    let out = sinew()
        .args(["runs", "show", "7", "--store"])
        .arg(dir.path().join("missing.db"))
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(
        !dir.path().join("missing.db").exists(),
        "reading commands never create a store"
    );
}

#[test]
fn the_paper_preset_is_stored_shown_overridden_and_resumed_bit_identically() {
    let dir = tempfile::tempdir().expect("temp dir");
    let store = dir.path().join("paper.db");
    let paper = evolve_json(&store, &["--preset", "paper"]);
    // The result says the paper's scoring, and the run stores the preset's settings.
    assert_eq!(paper["max_tilt"], "off");
    assert_eq!(paper["max_froude"], "off");
    assert_eq!(paper["count_flight"], true);
    assert_eq!(paper["effort"], 0.0);
    let shown = run_ok(
        sinew()
            .args(["runs", "show", "1", "--json", "--store"])
            .arg(&store),
    );
    let settings = &json(&shown)["settings"];
    assert_eq!(settings["preset"], "paper");
    assert_eq!(settings["contraction_time"], 0.0);
    assert_eq!(settings["force_caps"], "off");
    assert_eq!(settings["ga"]["selection"], "roulette");
    assert_eq!(settings["ga"]["crossover_rate"], 0.9);
    assert_eq!(settings["ga"]["clones"], "keep");
    assert_eq!(settings["ga"]["elitism"], 0);
    let text = run_ok(sinew().args(["runs", "show", "1", "--store"]).arg(&store));
    assert!(
        String::from_utf8_lossy(&text.stdout).contains("\"preset\":\"paper\""),
        "{}",
        String::from_utf8_lossy(&text.stdout)
    );
    // Every flag the preset sets, given by hand, is the same run.
    let by_hand = evolve_json(
        &store,
        &[
            "--contraction-time",
            "0",
            "--force-caps",
            "off",
            "--max-tilt",
            "off",
            "--max-froude",
            "off",
            "--count-flight",
            "--effort",
            "0",
            "--elitism",
            "0",
            "--selection",
            "roulette",
            "--crossover",
            "0.9",
            "--clones",
            "keep",
            "--steady",
            "off",
            "--islands",
            "1",
            "--crossover-kind",
            "one-point",
        ],
    );
    assert_eq!(essence(&by_hand), essence(&paper));
    // A flag beside the preset wins over it.
    let tilted = evolve_json(&store, &["--preset", "paper", "--max-tilt", "45"]);
    assert_eq!(tilted["max_tilt"], 45.0);
    assert_eq!(tilted["count_flight"], true);
    // The default preset is sinew's defaults.
    let default = evolve_json(&store, &["--preset", "default"]);
    let plain = evolve_json(&store, &[]);
    assert_eq!(essence(&default), essence(&plain));
    assert_ne!(essence(&default), essence(&paper));

    // Killed mid-run and resumed: the uninterrupted paper run, bit for bit.
    let reference = evolve_json(&dir.path().join("reference.db"), &["--preset", "paper"]);
    let killed = dir.path().join("killed.db");
    let mut child = spawn_evolve(&killed, &["--preset", "paper"]);
    wait_for_generations(&killed, 3, &mut child);
    child.kill().expect("SIGKILL");
    let _ = child.wait();
    let resumed = json(&run_ok(
        sinew()
            .args(["evolve", "--resume", "1", "--json", "--quiet", "--store"])
            .arg(&killed),
    ));
    assert_eq!(resumed["status"], "finished");
    assert_eq!(resumed["max_tilt"], "off");
    assert_eq!(essence(&resumed), essence(&reference));
}

#[test]
fn generations_are_numbered_from_zero_in_every_message_and_quiet_keeps_one_line() {
    let dir = tempfile::tempdir().expect("temp dir");
    let store = dir.path().join("runs.db");
    let out = run_ok(
        sinew()
            .arg("evolve")
            .arg(inchworm())
            .args([
                "--population",
                "8",
                "--generations",
                "3",
                "--seconds",
                "0.5",
            ])
            .arg("--store")
            .arg(&store),
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    for line in [
        "gen 0 of 0..2 ",
        "gen 2 of 0..2 ",
        "finished after 3 generations, 0 to 2 (",
    ] {
        assert!(stderr.contains(line), "{line:?} missing from:\n{stderr}");
    }
    assert!(!stderr.contains("gen 3"), "no generation 3 of 3:\n{stderr}");
    // Every generation the run printed is one that `render --generation` takes.
    run_ok(
        sinew()
            .args(["render", "--run", "1", "--generation", "2", "-o"])
            .arg(dir.path().join("last.png"))
            .arg("--store")
            .arg(&store),
    );
    let quiet = run_ok(
        sinew()
            .arg("evolve")
            .arg(inchworm())
            .args(["-n", "8", "-g", "2", "-s", "0.5", "-q", "--store"])
            .arg(&store),
    );
    let quiet = String::from_utf8_lossy(&quiet.stderr);
    assert_eq!(quiet.lines().count(), 1, "{quiet}");
    assert!(
        quiet.starts_with("run 2: finished after 2 generations, 0 to 1 ("),
        "{quiet}"
    );
}

#[test]
fn a_finished_run_extended_is_the_longer_run_bit_for_bit() {
    let dir = tempfile::tempdir().expect("temp dir");
    let small = ["--population", "12", "--seconds", "0.5", "--seed", "3"];
    let longer = dir.path().join("longer.db");
    let reference = json(&run_ok(
        sinew()
            .arg("evolve")
            .arg(inchworm())
            .args(small)
            .args(["--generations", "6", "--json", "--quiet", "--store"])
            .arg(&longer),
    ));
    let store = dir.path().join("extended.db");
    run_ok(
        sinew()
            .arg("evolve")
            .arg(inchworm())
            .args(small)
            .args(["--generations", "3", "--quiet", "--store"])
            .arg(&store),
    );
    // Not more than it has: refused, and the run is left as it was.
    let refused = sinew()
        .args(["evolve", "--resume", "1", "--generations", "3", "--store"])
        .arg(&store)
        .output()
        .expect("runs");
    assert_eq!(refused.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&refused.stderr).contains("it has 3 generations already (0 to 2)"),
        "{}",
        String::from_utf8_lossy(&refused.stderr)
    );
    let extended = json(&run_ok(
        sinew()
            .args([
                "evolve",
                "--resume",
                "1",
                "--generations",
                "6",
                "--json",
                "--quiet",
                "--store",
            ])
            .arg(&store),
    ));
    assert_eq!(essence(&extended), essence(&reference));
    let show = json(&run_ok(
        sinew()
            .args(["runs", "show", "--run", "1", "--json", "--store"])
            .arg(&store),
    ));
    assert_eq!(show["settings"]["ga"]["termination"]["generations"], 6);
    assert_eq!(show["status"], "finished");
}
