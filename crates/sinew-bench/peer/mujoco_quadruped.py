#!/usr/bin/env python3
"""Peer comparison: sinew's example quadruped walking for 5 s in MuJoCo.

Run with:

    python3 -m pip install mujoco
    python3 crates/sinew-bench/peer/mujoco_quadruped.py [--reps N] [--xml DIR]

`cargo run --release -p sinew-bench --example peer` runs this script too
(with `--machine`, which adds tab-separated RESULT lines it reads) when
python3 and mujoco are installed, and puts its figures in the same table.
`--xml DIR` writes the two generated MJCF models there, for reading or for
MuJoCo's viewer (`python3 -m mujoco.viewer --mjcf DIR/links.xml`); one file per row.

The creature is read from examples/creatures/quadruped.toml and the program
from examples/programs/quadruped.json, with sinew's defaults for absent keys,
exactly as peer/pymunk_quadruped.py does (its loader, op-code table and
schedule are copied here): before physics step k (from 1), floor(k *
opcode_hz / physics_hz) op-codes have been issued, looping over the program.

The MJCF is generated from the creature, not written by hand. sinew's 2-D
body lives in MuJoCo's 3-D world in the x-z plane: sinew's (x, y) is MuJoCo's
(x, z), gravity (gx, 0, gy), every rotational degree of freedom a hinge about
-y (so that positive angles turn counter-clockwise in the x-z plane, like
sinew's bends) and every translational one a slide along x or z: nothing can
leave the plane, so no constraint is spent keeping it there. timestep 1/500 s,
the floor a plane one ball radius below sinew's floor. Two models, like the
rapier2d and pymunk ones:

- links: every bone a body (a capsule, drawn only) carrying an equal share of
  each end particle's mass at that end (mass, centre of mass and moment about
  y set explicitly). The bodies form a kinematic tree: a spanning tree of
  "these two bones meet at a particle", chosen so that every sinew joint's
  pair of bones is a tree edge where possible; each tree edge is a hinge at
  the shared particle, and a sinew joint on a tree edge is that hinge's
  range, shifted by the rest bend (a hinge reads 0 at the start). The root
  bone of each tree has slide x, slide z and a hinge. The pins the tree
  cannot have (the closed loops of the braced body) are `connect`
  equalities. A joint whose bones are not a tree edge would be a limited
  fixed tendon over the hinges between them (the quadruped has none).
  This is the idiomatic MuJoCo articulation: 16 degrees of freedom and 3
  loop closures here, against the 14 free rods and 16 pins of the rapier and
  pymunk link models.
- particles: every particle a body of its mass with slide x and slide z only
  (a point mass); every bone a spatial tendon between the two particles'
  sites whose length an equality constraint holds at its starting value (a
  rigid distance; MuJoCo's `distance` equality is gone). No joint limits:
  MuJoCo has no three-point angle constraint, and point masses have no
  rotations to limit.

Springs, in both models: a spatial tendon between the two particles' sites,
driven by a `general` actuator with a fixed gain and an affine bias,
force = k * ctrl - k * length - d * velocity (the law of sinew's springs:
stiffness times length error, minus damping times the rate of length
change), and the op-codes set ctrl to the contracted, relaxed or stretched
length. An actuator rather than the tendon's own passive spring, because ctrl
is MuJoCo's per-step input (in MjData), where changing the tendon's spring
length would mean editing the compiled model while it runs; the force is the
same.

Each particle is a 1 cm sphere geom (no mass of its own) on the body that
carries it, colliding with the floor only (contype 2 / conaffinity 1 against
the floor's 1 / 2); friction 0.8 on spheres and floor (MuJoCo combines by the
maximum), condim 3. Everything else is MuJoCo's default: Euler integrator,
Newton solver (up to 100 iterations, tolerance 1e-8), pyramidal friction
cones, warm start, no sleeping, and no threads (one core).

MuJoCo's constraints are soft: each undoes a violation with a time constant,
solref (0.02 s by default, damping ratio 1). At the default this creature's
strong springs push the links model's feet up to 2 cm into the floor and its
knees about 15 degrees past their limits, and stretch the particle model's
bones by centimetres. So three rows: the links model at the default, and
both models with solref 0.004 s (twice the timestep, the stiffest MuJoCo's
documentation advises) on contacts, joint limits and equalities.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import time
from pathlib import Path

import mujoco
import numpy as np
from mujoco import rollout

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

# Radius of the capsules drawn for bones (visual only: they collide with nothing).
ROD_RADIUS = 0.005
# The stiffer constraint time constant of the second and third rows, s: twice
# the timestep, the stiffest MuJoCo's documentation advises.
STIFF_SOLREF = 0.004


def num(x: float) -> str:
    """A number for MJCF, exactly (repr round-trips a float)."""
    return repr(float(x))


def xz(p) -> str:
    """A sinew point (x, y) as an MJCF vector in the x-z plane."""
    return f"{num(p[0])} 0 {num(p[1])}"


def sub(p, q):
    return (p[0] - q[0], p[1] - q[1])


class Mapping:
    """What the builder made, and what it could not map."""

    def __init__(self, creature: dict):
        self.bodies = 0
        self.hinges = 0
        self.connects = 0
        self.bone_equalities = 0
        self.limits = 0
        self.tendon_limits = 0
        self.springs = 0
        self.unmapped_joints = 0
        self.unmapped_torsion_springs = creature["torsion_springs"]
        self.unmapped_claws = creature["claws"]

    def describe(self) -> str:
        return (
            f"{self.bodies} bodies, {self.hinges} hinges, {self.connects} connect equalities, "
            f"{self.bone_equalities} bone tendon equalities, {self.limits} hinge ranges, "
            f"{self.tendon_limits} tendon limits, {self.springs} spring actuators; not mapped: "
            f"{self.unmapped_joints} joint limits, {self.unmapped_torsion_springs} torsion springs, "
            f"{self.unmapped_claws} claws"
        )


class MjcfBuilder:
    """Generates the MJCF of one model of the creature."""

    def __init__(self, creature: dict, model: str, solref: float | None = None):
        self.c = creature
        self.model = model
        self.solref = solref
        self.mapping = Mapping(creature)
        # For each particle: (body name, the particle's point in that body's frame).
        self.particle_at: list = [None] * len(creature["particles"])
        self.bodies: list[str] = []
        self.equalities: list[str] = []
        self.tendons: list[str] = []

    def sphere(self, p: int, local) -> str:
        """The particle's collision sphere and its site (for springs and read-out)."""
        friction = num(self.c["friction"])
        return (
            f'<geom name="ball{p}" type="sphere" size="{BALL_RADIUS}" pos="{xz(local)}" '
            f'contype="2" conaffinity="1" condim="3" friction="{friction} 0.005 0.0001"/>'
            f'<site name="p{p}" pos="{xz(local)}"/>'
        )

    def point_body(self, p: int) -> str:
        """A particle as a body of its own: slide x and z, no rotation."""
        particle = self.c["particles"][p]
        self.particle_at[p] = (f"particle{p}", (0.0, 0.0))
        self.mapping.bodies += 1
        return (
            f'<body name="particle{p}" pos="{xz(particle["pos"])}">'
            f'<joint name="particle{p}_x" type="slide" axis="1 0 0"/>'
            f'<joint name="particle{p}_z" type="slide" axis="0 0 1"/>'
            f'<inertial pos="0 0 0" mass="{num(particle["mass"])}" diaginertia="1e-6 1e-6 1e-6"/>'
            + self.sphere(p, (0.0, 0.0))
            + "</body>"
        )

    def build_particles(self) -> None:
        c = self.c
        for p in range(len(c["particles"])):
            self.bodies.append(self.point_body(p))
        for i, b in enumerate(c["bones"]):
            self.tendons.append(
                f'<spatial name="bone{i}"><site site="p{b["a"]}"/><site site="p{b["b"]}"/></spatial>'
            )
            # With tendon2 omitted, the tendon's length is held at its value in the initial pose.
            self.equalities.append(f'<tendon name="bone{i}" tendon1="bone{i}"/>')
            self.mapping.bone_equalities += 1
        self.mapping.unmapped_joints = len(c["joints"])

    def build_links(self) -> None:
        c = self.c
        particles, bones = c["particles"], c["bones"]
        bones_at = [[] for _ in particles]
        for i, b in enumerate(bones):
            bones_at[b["a"]].append(i)
            bones_at[b["b"]].append(i)

        # Which sinew joint (if any) sits on each pair of bones meeting at a particle.
        joint_on = {}
        pending = []  # joints that are not a tree edge (mapped below as tendon limits)
        for j in c["joints"]:
            a, b, cc = j["p"]
            ab = next((i for i in bones_at[b] if a in (bones[i]["a"], bones[i]["b"])), None)
            bc = next((i for i in bones_at[b] if cc in (bones[i]["a"], bones[i]["b"])), None)
            if ab is None or bc is None or ab == bc:
                self.mapping.unmapped_joints += 1
                continue
            rest = bend_angle(particles[a]["pos"], particles[b]["pos"], particles[cc]["pos"])
            # The rotation of bone bc relative to bone ab, from the start, is bend - rest.
            limit = (ab, bc, j["min"] - rest, j["max"] - rest)
            key = (b, frozenset((ab, bc)))
            if key in joint_on:
                pending.append(limit)
            else:
                joint_on[key] = limit

        # A spanning forest of "bones i and j meet at particle p", joint pairs first (Kruskal).
        candidates = []
        for p, at in enumerate(bones_at):
            for x in range(len(at)):
                for y in range(x + 1, len(at)):
                    key = (p, frozenset((at[x], at[y])))
                    candidates.append((0 if key in joint_on else 1, p, at[x], at[y]))
        candidates.sort(key=lambda e: e[0])
        root_of = list(range(len(bones)))

        def find(i):
            while root_of[i] != i:
                root_of[i] = root_of[root_of[i]]
                i = root_of[i]
            return i

        neighbours = [[] for _ in bones]
        for _, p, i, j in candidates:
            ri, rj = find(i), find(j)
            if ri != rj:
                root_of[ri] = rj
                neighbours[i].append((j, p))
                neighbours[j].append((i, p))

        # Orient the forest: parent[bone] = (parent bone, particle of the hinge).
        parent = [None] * len(bones)
        origin = [None] * len(bones)
        children = [[] for _ in bones]
        roots = []
        seen = [False] * len(bones)
        for r in range(len(bones)):
            if seen[r]:
                continue
            seen[r] = True
            roots.append(r)
            origin[r] = particles[bones[r]["a"]]["pos"]
            queue = [r]
            while queue:
                i = queue.pop(0)
                for j, p in neighbours[i]:
                    if not seen[j]:
                        seen[j] = True
                        parent[j] = (i, p)
                        origin[j] = particles[p]["pos"]
                        children[i].append(j)
                        queue.append(j)

        # Where each particle is carried: on the first bone that meets it (as in pymunk).
        for p, at in enumerate(bones_at):
            if at:
                self.particle_at[p] = (f"bone{at[0]}", sub(particles[p]["pos"], origin[at[0]]))

        def hinge_range(bone):
            """The hinge between bone and its parent, with the range of a joint on that pair."""
            up, p = parent[bone]
            limit = joint_on.pop((p, frozenset((up, bone))), None)
            self.mapping.hinges += 1
            if limit is None:
                return ""
            self.mapping.limits += 1
            ab, _, lo, hi = limit
            # The hinge reads child - parent; the limit is on bc - ab.
            if ab == up:
                return f' range="{num(lo)} {num(hi)}"'
            return f' range="{num(-hi)} {num(-lo)}"'

        def body(bone, parent_origin):
            b = bones[bone]
            pa, pb = particles[b["a"]]["pos"], particles[b["b"]]["pos"]
            sa = particles[b["a"]]["mass"] / len(bones_at[b["a"]])
            sb = particles[b["b"]]["mass"] / len(bones_at[b["b"]])
            mass = sa + sb
            la, lb = sub(pa, origin[bone]), sub(pb, origin[bone])
            com = ((la[0] * sa + lb[0] * sb) / mass, (la[1] * sa + lb[1] * sb) / mass)
            iyy = sa * (sub(la, com)[0] ** 2 + sub(la, com)[1] ** 2) + sb * (
                sub(lb, com)[0] ** 2 + sub(lb, com)[1] ** 2
            )
            self.mapping.bodies += 1
            parts = [f'<body name="bone{bone}" pos="{xz(sub(origin[bone], parent_origin))}">']
            if parent[bone] is None:
                parts.append(
                    f'<joint name="bone{bone}_x" type="slide" axis="1 0 0"/>'
                    f'<joint name="bone{bone}_z" type="slide" axis="0 0 1"/>'
                    f'<joint name="bone{bone}_hinge" type="hinge" axis="0 -1 0"/>'
                )
            else:
                parts.append(
                    f'<joint name="bone{bone}_hinge" type="hinge" axis="0 -1 0"{hinge_range(bone)}/>'
                )
            # Every rotation is about y, so only the moment about y acts; the other
            # two are set equal to it to satisfy MuJoCo's checks.
            parts.append(
                f'<inertial pos="{xz(com)}" mass="{num(mass)}" '
                f'diaginertia="{num(iyy)} {num(iyy)} {num(iyy)}"/>'
            )
            parts.append(
                f'<geom name="rod{bone}" type="capsule" size="{ROD_RADIUS}" '
                f'fromto="{xz(la)} {xz(lb)}" contype="0" conaffinity="0" group="1"/>'
            )
            for p in (b["a"], b["b"]):
                if self.particle_at[p][0] == f"bone{bone}":
                    parts.append(self.sphere(p, self.particle_at[p][1]))
            for child in children[bone]:
                parts.append(body(child, origin[bone]))
            parts.append("</body>")
            return "".join(parts)

        for r in roots:
            self.bodies.append(body(r, (0.0, 0.0)))
        for p, particle in enumerate(particles):
            if not bones_at[p]:
                self.bodies.append(self.point_body(p))

        # Pins the tree does not make: join every bone at a particle to its first bone.
        for p, at in enumerate(bones_at):
            group = {i: i for i in at}

            def top(i):
                while group[i] != i:
                    i = group[i]
                return i

            for i in at:
                if parent[i] is not None and parent[i][1] == p:
                    group[top(i)] = top(parent[i][0])
            for i in at[1:]:
                if top(i) != top(at[0]):
                    group[top(i)] = top(at[0])
                    anchor = sub(particles[p]["pos"], origin[at[0]])
                    self.equalities.append(
                        f'<connect name="pin{p}_{i}" body1="bone{at[0]}" body2="bone{i}" anchor="{xz(anchor)}"/>'
                    )
                    self.mapping.connects += 1

        # Joints on pairs of bones that are no tree edge: a limited fixed tendon over
        # the hinges between them (the sum of hinge angles is their relative rotation).
        pending.extend(joint_on.values())

        def path_up(bone):
            out = []
            while parent[bone] is not None:
                out.append(bone)
                bone = parent[bone][0]
            return out

        for n, (ab, bc, lo, hi) in enumerate(pending):
            coefs = {}
            for bone in path_up(bc):
                coefs[bone] = coefs.get(bone, 0) + 1
            for bone in path_up(ab):
                coefs[bone] = coefs.get(bone, 0) - 1
            terms = "".join(
                f'<joint joint="bone{bone}_hinge" coef="{k}"/>' for bone, k in coefs.items() if k
            )
            self.tendons.append(f'<fixed name="limit{n}" range="{num(lo)} {num(hi)}">{terms}</fixed>')
            self.mapping.tendon_limits += 1

    def xml(self) -> str:
        c = self.c
        if self.model == "links":
            self.build_links()
        else:
            self.build_particles()
        actuators = []
        for i, s in enumerate(c["springs"]):
            self.tendons.append(
                f'<spatial name="spring{i}"><site site="p{s["a"]}"/><site site="p{s["b"]}"/></spatial>'
            )
            k, d = num(s["stiffness"]), num(s["damping"])
            # force = k * ctrl - k * length - d * velocity; ctrl is the target length.
            actuators.append(
                f'<general name="spring{i}" tendon="spring{i}" gaintype="fixed" gainprm="{k}" '
                f'biastype="affine" biasprm="0 -{k} -{d}"/>'
            )
            self.mapping.springs += 1
        g = c["gravity"]
        floor = c["ground"] - BALL_RADIUS
        # MuJoCo's constraints are soft: solref (time constant, damping ratio) sets how
        # fast a violation is undone. None keeps the default (0.02 s, 1) everywhere.
        default = ""
        if self.solref is not None:
            sr = f"{num(self.solref)} 1"
            default = (
                f'<default><geom solref="{sr}"/><joint solreflimit="{sr}"/>'
                f'<equality solref="{sr}"/><tendon solreflimit="{sr}"/></default>'
            )
        friction = num(c["friction"])
        return "\n".join(
            [
                f'<mujoco model="sinew quadruped, {self.model}">',
                '<compiler angle="radian" inertiafromgeom="false" autolimits="true"/>',
                f'<option timestep="{num(1.0 / c["physics_hz"])}" gravity="{num(g[0])} 0 {num(g[1])}"/>',
                default,
                "<worldbody>",
                f'<geom name="floor" type="plane" pos="0 0 {num(floor)}" size="0 0 1" '
                f'contype="1" conaffinity="2" condim="3" friction="{friction} 0.005 0.0001"/>',
                *self.bodies,
                "</worldbody>",
                "<tendon>",
                *self.tendons,
                "</tendon>",
                "<equality>",
                *self.equalities,
                "</equality>",
                "<actuator>",
                *actuators,
                "</actuator>",
                "</mujoco>",
            ]
        )


class MujocoCreature:
    def __init__(self, creature: dict, model: str, solref: float | None = None):
        self.creature = creature
        builder = MjcfBuilder(creature, model, solref)
        self.xml = builder.xml()
        self.mapping = builder.mapping
        self.model = mujoco.MjModel.from_xml_string(self.xml)
        self.data = mujoco.MjData(self.model)
        self.sites = [self.model.site(f"p{p}").id for p in range(len(creature["particles"]))]
        self.springs = [s["lengths"] for s in creature["springs"]]
        self.reset()

    def reset(self) -> None:
        """The initial pose at rest, every spring relaxed (its target its rest length)."""
        mujoco.mj_resetData(self.model, self.data)
        for i, lengths in enumerate(self.springs):
            self.data.ctrl[i] = lengths[1]
        mujoco.mj_forward(self.model, self.data)

    def particle_states(self):
        out = []
        vel = np.zeros(6)
        for site in self.sites:
            p = self.data.site_xpos[site]
            mujoco.mj_objectVelocity(self.model, self.data, mujoco.mjtObj.mjOBJ_SITE, site, vel, 0)
            out.append(((p[0], p[2]), (vel[3], vel[5])))
        return out


def run(model, data, ctrl, springs, creature, table, opcodes, steps, observe=None):
    """The timed part: `steps` calls of mj_step, op-codes issued on sinew's schedule."""
    n = len(opcodes)
    issued = 0
    opcode_hz, physics_hz = creature["opcode_hz"], creature["physics_hz"]
    step = mujoco.mj_step
    for k in range(steps):
        due = (k + 1) * opcode_hz // physics_hz
        while issued < due:
            if n:
                op = opcodes[issued % n]
                if op < len(table) and table[op][0] == "spring":
                    ctrl[table[op][1]] = springs[table[op][1]][table[op][2]]
            issued += 1
        step(model, data)
        if observe is not None:
            observe()


def controls(springs, creature, table, opcodes, steps, start):
    """sinew's schedule as one control vector per step (what `run` sets before each mj_step)."""
    ctrl = np.array(start, dtype=float)
    out = np.empty((steps, len(ctrl)))
    n = len(opcodes)
    issued = 0
    for k in range(steps):
        due = (k + 1) * creature["opcode_hz"] // creature["physics_hz"]
        while issued < due:
            if n:
                op = opcodes[issued % n]
                if op < len(table) and table[op][0] == "spring":
                    ctrl[table[op][1]] = springs[table[op][1]][table[op][2]]
            issued += 1
        out[k] = ctrl
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reps", type=int, default=11, help="timed repetitions per model (default 11)")
    parser.add_argument("--machine", action="store_true", help="also print tab-separated RESULT lines")
    parser.add_argument("--xml", type=Path, help="write the generated MJCF models into this directory")
    args = parser.parse_args()
    if args.reps < 1:
        parser.error("--reps must be at least 1")

    creature = load_creature(CREATURE)
    opcodes = json.loads(PROGRAM.read_text())["opcodes"]
    table = op_table(creature)
    steps = round(WALK_SECONDS * creature["physics_hz"])

    def tagged(tag: str, text: str) -> None:
        print(f"{tag}\t{text}" if args.machine else text)

    tagged(
        "VERSION",
        f"MuJoCo {mujoco.mj_versionString()} (Python bindings {mujoco.__version__}), "
        f"numpy {np.__version__}, Python {sys.version.split()[0]}",
    )
    print(f"mujoco: {steps} steps of 1/{creature['physics_hz']} s, {args.reps} repetitions per model, interleaved")

    # (file name, model, solref time constant or None for MuJoCo's default, label)
    models = [
        ("links", "links", None, "mujoco links+hinge, solref .02"),
        ("links_stiff", "links", STIFF_SOLREF, "mujoco links+hinge, solref .004"),
        ("particles_stiff", "particles", STIFF_SOLREF, "mujoco particles, solref .004"),
    ]
    built = {name: MujocoCreature(creature, model, solref) for name, model, solref, _ in models}
    if args.xml is not None:
        args.xml.mkdir(parents=True, exist_ok=True)
        for name, mc in built.items():
            (args.xml / f"{name}.xml").write_text(mc.xml + "\n")
    times = {name: [] for name, *_ in models}
    # The same steps with the loop in C: mujoco.rollout (one MjData, so one
    # thread) playing the schedule precomputed as one control vector per step.
    plans = {}
    for name, mc in built.items():
        mc.reset()
        plan = controls(mc.springs, creature, table, opcodes, steps, mc.data.ctrl)
        state = np.empty(mujoco.mj_stateSize(mc.model, mujoco.mjtState.mjSTATE_FULLPHYSICS))
        mujoco.mj_getState(mc.model, mc.data, state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
        out = np.empty((1, steps, state.size))
        plans[name] = (plan[np.newaxis], state[np.newaxis], out)
    rollout_times = {name: [] for name, *_ in models}
    for rnd in range(args.reps + 1):  # round 0 is an untimed warm-up
        for model, *_ in models:
            mc = built[model]
            mc.reset()  # untimed, as building the rapier and pymunk worlds is
            start = time.perf_counter()
            run(mc.model, mc.data, mc.data.ctrl, mc.springs, creature, table, opcodes, steps)
            elapsed = time.perf_counter() - start
            if rnd > 0:
                times[model].append(elapsed)
            plan, state, out = plans[model]
            start = time.perf_counter()
            rollout.rollout(mc.model, mc.data, state, plan, state=out)
            elapsed = time.perf_counter() - start
            if rnd > 0:
                rollout_times[model].append(elapsed)

    # What Python itself costs: the same loop and op-code handling around the
    # mj_step of an empty model.
    empty = mujoco.MjModel.from_xml_string(
        f'<mujoco><option timestep="{num(1.0 / creature["physics_hz"])}"/></mujoco>'
    )
    empty_data = mujoco.MjData(empty)
    ctrl = np.zeros(len(creature["springs"]))
    springs = [s["lengths"] for s in creature["springs"]]
    overhead = []
    for rnd in range(args.reps + 1):
        mujoco.mj_resetData(empty, empty_data)
        start = time.perf_counter()
        run(empty, empty_data, ctrl, springs, creature, table, opcodes, steps)
        if rnd > 0:
            overhead.append(time.perf_counter() - start)
    tagged(
        "NOTE",
        f"mujoco: {statistics.median(overhead) * 1e3:.3f} ms of each figure is Python's loop, "
        "op-code handling and the call of mj_step (the same loop stepping an empty model)",
    )

    for model, _, _, label in models:
        mc = built[model]
        mc.reset()
        tracker = Tracker(creature)
        constraints = []

        def observe():
            tracker.observe(mc)
            constraints.append(mc.data.nefc)

        run(mc.model, mc.data, mc.data.ctrl, mc.springs, creature, table, opcodes, steps, observe)
        warnings = {
            mujoco.mjtWarning(w).name: int(mc.data.warning[w].number)
            for w in range(len(mc.data.warning))
            if mc.data.warning[w].number
        }
        tagged(
            "NOTE",
            f"{label}: {mc.model.nv} degrees of freedom, {mc.mapping.describe()}; "
            f"{statistics.mean(constraints):.1f} constraint rows per step on average; "
            f"MuJoCo warnings: {warnings or 'none'}",
        )
        final = np.empty(mujoco.mj_stateSize(mc.model, mujoco.mjtState.mjSTATE_FULLPHYSICS))
        mujoco.mj_getState(mc.model, mc.data, final, mujoco.mjtState.mjSTATE_FULLPHYSICS)
        last = plans[model][2][0, -1]
        r = rollout_times[model]
        tagged(
            "NOTE",
            f"{label}: {statistics.median(r) * 1e3:.3f} ms (min {min(r) * 1e3:.3f}, max {max(r) * 1e3:.3f}) "
            f"with the loop in C (mujoco.rollout, one thread, the schedule as {steps} control vectors); "
            f"its final state differs from the Python loop's by at most {np.max(np.abs(final - last)):.1e}",
        )
        t = times[model]
        med = statistics.median(t)
        com = tracker.final_com
        print(
            f"{label:<34} median {med * 1e3:8.3f} ms (min {min(t) * 1e3:.3f}, max {max(t) * 1e3:.3f}), "
            f"{steps / med:9.0f} steps/s; stable {'yes' if tracker.stable else 'NO'}, final COM "
            f"({com[0]:.3f}, {com[1]:.3f}) m, lowest {tracker.lowest * 1e3:.2f} mm, "
            f"bone error {tracker.bone * 1e3:.3f} mm, limit excess {math.degrees(tracker.limit):.2f} deg"
        )
        if args.machine:
            print(result_line(label, t, tracker))
    return 0


if __name__ == "__main__":
    sys.exit(main())
