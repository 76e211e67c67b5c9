#!/usr/bin/env bash
# usage: steady.sh LABEL SEED "EXTRA FLAGS" BODY...
# prints: label body seed fitness disp5 disp20 persist(5->20) height_mean(10-20 ~ second half) closure_err
set -u
BIN=${BIN:-/work/main/target/release/sinew}
label=$1; seed=$2; flags=$3; shift 3
db=/tmp/exp/$label-$seed.db; rm -f $db
for body in "$@"; do
  name=$(basename $body .toml)
  out=/tmp/exp/$label-$seed-$name.json
  fit=$($BIN evolve $body --seed $seed --store $db -q --json --out $out $flags 2>/dev/null | python3 -c 'import json,sys; print(round(json.load(sys.stdin)["best_fitness"],3))')
  r5=$($BIN run $body --program $out --seconds 5 --json)
  r20=$($BIN run $body --program $out --seconds 20 --json)
  python3 - "$label" "$name" "$seed" "$fit" "$r5" "$r20" <<'PY'
import json,sys
label,name,seed,fit,a,b=sys.argv[1:]; fit=float(fit)
a=json.loads(a); b=json.loads(b)
d5=a["displacement"]; d20=b["displacement"]
pace0=d5/5; pace1=(d20-d5)/15
pers=pace1/pace0 if abs(pace0)>1e-9 else float('nan')
m=b["motion"]; c=b.get("closure") or {}
print(f"{label:10s} {name:18s} s{seed} fit {fit:7.3f} d5 {d5:+7.3f} d20 {d20:+7.3f} keep {pers:5.2f} hmean {m.get('height_mean') or 0:4.2f} tilt {m['max_tilt_deg']:5.1f} air {m['airborne_share']:.2f} err {c.get('shape_error',float('nan')):.3f}")
PY
done
