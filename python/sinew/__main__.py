"""``python -m sinew``: the ``sinew`` command line, with ``evolve --ray``.

Every command and option of the ``sinew`` binary works the same here (it is
the same code); ``evolve`` also takes ``--ray ADDRESS`` and
``--ray-actors N`` to evaluate generations on a Ray cluster, with a result
bit-identical to a run without them.
"""

from __future__ import annotations

import sys


def _ray_factory(options: dict[str, str]) -> object:
    from sinew.ray import RayEvaluator

    actors = options.get("ray_actors")
    num_actors = None
    if actors is not None:
        try:
            num_actors = int(actors)
        except ValueError:
            raise ValueError(f"--ray-actors must be a whole number, not {actors!r}") from None
        if num_actors < 1:
            raise ValueError(f"--ray-actors must be at least 1, not {num_actors}")
    return RayEvaluator(address=options["ray"], num_actors=num_actors)


def main(argv: list[str] | None = None) -> int:
    """Runs the command line; returns its exit code (0, 1, 2 or 130)."""
    from sinew._sinew import cli_main

    args = sys.argv[1:] if argv is None else argv
    return int(cli_main(list(args), _ray_factory))


if __name__ == "__main__":
    sys.exit(main())
