#!/usr/bin/env bash
# OMPL anchors for antnav's car-like plans (issue #36): installs OMPL (Debian's libompl-dev,
# 1.5.2 on bookworm) if it is missing, builds benches/ompl/ompl_anchor.cpp and antnav
# (release), and writes the tables of benches/ompl/RESULTS.md to $OUT/RESULTS.md.
#
#   bash benches/ompl/run.sh                 # everything (about 10 minutes on 2 cores)
#   SECONDS_LIST="0.1 1" SEEDS=3 bash benches/ompl/run.sh   # a quicker look
#
# Environment: OUT (default target/ompl), PAIRS (1000), PAIR_SEED (36), SEEDS (10),
# SECONDS_LIST ("0.1 1 5"), PLANNERS ("RRTstar InformedRRTstar BITstar").
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT=${OUT:-target/ompl}
PAIRS=${PAIRS:-1000}
PAIR_SEED=${PAIR_SEED:-36}
SEEDS=${SEEDS:-10}
SECONDS_LIST=${SECONDS_LIST:-"0.1 1 5"}
PLANNERS=${PLANNERS:-"RRTstar InformedRRTstar BITstar"}
mkdir -p "$OUT/runs"

# 1. OMPL, from the distribution's packages.
if ! dpkg -s libompl-dev >/dev/null 2>&1 || [ ! -e /usr/include/ompl-1.5/ompl/base/spaces/DubinsStateSpace.h ]; then
    SUDO=""
    [ "$(id -u)" -ne 0 ] && SUDO=sudo
    $SUDO apt-get install -y libompl-dev || { $SUDO apt-get update && $SUDO apt-get install -y libompl-dev; }
fi
for tool in g++ jq python3 cargo; do
    command -v "$tool" >/dev/null || { echo "run.sh: needs $tool" >&2; exit 1; }
done
OMPL_INC=$(pkg-config --variable=includedir ompl 2>/dev/null || true)
OMPL_INC=${OMPL_INC:-/usr/include/ompl-1.5}
[ -d "$OMPL_INC/ompl" ] || OMPL_INC=/usr/include/ompl-1.5

# 2. Build both sides. (pkg-config's --cflags for Debian's OMPL says -std=c++14 and
# --libs a broken -L: the flags are given by hand.)
g++ -O2 -std=c++17 -Wall -I"$OMPL_INC" -I/usr/include/eigen3 \
    -o "$OUT/ompl_anchor" benches/ompl/ompl_anchor.cpp -lompl -lpthread
cargo build --release --bin antnav --example car_anchor
TARGET=${CARGO_TARGET_DIR:-target}
ANTNAV=$TARGET/release/antnav
ANCHOR=$TARGET/release/examples/car_anchor

# 3. (a) Lengths without obstacles.
"$ANCHOR" pairs "$PAIRS" "$PAIR_SEED" "$OUT/pairs.csv" > "$OUT/antnav_lengths.json"
"$OUT/ompl_anchor" lengths "$OUT/pairs.csv" > "$OUT/ompl_lengths.jsonl"

# 3. (b) Planning on the car worlds: antnav (seeds 1..SEEDS) then OMPL.
: > "$OUT/ompl_plans.jsonl"
for world in tugger parking; do
    "$ANCHOR" world "worlds/$world.toml" > "$OUT/$world.txt"
    : > "$OUT/antnav_$world.jsonl"
    for seed in $(seq 1 "$SEEDS"); do
        "$ANTNAV" plan "worlds/$world.toml" --seed "$seed" --json \
            | jq -c '{algo, found, outcome, length, plan_ms, grid_ms, search_ms, seed, drive, end: .poses[-1]}' \
            >> "$OUT/antnav_$world.jsonl"
    done
    # The tugger's goal heading is free: OMPL is given the heading antnav's plan ends with
    # (the default seed's plan).
    if grep -q '^goal .* free$' "$OUT/$world.txt"; then
        GOAL_YAW=$("$ANTNAV" plan "worlds/$world.toml" --json | jq '.poses[-1][2]')
    else
        GOAL_YAW=-
    fi
    for planner in $PLANNERS; do
        for t in $SECONDS_LIST; do
            for seed in $(seq 1 "$SEEDS"); do
                run="$world.$planner.$t.$seed"
                # (A run OMPL aborts, an assertion in Debian's build, prints its own line and
                # exits 3: recorded, not fatal.)
                "$OUT/ompl_anchor" plan "$OUT/$world.txt" "$planner" "$t" "$seed" "$GOAL_YAW" "$OUT/runs/$run" \
                    > "$OUT/runs/$run.json" || true
                grep '^{' "$OUT/runs/$run.json" | tail -n1 \
                    | jq -c --arg world "$world" --arg run "$run" '. + {world: $world, run: $run}' \
                    >> "$OUT/ompl_plans.jsonl" || true
                if [ -s "$OUT/runs/$run.simplified.arcs" ]; then
                    "$ANCHOR" check "worlds/$world.toml" "$OUT/runs/$run.simplified.arcs" > "$OUT/runs/$run.check.json"
                fi
                echo "$run: $(tail -n1 "$OUT/ompl_plans.jsonl" | jq -c '{status, first_s, simplified_length}')" >&2
            done
        done
    done
done

# 4. The tables.
{
    echo "Machine: $(nproc) CPUs, $(lscpu | grep 'Model name' | sed 's/Model name: *//'); OMPL $(dpkg-query -W -f='${Version}' libompl-dev); antnav $(git rev-parse --short HEAD 2>/dev/null || echo '?')."
    echo
    python3 benches/ompl/summarize.py "$OUT"
} > "$OUT/RESULTS.md"
echo "wrote $OUT/RESULTS.md" >&2
