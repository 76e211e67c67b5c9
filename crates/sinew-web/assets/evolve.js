// The evolve page: a form for a new run (the options of `sinew evolve`, defaults shown) and
// this server's queue of runs, with live progress, stop and resume.
//
// Ids for tests: #evolve-form, #creature, #task, inputs named as the options (population,
// generations, seconds, seed, ...), #start, #form-error, #jobs (rows [data-job=ID] with
// .job-state, .job-run a, button.stop / button.resume).

import { api, postJson, el, fill, num, banner, poll } from "./common.js";

/** The option fields: name, label, unit and help. Their defaults come from the server. */
const FIELDS = [
  ["population", "Population", "programs", "programs per generation (>= 2)"],
  ["generations", "Generations", "", "counting the random first one (>= 1)"],
  ["seconds", "Seconds", "s", "simulated time of one evaluation"],
  ["seed", "Seed", "", "the same seed gives the same run"],
  ["max_tilt", "Upright gate", "° or off", "the run ends when the body tilts past this"],
  ["max_froude", "Froude limit", "or off", "walk: no distance earned faster than this"],
  ["effort", "Effort weight", "", "fitness lost per metre of muscle work per body weight"],
  ["target_speed", "Speed target", "m/s", "progress beyond it earns nothing (blank: none)"],
  ["target_fitness", "Target fitness", "", "stop early once the best fitness reaches this (blank: none)"],
  ["crossover", "Crossover", "0..1", "crossover probability per pair"],
  ["mutation", "Mutation", "0..1", "probability of each of the four mutators per child (sets all four)"],
  ["elitism", "Elitism", "programs", "best programs copied unchanged"],
];
/** The option menus: name, label, choices, help. */
const MENUS = [
  ["preset", "Preset", ["default", "paper"], "paper: the paper's model (docs/paper.md), under every field set here"],
  ["selection", "Selection", ["tournament", "roulette", "rank"], "how parents are chosen"],
  ["terrain_score", "Several terrains", ["mean", "min"], "a program's fitness: the mean over the terrains, or its worst"],
];
const NUMERIC = new Set(["population", "generations", "seconds", "seed", "effort", "target_speed", "target_fitness", "crossover", "mutation", "elitism"]);
const INTEGER = new Set(["population", "generations", "seed", "elitism"]);

const params = new URLSearchParams(location.search);
let server = { allow_edit: false };
let defaults = null;

async function loadDefaults() {
  const task = document.getElementById("task").value;
  defaults = await api(`/api/evolve/defaults?task=${encodeURIComponent(task)}`);
  for (const [name] of FIELDS) {
    const input = document.querySelector(`#fields input[name="${name}"]`);
    const value = name === "mutation" ? "0.05 to 0.1" : defaults[name];
    input.placeholder = value === null || value === undefined ? "none" : String(value);
  }
  for (const [name] of MENUS) {
    const first = document.querySelector(`#fields select[name="${name}"] option[value=""]`);
    first.textContent = `default (${defaults[name]})`;
  }
  const flight = document.querySelector('#fields input[name="count_flight"]');
  flight.disabled = defaults.task !== "walk";
  if (flight.disabled) flight.checked = false;
  updateCommand();
}

function buildForm(files) {
  const select = document.getElementById("creature");
  const groups = [
    ["Examples", files.examples.map((n) => [`example:${n}`, n])],
    ["Creatures folder", files.files.map((f) => [`file:${f}`, f])],
  ];
  for (const [label, options] of groups) {
    if (options.length === 0) continue;
    const group = el("optgroup", { label });
    for (const [value, text] of options) group.append(el("option", { value }, text));
    select.append(group);
  }
  const want = params.get("file") ? `file:${params.get("file")}` : params.get("example") ? `example:${params.get("example")}` : "example:quadruped";
  if ([...select.options].some((o) => o.value === want)) select.value = want;
  const fields = document.getElementById("fields");
  for (const [name, label, unit, help] of FIELDS) {
    fields.append(
      el("label", { title: help }, `${label}${unit ? ` (${unit})` : ""}`,
        el("input", { name, type: "text", inputmode: NUMERIC.has(name) ? "decimal" : "text", autocomplete: "off" }),
        el("small", { class: "muted" }, help)),
    );
  }
  for (const [name, label, choices, help] of MENUS) {
    const select = el("select", { name }, el("option", { value: "" }, "default"), ...choices.map((c) => el("option", { value: c }, c)));
    fields.append(el("label", { title: help }, label, select, el("small", { class: "muted" }, help)));
  }
  fields.append(
    el("label", { class: "check", title: "walk: count the distance covered in flight (for hoppers and runners)" },
      el("input", { type: "checkbox", name: "count_flight" }), "count flight (walk)"),
  );
  fields.addEventListener("input", updateCommand);
  fields.addEventListener("change", updateCommand);
  select.addEventListener("change", updateCommand);
  document.getElementById("task").addEventListener("change", () => loadDefaults().catch(showError));
}

function terrainsChosen() {
  return [...document.querySelectorAll('#terrains input[type="checkbox"]:checked')].map((c) => c.value);
}

/** The options the form sets (blank fields keep their defaults). Throws on a non-number. */
function options() {
  const out = { task: document.getElementById("task").value };
  for (const [name, label] of FIELDS) {
    const raw = document.querySelector(`#fields input[name="${name}"]`).value.trim();
    if (raw === "") continue;
    if (NUMERIC.has(name)) {
      const value = Number(raw);
      if (!Number.isFinite(value) || (INTEGER.has(name) && !Number.isInteger(value))) {
        throw new Error(`${label}: \`${raw}\` is not ${INTEGER.has(name) ? "a whole number" : "a number"}`);
      }
      out[name] = value;
    } else {
      out[name] = raw;
    }
  }
  for (const [name] of MENUS) {
    const value = document.querySelector(`#fields select[name="${name}"]`).value;
    if (value !== "") out[name] = value;
  }
  if (document.querySelector('#fields input[name="count_flight"]').checked) out.count_flight = true;
  return out;
}

/** The `sinew evolve` command line that starts the same run, shown under the form. */
function updateCommand() {
  const node = document.getElementById("command");
  try {
    const [kind, name] = document.getElementById("creature").value.split(/:(.*)/s);
    const path = kind === "example" ? `examples/creatures/${name}.toml` : `${server.creatures_dir}/${name}`;
    const parts = ["sinew evolve", path];
    for (const [key, value] of Object.entries(options())) {
      if (key === "task" && value === "walk") continue;
      parts.push(value === true ? `--${key.replace(/_/g, "-")}` : `--${key.replace(/_/g, "-")} ${value}`);
    }
    for (const t of terrainsChosen()) parts.push(`--terrain ${t === "flat" ? "flat" : `examples/terrains/${t}.toml`}`);
    node.textContent = `same as: ${parts.join(" ")}`;
  } catch (e) {
    node.textContent = "";
  }
}

function showError(e) {
  banner(document.getElementById("error"), e.message || String(e));
}

async function start(event) {
  event.preventDefault();
  const out = document.getElementById("form-error");
  out.textContent = "";
  let body;
  try {
    const [kind, name] = document.getElementById("creature").value.split(/:(.*)/s);
    body = { creature: { [kind]: name }, options: options(), terrains: terrainsChosen() };
  } catch (e) {
    out.textContent = e.message;
    return;
  }
  try {
    await postJson("/api/jobs", body);
    await refreshJobs();
  } catch (e) {
    out.textContent = e.message;
  }
}

async function act(path) {
  try {
    await postJson(path, {});
  } catch (e) {
    showError(e);
  }
  await refreshJobs();
}

function jobRow(job) {
  const run = job.run_id === null ? el("span", { class: "muted" }, "—") : el("a", { href: `/runs/${job.run_id}` }, `run ${job.run_id}`);
  const planned = job.generations_planned === null ? "" : ` / ${job.generations_planned}`;
  const action = el("td", { class: "r" });
  if (server.allow_edit) {
    if (job.state === "queued" || job.state === "running") {
      const b = el("button", { class: "button small stop", type: "button" }, "Stop");
      b.addEventListener("click", () => act(`/api/jobs/${job.id}/stop`));
      action.append(b);
    } else if (job.state === "stopped" && job.run_id !== null) {
      const b = el("button", { class: "button small resume", type: "button" }, "Resume");
      b.addEventListener("click", () => act(`/api/runs/${job.run_id}/resume`));
      action.append(b);
    }
  }
  const state = el("td", { class: "job-state", title: job.error || "" }, job.state, job.error ? el("div", { class: "error-text" }, job.error) : "");
  return el("tr", { "data-job": String(job.id) },
    el("td", {}, String(job.id)),
    el("td", {}, job.creature),
    state,
    el("td", { class: "job-run" }, run),
    el("td", {}, `${job.generations_done}${planned}`),
    el("td", { class: "r" }, job.best_fitness === null ? "—" : num(job.best_fitness)),
    action,
  );
}

async function refreshJobs() {
  const { jobs } = await api("/api/jobs");
  fill(document.getElementById("jobs"), ...jobs.map(jobRow));
  document.getElementById("jobs-empty").classList.toggle("hidden", jobs.length > 0);
}

async function main() {
  try {
    server = await api("/api/server");
    const files = await api("/api/editor/files");
    buildForm(files);
    if (params.get("task")) document.getElementById("task").value = params.get("task");
    await loadDefaults();
    const terrains = document.getElementById("terrains");
    for (const t of defaults.terrains) {
      const box = el("input", { type: "checkbox", value: t, name: "terrain" });
      box.addEventListener("change", updateCommand);
      terrains.append(el("label", { class: "check" }, box, t));
    }
    if (!server.allow_edit) {
      const startButton = document.getElementById("start");
      startButton.disabled = true;
      startButton.title = "this server is read-only: start it with `sinew serve --allow-edit`";
      document.getElementById("readonly-note").textContent = "read-only server: start it with sinew serve --allow-edit";
    }
    document.getElementById("evolve-form").addEventListener("submit", start);
    await refreshJobs();
    poll(() => refreshJobs(), 1000);
  } catch (e) {
    showError(e);
  }
}

main();
