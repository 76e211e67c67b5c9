"""What the peer scripts share: sinew's example quadruped and program, read with sinew's defaults.

pymunk_quadruped.py and mujoco_quadruped.py import this (each runs with its
own folder on the path): the creature file read into a dict with every
absent key given sinew's default, the op-code table, the walk's length and
sinew's stability limits, and the Tracker that measures where a peer's
creature goes (its final centre of mass, lowest particle, bone and joint
errors). A peer body passed to Tracker.observe has `particle_states()`.
"""

from __future__ import annotations

import math
import statistics
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
CREATURE = ROOT / "examples" / "creatures" / "quadruped.toml"
PROGRAM = ROOT / "examples" / "programs" / "quadruped.json"
WALK_SECONDS = 5.0
BALL_RADIUS = 0.01
MAX_COORDINATE = 1.0e6
MAX_SPEED = 1.0e3


def bend_angle(a, b, c):
    """Sinew's bend at b: the signed angle from a->b to b->c, radians."""
    d1 = (b[0] - a[0], b[1] - a[1])
    d2 = (c[0] - b[0], c[1] - b[1])
    return math.atan2(d1[0] * d2[1] - d1[1] * d2[0], d1[0] * d2[0] + d1[1] * d2[1])


def load_creature(path: Path) -> dict:
    raw = tomllib.loads(path.read_text())
    world = raw.get("world", {})
    sim = raw.get("simulation", {})
    particles = [
        {
            "name": p["name"],
            "pos": (float(p["position"][0]), float(p["position"][1])),
            "mass": float(p.get("mass", 1.0)),
        }
        for p in raw.get("particle", [])
    ]
    index = {p["name"]: i for i, p in enumerate(particles)}

    def dist(i, j):
        a, b = particles[i]["pos"], particles[j]["pos"]
        return math.hypot(b[0] - a[0], b[1] - a[1])

    bones = []
    for b in raw.get("bone", []):
        i, j = (index[n] for n in b["between"])
        bones.append({"a": i, "b": j, "length": dist(i, j)})
    joints = []
    for j in raw.get("joint", []):
        a, b, c = (index[n] for n in j["particles"])
        joints.append(
            {
                "p": (a, b, c),
                "min": math.radians(j["min_angle"]),
                "max": math.radians(j["max_angle"]),
            }
        )
    springs = []
    for s in raw.get("spring", []):
        i, j = (index[n] for n in s["between"])
        rest = dist(i, j)
        springs.append(
            {
                "a": i,
                "b": j,
                "stiffness": float(s["stiffness"]),
                "damping": float(s.get("damping", 0.0)),
                "lengths": (
                    rest * float(s.get("contracted", 0.5)),
                    rest,
                    rest * float(s.get("stretched", 2.0)),
                ),
            }
        )
    gravity = world.get("gravity", [0.0, -9.81])
    return {
        "particles": particles,
        "bones": bones,
        "joints": joints,
        "springs": springs,
        "torsion_springs": len(raw.get("torsion_spring", [])),
        "claws": len(raw.get("claw", [])),
        "gravity": (float(gravity[0]), float(gravity[1])),
        "ground": float(world.get("ground", 0.0)),
        "friction": float(world.get("friction", 0.8)),
        "physics_hz": int(sim.get("physics_hz", 500)),
        "opcode_hz": int(sim.get("opcode_hz", 200)),
    }


def op_table(creature: dict) -> list:
    """Sinew's op-code numbering; only spring actions are needed here."""
    table = []
    for i in range(len(creature["springs"])):
        for state in range(3):  # contract, relax, stretch
            table.append(("spring", i, state))
    table += [("torsion", None, None)] * (3 * creature["torsion_springs"])
    table += [("claw", None, None)] * (2 * creature["claws"])
    return table




class Tracker:
    def __init__(self, creature: dict):
        self.c = creature
        self.total = sum(p["mass"] for p in creature["particles"])
        self.start_x = self.com([p["pos"] for p in creature["particles"]])[0]
        self.stable = True
        self.final_com = self.com([p["pos"] for p in creature["particles"]])
        self.lowest = math.inf
        self.max_speed = 0.0
        self.bone = 0.0
        self.limit = 0.0

    def com(self, positions):
        x = sum(p[0] * q["mass"] for p, q in zip(positions, self.c["particles"])) / self.total
        y = sum(p[1] * q["mass"] for p, q in zip(positions, self.c["particles"])) / self.total
        return (x, y)

    def observe(self, body) -> None:
        if not self.stable:
            return
        states = body.particle_states()
        positions = [s[0] for s in states]
        for p, vel in states:
            speed = math.hypot(*vel)
            if not (abs(p[0]) <= MAX_COORDINATE and abs(p[1]) <= MAX_COORDINATE and speed <= MAX_SPEED):
                self.stable = False
                return
            self.lowest = min(self.lowest, p[1] - self.c["ground"])
            self.max_speed = max(self.max_speed, speed)
        for b in self.c["bones"]:
            pa, pb = positions[b["a"]], positions[b["b"]]
            self.bone = max(self.bone, abs(math.hypot(pb[0] - pa[0], pb[1] - pa[1]) - b["length"]))
        for j in self.c["joints"]:
            a, b, cc = j["p"]
            bend = bend_angle(positions[a], positions[b], positions[cc])
            self.limit = max(self.limit, j["min"] - bend, bend - j["max"], 0.0)
        self.final_com = self.com(positions)

    __call__ = observe


def result_line(label: str, times: list, tracker: Tracker) -> str:
    """The tab-separated RESULT line examples/peer.rs reads: the label, the
    median, fastest and slowest time (s), the repetitions, then where the
    tracked creature went."""
    com = tracker.final_com
    fields = [
        label,
        statistics.median(times),
        min(times),
        max(times),
        len(times),
        1 if tracker.stable else 0,
        com[0],
        com[1],
        com[0] - tracker.start_x,
        tracker.lowest,
        tracker.max_speed,
        tracker.bone,
        tracker.limit,
    ]
    return "RESULT\t" + "\t".join(str(f) for f in fields)
