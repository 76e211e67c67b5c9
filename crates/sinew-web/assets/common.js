// Shared helpers of the sinew pages: API calls, DOM building, formatting, polling, colours.

/** The colours of docs/web.md's legend (the same as app.css's variables). */
export const COLORS = {
  best: "#2e9e44",
  mean: "#2f6fd6",
  worst: "#9a9a9a",
  contracted: "#e03e2f",
  relaxed: "#9aa3ae",
  stretched: "#237fd8",
  bone: "#334155",
  particle: "#1d2630",
  claw: "#c92a2a",
  com: "#d6336c",
  floor: "#5c6670",
  ground: "#e9edf1",
  segment: "#5c6670",
  grid: "#eef1f4",
  axis: "#98a2ad",
  text: "#1d2630",
  muted: "#64707d",
  joint: "#0f766e",
};

/** An error from the API, with its HTTP status. */
export class ApiError extends Error {
  constructor(status, message) {
    super(message);
    this.status = status;
  }
}

/** GETs a JSON endpoint; throws ApiError with the server's `error` message on failure. */
export async function api(path) {
  let response;
  try {
    response = await fetch(path, { headers: { Accept: "application/json" }, cache: "no-store" });
  } catch (e) {
    throw new ApiError(0, "the sinew server cannot be reached; is `sinew serve` still running?");
  }
  let body = null;
  try {
    body = await response.json();
  } catch (e) {
    body = null;
  }
  if (!response.ok) {
    const message = body && typeof body.error === "string" ? body.error : `HTTP ${response.status}`;
    throw new ApiError(response.status, message);
  }
  return body;
}

/**
 * Builds an element: el("a", {href: "/", class: "x"}, "text", child).
 * Text is always set as text, never parsed as HTML.
 */
export function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attrs)) {
    if (value === undefined || value === null || value === false) continue;
    if (key === "class") node.className = value;
    else if (key.startsWith("on") && typeof value === "function") node.addEventListener(key.slice(2), value);
    else node.setAttribute(key, value === true ? "" : String(value));
  }
  append(node, children);
  return node;
}

function append(node, children) {
  for (const child of children) {
    if (child === undefined || child === null || child === false) continue;
    if (Array.isArray(child)) append(node, child);
    else node.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
}

/** Replaces the children of `node`. */
export function fill(node, ...children) {
  node.replaceChildren();
  append(node, children);
  return node;
}

/** A number with `digits` decimals, or "–" when missing. */
export function num(value, digits = 3) {
  if (value === null || value === undefined || !Number.isFinite(value)) return "–";
  return value.toFixed(digits);
}

/** A length in metres with a sign-aware fixed format: "0.123 m". */
export function metres(value, digits = 3) {
  return value === null || value === undefined ? "–" : `${num(value, digits)} m`;
}

/** "3 s ago", "5 min ago", or the date, from an ISO-8601 time. */
export function ago(iso) {
  const then = Date.parse(iso);
  if (!Number.isFinite(then)) return iso || "";
  const seconds = Math.max(0, Math.round((Date.now() - then) / 1000));
  if (seconds < 5) return "just now";
  if (seconds < 60) return `${seconds} s ago`;
  if (seconds < 3600) return `${Math.round(seconds / 60)} min ago`;
  if (seconds < 86400) return `${Math.round(seconds / 3600)} h ago`;
  return new Date(then).toLocaleDateString();
}

/** A status badge. */
export function badge(status) {
  return el("span", { class: `badge ${status}` }, status);
}

/** Shows or clears an error banner in `node`. */
export function banner(node, message, kind = "error") {
  if (!message) {
    node.classList.add("hidden");
    node.replaceChildren();
    return;
  }
  node.className = `banner ${kind}`;
  node.textContent = message;
}

/**
 * Calls `tick` now and then every `ms` milliseconds (after the previous call finished),
 * skipping while the page is hidden. `tick` may be async.
 */
export function poll(tick, ms = 1000) {
  let timer = null;
  const run = async () => {
    timer = null;
    if (!document.hidden) {
      try {
        await tick();
      } catch (e) {
        // The tick reports its own errors; polling goes on.
      }
    }
    timer = setTimeout(run, ms);
  };
  document.addEventListener("visibilitychange", () => {
    if (!document.hidden && timer !== null) {
      clearTimeout(timer);
      run();
    }
  });
  run();
}

/**
 * Watches the store's change counter every second and calls `onChange(changes)` whenever it
 * moved (and once at the start). Keeps the "live" indicator `liveNode` up to date.
 */
export function watchChanges(onChange, liveNode) {
  let last = null;
  poll(async () => {
    let changes;
    try {
      changes = await api("/api/changes");
    } catch (e) {
      setLive(liveNode, false, e.message);
      return;
    }
    setLive(liveNode, true);
    const key = `${changes.state}:${changes.change}`;
    if (key !== last) {
      last = key;
      await onChange(changes);
    }
  }, 1000);
}

function setLive(node, ok, why) {
  if (!node) return;
  node.classList.toggle("on", ok);
  node.classList.toggle("off", !ok);
  const label = node.querySelector(".label");
  if (label) label.textContent = ok ? "live" : "offline";
  node.title = ok ? "updates every second while runs evolve" : why || "";
}

/** Sizes a canvas to its CSS box at the device pixel ratio; returns its 2-D context and size. */
export function fitCanvas(canvas) {
  const ratio = window.devicePixelRatio || 1;
  const rect = canvas.getBoundingClientRect();
  const width = Math.max(1, Math.round(rect.width));
  const height = Math.max(1, Math.round(rect.height));
  if (canvas.width !== Math.round(width * ratio) || canvas.height !== Math.round(height * ratio)) {
    canvas.width = Math.round(width * ratio);
    canvas.height = Math.round(height * ratio);
  }
  const ctx = canvas.getContext("2d");
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  return { ctx, width, height };
}

/** "Nice" tick step for a range shown in about `count` ticks (1, 2 or 5 times a power of ten). */
export function niceStep(span, count) {
  if (!(span > 0) || !Number.isFinite(span)) return 1;
  const raw = span / Math.max(1, count);
  const power = Math.pow(10, Math.floor(Math.log10(raw)));
  const unit = raw / power;
  const nice = unit < 1.5 ? 1 : unit < 3.5 ? 2 : unit < 7.5 ? 5 : 10;
  return nice * power;
}

/** Decimals needed to print multiples of `step` without noise. */
export function stepDecimals(step) {
  return Math.max(0, Math.min(6, -Math.floor(Math.log10(step) + 1e-9)));
}

/** The run id in the page's path (/runs/ID or /runs/ID/creature). */
export function runIdFromPath() {
  const match = /^\/runs\/(\d+)(?:\/|$)/.exec(window.location.pathname);
  return match ? match[1] : null;
}

/**
 * POSTs `body` as JSON to an endpoint and returns the JSON answer. Throws ApiError with the
 * server's `error` message on failure; the `problems` of a 422 answer are kept on the error.
 */
export async function postJson(path, body) {
  let response;
  try {
    response = await fetch(path, {
      method: "POST",
      headers: { "Content-Type": "application/json", Accept: "application/json" },
      body: JSON.stringify(body),
      cache: "no-store",
    });
  } catch (e) {
    throw new ApiError(0, "the sinew server cannot be reached; is `sinew serve` still running?");
  }
  let data = null;
  try {
    data = await response.json();
  } catch (e) {
    data = null;
  }
  if (!response.ok) {
    const message = data && typeof data.error === "string" ? data.error : `HTTP ${response.status}`;
    const error = new ApiError(response.status, message);
    if (data && Array.isArray(data.problems)) error.problems = data.problems;
    throw error;
  }
  return data;
}

/**
 * A chart's two axis lines (left and bottom of the plot area, pixels) and its two axis titles:
 * `xTitle` centred under the plot (at `xTitleAt`, default the middle of left..right), `yTitle`
 * turned up the left edge at `yTitleX`.
 */
export function drawAxes(ctx, { left, right, top, bottom, height, xTitle, yTitle, xTitleAt = (left + right) / 2, yTitleX = 14 }) {
  ctx.strokeStyle = COLORS.axis;
  ctx.beginPath();
  ctx.moveTo(left + 0.5, top);
  ctx.lineTo(left + 0.5, bottom + 0.5);
  ctx.lineTo(right, bottom + 0.5);
  ctx.stroke();
  ctx.fillStyle = COLORS.muted;
  ctx.textAlign = "center";
  ctx.textBaseline = "bottom";
  ctx.fillText(xTitle, xTitleAt, height - 4);
  ctx.save();
  ctx.translate(yTitleX, (top + bottom) / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textBaseline = "middle";
  ctx.fillText(yTitle, 0, 0);
  ctx.restore();
}
