#!/usr/bin/env bash
# PCF shadows under the ImGui panel, on lavapipe under Xvfb with validation: the panel's draws
# (its pipeline, dynamic state, descriptor set, font texture, in the same queue as the frame)
# must not change what the renderer draws. Loading a scene with local lights then says that PCF
# leaves them unshadowed. The viewer's screenshot of the shadow factor view,
# right of the panel, must be the headless render of the same view, and the sphere's cast
# shadow there must be dark where the floor beside it is lit.
#   run_pcf_panel_test.sh DEFERRED_DEMO VIEWER_CHECK SCRIPT OUTDIR
set -euo pipefail
demo="$1" check="$2" script="$3" outdir="$4"
command -v xvfb-run >/dev/null || { echo "viewer test: xvfb-run is missing (scripts/setup installs it)"; exit 1; }
rm -rf "$outdir" && mkdir -p "$outdir" && cd "$outdir"
view=(--shadows pcf --view shadow --ibl off --ssgi off --width 640 --height 400)
rc=0
xvfb-run -a -s "-screen 0 800x600x24" "$demo" --window --validation --vsync off "${view[@]}" \
  --script "$script" >viewer.log 2>&1 || rc=$?
cat viewer.log
[ $rc -eq 0 ] || { echo "viewer exit code $rc"; exit 1; }
! grep -q "\[validation" viewer.log || { echo "validation messages"; exit 1; }
# The default scene has no local lights; the room loaded after the screenshot has 10.
[ "$(grep -c "warning: shadows: pcf shadows the sun only" viewer.log)" -eq 1 ] &&
  grep -q "warning: shadows: pcf shadows the sun only; the scene's 10 point and spot lights" viewer.log ||
  { echo "the room's unshadowed lights were not said once"; exit 1; }
"$demo" --validation "${view[@]}" --out headless.png >headless.log 2>&1 || { cat headless.log; exit 1; }
"$check" visible pcf-panel.png 285
# builtin:default at 640x400 from its camera: the sphere's shadow on the floor, and open floor.
echo "shadow under the sphere vs lit floor:"; "$check" darker pcf-panel.png 310,255,360,270 500,330,600,380
echo "the scene beside the panel vs headless:"; "$check" same pcf-panel.png headless.png 285
echo "viewer pcf panel test: passed"
