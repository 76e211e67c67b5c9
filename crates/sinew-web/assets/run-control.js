// Stop and resume on the run page, for a server started with --allow-edit: Stop while this
// server evolves the run, Resume once it is interrupted. Buttons: #run-stop, #run-resume.

import { api, postJson, el, banner, poll, runIdFromPath } from "./common.js";

const runId = runIdFromPath() === null ? null : Number(runIdFromPath());

async function main() {
  const server = await api("/api/server");
  const actions = document.querySelector(".page-head .actions");
  if (!server.allow_edit || !actions || runId === null) return;
  const stop = el("button", { class: "button", id: "run-stop", type: "button", title: "stop after the current generation; Resume continues it bit for bit" }, "Stop");
  const resume = el("button", { class: "button", id: "run-resume", type: "button", title: "continue this interrupted run where it stopped" }, "Resume");
  const edit = el("a", { class: "button", href: `/editor?run=${runId}` }, "Edit creature");
  for (const b of [stop, resume]) b.classList.add("hidden");
  actions.prepend(stop, resume, edit);
  const report = (e) => banner(document.getElementById("error"), e.message || String(e));
  stop.addEventListener("click", () => postJson(`/api/runs/${runId}/stop`, {}).then(refresh, report));
  resume.addEventListener("click", () => postJson(`/api/runs/${runId}/resume`, {}).then(refresh, report));
  async function refresh() {
    const [{ jobs }, run] = await Promise.all([api("/api/jobs"), api(`/api/runs/${runId}`)]);
    const mine = jobs.find((j) => j.run_id === runId && ["queued", "running", "stopping"].includes(j.state));
    stop.classList.toggle("hidden", !mine || mine.state === "stopping");
    resume.classList.toggle("hidden", Boolean(mine) || run.status !== "interrupted");
  }
  poll(refresh, 1000);
}

main().catch(() => {});
