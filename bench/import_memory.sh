#!/usr/bin/env bash
# Peak memory of `ctxmap import` on the demo hall's bag and on a bag 10 times as long
# (bench/bag_repeat): streaming means the second peak is within 1.2x of the first.
#   bench/import_memory.sh [BUILD_DIR]   (default build)
set -euo pipefail
build=${1:-build}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$build/bin/ctxmap" simulate --scene "$(dirname "$0")/../scenes/demo_hall.yaml" --bag "$tmp/x1.mcap" \
  --compression zstd > /dev/null
"$build/bench/bag_repeat" "$tmp/x1.mcap" "$tmp/x10.mcap" 10 > /dev/null
for n in 1 10; do
  /usr/bin/time -f "x$n: %e s, peak %M KB" "$build/bin/ctxmap" import --bag "$tmp/x$n.mcap" \
    --out "$tmp/rec$n" > /dev/null
  echo "  bag $(du -h "$tmp/x$n.mcap" | cut -f1), frames $(($(wc -l < "$tmp/rec$n/frames.csv") - 1))"
done
