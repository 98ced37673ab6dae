#!/usr/bin/env bash
# The viewer under Xvfb on lavapipe, validation on: a scripted flight (camera move, backend
# switch, screenshots) and real input through xdotool (right-mouse look, W held, F12), then
# checks that the panel and the scene are visible and that each input changed the image.
#   run_xvfb_test.sh DEFERRED_DEMO VIEWER_CHECK SCRIPT OUTDIR
set -euo pipefail
demo="$1" check="$2" script="$3" outdir="$4"
for tool in xvfb-run xdotool; do
  command -v "$tool" >/dev/null || { echo "viewer test: $tool is missing (scripts/setup installs it)"; exit 1; }
done
rm -rf "$outdir" && mkdir -p "$outdir" && cd "$outdir"
W=640 H=400 PANEL=285

if [ -z "${VOLTEX_IN_XVFB:-}" ]; then
  VOLTEX_IN_XVFB=1 exec xvfb-run -a -s "-screen 0 800x600x24" "$0" "$@"
fi

"$demo" --window --validation --vsync off --width $W --height $H --script "$script" >viewer.log 2>&1 &
pid=$!
wait_for() {  # FILE SECONDS
  for _ in $(seq $(( $2 * 10 ))); do
    [ -s "$1" ] && return 0
    kill -0 $pid 2>/dev/null || { echo "viewer exited early"; cat viewer.log; exit 1; }
    sleep 0.1
  done
  echo "timed out waiting for $1"; cat viewer.log; kill $pid; exit 1
}
wait_for scripted.png 40

wid=$(xdotool search --name '^Voltex' | head -1)
title=$(xdotool getwindowname "$wid")
echo "window title: $title"
case "$title" in *llvmpipe*pcf*) ;; *) echo "the title should name the GPU and the backend (pcf)"; exit 1 ;; esac
xdotool windowfocus --sync "$wid" || xdotool windowfocus "$wid"
xdotool mousemove --window "$wid" 460 200
xdotool mousedown 3 sleep 0.3 mousemove_relative --sync -- -60 0 sleep 0.3 mouseup 3
xdotool keydown w sleep 1.0 keyup w
# F12 only once the script waits for it (a key pressed before would not be awaited).
for _ in $(seq 300); do grep -q "script: waiting for key F12" viewer.log && break; sleep 0.1; done
xdotool key F12

rc=0
wait $pid || rc=$?
cat viewer.log
[ $rc -eq 0 ] || { echo "viewer exit code $rc"; exit 1; }
grep -q "\[validation" viewer.log && { echo "validation messages"; exit 1; }
[ -s out/screenshot-001.png ] || { echo "F12 (xdotool) wrote no out/screenshot-001.png"; exit 1; }

"$check" visible start.png $PANEL
"$check" visible scripted.png $PANEL
"$check" visible out/screenshot-001.png $PANEL
echo "scripted camera move + backend switch:"; "$check" differ start.png scripted.png $PANEL
echo "real input (xdotool):"; "$check" differ scripted.png out/screenshot-001.png $PANEL
echo "viewer test: passed"
