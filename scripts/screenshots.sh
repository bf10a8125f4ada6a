#!/usr/bin/env bash
# Regenerates every picture in screenshots/: each built-in scene (final and heatmap) through
# `lookdev render`, and the editor window under Xvfb.
#   needs: mesa-vulkan-drivers (lavapipe) and, for the editor shot, xvfb + imagemagick
#   usage: bash scripts/screenshots.sh
set -euo pipefail
cd "$(dirname "$0")/.."
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
chmod 700 "$XDG_RUNTIME_DIR"
cargo build -q -p lookdev
bin=target/debug/lookdev
mkdir -p screenshots
for scene in game story; do
  for view in final heatmap; do
    "$bin" render --scene "$scene" --size 1280x720 --view "$view" --out "screenshots/$scene-$view.png"
    echo "screenshots/$scene-$view.png"
  done
done

# The editor in a real window.
if command -v xvfb-run >/dev/null && command -v import >/dev/null; then
  xvfb-run -a -s "-screen 0 1600x900x24" bash -c "
    $bin game & pid=\$!
    sleep 25
    import -window root screenshots/editor.png
    kill \$pid"
  echo screenshots/editor.png
else
  echo "skipping the editor screenshot: install xvfb and imagemagick" >&2
fi
