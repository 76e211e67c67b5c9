// The run page: live fitness chart, settings, and the replay viewer of a generation's best.

import { ago, api, badge, banner, el, fill, num, runIdFromPath, watchChanges } from "./common.js";
import { FitnessChart } from "./chart.js";
import { Scene } from "./scene.js";
import { RunStatistics } from "./stats.js";

const runId = runIdFromPath();
const $ = (id) => document.getElementById(id);
const ui = {
  error: $("error"),
  title: $("title"),
  crumb: $("crumb"),
  status: $("status"),
  meta: $("meta"),
  settings: $("settings"),
  gaSettings: $("ga-settings"),
  description: $("fitness-description"),
  generation: $("generation"),
  program: $("dl-program"),
  gif: $("dl-gif"),
  glb: $("dl-glb"),
  json: $("dl-json"),
  cycle: $("dl-cycle"),
  play: $("play"),
  restart: $("restart"),
  back: $("back"),
  forward: $("forward"),
  scrub: $("scrub"),
  time: $("time"),
  speed: $("speed"),
  loop: $("loop"),
  distanceLabel: $("distance-label"),
  distance: $("distance"),
  height: $("height"),
  peak: $("peak"),
  clock: $("clock"),
  opcode: $("opcode"),
  listing: $("listing"),
  programMeta: $("program-meta"),
  replayError: $("replay-error"),
  motion: $("motion"),
};

const chart = new FitnessChart($("chart"), $("tip"), (g) => {
  picked = true;
  chooseGeneration(g);
});

const statistics = new RunStatistics(runId, {
  percentiles: $("chart-percentiles"),
  histogram: $("chart-histogram"),
  scrubber: $("histogram-generation"),
  histogramLabel: $("histogram-label"),
  histogramReadout: $("histogram-readout"),
  length: $("chart-length"),
  measuresChart: $("chart-measures"),
  measureKind: $("measures-kind"),
  measuresTable: $("measures-table"),
  measuresMeta: $("measures-meta"),
  measuresError: $("measures-error"),
  note: $("stats-note"),
  error: $("stats-error"),
});

let detail = null;
let history = [];
let creature = null;
let scene = null;
let replay = null;
let current = null; // the generation on show
let picked = false; // the person chose a generation: stop following the best
let loading = null;
let pendingBest = null;
const player = { playing: false, time: 0, last: null, frame: 0, peak: [] };

$("creature-link").href = `/runs/${runId}/creature`;
ui.crumb.textContent = `Run ${runId}`;

// ---- live data -------------------------------------------------------------------------

async function refresh() {
  try {
    [detail, history] = await Promise.all([api(`/api/runs/${runId}`), api(`/api/runs/${runId}/history`)]);
    banner(ui.error, null);
  } catch (e) {
    banner(ui.error, e.message);
    return;
  }
  document.title = `Run ${runId} · ${detail.creature} · sinew`;
  ui.title.textContent = `${detail.creature} · ${detail.task}`;
  fill(ui.status, badge(detail.status));
  const planned = detail.generations_planned ? ` of ${detail.generations_planned}` : "";
  ui.meta.textContent =
    `run ${detail.run_id} · ${detail.generations_done}${planned} generations · ` +
    `best ${detail.best_fitness === null ? "–" : `${num(detail.best_fitness, 4)} m`} · ` +
    `updated ${ago(detail.updated_at)}`;
  ui.description.textContent = detail.fitness_description ? `Fitness: ${detail.fitness_description}.` : "";
  ui.distanceLabel.textContent = detail.task === "jump" ? "distance moved" : "distance walked";
  renderSettings();
  chart.setHistory(history);
  statistics.refresh();
  renderGenerations();
  if (!creature) {
    try {
      creature = await api(`/api/runs/${runId}/creature`);
      scene = new Scene($("scene"), creature);
      scene.draw(0);
    } catch (e) {
      banner(ui.replayError, e.message);
    }
  }
  // Follow the best generation until the person picks one; a new best that arrives while
  // playing loads when playback pauses.
  const target = picked ? current : detail.best_generation;
  if (target === null || target === undefined || target === current) return;
  if (player.playing) {
    pendingBest = target;
    return;
  }
  await chooseGeneration(target);
}

function renderGenerations() {
  const select = ui.generation;
  const wanted = current;
  const options = history
    .slice()
    .reverse()
    .map((g) => {
      const best = detail && g.generation === detail.best_generation ? " ★ best" : "";
      return el("option", { value: g.generation }, `${g.generation} · ${num(g.best, 4)} m${best}`);
    });
  if (options.length === 0) options.push(el("option", { value: "" }, "none yet"));
  fill(select, options);
  if (wanted !== null) select.value = String(wanted);
  select.disabled = history.length === 0;
}

function flatten(prefix, value, out) {
  if (value !== null && typeof value === "object" && !Array.isArray(value)) {
    for (const [k, v] of Object.entries(value)) flatten(prefix ? `${prefix}.${k}` : k, v, out);
  } else {
    out.push([prefix, value]);
  }
  return out;
}

function fmtValue(value) {
  if (value === null || value === undefined) return "–";
  if (typeof value === "number") return Number.isInteger(value) ? String(value) : String(+value.toPrecision(6));
  if (Array.isArray(value)) return value.map(fmtValue).join(", ");
  return String(value);
}

function renderSettings() {
  const s = detail.settings || {};
  const run = [
    ["status", detail.status],
    ["task", detail.task],
    ["evaluation", detail.seconds === null ? "–" : `${fmtValue(detail.seconds)} s simulated`],
    ["upright gate", s.max_tilt === undefined ? "–" : s.max_tilt === "off" ? "off" : `${fmtValue(s.max_tilt)}°`],
    ["Froude limit", s.max_froude === undefined ? "–" : fmtValue(s.max_froude)],
    ["flight counts", s.count_flight === undefined || s.count_flight === null ? "–" : s.count_flight ? "yes" : "no (walk on the ground)"],
    ["effort", s.effort === undefined ? "–" : fmtValue(s.effort)],
    ["speed target", s.target_speed === undefined || s.target_speed === null ? "none" : `${fmtValue(s.target_speed)} m/s`],
    ["terrains", !s.terrains || s.terrains.length === 0 ? "the creature's own world"
      : `${s.terrains.map((t) => t.name).join(", ")}${s.terrains.length > 1 ? ` (${s.terrain_score || "mean"} of their fitness)` : ""}`],
    ["seed", detail.seed],
    ["generations", `${detail.generations_done}${detail.generations_planned ? ` of ${detail.generations_planned}` : ""}`],
    ["best fitness", detail.best_fitness === null ? "–" : `${num(detail.best_fitness, 4)} m`],
    ["best generation", fmtValue(detail.best_generation)],
    ["threads", s.threads === 0 ? "one per core" : fmtValue(s.threads)],
    ["created", new Date(detail.created_at).toLocaleString()],
    ["updated", new Date(detail.updated_at).toLocaleString()],
    ["sinew", detail.sinew_version],
    ["creature hash", detail.creature_hash],
  ];
  fill(
    ui.settings,
    el("dl", { class: "kv" }, run.map(([k, v]) => [el("dt", {}, k), el("dd", {}, fmtValue(v))])),
  );
  const ga = s.ga ? flatten("", s.ga, []) : [];
  fill(
    ui.gaSettings,
    ga.length === 0
      ? el("div", { class: "muted" }, "no settings recorded")
      : el(
          "div",
          { class: "cells" },
          ga.map(([k, v]) =>
            el(
              "div",
              { class: "cell" },
              el("div", { class: "label" }, k.replaceAll("_", " ").replaceAll(".", " · ")),
              el("div", { class: "value" }, fmtValue(v)),
            ),
          ),
        ),
  );
}

// ---- replay ----------------------------------------------------------------------------

async function chooseGeneration(g) {
  if (g === null || g === undefined) return;
  current = g;
  chart.select(g);
  ui.generation.value = String(g);
  const base = `/api/runs/${runId}/generations/${g}`;
  const stem = `${(detail && detail.creature) || "creature"}-run${runId}-gen${g}`;
  ui.program.href = `${base}/program`;
  ui.program.setAttribute("download", `${stem}.json`);
  ui.gif.href = `${base}/replay.gif`;
  ui.gif.setAttribute("download", `${stem}.gif`);
  ui.glb.href = `${base}/export/${stem}.glb`;
  ui.glb.setAttribute("download", `${stem}.glb`);
  ui.json.href = `${base}/export/${stem}.json`;
  ui.json.setAttribute("download", `${stem}.json`);
  // A cycle needs a looped program: walks and climbs, not jumps.
  const looped = !(detail && detail.task === "jump");
  ui.cycle.hidden = !looped;
  ui.cycle.href = `${base}/export/${stem}-cycle.glb?cycle=true`;
  ui.cycle.setAttribute("download", `${stem}-cycle.glb`);
  const request = api(`${base}/replay?fps=30`);
  loading = request;
  let data;
  try {
    data = await request;
  } catch (e) {
    if (loading === request) banner(ui.replayError, `Replay of generation ${g}: ${e.message}`);
    return;
  }
  if (loading !== request) return; // a newer choice won
  banner(ui.replayError, null);
  replay = data;
  const wasPlaying = player.playing;
  setReplay();
  if (wasPlaying) play();
}

function setReplay() {
  if (!scene || !replay) return;
  scene.setFrames(replay.frames);
  let peak = 0;
  const y0 = replay.frames.length ? replay.frames[0].com[1] : 0;
  player.peak = replay.frames.map((f) => (peak = Math.max(peak, f.com[1] - y0)));
  ui.scrub.max = String(Math.max(0, replay.frames.length - 1));
  renderListing();
  renderMotion(replay.summary);
  const loop = replay.program.loop ? "looped" : "played once";
  ui.programMeta.textContent = `${replay.program.opcodes.length} op-codes · ${loop}`;
  pause();
  seek(0);
}

// The motion measures of the whole replay (docs/physics.md, "Motion measures").
function renderMotion(summary) {
  const m = summary.motion;
  const opt = (v, digits) => (v === null ? "–" : num(v, digits));
  const stats = [
    ["max tilt", `${num(m.max_tilt_deg, 1)}°`],
    ["turns", num(m.turns, 2)],
    ["airborne", `${num(100 * m.airborne_share, 0)} %`],
    ["speed", `${num(m.speed, 3)} m/s`],
    ["body lengths/s", num(m.body_lengths_per_second, 2)],
    ["Froude", opt(m.froude, 2)],
    ["cost of transport", opt(m.cost_of_transport, 2)],
    ["peak muscle force", m.peak_muscle_force === null ? "–" : `${num(m.peak_muscle_force, 1)} × weight`],
  ];
  if (summary.tilted_at !== null) stats.push(["tilted past the gate at", `${num(summary.tilted_at, 2)} s`]);
  ui.motion.replaceChildren(
    ...stats.map(([label, value]) =>
      el("div", { class: "stat" }, el("span", { class: "label" }, label), el("span", { class: "value small" }, value)),
    ),
  );
}

function renderListing() {
  const rows = replay.listing.map((row) =>
    el(
      "li",
      { class: row.text === "nothing" ? "nothing" : null, "data-index": row.index },
      el("span", { class: "i" }, row.index),
      el("span", { class: "t" }, `${row.t.toFixed(3)} s`),
      el("span", { class: "op" }, row.opcode),
      el("span", { class: "x" }, row.text),
    ),
  );
  if (rows.length === 0) rows.push(el("li", {}, el("span", { class: "x" }, "an empty program: the body only falls")));
  fill(ui.listing, rows);
  highlighted = null;
}

let highlighted = null;

function highlight(index) {
  const li = index === null || index === undefined ? null : ui.listing.children[index] || null;
  if (li === highlighted) return;
  if (highlighted) highlighted.classList.remove("current");
  highlighted = li;
  if (!li) return;
  li.classList.add("current");
  const list = ui.listing;
  const top = li.offsetTop;
  if (top < list.scrollTop || top + li.offsetHeight > list.scrollTop + list.clientHeight) {
    list.scrollTop = Math.max(0, top - list.clientHeight / 3);
  }
}

function seek(frame) {
  if (!replay || replay.frames.length === 0) return;
  const i = Math.max(0, Math.min(frame, replay.frames.length - 1));
  player.frame = i;
  player.time = replay.frames[i].t;
  showFrame();
}

function showFrame() {
  const frames = replay.frames;
  const f = frames[player.frame];
  scene.draw(player.frame);
  ui.scrub.value = String(player.frame);
  const end = frames[frames.length - 1].t;
  ui.time.textContent = `${f.t.toFixed(2)} / ${end.toFixed(2)} s`;
  ui.distance.textContent = `${num(f.com[0] - frames[0].com[0], 3)} m`;
  ui.height.textContent = `${num(f.com[1] - frames[0].com[1], 3)} m`;
  ui.peak.textContent = `${num(player.peak[player.frame], 3)} m`;
  ui.clock.textContent = `${f.t.toFixed(2)} s`;
  const op = f.op === null ? null : replay.listing[f.op];
  ui.opcode.textContent = op ? `#${op.index} ${op.text}` : "none yet";
  highlight(f.op);
}

function play() {
  if (!replay || replay.frames.length < 2) return;
  if (player.frame >= replay.frames.length - 1) seek(0);
  player.playing = true;
  player.last = null;
  ui.play.textContent = "Pause";
  requestAnimationFrame(tick);
}

function pause() {
  player.playing = false;
  ui.play.textContent = "Play";
  if (pendingBest !== null && !picked) {
    const g = pendingBest;
    pendingBest = null;
    chooseGeneration(g);
  }
}

function tick(now) {
  if (!player.playing || !replay) return;
  if (player.last !== null) {
    player.time += ((now - player.last) / 1000) * Number(ui.speed.value);
  }
  player.last = now;
  const frames = replay.frames;
  const end = frames[frames.length - 1].t;
  if (player.time > end) {
    if (ui.loop.checked) {
      player.time = 0;
    } else {
      player.frame = frames.length - 1;
      showFrame();
      pause();
      return;
    }
  }
  player.frame = Math.min(frames.length - 1, Math.round(player.time * replay.fps));
  showFrame();
  requestAnimationFrame(tick);
}

ui.play.addEventListener("click", () => (player.playing ? pause() : play()));
ui.restart.addEventListener("click", () => seek(0));
ui.back.addEventListener("click", () => {
  pause();
  seek(player.frame - 1);
});
ui.forward.addEventListener("click", () => {
  pause();
  seek(player.frame + 1);
});
ui.scrub.addEventListener("input", () => {
  seek(Number(ui.scrub.value));
  player.last = null;
});
ui.generation.addEventListener("change", () => {
  if (ui.generation.value === "") return;
  picked = true;
  chooseGeneration(Number(ui.generation.value));
});
document.addEventListener("keydown", (e) => {
  if (e.target instanceof HTMLInputElement && e.target.type !== "range") return;
  if (e.target instanceof HTMLSelectElement) return;
  if (e.key === " ") {
    e.preventDefault();
    if (player.playing) pause();
    else play();
  } else if (e.key === "ArrowRight") {
    pause();
    seek(player.frame + 1);
  } else if (e.key === "ArrowLeft") {
    pause();
    seek(player.frame - 1);
  } else if (e.key === "Home") {
    seek(0);
  }
});

if (runId === null) {
  banner(ui.error, "this page needs a run id: /runs/ID");
} else {
  watchChanges(refresh, $("live"));
}

