"""``sinew evolve --evaluator`` on a Ray cluster: the evaluator process that
``python -m sinew evolve --ray ADDRESS`` starts.

It speaks the protocol of ``sinew evolve --evaluator`` (docs/evolution.md,
"Evaluating elsewhere"): JSON lines on stdin and stdout, fitness values as
the bits of each float, so the run is bit for bit the run without Ray.
Anything else that writes to stdout (Ray, a library) is sent to stderr, so
it cannot break the protocol.
"""

from __future__ import annotations

import argparse
import json
import os
import struct
import sys
from typing import IO, Any


def _bits(x: float) -> int:
    return int(struct.unpack("<Q", struct.pack("<d", x))[0])


def _say(out: IO[str], message: dict[str, Any]) -> None:
    out.write(json.dumps(message) + "\n")
    out.flush()


def _why(e: BaseException) -> str:
    return f"{type(e).__name__}: {e}"


def serve(address: str, num_actors: int | None, requests: IO[str], out: IO[str]) -> int:
    """Answers sinew's requests on ``requests`` with ``out`` until its input closes."""
    from sinew.ray import RayEvaluator

    try:
        evaluator = RayEvaluator(address=address, num_actors=num_actors)
        evaluator._connect()
    except Exception as e:  # every failure is reported to sinew, which exits 2
        _say(out, {"error": f"--ray {address}: {_why(e)}"})
        return 1
    _say(out, {"ready": True})
    try:
        for line in requests:
            request = json.loads(line)
            try:
                if "begin" in request:
                    begin = request["begin"]
                    evaluator.begin(begin["creature"], begin["settings_json"])
                    _say(out, {"ok": True})
                elif "evaluate" in request:
                    fitness = evaluator.evaluate(request["evaluate"])
                    _say(out, {"fitness": [_bits(float(f)) for f in fitness]})
                else:
                    _say(out, {"error": f"unknown request: {sorted(request)}"})
            except Exception as e:  # the run stops there, its store consistent
                _say(out, {"error": _why(e)})
    finally:
        evaluator.shutdown()
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m sinew._ray_evaluator")
    parser.add_argument("--ray", required=True, metavar="ADDRESS")
    parser.add_argument("--ray-actors", type=int, default=None, metavar="N")
    args = parser.parse_args(argv)
    # The protocol owns the real stdout; everything else printed goes to stderr.
    out = os.fdopen(os.dup(sys.stdout.fileno()), "w")
    os.dup2(sys.stderr.fileno(), sys.stdout.fileno())
    sys.stdout = sys.stderr
    return serve(args.ray, args.ray_actors, sys.stdin, out)


if __name__ == "__main__":
    sys.exit(main())
