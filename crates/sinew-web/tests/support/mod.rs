//! Test support: a store filled through sinew-store, a real server on 127.0.0.1:0, and a tiny
//! HTTP/1.1 client that sends request paths exactly as written (no normalisation of `..`).

#![allow(dead_code)]

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::path::{Path, PathBuf};
use std::time::Duration;

use sinew_core::Program;
use sinew_evolve::EvolveSettings;
use sinew_store::{Checkpoint, Distribution, GenerationRecord, NewRun, RunId, Store};
use sinew_web::{ServeConfig, Server};

/// The example inchworm's creature file.
pub const INCHWORM: &str = include_str!("../../../../examples/creatures/inchworm.toml");

/// The program recorded as generation `g`'s best: valid for the inchworm, different per generation.
pub fn program_for(g: u32) -> Program {
    let mut opcodes = vec![5, 4, 0, 7, 7, 7, 7, 3, 6, 2, 7, 7, 7, 7];
    opcodes.push(g % 7);
    Program::new(opcodes, true)
}

/// Settings of a 3-generation walk of 1 s evaluations.
pub fn settings_json() -> String {
    let mut s = EvolveSettings {
        seconds: Some(1.0),
        ..EvolveSettings::default()
    };
    s.ga.population_size = 8;
    s.ga.termination.generations = Some(3);
    serde_json::to_string(&s).expect("settings serialize")
}

/// Records a run of `creature_text` and returns its id.
pub fn create_run(store: &mut Store, creature_text: &str) -> RunId {
    store
        .create_run(&NewRun {
            creature_name: "inchworm".to_owned(),
            creature_text: creature_text.to_owned(),
            creature_hash: "0000000000000000".to_owned(),
            task: "walk".to_owned(),
            seed: 1,
            sinew_version: "0.1.0".to_owned(),
            settings_json: settings_json(),
        })
        .expect("run created")
}

/// The population recorded for generation `g` (8 individuals, as the settings say): fitness
/// from `worst` (−0.05) to `best` (0.1 · (g + 1)), one of them unstable from generation 1 on,
/// and program lengths 12 to 19.
pub fn distribution_for(g: u32) -> Distribution {
    let best = 0.1 * f64::from(g + 1);
    let mut fitness = vec![
        -0.05,
        0.0,
        0.01,
        0.02,
        best / 3.0,
        best / 2.0,
        best,
        f64::NAN,
    ];
    if g == 0 {
        fitness[7] = 0.03;
    }
    let lengths: Vec<u32> = (12..20).collect();
    Distribution::from_population(&fitness, &lengths)
}

/// Records generation `g` of `run` with `program_json` as its best program.
pub fn record(store: &mut Store, run: RunId, g: u32, program_json: &str) {
    record_with(store, run, g, program_json, Some(distribution_for(g)));
}

/// Records generation `g` of `run` with `program_json` as its best program and this
/// population's `distribution` (`None`: as sinew did before schema version 2).
pub fn record_with(
    store: &mut Store,
    run: RunId,
    g: u32,
    program_json: &str,
    distribution: Option<Distribution>,
) {
    let best = 0.1 * f64::from(g + 1);
    store
        .record_generation(
            run,
            &GenerationRecord {
                stats: sinew_store::GenerationStats {
                    generation: g,
                    best,
                    mean: best / 2.0,
                    median: best / 3.0,
                    worst: -0.05,
                    std_dev: 0.01,
                    mean_length: 15.0,
                    diversity: 8,
                    evaluations: u64::from(8 * (g + 1)),
                    wall_seconds: 0.01,
                    non_finite: distribution.as_ref().map_or(0, |d| d.unstable as usize),
                },
                best_program_json: program_json.to_owned(),
                distribution,
            },
            &Checkpoint {
                generation: g,
                data: vec![1, 2, 3],
            },
        )
        .expect("generation recorded");
}

/// A store at `path` holding run 1: the inchworm with generations 0, 1, 2.
pub fn filled_store(path: &Path) -> Store {
    let mut store = Store::open(path).expect("store opens");
    let run = create_run(&mut store, INCHWORM);
    for g in 0..3 {
        record(&mut store, run, g, &program_for(g).to_json());
    }
    store
}

/// Starts a server for `store` on 127.0.0.1 with a free port, on a thread of its own that
/// lives as long as the test process.
pub fn start(store: PathBuf) -> SocketAddr {
    start_config(ServeConfig {
        store,
        port: 0,
        ..ServeConfig::default()
    })
}

/// Starts a server of `config` (its port should be 0) as [`start`] does.
pub fn start_config(config: ServeConfig) -> SocketAddr {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let runtime = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(1)
            .enable_all()
            .build()
            .expect("runtime");
        runtime.block_on(async move {
            let server = Server::bind(config).await.expect("server binds");
            tx.send(server.local_addr()).expect("address sent");
            server
                .run_until(std::future::pending())
                .await
                .expect("server runs");
        });
    });
    rx.recv_timeout(Duration::from_secs(30))
        .expect("server started")
}

/// A response: status, headers (names lowercase) and body.
#[derive(Debug)]
pub struct Reply {
    pub status: u16,
    pub headers: Vec<(String, String)>,
    pub body: Vec<u8>,
}

impl Reply {
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    pub fn text(&self) -> String {
        String::from_utf8_lossy(&self.body).into_owned()
    }

    pub fn json(&self) -> serde_json::Value {
        serde_json::from_slice(&self.body)
            .unwrap_or_else(|e| panic!("not JSON ({e}): {}", self.text()))
    }

    /// Asserts the status and that the body is `{"error": "<non-empty>"}`; returns the message.
    pub fn expect_error(&self, status: u16) -> String {
        assert_eq!(self.status, status, "{}", self.text());
        assert_eq!(
            self.header("content-type"),
            Some("application/json"),
            "{self:?}"
        );
        let v = self.json();
        let obj = v.as_object().expect("error body is an object");
        assert_eq!(obj.len(), 1, "{v}");
        let message = obj["error"].as_str().expect("error is a string").to_owned();
        assert!(!message.is_empty());
        message
    }
}

/// GETs `path` (sent byte for byte) with `Host: 127.0.0.1:PORT`.
pub fn get(addr: SocketAddr, path: &str) -> Reply {
    request(addr, path, &[("Host", &addr.to_string())])
}

/// GETs `path` with the given headers.
pub fn request(addr: SocketAddr, path: &str, headers: &[(&str, &str)]) -> Reply {
    request_with("GET", addr, path, headers)
}

/// Sends a request with `method` and no body.
pub fn request_with(method: &str, addr: SocketAddr, path: &str, headers: &[(&str, &str)]) -> Reply {
    send(method, addr, path, headers, b"")
}

/// POSTs `body` as JSON, as the app's own pages do (`Origin` of the server itself).
pub fn post(addr: SocketAddr, path: &str, body: &serde_json::Value) -> Reply {
    let host = addr.to_string();
    let origin = format!("http://{host}");
    send(
        "POST",
        addr,
        path,
        &[
            ("Host", &host),
            ("Origin", &origin),
            ("Content-Type", "application/json"),
        ],
        body.to_string().as_bytes(),
    )
}

/// Sends a request with `method`, `headers` and `body` (its length added).
pub fn send(
    method: &str,
    addr: SocketAddr,
    path: &str,
    headers: &[(&str, &str)],
    body: &[u8],
) -> Reply {
    let mut stream = TcpStream::connect(addr).expect("connects");
    stream
        .set_read_timeout(Some(Duration::from_secs(60)))
        .expect("timeout");
    let mut head = format!("{method} {path} HTTP/1.1\r\n");
    for (name, value) in headers {
        head.push_str(&format!("{name}: {value}\r\n"));
    }
    let has_length = headers
        .iter()
        .any(|(n, _)| n.eq_ignore_ascii_case("content-length"));
    if !has_length && (!body.is_empty() || method == "POST") {
        head.push_str(&format!("Content-Length: {}\r\n", body.len()));
    }
    head.push_str("Connection: close\r\n\r\n");
    stream.write_all(head.as_bytes()).expect("request sent");
    // A server may answer (413) before reading a large body, and close: that is not an error.
    let _ = stream.write_all(body);
    let mut raw = Vec::new();
    stream.read_to_end(&mut raw).expect("response read");
    parse(&raw)
}

fn parse(raw: &[u8]) -> Reply {
    let split = raw
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .expect("a complete response head");
    let head = String::from_utf8_lossy(&raw[..split]).into_owned();
    let mut lines = head.split("\r\n");
    let status_line = lines.next().expect("status line");
    let status = status_line
        .split(' ')
        .nth(1)
        .and_then(|s| s.parse().ok())
        .expect("status code");
    let headers: Vec<(String, String)> = lines
        .filter_map(|l| l.split_once(':'))
        .map(|(n, v)| (n.trim().to_ascii_lowercase(), v.trim().to_owned()))
        .collect();
    let rest = &raw[split + 4..];
    let chunked = headers
        .iter()
        .any(|(n, v)| n == "transfer-encoding" && v.contains("chunked"));
    let body = if chunked {
        dechunk(rest)
    } else {
        rest.to_vec()
    };
    Reply {
        status,
        headers,
        body,
    }
}

fn dechunk(mut data: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    loop {
        let Some(end) = data.windows(2).position(|w| w == b"\r\n") else {
            return out;
        };
        let size_text = String::from_utf8_lossy(&data[..end]);
        let size = usize::from_str_radix(size_text.split(';').next().unwrap_or("0").trim(), 16)
            .expect("chunk size");
        if size == 0 {
            return out;
        }
        let start = end + 2;
        out.extend_from_slice(&data[start..start + size]);
        data = &data[start + size + 2..];
    }
}
