// The runs page: every run in the store, updated live while runs evolve.

import { ago, api, badge, banner, el, fill, num, watchChanges } from "./common.js";

const body = document.getElementById("runs");
const table = document.getElementById("runs-table");
const empty = document.getElementById("empty");
const error = document.getElementById("error");
const meta = document.getElementById("store-meta");
let runs = [];

function progress(run) {
  const planned = run.generations_planned;
  const done = run.generations_done;
  const share = planned ? Math.min(1, done / planned) : run.status === "finished" ? 1 : 0;
  const bar = el("div", { class: "bar" });
  const fillBar = el("div", { class: `fill ${run.status}` });
  fillBar.style.width = `${(share * 100).toFixed(1)}%`;
  bar.append(fillBar);
  return el(
    "div",
    { class: "progress" },
    bar,
    el("span", { class: "num" }, planned ? `${done} / ${planned}` : String(done)),
  );
}

function row(run) {
  const href = `/runs/${run.run_id}`;
  const tr = el(
    "tr",
    { class: "link", "data-run": run.run_id },
    el("td", { class: "id" }, `#${run.run_id}`),
    el(
      "td",
      {},
      el("a", { href, class: "run-link" }, run.creature),
      " ",
      el("a", { href: `${href}/creature`, class: "muted", title: "the creature, drawn with its parts named" }, "· parts"),
    ),
    el("td", {}, run.task),
    el("td", {}, badge(run.status)),
    el("td", {}, progress(run)),
    el("td", { class: "r num" }, run.best_fitness === null ? "–" : `${num(run.best_fitness, 4)} m`),
    el("td", { class: "r muted", title: run.updated_at }, ago(run.updated_at)),
  );
  tr.addEventListener("click", (e) => {
    if (e.target.closest("a")) return;
    window.location.href = href;
  });
  return tr;
}

function render(changes) {
  meta.textContent = `store ${changes.store} · ${runs.length} run${runs.length === 1 ? "" : "s"}`;
  if (runs.length === 0) {
    table.classList.add("hidden");
    empty.classList.remove("hidden");
    fill(
      empty,
      el("h2", {}, "No runs yet"),
      el("div", {}, changes.hint || "This store has no runs yet."),
      el("code", {}, `sinew evolve examples/creatures/inchworm.toml --store ${changes.store}`),
    );
    return;
  }
  table.classList.remove("hidden");
  empty.classList.add("hidden");
  fill(body, runs.map(row));
}

let lastChanges = null;
watchChanges(async (changes) => {
  lastChanges = changes;
  try {
    runs = await api("/api/runs");
    banner(error, null);
  } catch (e) {
    banner(error, e.message);
    return;
  }
  render(changes);
}, document.getElementById("live"));

// Keep the "updated" column fresh between changes.
setInterval(() => {
  if (lastChanges && runs.length > 0) render(lastChanges);
}, 15000);
