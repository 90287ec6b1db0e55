#!/usr/bin/env bash
# The live viewer under a virtual X server: start `tileshade view`, press keys with
# xdotool, take a screenshot of the window, and compare it with the offline render
# of the same key script: every pixel must match (the viewer shows the bytes that
# writePng stores, 1:1, through SDL's software renderer). Each press is a tap held
# for 100 ms, as a person taps: it must be one key frame. Then a key held for a
# second must act on frames of its own.
#
#   viewer_xvfb.sh TILESHADE SCRATCH_DIR
#
# Exit 0: passed; 1: failed; 77: skipped (no viewer built, or Xvfb, xdotool or
# ImageMagick missing: scripts/packages/viewer.txt installs them).
set -uo pipefail

skip() { echo "SKIP: $*"; exit 77; }
die() { echo "FAIL: $*"; exit 1; }

tileshade=$1 dir=$2
for tool in Xvfb xdotool import compare; do command -v $tool >/dev/null || skip "$tool is not installed"; done
"$tileshade" info | grep -q "live viewer (SDL2): built" || skip "the viewer was not built (no SDL2)"
mkdir -p "$dir" && rm -f "$dir"/*.png

frame=(--size 160x90 --threads 2)
# The presses, as xdotool names them, and the same presses as a key script.
presses=(w w w Right Right KP_5)
script="W*3 Right*2 Num5"

display=":$((90 + RANDOM % 400))"
Xvfb "$display" -screen 0 640x480x24 -nolisten tcp >"$dir/xvfb.log" 2>&1 &
xvfb=$!
viewer=
cleanup() {
  [ -n "$viewer" ] && kill "$viewer" 2>/dev/null
  kill "$xvfb" 2>/dev/null
  wait 2>/dev/null
}
trap cleanup EXIT
export DISPLAY=$display
for _ in $(seq 50); do xdotool getmouselocation >/dev/null 2>&1 && break; sleep 0.1; done

"$tileshade" view "${frame[@]}" >"$dir/viewer.log" 2>&1 &
viewer=$!

# Waits until the window's title contains $1 (the viewer sets it after presenting).
wait_title() {
  for _ in $(seq 600); do
    window=$(xdotool search --name '^tileshade' 2>/dev/null | head -1)
    if [ -n "$window" ] && xdotool getwindowname "$window" | grep -q -- "$1"; then return 0; fi
    kill -0 "$viewer" 2>/dev/null || die "the viewer exited: $(cat "$dir/viewer.log")"
    sleep 0.1
  done
  die "the title never showed '$1' (last: $(xdotool getwindowname "${window:-0}" 2>/dev/null))"
}

wait_title "keys 0 "
xdotool windowfocus --sync "$window" 2>/dev/null || xdotool windowfocus "$window"
for key in "${presses[@]}"; do xdotool keydown "$key"; sleep 0.1; xdotool keyup "$key"; sleep 0.05; done
wait_title "keys ${#presses[@]} "
echo "title: $(xdotool getwindowname "$window")"
import -window "$window" "$dir/viewer.png" || die "no screenshot"

xdotool keydown w; sleep 1; xdotool keyup w; sleep 0.3
title=$(xdotool getwindowname "$window")
held=$(sed -n 's/.* - keys \([0-9]*\) .*/\1/p' <<<"$title")
[ -n "$held" ] && [ "$held" -ge $(( ${#presses[@]} + 2 )) ] ||
  die "W held for 1 s made no key frames of its own (title: $title)"
echo "W held for 1 s: title: $title"
xdotool key Escape
for _ in $(seq 50); do kill -0 "$viewer" 2>/dev/null || break; sleep 0.1; done
kill -0 "$viewer" 2>/dev/null && die "Escape did not close the viewer"
viewer=

"$tileshade" render "${frame[@]}" --keys "$script" --out "$dir/offline.png" || die "offline render failed"
differing=$(compare -metric AE "$dir/viewer.png" "$dir/offline.png" "$dir/diff.png" 2>&1 >/dev/null)
[ "$differing" = 0 ] || die "$differing pixels differ between the window and render --keys \"$script\" (see $dir/diff.png)"
echo "PASS: the viewer after '${presses[*]}' shows exactly render --keys \"$script\""
