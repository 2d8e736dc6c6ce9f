#!/usr/bin/env bash
# Transparent frames and alpha video: canvas.background = "transparent" (--transparent) writes
# RGBA frames whose straight colours, laid over a colour by ImageMagick in linear light, give
# kaiten's own render on that colour; the videos that hold alpha keep it as ffmpeg decodes them
# back; the formats that hold none are refused before anything is written. And a scene's own
# print size (canvas.print, canvas.dpi).
#   alpha.sh --list | alpha.sh KAITEN SOURCE_DIR WORK CASE
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/cases.sh"
if [[ ${1:-} != --list ]]; then
  K=$1 SRC=$2 WORK=$3 CASE=$4
  FIGURE=$SRC/scenes/examples/euler-vs-slerp.toml STUDIO=$SRC/scenes/examples/studio.toml
fi
STEP=0.00393  # one 8-bit step, 1/255, with room for the float's rounding

# over COLOUR IMAGE OUT: ImageMagick lays IMAGE over COLOUR, in linear light, as kaiten composites.
over() {
  local size
  size=$(identify -format '%wx%h' "$2") || fail "identify cannot read $2"
  convert -size "$size" "xc:$1" "$2" -colorspace RGB -compose over -composite -colorspace sRGB -depth 8 "$3" || fail "convert cannot lay $2 over $1"
}

def frames_laid_over_a_colour_are_the_render_on_it
frames_laid_over_a_colour_are_the_render_on_it() {
  command -v convert >/dev/null || skip "ImageMagick is not installed (apt-get install imagemagick)"
  local c
  for c in '#3366aa' '#f0e8d0' '#202020'; do
    # A bare view (the studio engine): every pixel within one step.
    "$K" render "$STUDIO" --still t.png --frame 20 --size 640x360 --transparent --set "panel.view.background=\"$c\"" >/dev/null || fail "the transparent render"
    "$K" render "$STUDIO" --still o.png --frame 20 --size 640x360 --set "panel.view.background=\"$c\"" >/dev/null || fail "the render on $c"
    [[ $(identify -format '%A' t.png) == Blend || $(identify -format '%A' t.png) == True ]] || fail "the transparent frame has no alpha"
    [[ $(identify -format '%A' o.png) == Undefined || $(identify -format '%A' o.png) == False ]] || fail "the opaque frame has alpha"
    [[ $(convert t.png -format '%[fx:p{0,0}.a]' info:) == 0 ]] || fail "the transparent frame's corner is not clear"
    over "$c" t.png c.png
    "$K" diff o.png c.png --fail $STEP --warn $STEP >diff.txt || fail "the studio engine over $c is not its render on $c within one step: $(grep -E 'Max|over the failure' diff.txt)"
    # A figure of three panels, its marks and texts drawn on the canvas: the canvas's own
    # compositing, where alpha and colour are each rounded to 8 bits before ImageMagick
    # rounds again, keeps all but 0.01 % within one step and every pixel within two.
    local sets=(--set "panel.euler.background=\"$c\"" --set "panel.slerp.background=\"$c\"")
    "$K" render "$FIGURE" --still t.png --frame 20 --transparent "${sets[@]}" >/dev/null || fail "the transparent figure"
    "$K" render "$FIGURE" --still o.png --frame 20 --set "canvas.background=\"$c\"" "${sets[@]}" >/dev/null || fail "the figure on $c"
    over "$c" t.png c.png
    "$K" diff o.png c.png --fail $STEP --failpercent 0.01 --hardfail 0.0079 --warn 1 >diff.txt ||
      fail "the figure over $c is not its render on $c: $(grep -E 'Max|over the failure' diff.txt)"
  done
}

def a_transparent_folder_is_its_own_render
a_transparent_folder_is_its_own_render() {
  "$K" render "$FIGURE" --out seq --frames 0:3 --transparent --quiet || fail "the transparent sequence"
  command -v identify >/dev/null && { [[ $(identify -format '%[channels]' seq/euler-vs-slerp_0001.png) == srgba ]] || fail "a frame is not RGBA"; }
  # The same render resumes; the opaque one keeps none of its frames, and says why.
  "$K" render "$FIGURE" --out seq --frames 0:3 --set 'canvas.background="transparent"' --resume --quiet || fail "the resume with the scene's key"
  "$K" render "$FIGURE" --out seq --frames 0:3 --transparent --resume --quiet || fail "the resume with --transparent"
  run 1 'other options: --set none \(the folder.s: canvas.background="transparent"\)' -- "$K" render "$FIGURE" --out seq --frames 0:3 --resume
  # The contact sheet shows the clear parts on a checkerboard: two greys where the frame is clear.
  command -v convert >/dev/null || return 0
  [[ $(convert seq/sheet.png -crop 32x8+12+12 +repage -format '%k' info:) -ge 2 ]] || fail "the sheet's clear parts are not a checkerboard"
}

def videos_that_hold_alpha_keep_it
videos_that_hold_alpha_keep_it() {
  command -v ffmpeg >/dev/null && command -v ffprobe >/dev/null || skip "ffmpeg is not installed (apt-get install ffmpeg)"
  command -v convert >/dev/null || skip "ImageMagick is not installed (apt-get install imagemagick)"
  "$K" render "$STUDIO" --out seq --frames 0:6 --size 320x180 --transparent --video a.webm --video a.mov --video a.apng --quiet || fail "the alpha videos"
  local v fmt
  for v in a.webm a.mov a.apng; do
    fmt=$(ffprobe -v error -select_streams v:0 -show_entries stream=codec_name,pix_fmt:stream_tags=alpha_mode -of compact=p=0:nk=1 "$v")
    case $v in
      *.webm) [[ $fmt == vp9\|yuv420p\|1 ]] || fail "$v is not VP9 with alpha: $fmt" ;;
      *.mov) [[ $fmt == prores\|yuva444p* ]] || fail "$v is not ProRes 4444 with alpha: $fmt" ;;
      *.apng) [[ $fmt == apng\|rgba ]] || fail "$v is not an RGBA animated PNG: $fmt" ;;
    esac
    # Decoded back (VP9's alpha by libvpx, which reads it), frame 3 is clear at its corner and
    # covered at the engine's middle, as the PNG frame is.
    local dec=(); [[ $v == *.webm ]] && dec=(-c:v libvpx-vp9)
    rm -f f.png
    ffmpeg -v error "${dec[@]}" -i "$v" -vf 'select=eq(n\,3)' -frames:v 1 -pix_fmt rgba f.png || fail "ffmpeg cannot decode $v"
    [[ $(convert f.png -format '%[fx:p{0,0}.a] %[fx:p{160,90}.a]' info:) == "0 1" ]] || fail "$v's alpha is not the frame's: $(convert f.png -format '%[fx:p{0,0}.a] %[fx:p{160,90}.a]' info:)"
  done
  # An opaque scene's .mov and .apng are opaque.
  "$K" render "$STUDIO" --out opaque --frames 0:2 --size 320x180 --video b.mov --video b.apng --quiet || fail "the opaque videos"
  [[ $(ffprobe -v error -show_entries stream=pix_fmt -of csv=p=0 b.mov) == yuv444p* ]] || fail "the opaque .mov has alpha"
  [[ $(ffprobe -v error -show_entries stream=pix_fmt -of csv=p=0 b.apng) == rgb24 ]] || fail "the opaque .apng has alpha"
}

def formats_without_alpha_are_refused_for_a_transparent_scene
formats_without_alpha_are_refused_for_a_transparent_scene() {
  run 64 "--video a.mp4: H.264 in MP4 holds no alpha, and the scene's background is transparent: write .webm \(VP9 with alpha\), .mov \(ProRes 4444\) or .apng" -- \
    "$K" render "$FIGURE" --out seq --transparent --video a.mp4
  run 64 "--video a.gif: a GIF .*holds no alpha" -- "$K" render "$FIGURE" --out seq --set 'canvas.background="transparent"' --video a.gif
  [[ ! -e seq && ! -e a.mp4 && ! -e a.gif ]] || fail "a refused render wrote something: $(ls)"
  run 64 "--video a.avi: kaiten writes .mp4 \(H.264\), .webm \(VP9\), .mov \(ProRes 4444\), .apng \(animated PNG\) or .gif" -- "$K" render "$FIGURE" --out seq --video a.avi
  run 1 "canvas.background must be \"#rrggbb\", \"transparent\" or \[r, g, b\], got \"clear\"" -- "$K" render "$FIGURE" --still x.png --set 'canvas.background="clear"'
  [[ ! -e x.png ]] || fail "a refused render wrote its PNG"
}

def a_scene_says_its_print_size
a_scene_says_its_print_size() {
  command -v identify >/dev/null || skip "ImageMagick's identify is not installed (apt-get install imagemagick)"
  "$K" render "$FIGURE" --still a.png --set 'canvas.print="80mm"' >/dev/null || fail "canvas.print 80mm"
  [[ $(identify -format '%wx%h %x %U' a.png) == "945x339 118.1"*" PixelsPerCentimeter" ]] || fail "80 mm at 300 dpi is not 945x339 at 118.11 a cm: $(identify -format '%wx%h %x %U' a.png)"
  "$K" render "$FIGURE" --still b.png --set 'canvas.print="8cm"' --set canvas.dpi=150 >/dev/null || fail "canvas.print 8cm at 150 dpi"
  [[ $(identify -format '%wx%h %x' b.png) == "472x170 59.06"* ]] || fail "8 cm at 150 dpi is not 472x170: $(identify -format '%wx%h %x' b.png)"
  # The command line goes first: --dpi changes the resolution, --scale the size (and no print is said).
  "$K" render "$FIGURE" --still c.png --set 'canvas.print="80mm"' --dpi 600 >/dev/null || fail "canvas.print with --dpi"
  [[ $(identify -format '%w %x' c.png) == "1890 236.2"* ]] || fail "--dpi 600 over canvas.print 80mm: $(identify -format '%w %x' c.png)"
  "$K" render "$FIGURE" --still d.png --set 'canvas.print="80mm"' --scale 0.5 >/dev/null || fail "canvas.print with --scale"
  [[ $(identify -format '%w' d.png) == 780 ]] && ! identify -verbose d.png | grep -q 'Resolution:' || fail "--scale did not size the canvas alone"
  run 1 "canvas.print: \"80\" is not a width with its unit, e.g. \"80mm\", \"8cm\" or \"3.15in\"" -- "$K" render "$FIGURE" --still x.png --set 'canvas.print="80"'
  run 1 "canvas.print: \"2000mm\" is wider than a metre" -- "$K" render "$FIGURE" --still x.png --set 'canvas.print="2000mm"'
  run 1 "--set canvas.dpi=150: canvas.dpi is the resolution canvas.print is printed at: give canvas.print too" -- "$K" render "$FIGURE" --still x.png --set canvas.dpi=150
  run 64 "canvas.print 1mm at 300 dpi is 12 pixels wide" -- "$K" render "$FIGURE" --still x.png --set 'canvas.print="1mm"'
  [[ ! -e x.png ]] || fail "a refused render wrote its PNG"
}

run_cases "$@"
