#!/usr/bin/env bash
# Print sizes: --print-size WIDTH at --dpi N renders the canvas at the pixel width that gives,
# text and lines scaled with it, and the PNG says its resolution in a pHYs chunk, as
# ImageMagick's identify reads it back; --dpi alone marks the PNG and keeps its size.
#   print.sh --list | print.sh KAITEN SOURCE_DIR WORK CASE
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/cases.sh"
if [[ ${1:-} != --list ]]; then
  K=$1 SRC=$2 WORK=$3 CASE=$4
  SCENE=$SRC/scenes/examples/euler-vs-slerp.toml
fi

def a_print_size_is_its_pixels_and_its_resolution
a_print_size_is_its_pixels_and_its_resolution() {
  command -v identify >/dev/null || skip "ImageMagick's identify is not installed (apt-get install imagemagick)"
  "$K" render "$SCENE" --still a.png --print-size 80mm --dpi 300 >/dev/null || fail "the render at 80mm, 300 dpi"
  local out
  out=$(identify -verbose a.png) || fail "identify cannot read the PNG"
  [[ $out == *"Geometry: 945x339"* ]] || fail "80 mm at 300 dpi (the scene is 1560x560) is not 945x339: $(grep Geometry <<<"$out")"
  [[ $out == *"Resolution: 118.11x118.11"* && $out == *"Units: PixelsPerCentimeter"* ]] || fail "the PNG does not say 300 dpi: $(grep -E 'Resolution|Units' <<<"$out")"
  "$K" render "$SCENE" --still b.png --dpi 150 >/dev/null || fail "the render at 150 dpi"
  out=$(identify -verbose b.png)
  [[ $out == *"Geometry: 1560x560"* && $out == *"Resolution: 59.06x59.06"* ]] || fail "--dpi alone changed the size, or the PNG does not say 150 dpi: $(grep -E 'Geometry|Resolution' <<<"$out")"
  "$K" render "$SCENE" --still c.png >/dev/null || fail "the render without a resolution"
  ! identify -verbose c.png | grep -q "Resolution:" || fail "a PNG of no print size says a resolution"
  # A sequence's frames say it too, and a resume at another resolution keeps none of them.
  "$K" render "$SCENE" --out seq --frames 0:2 --dpi 300 --quiet || fail "the sequence at 300 dpi"
  [[ $(identify -format '%x' seq/euler-vs-slerp_0001.png) == 118.1* ]] || fail "a frame does not say 300 dpi"
  run 1 "" -- "$K" render "$SCENE" --out seq --frames 0:2 --dpi 150 --resume
}

def bad_print_sizes_are_refused
bad_print_sizes_are_refused() {
  run 64 "--print-size: '2m' is not a width with its unit, e.g. 80mm, 8cm or 3.15in" -- "$K" render "$SCENE" --still x.png --print-size 2m
  run 64 "--print-size: '2000mm' is wider than a metre" -- "$K" render "$SCENE" --still x.png --print-size 2000mm
  run 64 "--print-size sizes the canvas, and so does --scale: give one" -- "$K" render "$SCENE" --still x.png --print-size 80mm --scale 2
  run 64 "--print-size sizes the canvas, and so does --size: give one" -- "$K" render "$SCENE" --still x.png --print-size 80mm --size 640x360
  run 64 "--print-size 1mm at 300 dpi is 12 pixels wide" -- "$K" render "$SCENE" --still x.png --print-size 1mm
  run 64 "--dpi" -- "$K" render "$SCENE" --still x.png --dpi 0
  run 64 "--dpi: 'nan' is not a finite number" -- "$K" render "$SCENE" --still x.png --dpi nan
  [[ ! -e x.png ]] || fail "a refused render wrote its PNG"
}

run_cases "$@"
