#!/usr/bin/env python3
"""Peer comparison: sinew's example quadruped walking for 5 s in pymunk (Chipmunk2D).

Run with:

    python3 -m pip install pymunk
    python3 crates/sinew-bench/peer/pymunk_quadruped.py [--reps N]

`cargo run --release -p sinew-bench --example peer` runs this script too
(with `--machine`, which adds tab-separated RESULT lines it reads) when
python3 and pymunk are installed, and puts its figures in the same table.

The creature is read from examples/creatures/quadruped.toml and the program
from examples/programs/quadruped.json, with sinew's defaults for absent keys
(mass 1 kg, damping 0, contracted 0.5, stretched 2, friction 0.8, gravity
-9.81, 500 Hz physics, 200 Hz op-codes). Op-codes are issued on sinew's
integer schedule: before physics step k (from 1), floor(k * opcode_hz /
physics_hz) op-codes have been issued, looping over the program. The op-code
table is sinew's: each spring three op-codes (contract, relax, stretch), then
each torsion spring three, then each claw two; anything above is "nothing".

Two models, like the rapier2d ones of the Rust example:

- links: every bone a rigid rod body carrying an equal share of each end
  particle's mass at that end; rods meeting at a particle pinned with
  PivotJoint; each sinew joint a RotaryLimitJoint between its two rods (shifted
  by the rest bend); springs DampedSpring; a 1 cm Circle per particle.
- particles: every particle a Circle body of its mass with infinite moment
  (no rotation); bones PinJoint (a rigid distance); springs DampedSpring; no
  joint limits (RotaryLimitJoint acts on body rotations, which point masses
  do not have).

The floor is a static Segment one ball radius below sinew's floor. Creature
shapes share a ShapeFilter group, so they collide with the floor only.
Chipmunk multiplies friction coefficients, so the floor has 1.0 and the balls
the creature's friction. Solver: Chipmunk's impulse solver with its default
10 iterations, collision slop 1 mm, no sleeping, no damping.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import time

import pymunk

from quadruped_peer import (
    BALL_RADIUS,
    CREATURE,
    PROGRAM,
    WALK_SECONDS,
    Tracker,
    bend_angle,
    load_creature,
    op_table,
    result_line,
)

class PymunkCreature:
    def __init__(self, creature: dict, model: str):
        self.creature = creature
        space = pymunk.Space()
        space.gravity = creature["gravity"]
        space.collision_slop = 0.001
        space.sleep_time_threshold = float("inf")
        self.space = space
        floor_y = creature["ground"] - BALL_RADIUS
        floor = pymunk.Segment(space.static_body, (-1000.0, floor_y), (1000.0, floor_y), 0.0)
        floor.friction = 1.0  # Chipmunk multiplies: 1.0 x the balls' friction.
        floor.elasticity = 0.0
        space.add(floor)
        self.unmapped_joints = 0
        if model == "links":
            self.particle_at = self._links()
        else:
            self.particle_at = self._particles()
        self.springs = []
        for s in creature["springs"]:
            (ba, la), (bb, lb) = self.particle_at[s["a"]], self.particle_at[s["b"]]
            spring = pymunk.DampedSpring(ba, bb, la, lb, s["lengths"][1], s["stiffness"], s["damping"])
            spring.collide_bodies = False
            space.add(spring)
            self.springs.append((spring, s["lengths"]))

    def _ball(self, body, offset):
        shape = pymunk.Circle(body, BALL_RADIUS, offset)
        shape.friction = self.creature["friction"]
        shape.elasticity = 0.0
        shape.filter = pymunk.ShapeFilter(group=1)
        self.space.add(shape)

    def _links(self):
        c = self.creature
        particles, bones = c["particles"], c["bones"]
        bones_at = [[] for _ in particles]
        for i, b in enumerate(bones):
            bones_at[b["a"]].append(i)
            bones_at[b["b"]].append(i)
        links = []
        for b in bones:
            pa, pb = particles[b["a"]]["pos"], particles[b["b"]]["pos"]
            sa = particles[b["a"]]["mass"] / len(bones_at[b["a"]])
            sb = particles[b["b"]]["mass"] / len(bones_at[b["b"]])
            end = (pb[0] - pa[0], pb[1] - pa[1])
            mass = sa + sb
            com = (end[0] * sb / mass, end[1] * sb / mass)
            inertia = sa * (com[0] ** 2 + com[1] ** 2) + sb * (
                (end[0] - com[0]) ** 2 + (end[1] - com[1]) ** 2
            )
            body = pymunk.Body(mass, inertia)
            # The centre of gravity first: Chipmunk keeps it fixed in the world
            # when it is set, so setting it after the position moves the body.
            body.center_of_gravity = com
            body.position = pa
            self.space.add(body)
            links.append((body, end))

        def local(bone, p):
            return (0.0, 0.0) if bones[bone]["a"] == p else links[bone][1]

        particle_at = []
        for p, particle in enumerate(particles):
            at = bones_at[p]
            if at:
                body, here = links[at[0]][0], local(at[0], p)
                for other in at[1:]:
                    pin = pymunk.PivotJoint(body, links[other][0], here, local(other, p))
                    pin.collide_bodies = False
                    self.space.add(pin)
            else:
                body, here = pymunk.Body(particle["mass"], float("inf")), (0.0, 0.0)
                body.position = particle["pos"]
                self.space.add(body)
            self._ball(body, here)
            particle_at.append((body, here))
        for j in c["joints"]:
            a, b, cc = j["p"]
            ab = next((i for i in bones_at[b] if a in (bones[i]["a"], bones[i]["b"])), None)
            bc = next((i for i in bones_at[b] if cc in (bones[i]["a"], bones[i]["b"])), None)
            if ab is None or bc is None or ab == bc:
                self.unmapped_joints += 1
                continue
            rest = bend_angle(particles[a]["pos"], particles[b]["pos"], particles[cc]["pos"])
            limit = pymunk.RotaryLimitJoint(links[ab][0], links[bc][0], j["min"] - rest, j["max"] - rest)
            limit.collide_bodies = False
            self.space.add(limit)
        return particle_at

    def _particles(self):
        c = self.creature
        particle_at = []
        for particle in c["particles"]:
            body = pymunk.Body(particle["mass"], float("inf"))
            body.position = particle["pos"]
            self.space.add(body)
            self._ball(body, (0.0, 0.0))
            particle_at.append((body, (0.0, 0.0)))
        for b in c["bones"]:
            pin = pymunk.PinJoint(particle_at[b["a"]][0], particle_at[b["b"]][0])
            pin.collide_bodies = False
            self.space.add(pin)
        self.unmapped_joints = len(c["joints"])
        return particle_at

    def particle_states(self):
        out = []
        for body, here in self.particle_at:
            p = body.local_to_world(here)
            vel = body.velocity_at_world_point(p)
            out.append(((p.x, p.y), (vel.x, vel.y)))
        return out


def run(pc: PymunkCreature, table: list, opcodes: list, steps: int, observe=None):
    c = pc.creature
    dt = 1.0 / c["physics_hz"]
    n = len(opcodes)
    issued = 0
    space_step = pc.space.step
    springs = pc.springs
    for k in range(steps):
        due = (k + 1) * c["opcode_hz"] // c["physics_hz"]
        while issued < due:
            if n:
                op = opcodes[issued % n]
                if op < len(table) and table[op][0] == "spring":
                    spring, lengths = springs[table[op][1]]
                    spring.rest_length = lengths[table[op][2]]
            issued += 1
        space_step(dt)
        if observe is not None:
            observe(pc)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reps", type=int, default=11, help="timed repetitions per model (default 11)")
    parser.add_argument("--machine", action="store_true", help="also print tab-separated RESULT lines")
    args = parser.parse_args()
    if args.reps < 1:
        parser.error("--reps must be at least 1")

    creature = load_creature(CREATURE)
    opcodes = json.loads(PROGRAM.read_text())["opcodes"]
    table = op_table(creature)
    steps = round(WALK_SECONDS * creature["physics_hz"])
    def tagged(tag: str, text: str) -> None:
        print(f"{tag}\t{text}" if args.machine else text)

    tagged("VERSION", f"pymunk {pymunk.version} (Chipmunk {pymunk.chipmunk_version.split('-')[0]}), Python {sys.version.split()[0]}")
    print(f"pymunk: {steps} steps of 1/{creature['physics_hz']} s, {args.reps} repetitions per model, interleaved")

    models = [("links", "pymunk links+pivot, 10 it."), ("particles", "pymunk particles+pin, 10 it.")]
    times = {m: [] for m, _ in models}
    for rnd in range(args.reps + 1):  # round 0 is an untimed warm-up
        for model, _ in models:
            pc = PymunkCreature(creature, model)
            start = time.perf_counter()
            run(pc, table, opcodes, steps)
            elapsed = time.perf_counter() - start
            if rnd > 0:
                times[model].append(elapsed)

    # What Python itself costs: the same loop and op-code handling around the
    # step of an empty space.
    overhead = []
    for rnd in range(args.reps + 1):
        pc = PymunkCreature(creature, "links")
        pc.space = pymunk.Space()
        start = time.perf_counter()
        run(pc, table, opcodes, steps)
        if rnd > 0:
            overhead.append(time.perf_counter() - start)
    tagged(
        "NOTE",
        f"pymunk: {statistics.median(overhead) * 1e3:.3f} ms of each figure is Python's loop, "
        "op-code handling and the call into Chipmunk (the same loop stepping an empty space)",
    )

    for model, label in models:
        pc = PymunkCreature(creature, model)
        tracker = Tracker(creature)
        run(pc, table, opcodes, steps, observe=tracker)
        t = times[model]
        med = statistics.median(t)
        com = tracker.final_com
        print(
            f"{label:<30} median {med * 1e3:8.3f} ms (min {min(t) * 1e3:.3f}, max {max(t) * 1e3:.3f}), "
            f"{steps / med:9.0f} steps/s; stable {'yes' if tracker.stable else 'NO'}, final COM "
            f"({com[0]:.3f}, {com[1]:.3f}) m, lowest {tracker.lowest * 1e3:.2f} mm, "
            f"bone error {tracker.bone * 1e3:.3f} mm, limit excess {math.degrees(tracker.limit):.2f} deg; "
            f"unmapped joint limits {pc.unmapped_joints}"
        )
        if args.machine:
            print(result_line(label, t, tracker))
    return 0


if __name__ == "__main__":
    sys.exit(main())
