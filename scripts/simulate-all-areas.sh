#!/usr/bin/env bash
# The 82-area sweep of docs/benchmarks.md (issue 16): `simulate --throws N --target A --seed S
# --json -` for every area `board-targets` lists, one JSON line per area in OUT, then the totals
# (hits, faults, slack-cable cycles, smallest planned and carried cable force) and the worst
# areas. Usage: scripts/simulate-all-areas.sh [N=40] [SEED=1] [PROFILE=amateur] [OUT=areas.jsonl]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-40}
seed=${2:-1}
profile=${3:-amateur}
out=${4:-areas.jsonl}
cli=${DARTCATCH_CLI:-build/release/app/dartcatch-cli}
: >"$out"
for area in $("$cli" board-targets | awk 'NR > 1 {print $1}'); do
  "$cli" simulate --throws "$n" --target "$area" --seed "$seed" --profile "$profile" --json - >>"$out"
done
python3 - "$out" <<'EOF'
import json, sys
rows = [json.loads(line) for line in open(sys.argv[1])]
throws = sum(r["throws"] for r in rows)
hits = sum(r["hits"] for r in rows)
print(f"{len(rows)} areas, {throws} throws: {hits} hits ({100.0 * hits / throws:.2f} %), "
      f"faults {sum(r['faults'] for r in rows)}, slack-cable cycles {sum(r['slack_cycles'] for r in rows)}, "
      f"smallest cable force planned {min(r['min_planned_force_n'] for r in rows):.1f} N, "
      f"carried {min(r['min_plant_force_n'] for r in rows):.1f} N")
worst = sorted(rows, key=lambda r: r["hit_rate"])[:5]
print("lowest hit rates: " + ", ".join(f"{r['target']} {r['hits']}/{r['throws']}" for r in worst))
EOF
