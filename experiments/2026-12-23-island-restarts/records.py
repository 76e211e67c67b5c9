import sqlite3, json, sys
db = sys.argv[1]
c = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
for run_id, name, seed, settings, gens, best in c.execute("select run_id, creature_name, seed, settings_json, generations_done, best_fitness from runs order by run_id"):
    s = json.loads(settings)
    ra = s["ga"].get("restart_after")
    if gens <= 1:
        continue
    row = c.execute("select generation, data from checkpoints where run_id=?", (run_id,)).fetchone()
    cp = json.loads(row[1])
    isl = cp.get("islands", [])
    print(name, seed, "restart_after", ra, "best %.3f" % best,
          "last restarts", [r.get("restarted") for r in isl], "rose", [r["rose"] for r in isl])
