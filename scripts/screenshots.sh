#!/usr/bin/env bash
# Regenerates every picture in screenshots/: each built-in scene (final and heatmap) and the
# game scene at --props 300 --lights 128 through `lookdev render`, a contact sheet of the
# shipped story shot and of the shipped sequence, the DamagedHelmet and the WaterBottle under
# three environments, the helmet's turntable contact sheet, the story room through the
# example creative LUT, and the editor window under Xvfb in its default docked layout (the
# game scene as it opens, with the Stats tab; the story scene after the depth-of-field
# "lock once" focus tool was used on the torus; the File menu; the compare panel with its
# A/B wipe; story mode with the timeline and the curve view; the Log tab after an F12
# screenshot; the story scene in the heatmap view with its measured pass costs).
#   needs: mesa-vulkan-drivers (lavapipe); for the editor shots xvfb, xdotool, imagemagick
#   usage: bash scripts/screenshots.sh
set -euo pipefail
cd "$(dirname "$0")/.."
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
chmod 700 "$XDG_RUNTIME_DIR"
cargo build -q -p lookdev
bin=$PWD/target/debug/lookdev
mkdir -p screenshots
for scene in game story; do
  for view in final heatmap; do
    "$bin" render --scene "$scene" --size 1280x720 --view "$view" --out "screenshots/$scene-$view.png"
    echo "screenshots/$scene-$view.png"
  done
done

# The game scene rebuilt like the Bevy comparison's (300 props, 128 lights), final and heatmap.
for view in final heatmap; do
  "$bin" render --props 300 --lights 128 --size 1280x720 --view "$view" --out "screenshots/arena-$view.png"
  echo "screenshots/arena-$view.png"
done

# A contact sheet of the shipped story shot: 8 frames evenly over its 6 s (frame n at
# n * 6/7 s), rendered as a sequence, tiled 4 x 2.
sheet=$(mktemp -d)
"$bin" render --shot presets/story-dolly-rack-focus.shot.ron --frames 0..7 --fps 1.1666666 --size 512x288 --out "$sheet"
if command -v montage >/dev/null; then
  montage "$sheet"/frame-0000[0-7].png -tile 4x2 -geometry +4+4 -background '#202020' screenshots/story-shot-contact-sheet.png
  echo screenshots/story-shot-contact-sheet.png
fi

# A contact sheet of the shipped sequence: 8 frames over its 7 s (frame n at n * 7/8 s):
# the dolly's start, the side push in the warm-dusk look, the dolly's end.
sheet=$(mktemp -d)
"$bin" render --sequence presets/story-sequence.sequence.ron --frames 0..7 --fps 1.142857 --size 512x288 --out "$sheet"
if command -v montage >/dev/null; then
  montage "$sheet"/frame-0000[0-7].png -tile 4x2 -geometry +4+4 -background '#202020' screenshots/story-sequence-contact-sheet.png
  echo screenshots/story-sequence-contact-sheet.png
fi

# The story room's look volumes in the volumes view: the warm corner's box (red) and its
# blend band over the staircase; the cold doorway (green) lies behind the camera's edge.
"$bin" render --scene story --volumes presets/story.volumes.ron --view volumes --size 1280x720 --out screenshots/story-volumes.png
echo screenshots/story-volumes.png

# Image-based lighting: the DamagedHelmet and the WaterBottle (assets/models/) under the
# flat ambient, the synthetic studio HDRI (`lookdev hdri studio`) and the procedural sky,
# side by side, a row each.
envs="$(mktemp -d)"
"$bin" hdri studio --out "$envs/studio.hdr"
for env in none "$envs/studio.hdr" sky; do
  "$bin" render --scene assets/models/DamagedHelmet.glb --look presets/asset-review.look.ron --eye 0.6,0.3,3.0 \
    --target 0,0,0 --size 512x512 --environment "$env" --out "$envs/helmet-$(basename "$env" .hdr).png"
  "$bin" render --scene assets/models/WaterBottle.glb --look presets/asset-review.look.ron --eye 0.1,0.04,0.42 \
    --target 0,0,0 --size 512x512 --environment "$env" --out "$envs/bottle-$(basename "$env" .hdr).png"
done
if command -v convert >/dev/null; then
  for model in helmet bottle; do
    convert "$envs/$model-none.png" "$envs/$model-studio.png" "$envs/$model-sky.png" +append "$envs/$model-row.png"
  done
  convert "$envs/helmet-row.png" "$envs/bottle-row.png" -append screenshots/sample-models-environments.png
  echo screenshots/sample-models-environments.png
fi
# A turntable of the DamagedHelmet under the studio HDRI: its contact sheet.
"$bin" turntable --scene assets/models/DamagedHelmet.glb --frames 12 --look presets/asset-review.look.ron \
  --environment "$envs/studio.hdr" --size 384x384 --out "$envs/turntable"
cp "$envs/turntable/contact-sheet.png" screenshots/helmet-turntable-contact-sheet.png
echo screenshots/helmet-turntable-contact-sheet.png
# The creative LUT: the story room graded as the default look, and through
# presets/luts/teal-orange.cube (grading.lut_file) beside it.
sed 's|lut_file: ""|lut_file: "'"$PWD"'/presets/luts/teal-orange.cube"|' presets/default.look.ron >"$envs/lut.look.ron"
"$bin" render --scene story --size 640x360 --out "$envs/story-plain.png"
"$bin" render --scene story --size 640x360 --look "$envs/lut.look.ron" --out "$envs/story-lut.png"
if command -v convert >/dev/null; then
  convert "$envs/story-plain.png" "$envs/story-lut.png" +append screenshots/story-creative-lut.png
  echo screenshots/story-creative-lut.png
fi

if ! command -v xvfb-run >/dev/null || ! command -v import >/dev/null || ! command -v xdotool >/dev/null; then
  echo "skipping the editor screenshots: install xvfb, xdotool and imagemagick" >&2
  exit 0
fi

# The editor's state (layout, recent files, recovery) in a folder of its own, so the shots
# show the default layout whatever this machine's editor was left in.
export LOOKDEV_STATE_DIR="$(mktemp -d)"
export LOOKDEV_CAPTURE_DIR="$(mktemp -d)"
# One editor session under Xvfb: wait for the first frames (lavapipe is slow), then shoot.
editor_shot() { # scene, output, extra commands run inside the X session
  xvfb-run -a -s "-screen 0 1600x900x24" bash -c "
    '$bin' $1 & pid=\$!
    sleep 25
    $3
    import -window root '$2'
    kill \$pid"
  echo "$2"
}
editor_shot game screenshots/editor.png ""
# Lock the focus on the torus with the keyboard alternative of the talk's 'lock once' (L).
editor_shot "story --look presets/story-closeup.look.ron" screenshots/editor-dof.png "
    wid=\$(xdotool search --name lookdev | head -n 1)
    xdotool windowfocus --sync \$wid
    xdotool mousemove 900 330 key l
    sleep 4
    xdotool mousemove 150 65 click 1
    xdotool type dof
    sleep 12"
# The File menu open over the game scene.
editor_shot game screenshots/editor-file-menu.png "
    wid=\$(xdotool search --name lookdev | head -n 1)
    xdotool windowfocus --sync \$wid
    xdotool mousemove 22 12 click 1
    sleep 3"
# The story close-up compared with the warm-dusk look: the compare panel and the A/B wipe.
editor_shot "story --look presets/story-closeup.look.ron --compare presets/warm-dusk.look.ron" screenshots/editor-compare.png "sleep 20"
# Story mode: the shipped dolly with a rack focus, the playhead moved to its third key
# (Up jumps to the next key), the timeline and the focal depth's curve below.
editor_shot "presets/story-dolly-rack-focus.shot.ron" screenshots/editor-story.png "
    wid=\$(xdotool search --name lookdev | head -n 1)
    xdotool windowfocus --sync \$wid
    xdotool mousemove 1000 300 key Up
    sleep 8
    xdotool key Up
    sleep 12"
# The shipped sequence: the sequence track above the rows (three cuts), the playhead moved
# on to the second cut (Up jumps to the edited shot's next key, 3 s: in the side push).
editor_shot "presets/story-sequence.sequence.ron" screenshots/editor-sequence.png "
    wid=\$(xdotool search --name lookdev | head -n 1)
    xdotool windowfocus --sync \$wid
    xdotool mousemove 1000 300 key Up
    sleep 12"
# The story room's look volumes, the warm corner selected (the Scene tab scrolled one notch
# to its volumes): its box and blend band with the handles in the viewport, the Look tab on
# its overrides; the camera stands in the cold doorway, so the picture is cold.
editor_shot "story --volumes presets/story.volumes.ron" screenshots/editor-volumes.png "
    wid=\$(xdotool search --name lookdev | head -n 1)
    xdotool windowfocus --sync \$wid
    xdotool mousemove 90 437 click 1
    sleep 2
    xdotool mousemove 250 540 click 5
    sleep 2
    xdotool mousemove 50 546 click 1
    sleep 8"
# The story scene in the heatmap view (the View tab's Debug view box, then heatmap), measured
# once (Stats > Measure): the debug view pass costs what the view reads.
editor_shot story screenshots/editor-heatmap.png "
    wid=\$(xdotool search --name lookdev | head -n 1)
    xdotool windowfocus --sync \$wid
    xdotool mousemove 53 470 click 1
    sleep 2
    xdotool mousemove 46 659 click 1
    sleep 4
    xdotool mousemove 1385 560 click 1
    sleep 6"
# F12 over the game scene: the notification, and the Log tab saying where the files went.
editor_shot game screenshots/editor-log.png "
    wid=\$(xdotool search --name lookdev | head -n 1)
    xdotool windowfocus --sync \$wid
    xdotool mousemove 900 330 key F12
    sleep 1
    xdotool mousemove 1532 37 click 1
    sleep 1"
