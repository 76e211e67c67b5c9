//! `sinew serve --allow-edit` runs an evolution started from the browser exactly as
//! `sinew evolve` runs it: the same settings stored, the same generations, bit for bit.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::{Value, json};
use sinew_store::{RunId, Store};

struct Served {
    child: Child,
    host: String,
}

impl Drop for Served {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn serve(store: &Path, creatures: &Path) -> Served {
    let mut child = Command::new(env!("CARGO_BIN_EXE_sinew"))
        .args(["serve", "--port", "0", "--allow-edit", "--store"])
        .arg(store)
        .arg("--creatures")
        .arg(creatures)
        .stderr(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .expect("sinew serve starts");
    let stderr = child.stderr.take().expect("stderr");
    let mut lines = BufReader::new(stderr).lines();
    let first = lines.next().expect("a line").expect("text");
    let host = first
        .strip_prefix("serving http://")
        .and_then(|rest| rest.split(' ').next())
        .unwrap_or_else(|| panic!("no URL in `{first}`"))
        .to_owned();
    // Keep draining the pipe so the server never blocks on a full one.
    std::thread::spawn(move || for _ in lines {});
    Served { child, host }
}

fn http(host: &str, method: &str, path: &str, body: Option<&Value>) -> Value {
    let mut stream = TcpStream::connect(host).expect("connects");
    let body = body.map(Value::to_string).unwrap_or_default();
    let head = format!(
        "{method} {path} HTTP/1.1\r\nHost: {host}\r\nOrigin: http://{host}\r\n\
         Content-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
        body.len()
    );
    stream.write_all(head.as_bytes()).expect("sent");
    stream.write_all(body.as_bytes()).expect("sent");
    let mut raw = String::new();
    stream.read_to_string(&mut raw).expect("read");
    let (head, rest) = raw.split_once("\r\n\r\n").expect("response");
    assert!(head.starts_with("HTTP/1.1 2"), "{head}\n{rest}");
    // Bodies here are small; axum sends them with a length.
    serde_json::from_str(rest).unwrap_or_else(|e| panic!("{e}: {rest}"))
}

#[test]
fn a_run_started_in_the_browser_is_the_run_sinew_evolve_makes() {
    let dir = tempfile::tempdir().expect("tempdir");
    let creatures = dir.path().join("creatures");
    std::fs::create_dir_all(&creatures).expect("folder");
    let creature = creatures.join("worm.toml");
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/creatures/inchworm.toml"),
        &creature,
    )
    .expect("copied");
    let web_store = dir.path().join("web.db");
    let served = serve(&web_store, &creatures);
    let job = http(
        &served.host,
        "POST",
        "/api/jobs",
        Some(&json!({
            "creature": {"file": "worm.toml"},
            "options": {"population": 12, "generations": 6, "seconds": 1, "seed": 42,
                        "max_tilt": "75", "selection": "rank"},
            "terrains": ["flat", "rough"],
        })),
    );
    let id = job["id"].as_u64().expect("job id");
    let deadline = Instant::now() + Duration::from_secs(300);
    let run = loop {
        let jobs = http(&served.host, "GET", "/api/jobs", None);
        let mine = jobs["jobs"]
            .as_array()
            .expect("jobs")
            .iter()
            .find(|j| j["id"] == id)
            .cloned()
            .expect("listed");
        if mine["state"] == "finished" {
            break mine["run_id"].as_i64().expect("run id");
        }
        assert!(mine["state"] != "failed", "{mine}");
        assert!(Instant::now() < deadline, "{mine}");
        std::thread::sleep(Duration::from_millis(50));
    };

    let cli_store = dir.path().join("cli.db");
    let terrain = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/terrains/rough.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_sinew"))
        .arg("evolve")
        .arg(&creature)
        .args([
            "--population",
            "12",
            "--generations",
            "6",
            "--seconds",
            "1",
            "--seed",
            "42",
            "--max-tilt",
            "75",
            "--selection",
            "rank",
            "--terrain",
            "flat",
            "--terrain",
        ])
        .arg(&terrain)
        .arg("--store")
        .arg(&cli_store)
        .arg("--quiet")
        .output()
        .expect("sinew evolve runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    let web = Store::open_read_only(&web_store).expect("web store");
    let cli = Store::open_read_only(&cli_store).expect("cli store");
    let web_run = web.run(RunId(run)).expect("web run");
    let cli_run = cli.run(RunId(1)).expect("cli run");
    assert_eq!(web_run.creature_text, cli_run.creature_text);
    assert_eq!(web_run.creature_hash, cli_run.creature_hash);
    // The stored terrains carry their names: the web's example name, the CLI's file name.
    let settings = |text: &str| {
        let mut v: Value = serde_json::from_str(text).expect("settings");
        for t in v["terrains"].as_array_mut().expect("terrains") {
            t["name"] = Value::Null;
        }
        v
    };
    assert_eq!(
        settings(&web_run.settings_json),
        settings(&cli_run.settings_json)
    );
    let generations = |store: &Store, run: RunId| {
        store
            .history(run)
            .expect("history")
            .iter()
            .map(|g| {
                (
                    g.best_program_json.clone(),
                    g.stats.best.to_bits(),
                    g.stats.mean.to_bits(),
                    g.stats.worst.to_bits(),
                )
            })
            .collect::<Vec<_>>()
    };
    let from_web = generations(&web, RunId(run));
    assert_eq!(from_web.len(), 6);
    assert_eq!(from_web, generations(&cli, RunId(1)));
}

#[test]
fn stopping_the_server_interrupts_its_run_which_resumes_to_the_same_end() {
    let dir = tempfile::tempdir().expect("tempdir");
    let creatures = dir.path().join("creatures");
    let store = dir.path().join("web.db");
    let mut served = serve(&store, &creatures);
    // Enough work (several seconds) that SIGTERM lands mid-run.
    let options = json!({"population": 60, "generations": 300, "seconds": 5, "seed": 3});
    let job = http(
        &served.host,
        "POST",
        "/api/jobs",
        Some(&json!({"creature": {"example": "inchworm"}, "options": options})),
    );
    let id = job["id"].as_u64().expect("job id");
    let deadline = Instant::now() + Duration::from_secs(120);
    let run = loop {
        let jobs = http(&served.host, "GET", "/api/jobs", None);
        let mine = jobs["jobs"][0].clone();
        assert_eq!(mine["id"], id);
        if mine["generations_done"].as_u64().unwrap_or(0) >= 2 {
            break mine["run_id"].as_i64().expect("run id");
        }
        assert!(Instant::now() < deadline, "{mine}");
        std::thread::sleep(Duration::from_millis(20));
    };
    let pid = served.child.id().to_string();
    let killed = Command::new("kill")
        .args(["-TERM", &pid])
        .status()
        .expect("kill runs");
    assert!(killed.success());
    let status = served.child.wait().expect("server exits");
    assert_eq!(status.code(), Some(0), "a clean stop");
    let detail = Store::open_read_only(&store)
        .expect("store")
        .run(RunId(run))
        .expect("run");
    assert_eq!(detail.summary.status, sinew_store::RunStatus::Interrupted);
    let done = detail.summary.generations_done;
    assert!((2..300).contains(&done), "stopped mid-run at {done}");
    // `sinew evolve --resume` continues it; the CLI sees the browser's run.
    let out = Command::new(env!("CARGO_BIN_EXE_sinew"))
        .args(["evolve", "--resume", &run.to_string(), "--quiet", "--store"])
        .arg(&store)
        .output()
        .expect("resume runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let detail = Store::open_read_only(&store)
        .expect("store")
        .run(RunId(run))
        .expect("run");
    assert_eq!(detail.summary.status, sinew_store::RunStatus::Finished);
    assert_eq!(detail.summary.generations_done, 300);
}
