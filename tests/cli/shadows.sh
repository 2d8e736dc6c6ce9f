#!/usr/bin/env bash
# Shadows and a ground: a shadowed scene's frames are the same bytes whatever renders them —
# one thread or two, the whole range or parts of it — and the shadow shows in them.
#   shadows.sh --list | shadows.sh KAITEN SOURCE_DIR WORK CASE
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/cases.sh"
if [[ ${1:-} != --list ]]; then
  K=$1 SRC=$2 WORK=$3 CASE=$4
  SCENE=$SRC/scenes/examples/ground.toml
fi

def shadowed_frames_are_the_same_bytes_for_any_threads_and_split
shadowed_frames_are_the_same_bytes_for_any_threads_and_split() {
  local small=(--size 480x270 --set timeline.frames=8 --quiet)
  "$K" render "$SCENE" "${small[@]}" --out whole --threads 1 || fail "the whole range on one thread"
  "$K" render "$SCENE" "${small[@]}" --out split --frames 0:3 --threads 2 || fail "frames 0:3 on two threads"
  "$K" render "$SCENE" "${small[@]}" --out split --frames 3:8 --threads 2 || fail "frames 3:8 on two threads"
  local f
  for f in whole/ground_*.png; do
    cmp -s "$f" "split/${f#whole/}" || fail "${f#whole/} differs between the whole render on one thread and the split one on two"
  done
  # The shadow is there: without canvas.shadows the frames differ.
  "$K" render "$SCENE" --size 480x270 --still plain.png --frame 4 --set canvas.shadows=false >/dev/null || fail "the unshadowed frame"
  ! cmp -s plain.png whole/ground_0004.png || fail "canvas.shadows changed nothing"
}

run_cases "$@"
