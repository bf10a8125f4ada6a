#!/usr/bin/env bash
# The real-GPU figures the performance goals ask for (README, "Performance"): the game and
# story scenes and the Bevy-comparison arena (--props 300 --lights 128) at 1920x1080, the
# 16 -> 512 lights ratio (--lights-pair, ROUNDS times), the quality tiers and the exposure
# and DoF edit costs. Each run's table goes to OUT/NAME.txt and its JSON to OUT/NAME.json;
# a summary is printed at the end.
#
# It refuses a CPU adapter (lavapipe / llvmpipe, SwiftShader, softpipe): these numbers are
# for a real GPU. ALLOW_CPU=1 runs it anyway (at SIZE=256x256, to check the script).
#   usage: bash scripts/gpu-bench.sh [OUT]     (default OUT: gpu-bench)
#   env:   LOOKDEV_BIN (default target/release/lookdev, built when missing), FRAMES (120),
#          SIZE (1920x1080), ROUNDS of --lights-pair (3)
#   needs: a Vulkan driver for the GPU; on a machine without crates.io, build elsewhere and
#          bring target/release/lookdev along.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-gpu-bench}
bin=${LOOKDEV_BIN:-target/release/lookdev}
frames=${FRAMES:-120}
size=${SIZE:-1920x1080}
rounds=${ROUNDS:-3}
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
chmod 700 "$XDG_RUNTIME_DIR"
[ -x "$bin" ] || cargo build --release -p lookdev
mkdir -p "$out"

# The bench's first line names the adapter.
"$bin" bench --scene story --size 256x256 --frames 1 > "$out/probe.txt" 2>&1 || {
  echo "gpu-bench: lookdev found no adapter:" >&2
  cat "$out/probe.txt" >&2
  exit 1
}
adapter=$(grep -m1 '^lookdev bench:' "$out/probe.txt" | sed 's/.* frames\?, //')
echo "adapter: $adapter"
if echo "$adapter" | grep -qiE 'llvmpipe|lavapipe|swiftshader|softpipe' && [ "${ALLOW_CPU:-0}" != 1 ]; then
  echo "gpu-bench: the adapter is the CPU ($adapter), not a GPU; set ALLOW_CPU=1 to run anyway" >&2
  exit 1
fi

run() { # name, bench arguments...
  local name=$1
  shift
  "$bin" bench --size "$size" --frames "$frames" "$@" --json "$out/$name.json" > "$out/$name.txt" 2>&1
  echo "$name: $(grep -m1 'frame (GPU' "$out/$name.txt" || tail -n 1 "$out/$name.txt")"
  grep -m1 '^ratio (edited / whole)' "$out/$name.txt" || true
}

run game --scene game
run story --scene story
run arena --props 300 --lights 128
for r in $(seq 1 "$rounds"); do
  "$bin" bench --size "$size" --frames "$frames" --lights-pair 16,512 --json "$out/lights-pair-$r.json" \
    > "$out/lights-pair-$r.txt" 2>&1
  echo "lights 16 -> 512, run $r: $(grep -m1 '^ratio of the median frames' "$out/lights-pair-$r.txt")"
done
run edit-exposure --scene game --edit exposure
run edit-dof --scene game --edit dof
"$bin" bench --size "$size" --frames "$frames" --tiers > "$out/tiers.txt" 2>&1
echo "tiers: see $out/tiers.txt"
cat "$out/tiers.txt"
echo "all tables and JSON in $out/"
