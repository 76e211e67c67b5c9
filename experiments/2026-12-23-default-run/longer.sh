#!/bin/bash
# 10x longer runs (500 generations of the default 240) for the bodies whose Froude cap sits below twice random.
cd /work/main
for b in tests/creatures/generated/held-out/legged-drawn.toml tests/creatures/generated/held-out/legged-large.toml examples/creatures/torsion_crawler.toml; do
  rm -f /tmp/exp4/longer.db
  /tmp/exp4/sinew evolve $b --seed 1 --generations 500 --store /tmp/exp4/longer.db --quiet --json | python3 -c "import json,sys; d=json.load(sys.stdin); print('$b', 'seed 1 generations 500 fitness %.3f evaluations %d' % (d['best_fitness'], d['evaluations']))"
done
