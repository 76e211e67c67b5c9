// The evolve page: a form for a new run (the options of `sinew evolve`, defaults shown) and
// this server's queue of runs, with live progress, stop and resume.
//
// Ids for tests: #evolve-form, #creature, #task, inputs and menus named as the options
// (population, generations, seconds, seed, selection, ...), #start, #form-error, #jobs (rows [data-job=ID] with
// .job-state, .job-run a, button.stop / button.resume).

import { api, postJson, el, fill, num, banner, poll } from "./common.js";

/**
 * The options the form asks for: the server's one list of options (`SettingsOptions::LIST`, sent
 * with the defaults), but the task, which has its own menu above. Each is `{name, label, unit,
 * summary, value: {type: "integer" | "number" | "limit" | "switch" | "choice", choices}}`.
 */
let specs = [];
const inputOf = (name) => document.querySelector(`#fields [name="${name}"]`);
const numeric = (spec) => spec.value.type === "integer" || spec.value.type === "number";

const params = new URLSearchParams(location.search);
let server = { allow_edit: false };
let defaults = null;

async function loadDefaults() {
  const task = document.getElementById("task").value;
  defaults = await api(`/api/evolve/defaults?task=${encodeURIComponent(task)}`);
  for (const spec of specs) {
    const value = defaults[spec.name];
    const shown = value === null || value === undefined ? "none" : String(value);
    const input = inputOf(spec.name);
    if (spec.value.type === "choice") {
      input.querySelector('option[value=""]').textContent = `default (${shown})`;
    } else if (spec.value.type === "switch") {
      // A switch the task has no default for is not the task's (count flight on a jump).
      input.disabled = value === null;
      if (input.disabled) input.checked = false;
    } else if (spec.name === "mutation" && value === null) {
      input.placeholder = defaults.mutation_range.join(" to ");
    } else {
      input.placeholder = shown;
    }
  }
  updateCommand();
}

function buildForm(files, optionList) {
  specs = optionList.filter((o) => o.name !== "task");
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
  for (const spec of specs) {
    const { name, label, unit, summary } = spec;
    if (spec.value.type === "switch") {
      fields.append(el("label", { class: "check", title: summary }, el("input", { type: "checkbox", name }), `${label}${unit ? ` (${unit})` : ""}`));
      continue;
    }
    const input = spec.value.type === "choice"
      ? el("select", { name }, el("option", { value: "" }, "default"), ...spec.value.choices.map((c) => el("option", { value: c }, c)))
      : el("input", { name, type: "text", inputmode: numeric(spec) ? "decimal" : "text", autocomplete: "off" });
    fields.append(el("label", { title: summary }, `${label}${unit ? ` (${unit})` : ""}`, input, el("small", { class: "muted" }, summary)));
  }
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
  for (const spec of specs) {
    const input = inputOf(spec.name);
    if (spec.value.type === "switch") {
      if (input.checked) out[spec.name] = true;
      continue;
    }
    const raw = input.value.trim();
    if (raw === "") continue;
    if (numeric(spec)) {
      const value = Number(raw);
      const whole = spec.value.type === "integer";
      if (!Number.isFinite(value) || (whole && !Number.isInteger(value))) {
        throw new Error(`${spec.label}: \`${raw}\` is not ${whole ? "a whole number" : "a number"}`);
      }
      out[spec.name] = value;
    } else {
      out[spec.name] = raw;
    }
  }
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
    const { options: optionList } = await api("/api/evolve/defaults");
    buildForm(files, optionList);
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
