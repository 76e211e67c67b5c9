// End-to-end test of evolving from the browser (/evolve and the run page) in a real headless
// Chromium (Debian's /usr/bin/chromium, driven by playwright-core), against
// `sinew serve --allow-edit --creatures`. It continues where editor.test.mjs stops (a creature
// saved into the creatures folder): choose it on /evolve, set a few options, start, follow the
// run to its page, watch the chart and the generation list grow, stop it, resume it, let it
// finish, replay its best, and check with the CLI (`sinew runs show`) that the run is complete.
// No page may log a console error. Screenshots go to target/browser/workshop-*.png.

import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { copyFileSync, existsSync, mkdirSync, mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { chromiumPath, launch, out, root, serve, sinew, stop } from "./support.mjs";

const store = join(out, "workshop.db");

/** Number of drawn (not white, not transparent) pixels of a canvas. */
const drawn = (page, selector) =>
  page.$eval(selector, (canvas) => {
    const d = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i + 3] > 0 && !(d[i] > 245 && d[i + 1] > 245 && d[i + 2] > 245)) n += 1;
    return n;
  });

test("evolving from the browser: start, watch, stop, resume, replay", { timeout: 300000 }, async (t) => {
  assert.ok(existsSync(sinew), `no sinew binary at ${sinew}`);
  assert.ok(existsSync(chromiumPath), `no Chromium at ${chromiumPath}: apt-get install -y chromium`);
  mkdirSync(out, { recursive: true });
  for (const suffix of ["", "-wal", "-shm"]) rmSync(store + suffix, { force: true });
  const creatures = mkdtempSync(join(tmpdir(), "sinew-workshop-"));
  copyFileSync(join(root, "examples/creatures/inchworm.toml"), join(creatures, "worm.toml"));
  const server = serve(store, ["--allow-edit", "--creatures", creatures]);
  const base = await server.url;
  const { context, profile } = await launch({ viewport: { width: 1280, height: 900 } });
  const problems = [];
  const page = context.pages()[0] || (await context.newPage());
  page.on("console", (m) => { if (m.type() === "error") problems.push(`console error: ${m.text()}`); });
  page.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  try {
    let runUrl;
    await t.test("the evolve page shows the defaults and starts a run", async () => {
      await page.goto(`${base}/evolve?file=worm.toml`);
      await page.waitForFunction(() => document.querySelector('#fields input[name="population"]')?.placeholder);
      assert.equal(await page.locator("#creature").inputValue(), "file:worm.toml");
      const defaults = await (await page.request.get(`${base}/api/evolve/defaults?task=walk`)).json();
      assert.equal(await page.locator('#fields input[name="population"]').getAttribute("placeholder"), String(defaults.population));
      assert.equal(await page.locator('#fields select[name="selection"] option[value=""]').innerText(), `default (${defaults.selection})`);
      // One field per option of the server's list (the task has its own menu).
      for (const { name } of defaults.options) {
        assert.equal(await page.locator(name === "task" ? "#task" : `#fields [name="${name}"]`).count(), 1, name);
      }
      assert.equal(await page.locator("#fields [name]").count(), defaults.options.length - 1);
      // A bad value is refused by the server, in its words, and nothing starts.
      await page.fill('#fields input[name="generations"]', "0");
      await page.click("#start");
      await page.waitForFunction(() => /generations/.test(document.getElementById("form-error").textContent));
      assert.equal(await page.locator("#jobs tr").count(), 0);
      // The browser logs the refused request (422) itself; that one is expected.
      const refused = problems.findIndex((p) => /status of 422/.test(p));
      assert.ok(refused >= 0, "the refusal reached the browser");
      problems.splice(refused, 1);
      // Enough work (about ten seconds on two cores) that the stop lands mid-run.
      await page.fill('#fields input[name="population"]', "60");
      await page.fill('#fields input[name="generations"]', "200");
      await page.fill('#fields input[name="seconds"]', "5");
      await page.fill('#fields input[name="seed"]', "7");
      assert.match(await page.locator("#command").innerText(), /sinew evolve \S*worm\.toml --population 60 --generations 200 --seconds 5 --seed 7/);
      await page.click("#start");
      await page.waitForSelector("#jobs tr .job-run a", { timeout: 60000 });
      await page.screenshot({ path: join(out, "workshop-evolve.png"), fullPage: true });
      runUrl = await page.locator("#jobs tr .job-run a").first().getAttribute("href");
      assert.match(runUrl, /^\/runs\/\d+$/);
    });

    await t.test("the run page grows live, stops and resumes", async () => {
      await page.goto(`${base}${runUrl}`);
      await page.waitForSelector("#run-stop:not(.hidden)", { timeout: 60000 });
      const options = () => page.locator("#generation option").count();
      await page.waitForFunction(() => document.querySelectorAll("#generation option").length >= 2, null, { timeout: 60000 });
      const before = await options();
      await page.waitForFunction((n) => document.querySelectorAll("#generation option").length > n, before, { timeout: 60000 });
      assert.ok((await drawn(page, "#chart")) > 500, "the fitness chart is drawn");
      await page.click("#run-stop");
      await page.waitForSelector("#run-resume:not(.hidden)", { timeout: 60000 });
      const id = runUrl.split("/").pop();
      const stopped = await (await page.request.get(`${base}/api/runs/${id}`)).json();
      assert.equal(stopped.status, "interrupted");
      assert.ok(stopped.generations_done < 200, `stopped mid-run at ${stopped.generations_done}`);
      await page.screenshot({ path: join(out, "workshop-stopped.png"), fullPage: true });
      await page.click("#run-resume");
      let finished;
      const deadline = Date.now() + 240000;
      do {
        await page.waitForTimeout(250);
        finished = await (await page.request.get(`${base}/api/runs/${id}`)).json();
      } while (finished.status !== "finished" && Date.now() < deadline);
      assert.equal(finished.status, "finished");
      assert.equal(finished.generations_done, 200);
    });

    await t.test("the best generation replays, and the CLI sees the same run", async () => {
      await page.reload();
      await page.waitForFunction(() => document.querySelectorAll("#generation option").length === 200, null, { timeout: 30000 });
      await page.waitForTimeout(500);
      const still = await page.$eval("#scene", (c) => c.toDataURL());
      await page.click("#play");
      await page.waitForTimeout(1200);
      assert.notEqual(await page.$eval("#scene", (c) => c.toDataURL()), still, "the replay moves");
      await page.screenshot({ path: join(out, "workshop-run.png"), fullPage: true });
      const id = runUrl.split("/").pop();
      const shown = JSON.parse(execFileSync(sinew, ["runs", "show", id, "--store", store, "--json"], { cwd: root }).toString());
      assert.equal(shown.status ?? shown.run?.status, "finished");
    });
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
    await stop(server.child);
    rmSync(profile, { recursive: true, force: true });
    rmSync(creatures, { recursive: true, force: true });
  }
});
