// Drawing a creature on a canvas: the floor with distance marks, segments, bones, springs
// coloured by state, torsion springs, claws, and the centre of mass with its path.

import { COLORS, fitCanvas, niceStep, stepDecimals } from "./common.js";

const BOTTOM = 44; // pixels below the lowest point, for the floor and its distance labels

/** The rest pose of a creature (as /api/runs/{id}/creature returns it) as one frame. */
export function restFrame(creature) {
  let mass = 0;
  let cx = 0;
  let cy = 0;
  for (const p of creature.particles) {
    mass += p.mass;
    cx += p.mass * p.position[0];
    cy += p.mass * p.position[1];
  }
  return {
    t: 0,
    positions: creature.particles.map((p) => p.position),
    springs: creature.springs.map(() => "relaxed"),
    torsion_springs: creature.torsion_springs.map(() => "relaxed"),
    claws: creature.claws.map(() => "released"),
    com: mass > 0 ? [cx / mass, cy / mass] : [0, 0],
    op: null,
  };
}

/** A creature drawn on a canvas, frame by frame. */
export class Scene {
  constructor(canvas, creature) {
    this.canvas = canvas;
    this.creature = creature;
    this.frames = [restFrame(creature)];
    this.index = 0;
    this.labels = false;
    new ResizeObserver(() => this.draw(this.index)).observe(canvas);
  }

  /** Shows these frames (from a replay); the view is fitted to all of them. */
  setFrames(frames) {
    this.frames = frames.length > 0 ? frames : [restFrame(this.creature)];
    this.index = 0;
    this.bounds = null;
  }

  /** Names every part (for the creature page). */
  setLabels(on) {
    this.labels = on;
    this.bounds = null;
  }

  computeBounds() {
    let minX = Infinity;
    let maxX = -Infinity;
    let minY = Infinity;
    let maxY = -Infinity;
    let body = 0;
    for (const f of this.frames) {
      let fMin = Infinity;
      let fMax = -Infinity;
      for (const [x, y] of f.positions) {
        minX = Math.min(minX, x);
        maxX = Math.max(maxX, x);
        minY = Math.min(minY, y);
        maxY = Math.max(maxY, y);
        fMin = Math.min(fMin, x);
        fMax = Math.max(fMax, x);
      }
      body = Math.max(body, fMax - fMin, maxY - minY);
    }
    if (!Number.isFinite(minX)) {
      minX = -0.5;
      maxX = 0.5;
      minY = 0;
      maxY = 0.5;
    }
    const ground = this.creature.world.ground;
    body = Math.max(body, 0.05);
    return {
      minX,
      maxX,
      minY: Math.min(minY, ground),
      maxY: Math.max(maxY, ground + body * 0.5),
      body,
      ground,
      // Distance marks count from the start of a replay; at rest they are plain x positions.
      origin: this.frames.length > 1 ? this.frames[0].com[0] : 0,
    };
  }

  /** Chooses the scale and camera for a canvas of `width` × `height` pixels. */
  view(width, height) {
    if (!this.bounds) this.bounds = this.computeBounds();
    const b = this.bounds;
    const top = this.labels ? 36 : 20;
    const avail = Math.max(20, height - BOTTOM - top);
    const rangeY = Math.max(b.maxY - b.minY, 1e-3);
    const vertical = avail / rangeY;
    const padPx = this.labels ? 150 : 40;
    const spanX = Math.max(b.maxX - b.minX, 1e-3);
    const fitAll = Math.min(vertical, Math.max(20, width - 2 * padPx) / spanX);
    const close = Math.min(vertical, width / (b.body * 2.6));
    // A long walk would shrink the body to a speck: then the camera follows it instead.
    const follow = !this.labels && fitAll < close * 0.55;
    const scale = follow ? close : fitAll;
    // Spare height goes mostly above the body, so the floor sits low but not at the edge.
    const free = Math.max(0, avail - rangeY * scale);
    const baseY = height - BOTTOM - free * 0.35;
    return {
      scale,
      follow,
      cx: (b.minX + b.maxX) / 2,
      floorY: baseY - (b.ground - b.minY) * scale,
      baseY,
      minY: b.minY,
    };
  }

  /** Draws frame `index`. */
  draw(index = this.index) {
    this.index = Math.max(0, Math.min(index, this.frames.length - 1));
    const frame = this.frames[this.index];
    const { ctx, width, height } = fitCanvas(this.canvas);
    const v = this.view(width, height);
    const b = this.bounds;
    let cx = v.cx;
    if (v.follow) {
      const half = width / 2 / v.scale;
      cx = Math.min(Math.max(frame.com[0], b.minX - b.body + half), b.maxX + b.body - half);
    }
    const X = (x) => width / 2 + (x - cx) * v.scale;
    const Y = (y) => v.baseY - (y - v.minY) * v.scale;
    const P = (i) => [X(frame.positions[i][0]), Y(frame.positions[i][1])];

    // Sky and ground.
    const sky = ctx.createLinearGradient(0, 0, 0, v.floorY);
    sky.addColorStop(0, "#ffffff");
    sky.addColorStop(1, "#f3f6f9");
    ctx.fillStyle = sky;
    ctx.fillRect(0, 0, width, height);
    this.drawDistanceMarks(ctx, width, v, X, cx, b);
    const terrain = this.creature.world.terrain || [];
    if (terrain.length > 0) {
      // The terrain's solid ground: its surface, closed along the bottom of the picture.
      const left = cx - width / 2 / v.scale - 1;
      const right = cx + width / 2 / v.scale + 1;
      const shown = terrain.filter(([x], i) => {
        const next = terrain[Math.min(i + 1, terrain.length - 1)][0];
        const prev = terrain[Math.max(i - 1, 0)][0];
        return next >= left && prev <= right;
      });
      ctx.fillStyle = COLORS.ground;
      ctx.beginPath();
      shown.forEach(([x, y], i) => (i === 0 ? ctx.moveTo(X(x), Y(y)) : ctx.lineTo(X(x), Y(y))));
      ctx.lineTo(width + 10, height + 10);
      ctx.lineTo(-10, height + 10);
      ctx.closePath();
      ctx.fill();
      ctx.strokeStyle = COLORS.floor;
      ctx.lineWidth = 2;
      ctx.beginPath();
      shown.forEach(([x, y], i) => (i === 0 ? ctx.moveTo(X(x), Y(y)) : ctx.lineTo(X(x), Y(y))));
      ctx.stroke();
    } else {
      ctx.fillStyle = COLORS.ground;
      ctx.fillRect(0, v.floorY, width, height - v.floorY);
      ctx.strokeStyle = COLORS.floor;
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.moveTo(0, v.floorY);
      ctx.lineTo(width, v.floorY);
      ctx.stroke();
    }
    this.drawFloorTicks(ctx, width, v, X, cx, b);

    // Segments.
    ctx.strokeStyle = COLORS.segment;
    ctx.lineWidth = 3;
    ctx.lineCap = "round";
    for (const s of this.creature.world.segments) {
      ctx.beginPath();
      ctx.moveTo(X(s.from[0]), Y(s.from[1]));
      ctx.lineTo(X(s.to[0]), Y(s.to[1]));
      ctx.stroke();
    }

    // Centre-of-mass path up to this frame.
    if (this.frames.length > 1 && this.index > 0) {
      ctx.strokeStyle = "rgba(214, 51, 108, 0.55)";
      ctx.lineWidth = 1.5;
      ctx.setLineDash([3, 3]);
      ctx.beginPath();
      for (let i = 0; i <= this.index; i += 1) {
        const [x, y] = this.frames[i].com;
        if (i === 0) ctx.moveTo(X(x), Y(y));
        else ctx.lineTo(X(x), Y(y));
      }
      ctx.stroke();
      ctx.setLineDash([]);
    }

    const c = this.creature;
    // Joint limits (creature page only): a faint wedge of the allowed bend.
    if (this.labels) {
      for (const j of c.joints) this.drawJoint(ctx, j, P);
    }
    // Springs, coloured by state.
    c.springs.forEach((s, i) => {
      const color = COLORS[frame.springs[i]] || COLORS.relaxed;
      zigzag(ctx, P(s.a), P(s.b), color);
    });
    // Torsion springs: an arc between the two limbs at the middle particle.
    c.torsion_springs.forEach((t, i) => {
      const color = COLORS[frame.torsion_springs[i]] || COLORS.relaxed;
      torsionArc(ctx, P(t.particles[0]), P(t.particles[1]), P(t.particles[2]), color);
    });
    // Bones.
    ctx.strokeStyle = COLORS.bone;
    ctx.lineWidth = 5;
    ctx.lineCap = "round";
    for (const bone of c.bones) {
      const [ax, ay] = P(bone.a);
      const [bx, by] = P(bone.b);
      ctx.beginPath();
      ctx.moveTo(ax, ay);
      ctx.lineTo(bx, by);
      ctx.stroke();
    }
    // Particles.
    frame.positions.forEach((_, i) => {
      const [x, y] = P(i);
      ctx.fillStyle = "#ffffff";
      ctx.strokeStyle = COLORS.particle;
      ctx.lineWidth = 1.75;
      ctx.beginPath();
      ctx.arc(x, y, 4, 0, Math.PI * 2);
      ctx.fill();
      ctx.stroke();
    });
    // Claws.
    c.claws.forEach((claw, i) => drawClaw(ctx, P(claw.particle), frame.claws[i]));
    // Centre of mass.
    const [mx, my] = [X(frame.com[0]), Y(frame.com[1])];
    ctx.strokeStyle = COLORS.com;
    ctx.lineWidth = 1.75;
    ctx.beginPath();
    ctx.arc(mx, my, 5, 0, Math.PI * 2);
    ctx.moveTo(mx - 9, my);
    ctx.lineTo(mx + 9, my);
    ctx.moveTo(mx, my - 9);
    ctx.lineTo(mx, my + 9);
    ctx.stroke();

    if (this.labels) this.drawLabels(ctx, frame, P, [mx, my]);
  }

  drawDistanceMarks(ctx, width, v, X, cx, b) {
    // Faint vertical lines at the major distance marks, so motion reads in follow mode.
    const major = this.majorStep(v.scale);
    const left = cx - width / 2 / v.scale;
    const right = cx + width / 2 / v.scale;
    ctx.strokeStyle = "#edf1f5";
    ctx.lineWidth = 1;
    for (let d = Math.floor((left - b.origin) / major) * major; d + b.origin <= right; d += major) {
      const x = Math.round(X(b.origin + d)) + 0.5;
      ctx.beginPath();
      ctx.moveTo(x, 0);
      ctx.lineTo(x, v.floorY);
      ctx.stroke();
    }
    if (this.frames.length > 1) {
      // The start line.
      const x = Math.round(X(b.origin)) + 0.5;
      ctx.strokeStyle = "#b7c0c9";
      ctx.setLineDash([5, 4]);
      ctx.beginPath();
      ctx.moveTo(x, 12);
      ctx.lineTo(x, v.floorY);
      ctx.stroke();
      ctx.setLineDash([]);
      ctx.fillStyle = COLORS.muted;
      ctx.font = "11px system-ui, sans-serif";
      ctx.textAlign = "center";
      ctx.textBaseline = "top";
      ctx.fillText("start", x, 0);
    }
  }

  majorStep(scale) {
    return niceStep(120 / scale, 1);
  }

  drawFloorTicks(ctx, width, v, X, cx, b) {
    const major = this.majorStep(v.scale);
    const minor = major / 5;
    const left = cx - width / 2 / v.scale;
    const right = cx + width / 2 / v.scale;
    const decimals = stepDecimals(major);
    ctx.strokeStyle = COLORS.floor;
    ctx.fillStyle = COLORS.muted;
    ctx.font = "11px system-ui, sans-serif";
    ctx.textAlign = "center";
    ctx.textBaseline = "top";
    const first = Math.floor((left - b.origin) / minor);
    const last = Math.ceil((right - b.origin) / minor);
    for (let k = first; k <= last; k += 1) {
      const d = k * minor;
      const x = Math.round(X(b.origin + d)) + 0.5;
      const isMajor = k % 5 === 0;
      ctx.lineWidth = 1;
      ctx.beginPath();
      ctx.moveTo(x, v.floorY);
      ctx.lineTo(x, v.floorY + (isMajor ? 8 : 4));
      ctx.stroke();
      if (isMajor) {
        const value = Math.abs(d) < minor / 2 ? 0 : d;
        const text = `${value.toFixed(decimals)} m`;
        const half = ctx.measureText(text).width / 2;
        if (x - half >= 2 && x + half <= width - 2) ctx.fillText(text, x, v.floorY + 11);
      }
    }
  }

  drawJoint(ctx, joint, P) {
    const [a, bb] = joint.particles.map(P);
    const back = Math.atan2(bb[1] - a[1], bb[0] - a[0]);
    const r = 20;
    // Bends are counter-clockwise positive in world space, i.e. clockwise on the screen.
    const from = back - (joint.max_angle * Math.PI) / 180;
    const to = back - (joint.min_angle * Math.PI) / 180;
    ctx.fillStyle = "rgba(15, 118, 110, 0.10)";
    ctx.strokeStyle = "rgba(15, 118, 110, 0.45)";
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(bb[0], bb[1]);
    ctx.arc(bb[0], bb[1], r, from, to);
    ctx.closePath();
    ctx.fill();
    ctx.stroke();
  }

  drawLabels(ctx, frame, P, com) {
    const c = this.creature;
    const placed = [];
    const centre = frame.positions.reduce((s, p) => [s[0] + p[0], s[1] + p[1]], [0, 0]);
    const n = Math.max(1, frame.positions.length);
    const cxw = centre[0] / n;
    const cyw = centre[1] / n;
    ctx.font = "12px system-ui, sans-serif";
    // Particles: name beside the point, pushed away from the body's middle.
    frame.positions.forEach((p, i) => {
      const [x, y] = P(i);
      let dx = p[0] - cxw;
      let dy = -(p[1] - cyw);
      const len = Math.hypot(dx, dy) || 1;
      dx /= len;
      dy /= len;
      if (len < 1e-6) dy = -1;
      const claw = c.claws.find((k) => k.particle === i);
      const text = claw ? `${c.particles[i].name} (claw ${claw.name})` : c.particles[i].name;
      label(ctx, text, x + dx * 16, y + dy * 16 - (dy < 0.3 && dy > -0.3 ? 12 : 0), COLORS.text, placed, dx);
    });
    // Springs: along the spring, at a third, the middle or two thirds, so crossing springs part.
    c.springs.forEach((s, i) => {
      const [ax, ay] = P(s.a);
      const [bx, by] = P(s.b);
      const t = [0.5, 0.33, 0.67][i % 3];
      label(ctx, s.name, ax + (bx - ax) * t, ay + (by - ay) * t + 12, "#b54708", placed, 0);
    });
    c.torsion_springs.forEach((t) => {
      const [x, y] = P(t.particles[1]);
      label(ctx, t.name, x, y - 28, "#5f3dc4", placed, 0);
    });
    label(ctx, "centre of mass", com[0] + 12, com[1] + 2, COLORS.com, placed, 1);
  }
}

function label(ctx, text, x, y, color, placed, dir) {
  const w = ctx.measureText(text).width;
  const left = dir > 0.3 ? x : dir < -0.3 ? x - w : x - w / 2;
  const free = (t) => !placed.some((r) => left < r.x + r.w + 4 && left + w + 4 > r.x && t < r.y + r.h && t + 16 > r.y);
  // Nudge it up or down, nearest first, until it overlaps no earlier label.
  let top = y - 8;
  for (let k = 1; k < 16 && !free(top); k += 1) {
    top = y - 8 + (k % 2 === 1 ? -1 : 1) * 15 * Math.ceil(k / 2);
  }
  placed.push({ x: left, y: top, w, h: 16 });
  ctx.textAlign = "left";
  ctx.textBaseline = "middle";
  ctx.lineWidth = 4;
  ctx.strokeStyle = "rgba(255, 255, 255, 0.92)";
  ctx.lineJoin = "round";
  ctx.strokeText(text, left, top + 8);
  ctx.fillStyle = color;
  ctx.fillText(text, left, top + 8);
}

/** A spring drawn as a zigzag from `a` to `b` (canvas pixels), in `color`. */
export function zigzag(ctx, a, b, color) {
  const dx = b[0] - a[0];
  const dy = b[1] - a[1];
  const len = Math.hypot(dx, dy);
  ctx.strokeStyle = color;
  ctx.lineWidth = 2;
  ctx.lineJoin = "round";
  ctx.lineCap = "round";
  ctx.beginPath();
  ctx.moveTo(a[0], a[1]);
  if (len > 24) {
    const nx = -dy / len;
    const ny = dx / len;
    const zigs = Math.max(4, Math.min(14, Math.round(len / 14)));
    const start = 0.15;
    const end = 0.85;
    ctx.lineTo(a[0] + dx * start, a[1] + dy * start);
    for (let i = 1; i < zigs * 2; i += 1) {
      const t = start + ((end - start) * i) / (zigs * 2);
      const side = i % 2 === 1 ? 5 : -5;
      ctx.lineTo(a[0] + dx * t + nx * side, a[1] + dy * t + ny * side);
    }
    ctx.lineTo(a[0] + dx * end, a[1] + dy * end);
  }
  ctx.lineTo(b[0], b[1]);
  ctx.stroke();
}

function torsionArc(ctx, a, b, c, color) {
  const angA = Math.atan2(a[1] - b[1], a[0] - b[0]);
  const angC = Math.atan2(c[1] - b[1], c[0] - b[0]);
  let delta = angC - angA;
  while (delta > Math.PI) delta -= Math.PI * 2;
  while (delta < -Math.PI) delta += Math.PI * 2;
  ctx.strokeStyle = color;
  ctx.lineWidth = 3;
  ctx.lineCap = "round";
  ctx.beginPath();
  ctx.arc(b[0], b[1], 15, angA, angA + delta, delta < 0);
  ctx.stroke();
}

function drawClaw(ctx, [x, y], state) {
  ctx.lineWidth = 2;
  ctx.strokeStyle = COLORS.claw;
  if (state === "anchored") {
    ctx.fillStyle = COLORS.claw;
    ctx.beginPath();
    ctx.arc(x, y, 7, 0, Math.PI * 2);
    ctx.fill();
    ctx.fillStyle = "#fff";
    ctx.beginPath();
    ctx.arc(x, y, 2.2, 0, Math.PI * 2);
    ctx.fill();
  } else {
    ctx.fillStyle = "#fff";
    if (state === "gripping") ctx.setLineDash([3, 2.5]);
    ctx.beginPath();
    ctx.arc(x, y, 7, 0, Math.PI * 2);
    ctx.fill();
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.fillStyle = COLORS.claw;
    ctx.beginPath();
    ctx.arc(x, y, 2.2, 0, Math.PI * 2);
    ctx.fill();
  }
}
