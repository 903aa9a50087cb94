#!/usr/bin/env bash
# Unpack the Nav2 benchmark maps from ../shared/data/nav2 into target/nav2 for the
# plan_scale bench and the BENCHMARKS.md commands.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p target/nav2
cp ../shared/data/nav2/*.yaml target/nav2/
for f in ../shared/data/nav2/*.pgm.gz; do
  gunzip -c "$f" > "target/nav2/$(basename "${f%.gz}")"
done
ls target/nav2
