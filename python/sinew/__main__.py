"""``python -m sinew``: the ``sinew`` command line, with ``evolve --ray``.

Every command and option is the ``sinew`` binary's: this runs it (the
binary named by ``$SINEW_BIN``, else ``sinew`` on ``PATH``), so the Python
package carries no command line, web app or renderer of its own.
``evolve`` also takes ``--ray ADDRESS`` and ``--ray-actors N``: the binary
then evaluates each generation through ``sinew evolve --evaluator`` on a
Ray cluster, with a result bit-identical to a run without them.
"""

from __future__ import annotations

import os
import shlex
import shutil
import subprocess
import sys

_RAY_HELP = """
Ray (python -m sinew only):
      --ray <ADDRESS>
          Evaluate on a Ray cluster: `auto` (the cluster `ray start` made on
          this machine), `local` (start one here), or HEAD_IP:6379. The run is
          bit-identical to one without --ray.
      --ray-actors <N>
          Ray actors evaluating sub-batches of each generation [default: one
          per CPU of the cluster]
"""


def _binary() -> str | None:
    return os.environ.get("SINEW_BIN") or shutil.which("sinew")


def _take(args: list[str], name: str) -> tuple[str | None, list[str]]:
    """Removes ``--name VALUE`` or ``--name=VALUE`` from ``args``; returns the value."""
    value = None
    rest: list[str] = []
    i = 0
    while i < len(args):
        a = args[i]
        if a == "--":
            rest.extend(args[i:])
            break
        if a == name and i + 1 < len(args):
            value = args[i + 1]
            i += 2
            continue
        if a.startswith(name + "="):
            value = a[len(name) + 1 :]
            i += 1
            continue
        rest.append(a)
        i += 1
    return value, rest


def _fail(message: str, help: str | None = None) -> int:
    print(f"  × {message}", file=sys.stderr)
    if help:
        print(f"  help: {help}", file=sys.stderr)
    return 2


def main(argv: list[str] | None = None) -> int:
    """Runs the command line; returns its exit code (0, 1, 2 or 130)."""
    args = list(sys.argv[1:] if argv is None else argv)
    binary = _binary()
    if binary is None:
        return _fail(
            "python -m sinew runs the sinew command line, and no `sinew` is on PATH",
            "install it from the checkout with `cargo install --locked --path crates/sinew-cli`, "
            "or set SINEW_BIN to the binary",
        )
    evolve = bool(args) and args[0] == "evolve"
    ray, args = _take(args, "--ray")
    actors, args = _take(args, "--ray-actors")
    if not evolve and (ray is not None or actors is not None):
        return _fail("--ray and --ray-actors are options of `evolve`")
    if actors is not None:
        if ray is None:
            return _fail("--ray-actors needs --ray ADDRESS")
        if not actors.isdigit() or int(actors) < 1:
            return _fail(f"--ray-actors must be a whole number >= 1, not {actors!r}")
    if ray is not None:
        command = [sys.executable, "-m", "sinew._ray_evaluator", "--ray", ray]
        if actors is not None:
            command += ["--ray-actors", actors]
        args += ["--evaluator", shlex.join(command)]
    if evolve and any(a in ("-h", "--help") for a in args):
        shown = subprocess.run([binary, *args], capture_output=True, text=True)
        sys.stdout.write(shown.stdout.rstrip("\n") + "\n" + _RAY_HELP)
        sys.stderr.write(shown.stderr)
        return shown.returncode
    if os.name == "posix":
        # The binary takes this process's place: its signals, exit code and output.
        os.execv(binary, [binary, *args])
    return subprocess.run([binary, *args]).returncode


if __name__ == "__main__":
    sys.exit(main())
