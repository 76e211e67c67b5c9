#!/bin/bash
# The default run, whole, 3 alternating repetitions of before and after.
cd /work/main
for rep in 1 2 3; do
  for b in /tmp/sinew-before/target/release/sinew target/release/sinew; do
    for body in quadruped inchworm; do
      rm -f /tmp/tb.db
      /usr/bin/time -f "$b $body rep$rep %e s" $b evolve examples/creatures/$body.toml --seed 1 --store /tmp/tb.db --quiet --json > /tmp/tb.json 2>>/tmp/default-timing.err
      python3 -c "import json; d=json.load(open('/tmp/tb.json')); print('$b $body rep$rep', d['evaluations'], d['best_fitness'])"
    done
  done
done
