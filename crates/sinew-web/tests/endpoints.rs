//! Every endpoint of the web app, over a real socket on 127.0.0.1: status codes, JSON shapes,
//! 400 and 404 answers, path traversal, the host check, and live updates.

mod support;

use sinew_core::{Creature, play};
use sinew_store::{RunId, Store};
use sinew_web::{ServeConfig, Server, WebError};
use support::{
    INCHWORM, create_run, filled_store, get, program_for, record, request, request_with, start,
};

fn served_store() -> (tempfile::TempDir, std::net::SocketAddr, Store) {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("runs.db");
    let store = filled_store(&path);
    let addr = start(path);
    (dir, addr, store)
}

#[test]
fn a_missing_store_is_an_empty_list_with_a_hint() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("not-yet.db");
    let addr = start(path.clone());

    let runs = get(addr, "/api/runs");
    assert_eq!(runs.status, 200);
    assert_eq!(runs.json(), serde_json::json!([]));

    let changes = get(addr, "/api/changes").json();
    assert_eq!(changes["state"], "missing");
    assert_eq!(changes["change"], 0);
    let hint = changes["hint"].as_str().expect("a hint");
    assert!(hint.contains("sinew evolve"), "{hint}");

    get(addr, "/api/runs/1").expect_error(404);
    assert!(!path.exists(), "the server must never create the store");

    // The store appears while the server runs: the next request sees it.
    let store = filled_store(&path);
    let runs = get(addr, "/api/runs").json();
    assert_eq!(runs.as_array().map(Vec::len), Some(1));
    let changes = get(addr, "/api/changes").json();
    assert_eq!(changes["state"], "ready");
    assert_eq!(changes["hint"], serde_json::Value::Null);
    assert_eq!(
        changes["change"].as_u64(),
        Some(store.latest_change().expect("counter"))
    );
}

#[test]
fn runs_list_has_the_documented_fields() {
    let (_dir, addr, _store) = served_store();
    let reply = get(addr, "/api/runs");
    assert_eq!(reply.status, 200);
    assert_eq!(reply.header("content-type"), Some("application/json"));
    assert_eq!(reply.header("cache-control"), Some("no-store"));
    let runs = reply.json();
    let runs = runs.as_array().expect("an array");
    assert_eq!(runs.len(), 1);
    let run = &runs[0];
    assert_eq!(run["run_id"], 1);
    assert_eq!(run["status"], "running");
    assert_eq!(run["creature"], "inchworm");
    assert_eq!(run["task"], "walk");
    assert_eq!(run["generations_done"], 3);
    assert_eq!(run["generations_planned"], 3);
    assert_eq!(run["seed"], "1");
    let best = run["best_fitness"].as_f64().expect("best fitness");
    assert!((best - 0.3).abs() < 1e-12, "{best}");
    assert!(run["created_at"].as_str().is_some_and(|s| s.ends_with('Z')));
}

#[test]
fn run_detail_and_history() {
    let (_dir, addr, _store) = served_store();
    let detail = get(addr, "/api/runs/1").json();
    assert_eq!(detail["run_id"], 1);
    assert_eq!(detail["best_generation"], 2);
    assert_eq!(detail["seconds"], 1.0);
    assert_eq!(detail["settings"]["ga"]["population_size"], 8);
    assert_eq!(detail["settings"]["task"], "walk");
    assert!(
        detail["fitness_description"]
            .as_str()
            .is_some_and(|s| s.contains("the gait the body settles into"))
    );

    let history = get(addr, "/api/runs/1/history").json();
    let rows = history.as_array().expect("an array");
    assert_eq!(rows.len(), 3);
    for (g, row) in rows.iter().enumerate() {
        assert_eq!(row["generation"], g);
        for key in ["best", "mean", "median", "worst", "std_dev", "mean_length"] {
            assert!(row[key].is_f64(), "{key} in {row}");
        }
        assert!(row["non_finite"].is_u64(), "{row}");
        assert!(row.get("best_program_json").is_none(), "{row}");
    }
    assert_eq!(rows[1]["worst"], -0.05);
}

#[test]
fn creature_is_described_with_its_parts_and_opcodes() {
    let (_dir, addr, _store) = served_store();
    let c = get(addr, "/api/runs/1/creature").json();
    assert_eq!(c["name"], "inchworm");
    let names: Vec<&str> = c["particles"]
        .as_array()
        .expect("particles")
        .iter()
        .filter_map(|p| p["name"].as_str())
        .collect();
    assert_eq!(names, ["tail", "middle", "head"]);
    assert_eq!(
        c["particles"][1]["position"],
        serde_json::json!([0.25, 0.12])
    );
    assert_eq!(c["bones"].as_array().map(Vec::len), Some(2));
    assert_eq!(c["joints"][0]["min_angle"], -150.0);
    assert_eq!(c["springs"][0]["name"], "belly");
    assert_eq!(c["claws"][1]["name"], "front_foot");
    assert_eq!(c["opcodes"].as_array().map(Vec::len), Some(7));
    assert_eq!(c["opcodes"][5]["text"], "claw front_foot: grip");
    assert_eq!(c["world"]["ground"], 0.0);
    assert_eq!(c["source"], INCHWORM);
}

#[test]
fn program_download_is_the_recorded_program() {
    let (_dir, addr, _store) = served_store();
    let reply = get(addr, "/api/runs/1/generations/1/program");
    assert_eq!(reply.status, 200);
    let program: sinew_core::Program =
        sinew_core::Program::from_json(&reply.text()).expect("a program file");
    assert_eq!(program, program_for(1));
    assert_eq!(
        reply.header("content-disposition"),
        Some("inline; filename=\"inchworm-run1-gen1.json\"")
    );
    let best = get(addr, "/api/runs/1/generations/best/program");
    assert_eq!(
        sinew_core::Program::from_json(&best.text()).expect("program"),
        program_for(2)
    );
    let latest = get(addr, "/api/runs/1/generations/latest/program");
    assert_eq!(latest.body, best.body);
}

#[test]
fn replay_frames_are_the_deterministic_playback() {
    let (_dir, addr, _store) = served_store();
    let r = get(addr, "/api/runs/1/generations/2/replay?fps=10").json();
    assert_eq!(r["run_id"], 1);
    assert_eq!(r["generation"], 2);
    assert_eq!(r["fps"], 10);
    assert_eq!(r["seconds"], 1.0);
    assert_eq!(r["physics_hz"], 500);
    assert_eq!(r["task"], "walk");
    let frames = r["frames"].as_array().expect("frames");
    assert_eq!(frames.len(), 11, "1 s at 10 fps, both ends");
    for (k, f) in frames.iter().enumerate() {
        assert_eq!(f["step"], 50 * k);
        assert_eq!(f["positions"].as_array().map(Vec::len), Some(3));
        assert_eq!(f["springs"].as_array().map(Vec::len), Some(1));
        assert_eq!(f["claws"].as_array().map(Vec::len), Some(2));
        assert!(f["com"].is_array());
    }
    assert_eq!(frames[0]["op"], serde_json::Value::Null);
    assert_eq!(frames[0]["springs"][0], "relaxed");
    assert_eq!(frames[0]["claws"][0], "released");
    assert!(frames.iter().any(|f| f["claws"][1] == "anchored"), "{r}");
    assert!(
        frames.iter().any(|f| f["springs"][0] == "contracted"),
        "{r}"
    );
    assert!(
        frames
            .iter()
            .all(|f| f["op"].is_null() || f["op"].as_u64() < Some(15))
    );

    let listing = r["listing"].as_array().expect("listing");
    assert_eq!(listing.len(), 15);
    assert_eq!(listing[0]["text"], "claw front_foot: grip");
    assert_eq!(listing[3]["text"], "nothing");
    assert_eq!(listing[0]["t"], 0.005);

    let creature = Creature::from_toml(INCHWORM).expect("inchworm");
    let offline = play(&creature, &program_for(2), 1.0);
    assert_eq!(
        r["summary"]["state_hash"],
        format!("{:016x}", offline.state_hash)
    );
    assert_eq!(r["summary"]["displacement"], offline.displacement);
    // The motion measures of the whole replay, as `sinew run` computes them.
    let motion = &r["summary"]["motion"];
    assert_eq!(motion["max_tilt_deg"], offline.motion.max_tilt_deg);
    assert_eq!(motion["turns"], offline.motion.turns);
    assert_eq!(motion["airborne_share"], offline.motion.airborne_share);
    assert_eq!(motion["muscle_work"], offline.motion.muscle_work);
    assert_eq!(r["summary"]["tilted_at"], serde_json::Value::Null);
    let last = frames.last().expect("a last frame");
    assert_eq!(last["com"][0], offline.final_center_of_mass.x);

    // The default is 30 fps over the run's evaluation time.
    let r = get(addr, "/api/runs/1/generations/best/replay").json();
    assert_eq!(r["fps"], 30);
    assert_eq!(r["frames"].as_array().map(Vec::len), Some(31));
    let r = get(addr, "/api/runs/1/generations/0/replay?seconds=0.5&fps=4").json();
    assert_eq!(r["frames"].as_array().map(Vec::len), Some(3));
}

#[test]
fn unknown_ids_are_404_with_a_json_error() {
    let (_dir, addr, _store) = served_store();
    for path in [
        "/api/runs/99",
        "/api/runs/99/history",
        "/api/runs/99/creature",
        "/api/runs/99/generations/0/program",
        "/api/runs/99/generations/0/replay",
        "/api/runs/99/generations/0/replay.gif",
        "/api/runs/1/generations/3/program",
        "/api/runs/1/generations/4000000000/replay",
        "/api/nothing",
        "/api/runs/1/nothing",
    ] {
        let message = get(addr, path).expect_error(404);
        if path.contains("/99") {
            assert!(message.contains("no run 99"), "{path}: {message}");
        }
    }
    let message = get(addr, "/api/runs/1/generations/3/replay").expect_error(404);
    assert!(message.contains("generations 0 to 2"), "{message}");
}

#[test]
fn malformed_ids_and_queries_are_400_with_a_json_error() {
    let (_dir, addr, _store) = served_store();
    for path in [
        "/api/runs/abc",
        "/api/runs/0",
        "/api/runs/-1",
        "/api/runs/1.5/history",
        "/api/runs/99999999999999999999999",
        "/api/runs/%FF",
        "/api/runs/x/creature",
        "/api/runs/1/generations/x/program",
        "/api/runs/1/generations/-1/replay",
        "/api/runs/1/generations/1e3/replay",
        "/api/runs/1/generations/0/replay?fps=abc",
        "/api/runs/1/generations/0/replay?fps=0",
        "/api/runs/1/generations/0/replay?fps=121",
        "/api/runs/1/generations/0/replay?fps=-3",
        "/api/runs/1/generations/0/replay?seconds=-1",
        "/api/runs/1/generations/0/replay?seconds=0",
        "/api/runs/1/generations/0/replay?seconds=nan",
        "/api/runs/1/generations/0/replay?seconds=inf",
        "/api/runs/1/generations/0/replay?seconds=1e9",
        "/api/runs/1/generations/0/replay?seconds=",
        "/api/runs/1/generations/0/replay?fps=30&fps=31",
        "/api/runs/1/generations/0/replay?speed=2",
        "/api/runs/1/generations/0/replay?%ZZ",
    ] {
        get(addr, path).expect_error(400);
    }
}

#[test]
fn no_path_reads_a_file_outside_the_embedded_assets() {
    let (_dir, addr, _store) = served_store();
    for path in [
        "/../Cargo.toml",
        "/%2e%2e/Cargo.toml",
        "/%2E%2E/%2E%2E/Cargo.toml",
        "/static/../../etc/passwd",
        "/static/..%2f..%2fCargo.toml",
        "/static/%2e%2e%2f%2e%2e%2fCargo.toml",
        "/static/",
        "/static/app.css/..",
        "/static/app.css%00.txt",
        "/static/Cargo.toml",
        "/static/lib.rs",
        "//etc/passwd",
        "/etc/passwd",
        "/Cargo.toml",
        "/src/lib.rs",
        "/crates/sinew-web/Cargo.toml",
        "/runs/1/../../Cargo.toml",
    ] {
        let reply = get(addr, path);
        assert_eq!(reply.status, 404, "{path}: {}", reply.text());
        let body = reply.text();
        assert!(
            !body.contains("[package]") && !body.contains("root:") && !body.contains("mod "),
            "{path}: {body}"
        );
    }
    // A backslash is not even a valid request target: refused before any route.
    let reply = get(addr, "/static/..\\..\\Cargo.toml");
    assert!(matches!(reply.status, 400 | 404), "{}", reply.status);
    assert!(!reply.text().contains("[package]"));
}

#[test]
fn pages_and_static_files() {
    let (_dir, addr, _store) = served_store();
    for (path, marker) in [
        ("/", "/static/runs.js"),
        ("/runs/1", "/static/run.js"),
        ("/runs/1/creature", "/static/creature.js"),
    ] {
        let reply = get(addr, path);
        assert_eq!(reply.status, 200, "{path}");
        assert_eq!(
            reply.header("content-type"),
            Some("text/html; charset=utf-8")
        );
        assert!(reply.text().contains(marker), "{path}");
        let csp = reply.header("content-security-policy").expect("a CSP");
        assert!(csp.contains("script-src 'self'"), "{csp}");
        assert_eq!(reply.header("x-content-type-options"), Some("nosniff"));
    }
    for (name, kind) in [
        ("app.css", "text/css; charset=utf-8"),
        ("common.js", "text/javascript; charset=utf-8"),
        ("chart.js", "text/javascript; charset=utf-8"),
        ("scene.js", "text/javascript; charset=utf-8"),
        ("runs.js", "text/javascript; charset=utf-8"),
        ("run.js", "text/javascript; charset=utf-8"),
        ("creature.js", "text/javascript; charset=utf-8"),
        ("favicon.svg", "image/svg+xml"),
    ] {
        let reply = get(addr, &format!("/static/{name}"));
        assert_eq!(reply.status, 200, "{name}");
        assert_eq!(reply.header("content-type"), Some(kind), "{name}");
        assert!(!reply.body.is_empty());
    }
    // Pages of unknown or malformed runs are error pages, not the app.
    let missing = request(
        addr,
        "/runs/99",
        &[("Host", "127.0.0.1"), ("Accept", "text/html")],
    );
    assert_eq!(missing.status, 404);
    assert!(missing.text().contains("no run 99"));
    assert!(!missing.text().contains("<script"));
    assert_eq!(get(addr, "/runs/abc").status, 400);
    assert_eq!(get(addr, "/runs/1/creature/x").status, 404);
    // Browsers get a page for unknown paths, other clients JSON.
    let page = request(
        addr,
        "/nowhere",
        &[("Host", "localhost"), ("Accept", "text/html,*/*")],
    );
    assert_eq!(page.status, 404);
    assert!(page.text().starts_with("<!doctype html>"));
    get(addr, "/nowhere").expect_error(404);
}

#[test]
fn only_loopback_host_names_are_answered() {
    let (_dir, addr, _store) = served_store();
    let port = addr.port();
    for host in [
        format!("127.0.0.1:{port}"),
        format!("localhost:{port}"),
        "localhost".to_owned(),
    ] {
        assert_eq!(
            request(addr, "/api/runs", &[("Host", &host)]).status,
            200,
            "{host}"
        );
    }
    for host in ["evil.example", "evil.example:7878", "192.168.1.2:80"] {
        let reply = request(addr, "/api/runs", &[("Host", host)]);
        let message = reply.expect_error(403);
        assert!(message.contains("localhost"), "{message}");
    }
}

#[test]
fn changes_and_lists_follow_a_run_in_progress() {
    let (_dir, addr, mut store) = served_store();
    let before = get(addr, "/api/changes").json()["change"]
        .as_u64()
        .expect("a counter");
    let run = create_run(&mut store, INCHWORM);
    assert_eq!(run, RunId(2));
    let after_create = get(addr, "/api/changes").json()["change"]
        .as_u64()
        .expect("a counter");
    assert!(after_create > before);
    assert_eq!(get(addr, "/api/runs").json()[0]["generations_done"], 0);
    assert_eq!(
        get(addr, "/api/runs/2").json()["best_generation"],
        serde_json::Value::Null
    );
    assert_eq!(
        get(addr, "/api/runs/2/history").json(),
        serde_json::json!([])
    );
    get(addr, "/api/runs/2/generations/best/replay").expect_error(404);

    record(&mut store, run, 0, &program_for(0).to_json());
    let after_record = get(addr, "/api/changes").json()["change"]
        .as_u64()
        .expect("a counter");
    assert!(after_record > after_create);
    let runs = get(addr, "/api/runs").json();
    assert_eq!(runs[0]["run_id"], 2, "newest first");
    assert_eq!(runs[0]["generations_done"], 1);
    assert_eq!(
        get(addr, "/api/runs/2/history")
            .json()
            .as_array()
            .map(Vec::len),
        Some(1)
    );
}

#[test]
fn damaged_records_are_500_with_a_json_error_never_a_panic() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("runs.db");
    let mut store = filled_store(&path);
    record(&mut store, RunId(1), 3, "this is not a program");
    let bad_creature = create_run(&mut store, "name = 3\n");
    record(&mut store, bad_creature, 0, &program_for(0).to_json());
    let addr = start(path);

    let message = get(addr, "/api/runs/1/generations/3/replay").expect_error(500);
    assert!(message.contains("cannot be read"), "{message}");
    get(addr, "/api/runs/1/generations/3/program").expect_error(500);
    get(addr, "/api/runs/2/creature").expect_error(500);
    get(addr, "/api/runs/2/generations/0/replay").expect_error(500);
    // The rest of the store still answers.
    assert_eq!(get(addr, "/api/runs").status, 200);
    assert_eq!(get(addr, "/api/runs/1/generations/2/replay").status, 200);
}

#[tokio::test]
async fn start_up_refuses_bad_stores_and_busy_ports() {
    let dir = tempfile::tempdir().expect("temp dir");
    let text = dir.path().join("notes.txt");
    std::fs::write(&text, "not a database at all").expect("written");
    let config = |store| ServeConfig {
        store,
        port: 0,
        ..ServeConfig::default()
    };
    let e = Server::bind(config(text)).await.expect_err("not a store");
    assert!(matches!(e, WebError::Store(_)), "{e}");
    let e = Server::bind(config(dir.path().to_owned()))
        .await
        .expect_err("a directory");
    assert!(matches!(e, WebError::Store(_)), "{e}");

    let first = Server::bind(config(dir.path().join("a.db")))
        .await
        .expect("binds");
    assert!(first.local_addr().ip().is_loopback());
    assert_ne!(first.local_addr().port(), 0);
    assert_eq!(
        first.banner()[0],
        format!("serving http://{} (local only)", first.local_addr())
    );
    assert!(first.banner().iter().any(|l| l.starts_with("note: ")));
    let busy = ServeConfig {
        store: dir.path().join("a.db"),
        port: first.local_addr().port(),
        ..ServeConfig::default()
    };
    let e = Server::bind(busy).await.expect_err("the port is taken");
    assert!(matches!(e, WebError::Bind { .. }), "{e}");
    assert!(e.to_string().contains("--port"), "{e}");
}

#[test]
fn replay_gif_is_an_animated_gif_from_sinew_render() {
    let (_dir, addr, _store) = served_store();
    let reply = get(
        addr,
        "/api/runs/1/generations/best/replay.gif?width=96&height=64&fps=5&seconds=1",
    );
    assert_eq!(reply.status, 200, "{}", reply.text());
    assert_eq!(reply.header("content-type"), Some("image/gif"));
    assert_eq!(
        reply.header("content-disposition"),
        Some("inline; filename=\"inchworm-run1-gen2.gif\"")
    );
    assert!(reply.body.starts_with(b"GIF89a"), "not a GIF");
    assert_eq!(&reply.body[6..10], &[96, 0, 64, 0], "logical screen size");
    assert_eq!(reply.body.last(), Some(&0x3b), "GIF trailer");
    // The same request gives the same bytes: rendering is deterministic.
    let again = get(
        addr,
        "/api/runs/1/generations/best/replay.gif?width=96&height=64&fps=5&seconds=1",
    );
    assert_eq!(again.body, reply.body);

    for bad in [
        "width=5000",
        "height=8",
        "fps=0",
        "fps=100",
        "seconds=-1",
        "seconds=1000",
        "width=abc",
        "colour=red",
        "width=1280&height=1280&fps=50&seconds=60",
    ] {
        get(addr, &format!("/api/runs/1/generations/0/replay.gif?{bad}")).expect_error(400);
    }
    get(addr, "/api/runs/1/generations/9/replay.gif").expect_error(404);
}

#[test]
fn export_writes_what_sinew_export_writes() {
    let (_dir, addr, _store) = served_store();
    let glb = get(
        addr,
        "/api/runs/1/generations/best/export/walk.glb?seconds=1",
    );
    assert_eq!(glb.status, 200, "{}", glb.text());
    assert_eq!(glb.header("content-type"), Some("model/gltf-binary"));
    assert_eq!(
        glb.header("content-disposition"),
        Some("attachment; filename=\"walk.glb\"")
    );
    assert_eq!(&glb.body[..4], b"glTF");
    let json = get(
        addr,
        "/api/runs/1/generations/0/export/walk.json?seconds=1&fps=10&in_place=true",
    );
    assert_eq!(json.status, 200, "{}", json.text());
    let doc = json.json();
    assert_eq!(doc["format"], "sinew-animation");
    assert_eq!(doc["times"].as_array().map(Vec::len), Some(11));
    assert_eq!(doc["in_place"], true);
    let gltf = get(addr, "/api/runs/1/generations/best/export/w.gltf?seconds=1");
    assert_eq!(gltf.header("content-type"), Some("model/gltf+json"));
    assert_eq!(gltf.json()["asset"]["version"], "2.0");
    for bad in [
        "export/walk.fbx",
        "export/walk",
        "export/walk.glb?fps=0",
        "export/walk.glb?seconds=0",
        "export/walk.glb?seconds=100",
        "export/walk.glb?cycle=maybe",
        "export/walk.glb?colour=red",
    ] {
        get(addr, &format!("/api/runs/1/generations/0/{bad}")).expect_error(400);
    }
    get(addr, "/api/runs/1/generations/9/export/walk.glb").expect_error(404);
}

#[test]
fn reads_refuse_other_methods() {
    let (_dir, addr, _store) = served_store();
    let host = addr.to_string();
    for method in ["POST", "PUT", "DELETE", "PATCH"] {
        let reply = request_with(
            method,
            addr,
            "/api/runs",
            &[("Host", host.as_str()), ("Content-Length", "0")],
        );
        let message = reply.expect_error(405);
        assert!(message.contains("GET"), "{message}");
        assert!(
            reply
                .header("allow")
                .is_some_and(|a| a.starts_with("GET, HEAD")),
            "{reply:?}"
        );
    }
    let head = request_with("HEAD", addr, "/api/runs/1", &[("Host", host.as_str())]);
    assert_eq!(head.status, 200);
    assert!(head.body.is_empty());
}

#[test]
fn a_creature_on_terrain_with_senses_is_described_with_its_ground_and_conditions() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("runs.db");
    let mut store = Store::open(&path).expect("new store");
    let text = format!(
        "{INCHWORM}\n[senses]\n\n[[world.terrain]]\nkind = \"step\"\nat = 1.0\nheight = 0.05\n"
    );
    let run = create_run(&mut store, &text);
    record(&mut store, run, 0, &program_for(0).to_json());
    let addr = start(path);
    let c = get(addr, &format!("/api/runs/{run}/creature")).json();
    let terrain = c["world"]["terrain"].as_array().expect("terrain vertices");
    let points: Vec<(f64, f64)> = terrain
        .iter()
        .map(|v| (v[0].as_f64().expect("x"), v[1].as_f64().expect("y")))
        .collect();
    assert_eq!(points.first(), Some(&(-1.0e4, 0.0)));
    assert_eq!(points.last(), Some(&(1.0e4, 0.05)));
    assert!(
        points.contains(&(1.0, 0.0)) && points.contains(&(1.0, 0.05)),
        "{points:?}"
    );
    // 7 actuator op-codes, then two per sense: two feet and one joint.
    let ops = c["opcodes"].as_array().expect("opcodes");
    assert_eq!(ops.len(), 7 + 2 * 3);
    assert_eq!(ops[7]["text"], "if tail touches");
    // The plain inchworm has no terrain to draw.
    let (_dir2, addr2, _store2) = served_store();
    let plain = get(addr2, "/api/runs/1/creature").json();
    assert_eq!(plain["world"]["terrain"], serde_json::json!([]));
}
