#!/bin/bash
# Export each seed-1 default walk's cycle and compare its speed with the walk's.
cd /tmp/cyc
for b in /work/main/examples/creatures/{biped,caterpillar,inchworm,quadruped,star,torsion_crawler}.toml /work/main/tests/creatures/generated/held-out/*.toml; do
  n=$(basename $b .toml); rm -f $n.db
  /tmp/exp4/sinew evolve $b --seed 1 --store $n.db --quiet > /dev/null
  echo "== $n"; /tmp/exp4/sinew export --run 1 --store $n.db --cycle -o $n.glb 2>&1 | tail -3
done
