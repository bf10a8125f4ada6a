#!/usr/bin/env bash
# The Bevy comparison, measured in one run: the game arena (`--props 300 --lights 128`,
# 1280x720, SSAO and depth of field, the sun's shadows redrawn every frame) drawn by lookdev
# and by Bevy 0.19 (compare/bevy, which draws lookdev's own scene: the same triangles),
# alternately, ROUNDS times, so the shared machine's drift hits both alike. Prints each
# round's frame times and ratio and the median ratio; the JSON and a screenshot of every
# run stay in OUT, and the last round's Bevy frame becomes screenshots/bevy-arena.png.
#   needs: what `lookdev bench` needs (lavapipe), plus xvfb for Bevy's window and a first
#          Bevy build (about 12 minutes on two cores; compare/bevy is its own workspace, so
#          the project's own build and tests never compile Bevy)
#   usage: bash scripts/bevy-compare.sh [ROUNDS] [BEVY_SSAO]   (defaults 3, high: Bevy's
#          default quality; medium takes 8 samples a pixel, lookdev's default 16 at quarter size)
set -euo pipefail
cd "$(dirname "$0")/.."
ROUNDS="${1:-3}"
BEVY_SSAO="${2:-high}"
OUT="${OUT:-target/bevy-compare}"
SIZE=1280x720
source scripts/setup-machine.sh
setup_machine run
if ! command -v xvfb-run >/dev/null; then
  echo "bevy-compare: Bevy needs a window; install xvfb (apt-get install -y xvfb xauth)" >&2
  exit 1
fi
cargo build --release --locked -p lookdev
(cd compare/bevy && cargo build --release --locked)
mkdir -p "$OUT"
lookdev_bin=target/release/lookdev
bevy_bin=compare/bevy/target/release/lookdev-bevy-compare

# The medians compared: lookdev's whole frame drawn without timestamp queries (wall clock,
# submission to the GPU finishing, as the editor draws when it is not profiling) and Bevy's
# frame interval.
lookdev_ms() { grep '"untimed_frame"' "$1" | sed 's/.*"median_ms": *\([0-9.]*\).*/\1/'; }
bevy_ms() { sed -n 's/.*"median_ms": *\([0-9.]*\).*/\1/p' "$1"; }

ratios=()
for round in $(seq 1 "$ROUNDS"); do
  "$lookdev_bin" bench --props 300 --lights 128 --size "$SIZE" --frames 10 --json "$OUT/lookdev-$round.json" >/dev/null
  xvfb-run -a -s "-screen 0 ${SIZE}x24" "$bevy_bin" --props 300 --lights 128 --size "$SIZE" \
    --ssao "$BEVY_SSAO" --frames 10 --screenshot "$OUT/bevy-$round.png" >"$OUT/bevy-$round.json" 2>"$OUT/bevy-$round.log"
  l=$(lookdev_ms "$OUT/lookdev-$round.json")
  b=$(bevy_ms "$OUT/bevy-$round.json")
  r=$(awk -v b="$b" -v l="$l" 'BEGIN { printf "%.2f", b / l }')
  ratios+=("$r")
  echo "round $round: lookdev $l ms, Bevy $b ms (SSAO $BEVY_SSAO): Bevy / lookdev = ${r}x"
done
median=$(printf '%s\n' "${ratios[@]}" | sort -n | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }')
cp "$OUT/bevy-$ROUNDS.png" screenshots/bevy-arena.png
echo "median over $ROUNDS rounds: lookdev is ${median}x faster than Bevy 0.19 (frames in $OUT)"
