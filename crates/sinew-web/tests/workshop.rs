//! The workshop's write side on a real server: read-only unless `--allow-edit`, cross-origin and
//! non-JSON POSTs refused, bodies bounded, file names kept inside the creatures folder, invalid
//! creatures never saved, the editor's check and drop, and evolutions started, stopped and
//! resumed bit-identical to a run never stopped.

mod support;

use std::net::SocketAddr;
use std::path::Path;
use std::time::{Duration, Instant};

use serde_json::{Value, json};
use sinew_store::{RunId, RunStatus, Store};
use sinew_web::ServeConfig;
use support::{INCHWORM, get, post, send};

fn server(dir: &Path, allow_edit: bool) -> SocketAddr {
    let creatures = dir.join("creatures");
    std::fs::create_dir_all(&creatures).expect("folder");
    support::start_config(ServeConfig {
        store: dir.join("runs.db"),
        port: 0,
        allow_edit,
        creatures: Some(creatures),
        ..ServeConfig::default()
    })
}

#[test]
fn a_read_only_server_checks_but_never_writes() {
    let dir = tempfile::tempdir().expect("tempdir");
    let addr = server(dir.path(), false);
    let info = get(addr, "/api/server").json();
    assert_eq!(info["allow_edit"], false);
    let checked = post(addr, "/api/editor/check", &json!({"text": INCHWORM}));
    assert_eq!(checked.status, 200, "{}", checked.text());
    assert_eq!(checked.json()["ok"], true);
    let saved = post(
        addr,
        "/api/editor/save",
        &json!({"file": "w.toml", "text": INCHWORM}),
    );
    assert!(saved.expect_error(403).contains("--allow-edit"));
    assert!(!dir.path().join("creatures/w.toml").exists());
    let job = post(
        addr,
        "/api/jobs",
        &json!({"creature": {"example": "inchworm"}}),
    );
    job.expect_error(403);
    assert!(!dir.path().join("runs.db").exists(), "no store was created");
}

#[test]
fn cross_origin_and_non_json_posts_are_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let addr = server(dir.path(), true);
    let host = addr.to_string();
    let body = json!({"file": "w.toml", "text": INCHWORM}).to_string();
    for headers in [
        vec![
            ("Host", host.as_str()),
            ("Origin", "http://evil.example"),
            ("Content-Type", "application/json"),
        ],
        vec![
            ("Host", host.as_str()),
            ("Sec-Fetch-Site", "cross-site"),
            ("Content-Type", "application/json"),
        ],
        vec![
            ("Host", "evil.example"),
            ("Content-Type", "application/json"),
        ],
    ] {
        let reply = send("POST", addr, "/api/editor/save", &headers, body.as_bytes());
        reply.expect_error(403);
    }
    // A form post (what a cross-site page can send without asking) is not JSON.
    let origin = format!("http://{host}");
    let form = send(
        "POST",
        addr,
        "/api/editor/save",
        &[
            ("Host", &host),
            ("Origin", &origin),
            ("Content-Type", "text/plain"),
        ],
        body.as_bytes(),
    );
    assert!(form.expect_error(415).contains("application/json"));
    assert!(!dir.path().join("creatures/w.toml").exists());
    // Too large a body.
    let huge = json!({"text": "#".repeat(sinew_web::MAX_BODY_BYTES + 10)});
    post(addr, "/api/editor/check", &huge).expect_error(413);
}

#[test]
fn saving_stays_in_the_folder_and_keeps_what_was_saved() {
    let dir = tempfile::tempdir().expect("tempdir");
    let addr = server(dir.path(), true);
    for bad in [
        "../escape.toml",
        "sub/x.toml",
        "/tmp/x.toml",
        ".hidden.toml",
        "x.txt",
    ] {
        let reply = post(
            addr,
            "/api/editor/save",
            &json!({"file": bad, "text": INCHWORM}),
        );
        reply.expect_error(400);
        let opened = get(addr, &format!("/api/editor/open?file={bad}"));
        assert!(opened.status == 400, "{bad}: {}", opened.text());
    }
    assert!(!dir.path().join("escape.toml").exists());

    let saved = post(
        addr,
        "/api/editor/save",
        &json!({"file": "worm.toml", "text": INCHWORM}),
    );
    assert_eq!(saved.status, 200, "{}", saved.text());
    let path = dir.path().join("creatures/worm.toml");
    assert_eq!(std::fs::read_to_string(&path).expect("saved"), INCHWORM);

    // Not replaced without overwrite; an invalid creature is never written.
    let other = INCHWORM.replace("name = \"inchworm\"", "name = \"other\"");
    post(
        addr,
        "/api/editor/save",
        &json!({"file": "worm.toml", "text": other}),
    )
    .expect_error(409);
    let broken = INCHWORM.replace(
        "between = [\"tail\", \"middle\"]",
        "between = [\"tail\", \"nobody\"]",
    );
    assert_ne!(broken, INCHWORM, "the test edits a bone");
    let refused = post(
        addr,
        "/api/editor/save",
        &json!({"file": "worm.toml", "text": broken, "overwrite": true}),
    );
    assert_eq!(refused.status, 422, "{}", refused.text());
    let problems = refused.json()["problems"].clone();
    assert_eq!(problems[0]["kind"], "unknownparticle", "{problems}");
    assert_eq!(std::fs::read_to_string(&path).expect("kept"), INCHWORM);
    let replaced = post(
        addr,
        "/api/editor/save",
        &json!({"file": "worm.toml", "text": other, "overwrite": true}),
    );
    assert_eq!(replaced.status, 200, "{}", replaced.text());
    assert_eq!(std::fs::read_to_string(&path).expect("replaced"), other);

    // A link in the folder is never written through.
    #[cfg(unix)]
    {
        let outside = dir.path().join("outside.toml");
        std::fs::write(&outside, "kept").expect("outside");
        std::os::unix::fs::symlink(&outside, dir.path().join("creatures/link.toml")).expect("link");
        post(
            addr,
            "/api/editor/save",
            &json!({"file": "link.toml", "text": INCHWORM, "overwrite": true}),
        )
        .expect_error(403);
        assert_eq!(std::fs::read_to_string(&outside).expect("outside"), "kept");
    }
    let files = get(addr, "/api/editor/files").json();
    assert!(
        files["files"]
            .as_array()
            .expect("files")
            .contains(&json!("worm.toml")),
        "{files}"
    );
}

#[test]
fn the_editor_is_served_the_formats_schema() {
    let dir = tempfile::tempdir().expect("tempdir");
    let addr = server(dir.path(), false);
    let schema = get(addr, "/api/editor/schema").json();
    let served = serde_json::to_value(sinew_core::creature::SCHEMA).expect("JSON");
    assert_eq!(schema, served);
    let paths: Vec<&str> = schema["tables"]
        .as_array()
        .expect("tables")
        .iter()
        .map(|t| t["path"].as_str().expect("a path"))
        .collect();
    assert!(paths.contains(&"torsion_spring") && paths.contains(&"world.segment"));
    let spring = &schema["tables"][paths.iter().position(|p| *p == "spring").expect("spring")];
    assert_eq!(spring["form"], "list");
    assert_eq!(spring["keys"][2]["key"], "stiffness");
    assert_eq!(spring["keys"][2]["default"], "required");
    assert_eq!(spring["keys"][3]["default"], json!({"number": 0.0}));
    let kinds: Vec<&str> = schema["terrain_kinds"]
        .as_array()
        .expect("kinds")
        .iter()
        .map(|k| k["kind"].as_str().expect("a kind"))
        .collect();
    assert_eq!(
        kinds,
        ["stairs", "step", "slope", "rough", "ledges", "gap", "wall"]
    );
}

#[test]
fn the_editor_round_trips_files_and_points_at_parts() {
    let dir = tempfile::tempdir().expect("tempdir");
    let addr = server(dir.path(), false);
    let opened = get(addr, "/api/editor/open?example=quadruped").json();
    let text = opened["text"].as_str().expect("text").to_owned();
    assert_eq!(
        text,
        include_str!("../../../examples/creatures/quadruped.toml")
    );
    // The document sent back unchanged gives the very same bytes, comments and all.
    let mut request = json!({"base": text, "document": opened["document"]});
    let same = post(addr, "/api/editor/check", &request).json();
    assert_eq!(same["text"], opened["text"]);
    assert_eq!(same["ok"], true);
    // One mass changed: one line changes.
    request["document"]["particle"][4]["mass"] = json!(0.5);
    let changed = post(addr, "/api/editor/check", &request).json();
    let new_text = changed["text"].as_str().expect("text");
    let differing: Vec<_> = text
        .lines()
        .zip(new_text.lines())
        .filter(|(a, b)| a != b)
        .collect();
    assert_eq!(differing, vec![("mass = 0.4", "mass = 0.5")]);
    // A problem names its part.
    request["document"]["particle"][4]["mass"] = json!(-1);
    let bad = post(addr, "/api/editor/check", &request).json();
    assert_eq!(bad["ok"], false);
    assert_eq!(
        bad["problems"][0]["part"],
        json!({"section": "particle", "index": 4, "key": "mass"}),
        "{bad}"
    );
    assert!(bad["problems"][0]["line"].as_u64().is_some());
}

#[test]
fn a_dropped_body_falls_and_settles() {
    let dir = tempfile::tempdir().expect("tempdir");
    let addr = server(dir.path(), false);
    let raised = INCHWORM.replace("position = [0.0, 0.0]", "position = [0.0, 0.4]");
    let reply = post(
        addr,
        "/api/editor/drop",
        &json!({"text": raised, "seconds": 2, "fps": 10}),
    );
    assert_eq!(reply.status, 200, "{}", reply.text());
    let body = reply.json();
    let frames = body["frames"].as_array().expect("frames");
    assert_eq!(frames.len(), 21);
    let com_y = |f: &Value| f["com"][1].as_f64().expect("com");
    assert!(
        com_y(&frames[20]) < com_y(&frames[0]),
        "{} -> {}",
        com_y(&frames[0]),
        com_y(&frames[20])
    );
    post(
        addr,
        "/api/editor/drop",
        &json!({"text": raised, "seconds": 99}),
    )
    .expect_error(400);
    let invalid = post(addr, "/api/editor/drop", &json!({"text": "name = 1"}));
    assert_eq!(invalid.status, 422, "{}", invalid.text());
}

fn wait_for(addr: SocketAddr, job: u64, states: &[&str]) -> Value {
    let deadline = Instant::now() + Duration::from_secs(300);
    loop {
        let jobs = get(addr, "/api/jobs").json();
        let found = jobs["jobs"]
            .as_array()
            .expect("jobs")
            .iter()
            .find(|j| j["id"] == job)
            .cloned()
            .expect("job listed");
        if states.iter().any(|s| found["state"] == *s) {
            return found;
        }
        assert!(Instant::now() < deadline, "job stuck: {found}");
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Every generation's best program and statistics, in order.
fn generations(store: &Path, run: i64) -> Vec<(u32, String, u64, u64)> {
    let store = Store::open_read_only(store).expect("store");
    store
        .history(RunId(run))
        .expect("history")
        .iter()
        .map(|g| {
            (
                g.stats.generation,
                g.best_program_json.clone(),
                g.stats.best.to_bits(),
                g.stats.mean.to_bits(),
            )
        })
        .collect()
}

#[test]
fn a_run_stopped_and_resumed_from_the_browser_equals_one_never_stopped() {
    let dir = tempfile::tempdir().expect("tempdir");
    let addr = server(dir.path(), true);
    // Long enough generations that the stop lands mid-run (a few tenths of a second each).
    let options = json!({"population": 40, "generations": 30, "seconds": 3, "seed": 11});
    let start = |_| {
        let reply = post(
            addr,
            "/api/jobs",
            &json!({"creature": {"example": "inchworm"}, "options": options}),
        );
        assert_eq!(reply.status, 202, "{}", reply.text());
        reply.json()["id"].as_u64().expect("id")
    };
    let whole_id = start(());
    let stopped_id = start(());
    // The second job waits in the queue while the first runs.
    assert_eq!(wait_for(addr, stopped_id, &["queued"])["state"], "queued");
    let done = wait_for(addr, whole_id, &["finished", "failed"]);
    assert_eq!(done["state"], "finished", "{done}");
    assert_eq!(done["generations_done"], 30);
    // Then it runs; stop it after two generations.
    let run = loop {
        let job = wait_for(addr, stopped_id, &["running", "finished"]);
        if job["generations_done"].as_u64().unwrap_or(0) >= 2 {
            break job["run_id"].as_i64().expect("run");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let reply = post(addr, &format!("/api/runs/{run}/stop"), &json!({}));
    assert_eq!(reply.status, 200, "{}", reply.text());
    let job = wait_for(addr, stopped_id, &["stopped", "finished", "failed"]);
    assert_eq!(job["state"], "stopped", "{job}");
    let store = dir.path().join("runs.db");
    {
        let open = Store::open_read_only(&store).expect("store");
        let detail = open.run(RunId(run)).expect("run");
        assert_eq!(detail.summary.status, RunStatus::Interrupted);
        assert!(detail.summary.generations_done < 30, "stopped mid-run");
    }
    let resumed = post(addr, &format!("/api/runs/{run}/resume"), &json!({}));
    assert_eq!(resumed.status, 202, "{}", resumed.text());
    let id = resumed.json()["id"].as_u64().expect("id");
    assert_eq!(
        wait_for(addr, id, &["finished", "failed"])["state"],
        "finished"
    );
    let first = done["run_id"].as_i64().expect("run");
    assert_eq!(generations(&store, first).len(), 30);
    assert_eq!(generations(&store, first), generations(&store, run));
    // Nothing to resume on a finished run.
    post(addr, &format!("/api/runs/{first}/resume"), &json!({})).expect_error(409);
}

#[test]
fn bad_evolve_requests_are_refused_before_anything_runs() {
    let dir = tempfile::tempdir().expect("tempdir");
    let addr = server(dir.path(), true);
    for (body, needle) in [
        (
            json!({"creature": {"example": "inchworm"}, "options": {"generations": 0}}),
            "generations",
        ),
        (
            json!({"creature": {"example": "inchworm"}, "options": {"populaton": 5}}),
            "populaton",
        ),
        (
            json!({"creature": {"example": "nobody"}}),
            "no example creature",
        ),
        (
            json!({"creature": {"example": "inchworm"}, "terrains": ["moon"]}),
            "no terrain `moon`",
        ),
        (json!({"creature": {"text": "name = \"x\""}}), "not valid"),
    ] {
        let reply = post(addr, "/api/jobs", &body);
        assert!(
            reply.status == 422 || reply.status == 400,
            "{body}: {}",
            reply.text()
        );
        assert!(reply.text().contains(needle), "{body}: {}", reply.text());
    }
    assert_eq!(get(addr, "/api/jobs").json()["jobs"], json!([]));
    let defaults = get(addr, "/api/evolve/defaults?task=jump").json();
    assert_eq!(defaults["task"], "jump");
    // The form's options are the one list, but the server's threads.
    let names: Vec<&str> = defaults["options"]
        .as_array()
        .expect("options")
        .iter()
        .map(|o| o["name"].as_str().expect("a name"))
        .collect();
    let listed: Vec<&str> = sinew_evolve::SettingsOptions::LIST
        .iter()
        .map(|o| o.name)
        .filter(|&n| n != "threads")
        .collect();
    assert_eq!(names, listed);
    // Each default is the option's value that gives the default run back.
    let mut from_defaults = sinew_evolve::EvolveSettings::default();
    let options: sinew_evolve::SettingsOptions = serde_json::from_value(json!({
        "task": defaults["task"], "population": defaults["population"],
        "seconds": defaults["seconds"], "max_tilt": defaults["max_tilt"],
    }))
    .expect("options");
    options.apply(&mut from_defaults).expect("valid");
    let jump = sinew_evolve::EvolveSettings {
        task: sinew_core::TaskKind::Jump,
        ..sinew_evolve::EvolveSettings::default()
    };
    assert_eq!(from_defaults.resolved(), jump.resolved());
    assert_eq!(
        defaults["count_flight"],
        json!(null),
        "a jump has no flight rule"
    );
    assert!(
        defaults["terrains"]
            .as_array()
            .expect("terrains")
            .contains(&json!("stairs_up"))
    );
}

#[test]
fn a_run_that_cannot_open_its_store_fails_and_leaves_the_file_alone() {
    let dir = tempfile::tempdir().expect("tempdir");
    let addr = server(dir.path(), true);
    // After the server started, something else puts a file that is not a store there.
    let path = dir.path().join("runs.db");
    std::fs::write(&path, "not a store\n").expect("written");
    let reply = post(
        addr,
        "/api/jobs",
        &json!({"creature": {"example": "inchworm"}, "options": {"generations": 2}}),
    );
    assert_eq!(reply.status, 202, "{}", reply.text());
    let id = reply.json()["id"].as_u64().expect("id");
    let job = wait_for(addr, id, &["failed", "finished"]);
    assert_eq!(job["state"], "failed", "{job}");
    assert!(
        job["error"]
            .as_str()
            .is_some_and(|e| e.contains("not a sinew")),
        "{job}"
    );
    assert_eq!(
        std::fs::read_to_string(&path).expect("kept"),
        "not a store\n"
    );
}

#[test]
fn the_queue_is_bounded() {
    let dir = tempfile::tempdir().expect("tempdir");
    let addr = server(dir.path(), true);
    let long = json!({"creature": {"example": "inchworm"},
                      "options": {"population": 60, "generations": 100000, "seconds": 5}});
    let mut ids = Vec::new();
    let mut refused = None;
    for _ in 0..80 {
        let reply = post(addr, "/api/jobs", &long);
        if reply.status == 202 {
            ids.push(reply.json()["id"].as_u64().expect("id"));
        } else {
            refused = Some(reply);
            break;
        }
    }
    let refused = refused.expect("the queue filled up");
    assert!(refused.expect_error(503).contains("waiting already"));
    // One is running and 64 wait: 65 accepted.
    assert_eq!(ids.len(), 65);
    for id in ids.iter().rev() {
        post(addr, &format!("/api/jobs/{id}/stop"), &json!({}));
    }
    let first = wait_for(addr, ids[0], &["stopped", "finished", "failed"]);
    assert_eq!(first["state"], "stopped", "{first}");
}
