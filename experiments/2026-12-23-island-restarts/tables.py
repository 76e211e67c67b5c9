import sys, statistics
from collections import defaultdict
rows = []
for path in sys.argv[1:]:
    for line in open(path):
        if not line.startswith("set "):
            continue
        w = line.split()
        d = {w[i]: w[i + 1] for i in range(0, len(w) - 1, 2)}
        for k in list(d):
            if k not in ("set", "body"):
                d[k] = float(d[k])
        rows.append(d)
sets = []
for r in rows:
    if r["set"] not in sets:
        sets.append(r["set"])
summary = []
for s in sets:
    mine = [r for r in rows if r["set"] == s]
    per = defaultdict(list)
    for r in mine:
        per[r["body"]].append(r)
    print(f"\n{s}:\n")
    print("| body | fitness | ratio | median | worst | spread | keep | height | tilt | turns | airborne | Froude |")
    print("|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    meds, worsts, spreads, keeps = {}, {}, {}, {}
    for b, rs in per.items():
        rs.sort(key=lambda r: r["seed"])
        f = [r["fitness"] for r in rs]; ra = [r["ratio"] for r in rs]
        meds[b] = statistics.median(ra); worsts[b] = min(ra)
        spreads[b] = min(f) / max(f) if max(f) > 0 else float("nan")
        keeps[b] = statistics.median(r["keep"] for r in rs)
        print(f"| {b} | {' '.join(f'{x:.2f}' for x in f)} | {' '.join(f'{x:.2f}' for x in ra)} | {meds[b]:.2f} | {worsts[b]:.2f} | {spreads[b]:.2f} | {min(r['keep'] for r in rs):.2f} | {min(r['height_mean'] for r in rs):.2f} | {max(r['tilt'] for r in rs):.0f} | {max(r['turns'] for r in rs):.3f} | {max(r['airborne'] for r in rs):.2f} | {max(r['froude'] for r in rs):.2f} |")
        for r in rs:
            if r["turns"] >= 0.25 or r["froude"] > 1 or r["airborne"] > 0.3:
                print("  FLAG", s, b, r["seed"], r["turns"], r["froude"], r["airborne"])
    n = len(per)
    summary.append(f"| {s} | {statistics.median(meds.values()):.2f} | {sum(v >= 2 for v in meds.values())}/{n} | {sum(v >= 1.5 for v in worsts.values())}/{n} | {sum(v >= 0.7 for v in spreads.values())}/{n} | {sum(v >= 0.8 for v in keeps.values())}/{n} | {statistics.median(r['fitness'] for r in mine):.2f} |")
print("\n| setting | median ratio over bodies | bodies ≥ 2× by median seed | worst seed ≥ 1.5× | worst seed ≥ 0.7 of best | keep ≥ 0.8 (median seed) | median fitness |")
print("|---|---:|---:|---:|---:|---:|---:|")
print("\n".join(summary))
