#!/usr/bin/env bash
# The viewer's window features under Xvfb, scripted: resize (the swapchain and pipeline
# follow), vsync on/off (swapchain recreation), a debug view, a bad file load (error shown,
# scene kept) and a good one, an animated scene paused and scrubbed, the sun's size, and blended
# layers beyond what a pixel draws reported once.
# Validation on; any message fails.
#   run_features_test.sh DEFERRED_DEMO VIEWER_CHECK SCRIPT OUTDIR
set -euo pipefail
demo="$1" check="$2" script="$3" outdir="$4"
command -v xvfb-run >/dev/null || { echo "viewer test: xvfb-run is missing (scripts/setup installs it)"; exit 1; }
rm -rf "$outdir" && mkdir -p "$outdir" && cd "$outdir"
bunny=/usr/share/glmark2/models/bunny.obj
[ -f "$bunny" ] || { echo "missing $bunny (glmark2-data)"; exit 1; }
animated="$(cd "$(dirname "$script")/../data/gltf" && pwd)/animated_shadows.gltf"
stacked="$(cd "$(dirname "$script")/../data/gltf/materials" && pwd)/stacked_blend.gltf"
sed -e "s#BUNNY#$bunny#" -e "s#ANIMATED#$animated#" -e "s#STACKED#$stacked#" "$script" > features.script
rc=0
xvfb-run -a -s "-screen 0 800x600x24" "$demo" --window --validation --vsync off --width 640 --height 400 \
  --ssgi off --script features.script >viewer.log 2>&1 || rc=$?
cat viewer.log
[ $rc -eq 0 ] || { echo "viewer exit code $rc"; exit 1; }
! grep -q "\[validation" viewer.log || { echo "validation messages"; exit 1; }
grep -q "error: .*does-not-exist.obj" viewer.log || { echo "the bad load was not reported"; exit 1; }
grep -q "loaded: $bunny" viewer.log || { echo "the good load did not happen"; exit 1; }
size() { od -An -tu1 -j16 -N8 "$1" | awk '{print $3*256+$4 "x" $7*256+$8}'; }
[ "$(size resized.png)" = "480x300" ] || { echo "resized.png is $(size resized.png), not 480x300"; exit 1; }
"$check" visible resized.png 285
"$check" visible after-bad-load.png 285
"$check" visible bunny.png 285
echo "bunny replaced the scene:"; "$check" differ after-bad-load.png bunny.png 285
grep -q "loaded: $animated" viewer.log || { echo "the animated scene did not load"; exit 1; }
grep -q "animation: 1.5 s, paused" viewer.log || { echo "the script's time did not set the animation's"; exit 1; }
echo "scrubbing the paused animation moved it:"; "$check" differ anim-0.png anim-1.5.png 285
grep -q "lights: 1 (sun 2.00 deg" viewer.log || { echo "the pipeline did not get the sun's size"; exit 1; }
grep -q "loaded: $stacked" viewer.log || { echo "the stacked cards did not load"; exit 1; }
[ "$(grep -c "warning: transparent: [0-9]* pixels have blended surfaces behind the 8 layers" viewer.log)" -eq 1 ] ||
  { echo "the undrawn blended layers were not said once"; exit 1; }
echo "viewer features test: passed"
