"""Compare sinew's genetic algorithm with CMA-ES (pycma) on the same creature and budget.

CMA-ES searches real vectors, so each candidate vector is decoded into a
program of fixed length (each coordinate rounded into the op-code range);
sinew's GA evolves variable-length programs directly. Both get the same
number of evaluations, scored by the same task with sinew.evaluate.

    python python/examples/cma_vs_ga.py examples/creatures/inchworm.toml --evaluations 1200

Needs: pip install cma
"""

from __future__ import annotations

import argparse
import warnings

warnings.filterwarnings("ignore", message="Could not import matplotlib")
import cma  # noqa: E402
import numpy as np  # noqa: E402

import sinew  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("creature")
    ap.add_argument("--evaluations", type=int, default=3000, help="budget of each method (default 3000)")
    ap.add_argument("--length", type=int, default=40, help="program length CMA-ES searches (default 40)")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()

    c = sinew.Creature.from_file(args.creature)
    population = 60
    ga = sinew.Evolution(
        c, task="walk", population=population, generations=max(1, args.evaluations // population), seed=args.seed
    ).run()

    top = c.opcode_count  # the op-codes 0..top-1 act; larger ones do nothing, as the GA's "nothing" op-codes
    strategy = cma.CMAEvolutionStrategy(
        [top / 2.0] * args.length,
        top / 3.0,
        {"seed": args.seed, "popsize": population, "bounds": [0, 1.5 * top], "verbose": -9},
    )
    best = -np.inf
    evaluations = 0
    while evaluations < args.evaluations:
        xs = strategy.ask()
        programs = [np.floor(np.asarray(x)).astype(int).tolist() for x in xs]
        fitness = sinew.evaluate(c, programs, task="walk")
        evaluations += len(programs)
        best = max(best, float(np.max(fitness)))
        # CMA-ES minimises; unstable programs (-inf) get a large finite cost.
        strategy.tell(xs, [1e6 if not np.isfinite(f) else -f for f in fitness])

    print(f"{c.name}: {args.evaluations} evaluations each")
    print(f"  sinew GA  best walk fitness {ga.best_fitness:.4f} m ({ga.evaluations} evaluations)")
    print(f"  CMA-ES    best walk fitness {best:.4f} m ({evaluations} evaluations, programs of {args.length})")


if __name__ == "__main__":
    main()
