// What the browser tests share: where the binary and Chromium are, starting and stopping
// `sinew serve`, and launching Debian's Chromium through playwright-core.

import { spawn } from "node:child_process";
import { mkdtempSync } from "node:fs";
import { tmpdir } from "node:os";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

/** The sinew checkout. */
export const root = resolve(dirname(fileURLToPath(import.meta.url)), "..", "..");
/** The binary under test (scripts/browser-test sets SINEW_BIN). */
export const sinew = process.env.SINEW_BIN || join(root, "target", "debug", "sinew");
/** Where stores and screenshots go. */
export const out = join(root, "target", "browser");
/** Debian's Chromium (never downloaded). */
export const chromiumPath = process.env.CHROMIUM || "/usr/bin/chromium";
const CHROMIUM_ARGS = [
  "--headless",
  "--no-sandbox",
  "--disable-gpu",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-quic",
  "--no-first-run",
  "--disable-sync",
];

/**
 * Starts `sinew serve --store STORE --port 0 ARGS...` and returns `{child, url, log}`: `url`
 * resolves with the address read from its first line.
 */
export function serve(store, args = []) {
  const child = spawn(sinew, ["serve", "--store", store, "--port", "0", ...args], {
    cwd: root,
    stdio: ["ignore", "pipe", "pipe"],
  });
  let stderr = "";
  const url = new Promise((resolveUrl, reject) => {
    const timer = setTimeout(() => reject(new Error(`sinew serve printed no URL:\n${stderr}`)), 30000);
    child.stderr.on("data", (chunk) => {
      stderr += chunk;
      const match = /^serving (http:\/\/127\.0\.0\.1:\d+) \(local only\)$/m.exec(stderr);
      if (match) {
        clearTimeout(timer);
        resolveUrl(match[1]);
      }
    });
    child.on("exit", (code) => {
      clearTimeout(timer);
      reject(new Error(`sinew serve exited with ${code}:\n${stderr}`));
    });
  });
  return { child, url, log: () => stderr };
}

/** Stops the server with SIGTERM (SIGKILL after 10 s) and resolves with its exit code. */
export function stop(child) {
  return new Promise((resolveCode) => {
    if (child.exitCode !== null) {
      resolveCode(child.exitCode);
      return;
    }
    const timer = setTimeout(() => child.kill("SIGKILL"), 10000);
    child.once("exit", (code, signal) => {
      clearTimeout(timer);
      resolveCode(code === null ? signal : code);
    });
    child.kill("SIGTERM");
  });
}

/** A headless Chromium with a fresh profile; resolves with `{context, profile}`. */
export async function launch(options = {}) {
  const profile = mkdtempSync(join(tmpdir(), "sinew-chromium-"));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: chromiumPath,
    headless: true,
    args: CHROMIUM_ARGS,
    ...options,
  });
  return { context, profile };
}
