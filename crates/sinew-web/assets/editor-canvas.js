// The creature editor's drawing board: the document drawn on a grid in metres (y up), pan and
// zoom, hit testing of every part, and the pointer gestures of the tools.

import { COLORS, fitCanvas, niceStep, stepDecimals } from "./common.js";
import { bendOf, finitePoint, list, positionOf, round } from "./editor-model.js";
import { zigzag } from "./scene.js";

const SELECT = "#f59f00";
const BAD = "#e03131";
const PENDING = "#2f6fd6";
const PARTICLE_R = 5;

/** The canvas of the editor. `ed` is the editor (state and commands, see editor.js). */
export class Board {
  constructor(canvas, ed) {
    this.canvas = canvas;
    this.ed = ed;
    this.scale = 500; // pixels per metre
    this.cx = 0.3; // world point at the middle of the canvas, m
    this.cy = 0.25;
    this.mouse = null; // last pointer position, canvas pixels
    this.gesture = null;
    this.space = false;
    this.width = 1;
    this.height = 1;
    new ResizeObserver(() => this.draw()).observe(canvas);
    canvas.addEventListener("pointerdown", (e) => this.down(e));
    canvas.addEventListener("pointermove", (e) => this.move(e));
    canvas.addEventListener("pointerup", (e) => this.up(e));
    canvas.addEventListener("pointercancel", () => this.cancelGesture());
    canvas.addEventListener("pointerleave", () => {
      this.mouse = null;
      this.draw();
    });
    canvas.addEventListener("wheel", (e) => this.wheel(e), { passive: false });
    canvas.addEventListener("contextmenu", (e) => e.preventDefault());
    canvas.addEventListener("auxclick", (e) => e.preventDefault());
  }

  /** Screen x of world x. */
  X(x) {
    return this.width / 2 + (x - this.cx) * this.scale;
  }

  /** Screen y of world y (world y is up). */
  Y(y) {
    return this.height / 2 - (y - this.cy) * this.scale;
  }

  /** The world point under canvas pixel [px, py]. */
  world([px, py]) {
    return [this.cx + (px - this.width / 2) / this.scale, this.cy - (py - this.height / 2) / this.scale];
  }

  /** A world point on the grid when snapping is on. */
  snap([x, y]) {
    const { step, snap } = this.ed.grid;
    if (!snap || !(step > 0)) return [round(x, 4), round(y, 4)];
    return [round(Math.round(x / step) * step), round(Math.round(y / step) * step)];
  }

  /** Fits the view to the body (or to the segments, when there is no particle yet). */
  fit() {
    const r = this.canvas.getBoundingClientRect();
    const pts = [];
    for (const p of list(this.ed.doc, "particle")) if (finitePoint(p.position)) pts.push(p.position);
    if (pts.length === 0) {
      for (const s of list(this.ed.doc, "world.segment")) for (const q of [s.from, s.to]) if (finitePoint(q)) pts.push(q);
    }
    const ground = this.ground();
    if (pts.length === 0) {
      this.scale = 500;
      this.cx = 0.3;
      this.cy = ground + 0.25;
    } else {
      const xs = pts.map((p) => p[0]);
      const ys = pts.map((p) => p[1]).concat([ground]);
      const w = Math.max(0.2, Math.max(...xs) - Math.min(...xs));
      const h = Math.max(0.2, Math.max(...ys) - Math.min(...ys));
      this.scale = Math.max(30, Math.min(3000, Math.min((r.width * 0.7) / w, (r.height * 0.7) / h)));
      this.cx = (Math.max(...xs) + Math.min(...xs)) / 2;
      this.cy = (Math.max(...ys) + Math.min(...ys)) / 2;
    }
    this.draw();
  }

  ground() {
    const g = this.ed.doc.world && this.ed.doc.world.ground;
    return Number.isFinite(g) ? g : 0;
  }

  point(e) {
    const r = this.canvas.getBoundingClientRect();
    return [e.clientX - r.left, e.clientY - r.top];
  }

  // --- hit testing ---

  /** Every part under canvas pixel `p`, nearest kind first: particles, claws, joints, torsion springs, bones, springs, segments. */
  hits(p) {
    const doc = this.ed.doc;
    const out = [];
    const S = (q) => [this.X(q[0]), this.Y(q[1])];
    const near = (q, r) => Math.hypot(q[0] - p[0], q[1] - p[1]) <= r;
    list(doc, "particle").forEach((e, i) => {
      const q = finitePoint(e.position);
      if (q && near(S(q), PARTICLE_R + 5)) out.push({ section: "particle", index: i, d: Math.hypot(S(q)[0] - p[0], S(q)[1] - p[1]) });
    });
    out.sort((a, b) => a.d - b.d);
    list(doc, "claw").forEach((e, i) => {
      const q = positionOf(doc, e.particle);
      if (q && near(S(q), 12)) out.push({ section: "claw", index: i });
    });
    for (const section of ["joint", "torsion_spring"]) {
      list(doc, section).forEach((e, i) => {
        const q = Array.isArray(e.particles) ? positionOf(doc, e.particles[1]) : null;
        if (!q) return;
        const d = Math.hypot(S(q)[0] - p[0], S(q)[1] - p[1]);
        if (d <= 26 && d >= 6) out.push({ section, index: i });
      });
    }
    const onLine = (a, b, r) => a && b && distToSegment(p, S(a), S(b)) <= r;
    list(doc, "bone").forEach((e, i) => {
      const [a, b] = Array.isArray(e.between) ? e.between.map((n) => positionOf(doc, n)) : [];
      if (onLine(a, b, 5)) out.push({ section: "bone", index: i });
    });
    list(doc, "spring").forEach((e, i) => {
      const [a, b] = Array.isArray(e.between) ? e.between.map((n) => positionOf(doc, n)) : [];
      if (onLine(a, b, 7)) out.push({ section: "spring", index: i });
    });
    list(doc, "world.segment").forEach((e, i) => {
      if (onLine(finitePoint(e.from), finitePoint(e.to), 6)) out.push({ section: "world.segment", index: i });
    });
    return out;
  }

  /** The particle under canvas pixel `p` (its index), or -1. */
  particleAt(p) {
    const hit = this.hits(p).find((h) => h.section === "particle");
    return hit ? hit.index : -1;
  }

  // --- gestures ---

  down(e) {
    const p = this.point(e);
    this.mouse = p;
    this.canvas.focus({ preventScroll: true });
    const pan = e.button === 1 || (e.button === 0 && this.space);
    if (pan) {
      e.preventDefault();
      this.gesture = { kind: "pan", start: p, cx: this.cx, cy: this.cy };
      this.canvas.setPointerCapture(e.pointerId);
      this.canvas.classList.add("panning");
      return;
    }
    if (e.button !== 0) return;
    this.canvas.setPointerCapture(e.pointerId);
    const tool = this.ed.tool;
    const particle = this.particleAt(p);
    if (tool === "select" || tool === "particle") {
      const hits = this.hits(p);
      if (particle >= 0) {
        this.gesture = { kind: "maybe-drag", start: p, particle, hits };
      } else if (hits.length > 0) {
        this.gesture = { kind: "click", start: p, hits };
      } else if (tool === "particle") {
        this.gesture = { kind: "add", start: p };
      } else {
        this.gesture = { kind: "pan-or-clear", start: p, cx: this.cx, cy: this.cy };
      }
      return;
    }
    this.gesture = { kind: "tool", start: p, particle };
  }

  move(e) {
    const p = this.point(e);
    this.mouse = p;
    const g = this.gesture;
    if (!g) {
      this.draw();
      return;
    }
    const moved = Math.hypot(p[0] - g.start[0], p[1] - g.start[1]) > 3;
    if (g.kind === "pan" || (g.kind === "pan-or-clear" && moved)) {
      g.kind = "pan";
      this.cx = g.cx - (p[0] - g.start[0]) / this.scale;
      this.cy = g.cy + (p[1] - g.start[1]) / this.scale;
      this.canvas.classList.add("panning");
    } else if (g.kind === "maybe-drag" && moved) {
      g.kind = "drag";
      this.ed.beginDrag(g.particle);
    }
    if (g.kind === "drag") this.ed.dragParticle(g.particle, this.snap(this.world(p)));
    this.draw();
  }

  up(e) {
    const p = this.point(e);
    const g = this.gesture;
    this.gesture = null;
    this.canvas.classList.remove("panning");
    if (this.canvas.hasPointerCapture(e.pointerId)) this.canvas.releasePointerCapture(e.pointerId);
    if (!g) return;
    if (g.kind === "drag") this.ed.endDrag();
    else if (g.kind === "maybe-drag" || g.kind === "click") this.ed.cycleSelect(g.hits);
    else if (g.kind === "pan-or-clear") this.ed.select(null);
    else if (g.kind === "add") this.ed.addParticle(this.snap(this.world(p)));
    else if (g.kind === "tool") this.ed.toolClick(this.snap(this.world(p)), this.particleAt(p));
    this.draw();
  }

  cancelGesture() {
    if (this.gesture && this.gesture.kind === "drag") this.ed.endDrag();
    this.gesture = null;
    this.canvas.classList.remove("panning");
  }

  wheel(e) {
    e.preventDefault();
    const p = this.point(e);
    const before = this.world(p);
    const factor = Math.exp(-e.deltaY * (e.deltaMode === 1 ? 0.05 : 0.0015));
    this.scale = Math.max(20, Math.min(20000, this.scale * factor));
    const after = this.world(p);
    this.cx += before[0] - after[0];
    this.cy += before[1] - after[1];
    this.draw();
  }

  /** Zooms about the middle of the canvas. */
  zoom(factor) {
    this.scale = Math.max(20, Math.min(20000, this.scale * factor));
    this.draw();
  }

  // --- drawing ---

  draw() {
    const { ctx, width, height } = fitCanvas(this.canvas);
    this.width = width;
    this.height = height;
    const ed = this.ed;
    const doc = ed.doc;
    ctx.fillStyle = "#ffffff";
    ctx.fillRect(0, 0, width, height);
    this.drawGrid(ctx);
    this.drawGround(ctx);

    const S = (q) => [this.X(q[0]), this.Y(q[1])];
    const P = (name) => {
      const q = positionOf(doc, name);
      return q ? S(q) : null;
    };
    const sel = ed.selection;
    const isSel = (section, i) => sel && sel.section === section && sel.index === i;
    const isBad = (section, i) => ed.badParts.has(`${section}:${i}`);
    const colour = (section, i, normal) => (isSel(section, i) ? SELECT : isBad(section, i) ? BAD : normal);

    // Segments.
    ctx.lineCap = "round";
    list(doc, "world.segment").forEach((s, i) => {
      const a = finitePoint(s.from);
      const b = finitePoint(s.to);
      if (!a || !b) return;
      marks(ctx, S(a), S(b), isBad("world.segment", i), isSel("world.segment", i), 9);
      ctx.strokeStyle = COLORS.segment;
      ctx.lineWidth = 3;
      line(ctx, S(a), S(b));
      // The left side (where a particle on the line counts as being): a short tick.
      const m = [(S(a)[0] + S(b)[0]) / 2, (S(a)[1] + S(b)[1]) / 2];
      const d = [S(b)[0] - S(a)[0], S(b)[1] - S(a)[1]];
      const len = Math.hypot(...d) || 1;
      ctx.lineWidth = 1;
      line(ctx, m, [m[0] + (d[1] / len) * 7, m[1] - (d[0] / len) * 7]);
    });

    // Joints: the wedge of the allowed bend at the middle particle.
    list(doc, "joint").forEach((j, i) => {
      if (!Array.isArray(j.particles) || j.particles.length !== 3) return;
      const [a, b, c] = j.particles.map(P);
      if (!a || !b || !c) return;
      const lo = Number.isFinite(j.min_angle) ? j.min_angle : -180;
      const hi = Number.isFinite(j.max_angle) ? j.max_angle : 180;
      const back = Math.atan2(b[1] - a[1], b[0] - a[0]);
      const col = colour("joint", i, null);
      ctx.fillStyle = col === SELECT ? "rgba(245, 159, 0, 0.25)" : col === BAD ? "rgba(224, 49, 49, 0.22)" : "rgba(15, 118, 110, 0.10)";
      ctx.strokeStyle = col || "rgba(15, 118, 110, 0.55)";
      ctx.lineWidth = col ? 2 : 1;
      ctx.beginPath();
      ctx.moveTo(b[0], b[1]);
      if (hi - lo >= 360) ctx.arc(b[0], b[1], 20, 0, Math.PI * 2);
      else ctx.arc(b[0], b[1], 20, back - (hi * Math.PI) / 180, back - (lo * Math.PI) / 180);
      ctx.closePath();
      ctx.fill();
      ctx.stroke();
    });

    // Springs.
    list(doc, "spring").forEach((s, i) => {
      const [a, b] = Array.isArray(s.between) ? s.between.map(P) : [];
      if (!a || !b) return;
      marks(ctx, a, b, isBad("spring", i), isSel("spring", i), 12);
      zigzag(ctx, a, b, COLORS.relaxed);
    });
    // Torsion springs.
    list(doc, "torsion_spring").forEach((t, i) => {
      const [a, b, c] = Array.isArray(t.particles) && t.particles.length === 3 ? t.particles.map(P) : [];
      if (!a || !b || !c) return;
      torsionArc(ctx, a, b, c, colour("torsion_spring", i, "#7048e8"), isSel("torsion_spring", i) || isBad("torsion_spring", i) ? 5 : 3);
    });
    // Bones.
    list(doc, "bone").forEach((bone, i) => {
      const [a, b] = Array.isArray(bone.between) ? bone.between.map(P) : [];
      if (!a || !b) return;
      marks(ctx, a, b, isBad("bone", i), isSel("bone", i), 11);
      ctx.strokeStyle = COLORS.bone;
      ctx.lineWidth = 5;
      line(ctx, a, b);
    });
    // Particles and their names.
    ctx.font = "11px system-ui, sans-serif";
    const mass = (m) => (Number.isFinite(m) && m > 0 ? m : 1);
    const labels = new Map();
    list(doc, "particle").forEach((p, i) => {
      const q = finitePoint(p.position);
      if (!q) return;
      const [x, y] = S(q);
      const r = PARTICLE_R * Math.max(0.8, Math.min(1.6, Math.sqrt(mass(p.mass))));
      if (isBad("particle", i)) {
        ctx.fillStyle = BAD;
        ctx.beginPath();
        ctx.arc(x, y, r + (isSel("particle", i) ? 8 : 5), 0, Math.PI * 2);
        ctx.fill();
      }
      if (isSel("particle", i)) {
        ctx.fillStyle = SELECT;
        ctx.beginPath();
        ctx.arc(x, y, r + 4, 0, Math.PI * 2);
        ctx.fill();
      }
      ctx.fillStyle = "#ffffff";
      ctx.strokeStyle = COLORS.particle;
      ctx.lineWidth = 1.75;
      ctx.beginPath();
      ctx.arc(x, y, r, 0, Math.PI * 2);
      ctx.fill();
      ctx.stroke();
      // Particles at the same place (a pair of legs seen from the side) share one label.
      const at = `${Math.round(x)},${Math.round(y)}`;
      if (!labels.has(at)) labels.set(at, { x: x + r + 3, y: y - 3, names: [] });
      labels.get(at).names.push(String(p.name));
    });
    if (ed.showNames) {
      ctx.textAlign = "left";
      ctx.textBaseline = "bottom";
      ctx.lineWidth = 3;
      for (const { x, y, names } of labels.values()) {
        const text = names.join(", ");
        ctx.strokeStyle = "rgba(255,255,255,0.9)";
        ctx.strokeText(text, x, y);
        ctx.fillStyle = COLORS.muted;
        ctx.fillText(text, x, y);
      }
    }
    // Claws: a red ring round the particle.
    list(doc, "claw").forEach((k, i) => {
      const q = P(k.particle);
      if (!q) return;
      ctx.strokeStyle = colour("claw", i, COLORS.claw);
      ctx.lineWidth = isSel("claw", i) || isBad("claw", i) ? 3.5 : 2;
      ctx.beginPath();
      ctx.arc(q[0], q[1], 10, 0, Math.PI * 2);
      ctx.stroke();
    });

    this.drawPending(ctx, P, S);
    this.drawScale(ctx);
  }

  drawGrid(ctx) {
    const { step } = this.ed.grid;
    const [x0, y1] = this.world([0, 0]);
    const [x1, y0] = this.world([this.width, this.height]);
    let minor = step > 0 ? step : 0.05;
    while (minor * this.scale < 7) minor *= 2;
    const major = minor * 5;
    for (const [s, colour] of [
      [minor, "#f1f3f5"],
      [major, "#e3e7eb"],
    ]) {
      ctx.strokeStyle = colour;
      ctx.lineWidth = 1;
      ctx.beginPath();
      for (let k = Math.ceil(x0 / s); k * s <= x1; k += 1) {
        const x = Math.round(this.X(k * s)) + 0.5;
        ctx.moveTo(x, 0);
        ctx.lineTo(x, this.height);
      }
      for (let k = Math.ceil(y0 / s); k * s <= y1; k += 1) {
        const y = Math.round(this.Y(k * s)) + 0.5;
        ctx.moveTo(0, y);
        ctx.lineTo(this.width, y);
      }
      ctx.stroke();
    }
    // The y axis (x = 0).
    ctx.strokeStyle = "#c5ccd3";
    ctx.setLineDash([4, 4]);
    line(ctx, [Math.round(this.X(0)) + 0.5, 0], [Math.round(this.X(0)) + 0.5, this.height]);
    ctx.setLineDash([]);
  }

  drawGround(ctx) {
    const outline = this.ed.terrainOutline;
    ctx.fillStyle = "rgba(233, 237, 241, 0.85)";
    ctx.strokeStyle = COLORS.floor;
    ctx.lineWidth = 2;
    if (outline && outline.length > 1) {
      const [left] = this.world([0, 0]);
      const [right] = this.world([this.width, 0]);
      const shown = outline.filter(([x], i) => {
        const next = outline[Math.min(i + 1, outline.length - 1)][0];
        const prev = outline[Math.max(i - 1, 0)][0];
        return next >= left - 1 && prev <= right + 1;
      });
      ctx.beginPath();
      shown.forEach(([x, y], i) => (i === 0 ? ctx.moveTo(this.X(x), this.Y(y)) : ctx.lineTo(this.X(x), this.Y(y))));
      ctx.lineTo(this.width + 10, this.height + 10);
      ctx.lineTo(-10, this.height + 10);
      ctx.closePath();
      ctx.fill();
      ctx.beginPath();
      shown.forEach(([x, y], i) => (i === 0 ? ctx.moveTo(this.X(x), this.Y(y)) : ctx.lineTo(this.X(x), this.Y(y))));
      ctx.stroke();
    } else {
      const y = this.Y(this.ground());
      ctx.fillRect(0, y, this.width, this.height - y);
      line(ctx, [0, y], [this.width, y]);
    }
  }

  drawPending(ctx, P, S) {
    const ed = this.ed;
    const mouse = this.mouse;
    const target = mouse ? this.snap(this.world(mouse)) : null;
    if (ed.tool === "segment") {
      if (target && !this.gesture) cross(ctx, S(target), PENDING);
      if (ed.pending.length === 1) {
        const a = S(ed.pending[0]);
        cross(ctx, a, PENDING);
        if (target) {
          ctx.strokeStyle = PENDING;
          ctx.lineWidth = 2;
          ctx.setLineDash([6, 4]);
          line(ctx, a, S(target));
          ctx.setLineDash([]);
        }
      }
      return;
    }
    if (ed.tool === "particle" && target && mouse && this.particleAt(mouse) < 0 && !this.gesture) {
      ctx.strokeStyle = PENDING;
      ctx.lineWidth = 1.5;
      ctx.setLineDash([3, 3]);
      ctx.beginPath();
      ctx.arc(...S(target), PARTICLE_R, 0, Math.PI * 2);
      ctx.stroke();
      ctx.setLineDash([]);
    }
    const picked = ed.pending.map(P).filter(Boolean);
    picked.forEach((q, i) => {
      ctx.strokeStyle = PENDING;
      ctx.lineWidth = 2.5;
      ctx.beginPath();
      ctx.arc(q[0], q[1], PARTICLE_R + 5, 0, Math.PI * 2);
      ctx.stroke();
      ctx.fillStyle = PENDING;
      ctx.font = "bold 11px system-ui, sans-serif";
      ctx.textAlign = "center";
      ctx.textBaseline = "top";
      ctx.fillText(String(i + 1), q[0], q[1] + PARTICLE_R + 7);
    });
    if (picked.length > 0 && mouse) {
      const hover = this.particleAt(mouse);
      const end = hover >= 0 ? S(list(ed.doc, "particle")[hover].position) : S(target);
      ctx.strokeStyle = PENDING;
      ctx.lineWidth = 1.5;
      ctx.setLineDash([6, 4]);
      line(ctx, picked[picked.length - 1], end);
      ctx.setLineDash([]);
    }
    // Joint and torsion tools: the bend that three picks would make.
    if ((ed.tool === "joint" || ed.tool === "torsion") && ed.pending.length === 2 && mouse) {
      const names = ed.pending.slice();
      const hover = this.particleAt(mouse);
      if (hover >= 0) {
        names.push(list(ed.doc, "particle")[hover].name);
        const bend = bendOf(ed.doc, names);
        if (bend !== null) {
          ctx.fillStyle = PENDING;
          ctx.font = "12px system-ui, sans-serif";
          ctx.textAlign = "left";
          ctx.fillText(`bend ${bend.toFixed(1)}°`, mouse[0] + 12, mouse[1] + 12);
        }
      }
    }
  }

  drawScale(ctx) {
    const metres = niceStep(110 / this.scale, 1);
    const px = metres * this.scale;
    const x = 14;
    const y = this.height - 16;
    ctx.strokeStyle = COLORS.text;
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(x, y - 5);
    ctx.lineTo(x, y);
    ctx.lineTo(x + px, y);
    ctx.lineTo(x + px, y - 5);
    ctx.stroke();
    ctx.fillStyle = COLORS.text;
    ctx.font = "11px system-ui, sans-serif";
    ctx.textAlign = "center";
    ctx.textBaseline = "bottom";
    ctx.fillText(`${metres.toFixed(stepDecimals(metres))} m`, x + px / 2, y - 3);
    // The cursor's position, snapped.
    if (this.mouse) {
      const [wx, wy] = this.snap(this.world(this.mouse));
      ctx.textAlign = "right";
      ctx.fillStyle = COLORS.muted;
      ctx.fillText(`x ${wx.toFixed(3)} m · y ${wy.toFixed(3)} m`, this.width - 10, this.height - 8);
    }
  }
}

function line(ctx, a, b) {
  ctx.beginPath();
  ctx.moveTo(a[0], a[1]);
  ctx.lineTo(b[0], b[1]);
  ctx.stroke();
}

/** A wide translucent line under a part: red when it has a problem, and orange when selected. */
function marks(ctx, a, b, bad, selected, width) {
  if (bad) halo(ctx, a, b, BAD, selected ? width + 6 : width);
  if (selected) halo(ctx, a, b, SELECT, width);
}

function halo(ctx, a, b, colour, width) {
  ctx.save();
  ctx.strokeStyle = colour;
  ctx.globalAlpha = 0.55;
  ctx.lineWidth = width;
  ctx.lineCap = "round";
  line(ctx, a, b);
  ctx.restore();
}

function cross(ctx, [x, y], colour) {
  ctx.strokeStyle = colour;
  ctx.lineWidth = 1.5;
  line(ctx, [x - 6, y], [x + 6, y]);
  line(ctx, [x, y - 6], [x, y + 6]);
}

function distToSegment(p, a, b) {
  const dx = b[0] - a[0];
  const dy = b[1] - a[1];
  const len2 = dx * dx + dy * dy;
  const t = len2 === 0 ? 0 : Math.max(0, Math.min(1, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2));
  return Math.hypot(p[0] - (a[0] + t * dx), p[1] - (a[1] + t * dy));
}

function torsionArc(ctx, a, b, c, color, width) {
  const angA = Math.atan2(a[1] - b[1], a[0] - b[0]);
  const angC = Math.atan2(c[1] - b[1], c[0] - b[0]);
  let delta = angC - angA;
  while (delta > Math.PI) delta -= Math.PI * 2;
  while (delta < -Math.PI) delta += Math.PI * 2;
  ctx.strokeStyle = color;
  ctx.lineWidth = width;
  ctx.lineCap = "round";
  ctx.beginPath();
  ctx.arc(b[0], b[1], 15, angA, angA + delta, delta < 0);
  ctx.stroke();
}
