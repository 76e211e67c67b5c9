"""An evaluator for ``sinew evolve --evaluator``, the whole protocol in a page.

    sinew evolve examples/creatures/inchworm.toml --evaluator "python python/examples/evaluator.py"

sinew keeps the store and the progress; this process gets each
generation's programs as JSON lines on stdin and answers their fitness on
stdout (docs/evolution.md, "Evaluating elsewhere"). It evaluates them with
``sinew.TaskEvaluator`` here; put your own farm, queue or cluster in
``evaluate`` instead. The result is the run ``sinew evolve`` makes alone.
"""

from __future__ import annotations

import json
import struct
import sys

import sinew


def bits(x: float) -> int:
    """The IEEE-754 bits of a float: every value, -inf included, survives JSON."""
    return int(struct.unpack("<Q", struct.pack("<d", x))[0])


def say(message: dict) -> None:
    print(json.dumps(message), flush=True)


def main() -> None:
    say({"ready": True})
    evaluator = None
    for line in sys.stdin:
        request = json.loads(line)
        try:
            if "begin" in request:
                begin = request["begin"]
                evaluator = sinew.TaskEvaluator.from_settings_json(
                    begin["creature"], begin["settings_json"]
                )
                say({"ok": True})
            elif "evaluate" in request and evaluator is not None:
                fitness = evaluator.evaluate(request["evaluate"])
                say({"fitness": [bits(float(f)) for f in fitness]})
            else:
                say({"error": f"cannot answer {sorted(request)} now"})
        except Exception as e:  # the run stops with this message, its store resumable
            say({"error": f"{type(e).__name__}: {e}"})


if __name__ == "__main__":
    main()
