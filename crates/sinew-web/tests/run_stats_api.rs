//! The statistics endpoints over a real socket: percentiles, histograms and program length per
//! generation, the motion measures of each generation's best, their limits, and runs recorded
//! without a distribution (by an older sinew).

mod support;

use serde_json::Value;
use sinew_core::{Creature, evaluate};
use sinew_evolve::{EvolveSettings, percentile};
use sinew_store::{RunId, Store};
use support::{
    INCHWORM, create_run, distribution_for, filled_store, get, program_for, record, settings_json,
    start,
};

fn served() -> (tempfile::TempDir, std::net::SocketAddr, Store) {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("runs.db");
    let store = filled_store(&path);
    let addr = start(path);
    (dir, addr, store)
}

/// `x` as the server writes it and a client reads it back: serde_json's default float parser may
/// be one unit in the last place off, so a value is compared after the same trip through text.
fn via_json<T: serde::Serialize>(x: T) -> Value {
    serde_json::from_str(&serde_json::to_string(&x).expect("serializes")).expect("parses")
}

fn f64s(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

#[test]
fn stats_are_the_recorded_populations_percentiles_histograms_and_lengths() {
    let (_dir, addr, _store) = served();
    let reply = get(addr, "/api/runs/1/stats");
    assert_eq!(reply.status, 200, "{}", reply.text());
    assert_eq!(reply.header("cache-control"), Some("no-store"));
    let s = reply.json();
    assert_eq!(s["run_id"], 1);
    assert_eq!(s["percentiles"], serde_json::json!([10.0, 50.0, 90.0]));
    assert_eq!(s["recorded"], 3);
    assert_eq!(s["note"], Value::Null);
    let edges = f64s(&s["bins"]["edges"]);
    let width = s["bins"]["width"].as_f64().expect("a width");
    assert!(edges.len() >= 2 && width > 0.0);
    assert!(
        edges.windows(2).all(|w| (w[1] - w[0] - width).abs() < 1e-9),
        "{edges:?}"
    );
    assert!(
        edges[0] <= -0.05 && *edges.last().expect("edge") >= 0.3,
        "{edges:?}"
    );
    let rows = s["generations"].as_array().expect("generations");
    assert_eq!(rows.len(), 3);
    for (g, row) in rows.iter().enumerate() {
        let d = distribution_for(g as u32);
        assert_eq!(row["generation"], g);
        assert_eq!(row["recorded"], true);
        assert_eq!(row["population"], 8);
        assert_eq!(row["unstable"], if g == 0 { 0 } else { 1 });
        for (key, p) in [("p10", 10.0), ("p50", 50.0), ("p90", 90.0)] {
            assert_eq!(
                row[key],
                via_json(percentile(&d.fitness, p)),
                "{key} of {g}"
            );
        }
        // Recorded summary statistics come through as they are.
        assert_eq!(row["best"], via_json(0.1 * (g as f64 + 1.0)));
        assert_eq!(row["worst"], -0.05);
        assert_eq!(row["length_mean"], 15.0);
        assert_eq!(
            (row["length_min"].as_u64(), row["length_max"].as_u64()),
            (Some(12), Some(19))
        );
        assert_eq!(row["length_median"], 15.5);
        let counts = row["histogram"]["counts"].as_array().expect("counts");
        assert_eq!(
            counts.len(),
            edges.len() - 1,
            "the run's bins in every generation"
        );
        let total: u64 = counts
            .iter()
            .map(|c| c.as_u64().expect("count"))
            .sum::<u64>()
            + row["histogram"]["below"].as_u64().expect("below");
        assert_eq!(
            total,
            d.fitness.len() as u64,
            "every finite value counted once"
        );
    }
}

/// Records generation `g` of `run` without a distribution, as sinew did before schema version 2.
fn record_without_distribution(store: &mut Store, run: RunId, g: u32) {
    support::record_with(store, run, g, &program_for(g).to_json(), None);
}

#[test]
fn a_run_recorded_without_distributions_says_so_and_keeps_its_summary() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("runs.db");
    let mut store = Store::open(&path).expect("store");
    let old = create_run(&mut store, INCHWORM);
    for g in 0..2 {
        record_without_distribution(&mut store, old, g);
    }
    // A run recorded by an older sinew and resumed by this one: partly recorded.
    let mixed = create_run(&mut store, INCHWORM);
    record_without_distribution(&mut store, mixed, 0);
    record(&mut store, mixed, 1, &program_for(1).to_json());
    let addr = start(path);

    let s = get(addr, "/api/runs/1/stats").json();
    assert_eq!(s["recorded"], 0);
    assert_eq!(s["bins"], Value::Null);
    let note = s["note"].as_str().expect("a note");
    assert!(note.contains("not recorded for this run"), "{note}");
    for row in s["generations"].as_array().expect("generations") {
        assert_eq!(row["recorded"], false);
        for key in ["p10", "p50", "p90", "histogram", "length_min", "population"] {
            assert_eq!(row[key], Value::Null, "{key}");
        }
        assert!(row["best"].is_f64() && row["mean"].is_f64());
        assert_eq!(row["length_mean"], 15.0);
    }

    let s = get(addr, "/api/runs/2/stats").json();
    assert_eq!(s["recorded"], 1);
    assert!(
        s["note"]
            .as_str()
            .is_some_and(|n| n.contains("1 of this run's 2")),
        "{s}"
    );
    assert_eq!(s["generations"][0]["histogram"], Value::Null);
    assert!(s["generations"][1]["histogram"]["counts"].is_array());
    // Measures need only the best programs, which every generation has.
    let m = get(addr, "/api/runs/1/measures").json();
    assert_eq!(m["measured"].as_array().map(Vec::len), Some(2));
}

#[test]
fn measures_are_each_generations_best_replayed_as_the_task_scores_it() {
    let (_dir, addr, _store) = served();
    let reply = get(addr, "/api/runs/1/measures");
    assert_eq!(reply.status, 200, "{}", reply.text());
    let m = reply.json();
    assert_eq!(m["run_id"], 1);
    assert_eq!(m["task"], "walk");
    assert_eq!(m["seconds"], 1.0);
    assert_eq!(m["generations"], 3);
    assert_eq!(m["every"], 1);
    assert_eq!(m["max_generations"], 200);
    let measured = m["measured"].as_array().expect("measured");
    assert_eq!(measured.len(), 3);
    let creature = Creature::from_toml(INCHWORM).expect("inchworm");
    let settings: EvolveSettings = serde_json::from_str(&settings_json()).expect("settings");
    let task = settings.build_task();
    for (g, row) in measured.iter().enumerate() {
        let program = program_for(g as u32);
        let e = evaluate(&creature, &program.opcodes, task.as_ref());
        assert_eq!(row["generation"], g);
        assert_eq!(row["fitness"], via_json(e.fitness), "generation {g}");
        assert_eq!(row["recorded_fitness"], via_json(0.1 * (g as f64 + 1.0)));
        assert_eq!(row["length"], program.opcodes.len());
        assert_eq!(row["unstable"], false);
        // Every motion measure, as `sinew run --task walk` computes it.
        assert_eq!(row["motion"], via_json(e.report.motion), "generation {g}");
        assert!(row["motion"]["max_tilt_deg"].is_f64());
    }
    let m = get(addr, "/api/runs/1/measures?every=2").json();
    assert_eq!(m["every"], 2);
    let gens: Vec<u64> = m["measured"]
        .as_array()
        .expect("measured")
        .iter()
        .map(|r| r["generation"].as_u64().expect("generation"))
        .collect();
    assert_eq!(gens, vec![0, 2]);
}

#[test]
fn one_request_cannot_ask_for_minutes_of_replays() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("runs.db");
    let mut store = Store::open(&path).expect("store");
    let run = create_run(&mut store, INCHWORM);
    for g in 0..250 {
        record(&mut store, run, g, &program_for(g).to_json());
    }
    let addr = start(path);
    let message = get(addr, "/api/runs/1/measures?every=1").expect_error(400);
    assert!(message.contains("every=2"), "{message}");
    let m = get(addr, "/api/runs/1/measures").json();
    let measured = m["measured"].as_array().expect("measured");
    assert!(measured.len() <= 200, "{}", measured.len());
    assert_eq!(m["every"], 2);
    assert_eq!(
        measured.last().map(|r| r["generation"].clone()),
        Some(249.into())
    );
    assert_eq!(
        get(addr, "/api/runs/1/measures?every=5").json()["measured"]
            .as_array()
            .map(Vec::len),
        Some(51)
    );
}

#[test]
fn bad_requests_are_400_unknown_runs_404_and_damaged_records_500() {
    let (_dir, addr, mut store) = served();
    for path in ["/api/runs/99/stats", "/api/runs/99/measures"] {
        let message = get(addr, path).expect_error(404);
        assert!(message.contains("no run 99"), "{path}: {message}");
    }
    for path in [
        "/api/runs/abc/stats",
        "/api/runs/0/measures",
        "/api/runs/1/measures?every=0",
        "/api/runs/1/measures?every=-1",
        "/api/runs/1/measures?every=abc",
        "/api/runs/1/measures?every=",
        "/api/runs/1/measures?fps=30",
    ] {
        get(addr, path).expect_error(400);
    }
    let message = get(addr, "/api/runs/1/measures?every=0").expect_error(400);
    assert!(message.contains("every"), "{message}");
    // A run with no generation yet: empty, not an error.
    let empty = create_run(&mut store, INCHWORM);
    let s = get(addr, &format!("/api/runs/{empty}/stats")).json();
    assert_eq!(s["generations"], serde_json::json!([]));
    assert_eq!(s["note"], Value::Null);
    assert_eq!(
        get(addr, &format!("/api/runs/{empty}/measures")).json()["measured"],
        serde_json::json!([])
    );
    // A best program this build cannot read.
    record(&mut store, RunId(1), 3, "this is not a program");
    let message = get(addr, "/api/runs/1/measures").expect_error(500);
    assert!(message.contains("cannot be read"), "{message}");
    assert_eq!(
        get(addr, "/api/runs/1/stats").status,
        200,
        "stats need no program"
    );
}

#[test]
fn the_run_page_has_the_statistics_and_its_module_is_served() {
    let (_dir, addr, _store) = served();
    let page = get(addr, "/runs/1").text();
    for id in [
        "chart-percentiles",
        "chart-histogram",
        "histogram-generation",
        "chart-length",
        "chart-measures",
        "measures-table",
    ] {
        assert!(
            page.contains(&format!("id=\"{id}\"")),
            "the run page has #{id}"
        );
    }
    let module = get(addr, "/static/stats.js");
    assert_eq!(module.status, 200);
    assert_eq!(
        module.header("content-type"),
        Some("text/javascript; charset=utf-8")
    );
    assert!(module.text().contains("/api/runs/${this.runId}/stats"));
    assert!(
        get(addr, "/static/run.js")
            .text()
            .contains("from \"./stats.js\"")
    );
}
