#!/usr/bin/env bash
# Regenerates the README's pictures in assets/ (run from anywhere).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
bin=target/release/antnav
"$bin" plan worlds/paper.toml --layers paper --svg assets/plan-paper.svg --png assets/plan-paper.png > /dev/null
"$bin" simulate worlds/clutter.toml --png assets/run-clutter.png > /dev/null
"$bin" simulate worlds/u_trap.toml --png assets/run-u-trap.png > /dev/null
"$bin" simulate worlds/scenarios/paper_blocked.toml --png assets/run-scenario.png > /dev/null
"$bin" simulate worlds/scenarios/warehouse_person.toml --png assets/story-person.png > /dev/null
"$bin" simulate worlds/scenarios/warehouse_pallet.toml --png assets/story-pallet.png > /dev/null
"$bin" simulate worlds/scenarios/warehouse_door.toml --png assets/story-door.png > /dev/null
"$bin" simulate worlds/footprint_door.toml --algo astar --png assets/run-footprint-door.png > /dev/null
"$bin" simulate worlds/scenarios/warehouse_forklift.toml --png assets/story-forklift.png > /dev/null || true
out=$(mktemp -d)
"$bin" paper --out "$out" > /dev/null 2>&1
install -m 644 "$out/fig10.png" assets/convergence-paper.png
install -m 644 "$out/fig9.png" assets/convergence-ppaco.png
rm -rf "$out"
echo "pictures written to assets/"
