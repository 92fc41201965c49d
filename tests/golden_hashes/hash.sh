#!/usr/bin/env bash
# Hashes of every scenario's and every shared log's outputs (report.json with its timings stripped,
# graph.json, map.png), so a refactor can prove that behaviour stayed byte for byte the same.
# Usage: tests/golden_hashes/hash.sh [BIN] > hashes.txt; then diff against tests/golden_hashes/hashes.txt.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${1:-target/release/thinmap}
data=../shared/data
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Wall-clock figures, and what a check on them decides, differ from run to run.
strip() {
  python3 - "$1" <<'PY'
import json, re, sys
timed = re.compile(r"(_ms|per_s|wall_time|rss|real_time)")
# A replay's timing.stages is wall-clock; topology.stages is not.
def clean(v, parent=""):
    if isinstance(v, dict):
        return {k: clean(x, k) for k, x in v.items()
                if not timed.search(k) and k != "passed"
                and not (parent == "timing" and k == "stages")}
    if isinstance(v, list):
        return [clean(x) for x in v
                if not (isinstance(x, dict) and timed.search(str(x.get("name", ""))))]
    return v
print(json.dumps(clean(json.load(open(sys.argv[1]))), sort_keys=True))
PY
}

emit() { # name dir
  printf '%s report.json %s\n' "$1" "$(strip "$2/report.json" | sha256sum | cut -c1-16)"
  for f in graph.json map.png poses.txt loops.txt; do
    # loops.txt only where loops were closed.
    [ -f "$2/$f" ] || continue
    printf '%s %s %s\n' "$1" "$f" "$(sha256sum < "$2/$f" | cut -c1-16)"
  done
}

for s in scenarios/*.ron; do
  name=$(basename "$s" .ron)
  "$bin" run "$s" --out "$work/$name" --no-mcap > /dev/null || true
  emit "$name" "$work/$name"
done
for log in intel/intel-corrected.log.gz intel/intel.clf.gz fr079/freiburg-079-corrected.log.gz \
  fr079/fr079.clf.gz belgioioso/belgioioso-corrected.log.gz edmonton/edmonton-corrected.log.gz \
  fhw-museum/fhw-corrected.log.gz; do
  name=$(basename "$log" .gz)
  "$bin" replay "$data/$log" --out "$work/$name" --no-mcap > /dev/null
  emit "$name" "$work/$name"
done
# The pose estimator on a raw log, with loop closure: its poses, its loops, and the map they
# make.
"$bin" replay "$data/intel/intel.clf.gz" --poses slam --out "$work/intel_slam" --no-mcap > /dev/null
emit intel.clf.slam "$work/intel_slam"

