#!/usr/bin/env bash
# Grid-size sweep for BENCHMARKS.md: HACO (defaults) on the Nav2 10 % map at planning cells
# of 1.0 m down to 0.05 m (100^2 to 2000^2 cells): plan time and peak memory.
# Usage: bash benches/grid_sweep.sh [DIR with the gunzipped Nav2 maps]
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-/tmp/nav2}
if [ ! -f "$dir/100by100_10.pgm" ]; then
    mkdir -p "$dir"
    for f in ../shared/data/nav2/100by100_10.*; do
        case $f in *.gz) gunzip -c "$f" > "$dir/$(basename "$f" .gz)";; *) cp "$f" "$dir/";; esac
    done
fi
cargo build --release --quiet
echo "| grid | cell (m) | found | length (m) | grid ms | plan ms | wall s | peak RSS MB |"
echo "|---|---|---|---|---|---|---|---|"
for c in 1.0 0.5 0.25 0.1 0.05; do
    out=$( { /usr/bin/time -f "%e %M" target/release/antnav plan "$dir/100by100_10.yaml" --start 2,2 --goal 98,98 --cell $c --json > /tmp/sweep.json; } 2>&1 )
    read -r wall kb <<< "$out"
    python3 - "$c" "$wall" "$kb" <<'PY'
import json, sys
c, wall, kb = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
r = json.load(open('/tmp/sweep.json'))
n = int(round(100 / float(c)))
print(f"| {n}^2 | {c} | {r['found']} | {r['length']:.2f} | {r['grid_ms']:.0f} | {r['plan_ms']:.0f} | {wall:.2f} | {kb/1024:.0f} |")
PY
done
