#!/usr/bin/env bash
# kaiten render --video: frames streamed to ffmpeg, one case a function. The cases that need
# the real ffmpeg are skipped (ctest: Skipped) without it; the rest run a fake one.
#   video.sh --list | video.sh KAITEN SOURCE_DIR WORK CASE
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/cases.sh"
if [[ ${1:-} != --list ]]; then
  K=$1 SRC=$2 WORK=$3 CASE=$4
  SCENE=$SRC/scenes/examples/euler-vs-slerp.toml
fi
small=(--size 780x280 --samples 1 --set timeline.frames=6 --quiet)

need_ffmpeg() {
  command -v ffmpeg >/dev/null && command -v ffprobe >/dev/null || skip "ffmpeg is not installed (apt-get install ffmpeg)"
}
# codec,width,height,frame rate,frames counted by decoding
probe() {
  ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=codec_name,width,height,r_frame_rate,nb_read_frames \
    -of csv=p=0 "$1"
}
# first_frame VIDEO PNG [FILTER]: its first frame, decoded to RGB
first_frame() { ffmpeg -nostdin -v error -y -i "$1" -frames:v 1 -vf "format=rgb24,${3:-null}" "$2" || fail "cannot decode $1"; }
# close REFERENCE IMAGE TOLERANCE PERCENT HARDFAIL: kaiten diff passes with these
close() {
  "$K" diff --fail "$3" --warn "$3" --failpercent "$4" --warnpercent "$4" --hardfail "$5" "$1" "$2" >diff.txt ||
    fail "$2 is not close to $1:"$'\n'"$(cat diff.txt)"
}
no_temporaries() { [[ -z $(find . -name '.kaiten-*') ]] || fail "temporaries left: $(find . -name '.kaiten-*')"; }

# The three formats: the frames, size and rate asked for, pixels close to the PNGs (4:2:0
# video is lossy; the GIF's one palette nearly exact), and the PNGs as without --video.
def formats
formats() {
  need_ffmpeg
  "$K" render "$SCENE" "${small[@]}" --out plain || fail "render without --video"
  for v in v.mp4 v.webm v.gif; do
    "$K" render "$SCENE" "${small[@]}" --out "seq-$v" --video "$v" || fail "render --video $v"
    for f in plain/*; do cmp -s "$f" "seq-$v/${f#plain/}" || fail "--video $v changed seq-$v/${f#plain/}"; done
  done
  [[ $(probe v.mp4) == h264,780,280,30/1,6 ]] || fail "v.mp4: $(probe v.mp4)"
  [[ $(probe v.webm) == vp9,780,280,30/1,6 ]] || fail "v.webm: $(probe v.webm)"
  [[ $(probe v.gif) == gif,780,280,*,6 ]] || fail "v.gif: $(probe v.gif)"  # its rate: below
  moov=$(grep -obUa moov v.mp4 | head -1 | cut -d: -f1) mdat=$(grep -obUa mdat v.mp4 | head -1 | cut -d: -f1)
  [[ -n $moov && -n $mdat ]] && ((moov < mdat)) || fail "v.mp4 is not +faststart: its index is not first"
  for v in v.mp4 v.webm; do
    [[ $(ffprobe -v error -show_entries stream=pix_fmt,color_space -of csv=p=0 "$v") == yuv420p,bt709 ]] || fail "$v is not tagged 4:2:0 BT.709"
  done
  # A GIF counts time in hundredths: 6 frames at 30 frames/s are 0.20 s, one hundredth a frame either way.
  duration=$(ffprobe -v error -show_entries format=duration -of csv=p=0 v.gif)
  awk -v d="$duration" 'BEGIN { exit !(d >= 0.14 && d <= 0.26) }' || fail "v.gif lasts $duration s, not 0.2"
  first_frame v.mp4 mp4.png; close plain/euler-vs-slerp_0000.png mp4.png 0.1 1 0.6
  first_frame v.webm webm.png; close plain/euler-vs-slerp_0000.png webm.png 0.1 1 0.6
  first_frame v.gif gif.png; close plain/euler-vs-slerp_0000.png gif.png 0.05 0.1 0.25  # a 256-colour palette: a rare colour may be off by a quarter
  ffmpeg -nostdin -v error -i v.mp4 -vf 'select=eq(n\,5),format=rgb24' -frames:v 1 mp4-5.png || fail "cannot decode frame 5"
  close plain/euler-vs-slerp_0005.png mp4-5.png 0.1 1 0.6  # the last frame is the last: in order
  no_temporaries
}

# Odd sides: H.264 4:2:0 needs even ones, so the mp4 gains a column and a row copied from
# the edge; VP9 and GIF keep the size.
def odd_sizes
odd_sizes() {
  need_ffmpeg
  local odd=(--size 781x281 --samples 1 --set timeline.frames=3 --quiet)
  "$K" render "$SCENE" "${odd[@]}" --out seq --video v.mp4 || fail "render --video v.mp4"
  "$K" render "$SCENE" "${odd[@]}" --out seq --video v.webm || fail "render --video v.webm"
  "$K" render "$SCENE" "${odd[@]}" --out seq --video v.gif || fail "render --video v.gif"
  [[ $(probe v.mp4) == h264,782,282,30/1,3 ]] || fail "v.mp4: $(probe v.mp4)"
  [[ $(probe v.webm) == vp9,781,281,30/1,3 ]] || fail "v.webm: $(probe v.webm)"
  [[ $(probe v.gif) == gif,781,281,*,3 ]] || fail "v.gif: $(probe v.gif)"
  first_frame v.mp4 mp4.png crop=781:281:0:0; close seq/euler-vs-slerp_0000.png mp4.png 0.1 1 0.6
  first_frame v.mp4 edge.png crop=1:282:780:0; first_frame v.mp4 pad.png crop=1:282:781:0
  close edge.png pad.png 0.1 5 0.6  # the padding repeats the edge: not a black line
  first_frame v.webm webm.png; close seq/euler-vs-slerp_0000.png webm.png 0.1 1 0.6
  first_frame v.gif gif.png; close seq/euler-vs-slerp_0000.png gif.png 0.05 0.1 0.25
  no_temporaries
}

# Refused before any work, with or without ffmpeg: a name that asks for no format, --still,
# and no ffmpeg on PATH (the package named).
def refused_names
refused_names() {
  mkdir empty-bin
  run 64 "--video v.avi: kaiten writes .mp4 \\(H.264\\), .webm \\(VP9\\), .mov \\(ProRes 4444\\), .apng \\(animated PNG\\) or .gif; the name's extension chooses" -- "$K" render "$SCENE" "${small[@]}" --out o1 --video v.avi
  run 64 "--video v: kaiten writes .mp4" -- "$K" render "$SCENE" "${small[@]}" --out o1 --video v
  run 64 "--video v.mp4.png: kaiten writes .mp4" -- "$K" render "$SCENE" "${small[@]}" --out o1 --video v.mp4.png
  run 64 "--still writes one PNG; --video encodes a sequence: give one" -- "$K" render "$SCENE" "${small[@]}" --still s.png --video v.mp4
  run 1 "--video needs ffmpeg, which is not on PATH: install the Debian package ffmpeg \\(apt-get install ffmpeg\\)" -- \
    env PATH="$PWD/empty-bin" "$K" render "$SCENE" "${small[@]}" --out o1 --video v.mp4
  run 64 "--video v.avi: kaiten writes" -- env PATH="$PWD/empty-bin" "$K" render "$SCENE" "${small[@]}" --out o1 --video v.avi
  [[ -z $(ls -A | grep -v empty-bin) ]] || fail "a refused render wrote something: $(ls -A)"
  env PATH="$PWD/empty-bin" "$K" render "$SCENE" "${small[@]}" --out o2 || fail "without --video, kaiten needs no PATH"
}

# Targets the writer refuses, as for every output: a folder, a FIFO (without hanging), a
# device, an input by another name, a link out of the folder, a frame of the same render.
def refused_targets
refused_targets() {
  need_ffmpeg
  mkdir folder.mp4; mkfifo fifo.webm
  printf '[timeline]\nframes = 3\n[canvas]\nsize = [64, 64]\nsamples = 1\n[[object]]\nname = "a"\nshape = "cube"\n' >scene.toml
  cp scene.toml scene.orig; ln scene.toml hard.mp4; ln -s scene.toml soft.gif
  ln -s /dev/null null.mp4
  mkdir inner; echo precious >outside.gif; ln -s ../outside.gif inner/out.gif
  local r=("$K" render scene.toml --quiet)
  run 64 "folder.mp4: is a folder; give the name of the file to write" -- "${r[@]}" --out o1 --video folder.mp4
  run 64 "fifo.webm: is a FIFO; kaiten writes only regular files" -- "${r[@]}" --out o1 --video fifo.webm
  run 64 "null.mp4: is a link to a character device" -- "${r[@]}" --out o1 --video null.mp4
  run 64 "hard.mp4: is an input of this command; kaiten never writes over a file it reads" -- "${r[@]}" --out o1 --video hard.mp4
  run 64 "soft.gif: is an input of this command" -- "${r[@]}" --out o1 --video soft.gif
  run 64 "inner/out.gif: is a link to .*outside.gif, which is outside the folder" -- "${r[@]}" --out o1 --video inner/out.gif
  run 64 "nowhere/v.mp4: the folder nowhere does not exist" -- "${r[@]}" --out o1 --video nowhere/v.mp4
  [[ ! -e o1 ]] || fail "a refused render made its folder"
  # A link to one of the render's own frames: written by this run, or kept by --resume.
  "${r[@]}" --out o2 || fail "render"
  ln -s scene_0002.png o2/frame.webm
  run 1 "are the same file" -- "${r[@]}" --out o2 --video o2/frame.webm
  run 1 "o2/frame.webm: is an input of this command" -- "${r[@]}" --out o2 --video o2/frame.webm --resume
  cmp -s scene.toml scene.orig || fail "the scene was written over"
  [[ -p fifo.webm && -d folder.mp4 && $(cat outside.gif) == precious ]] || fail "a refused target changed"
  no_temporaries
}

# A fake ffmpeg shows what kaiten hands it: the arguments, raw RGBA frames in order on
# stdin, and no descriptor but stdin, stdout (/dev/null), stderr and the temporary as 3.
def what_ffmpeg_gets
what_ffmpeg_gets() {
  mkdir bin
  cat >bin/ffmpeg <<'EOF'
#!/bin/sh
echo "$@" >args.txt
echo "$(readlink /proc/$$/fd/1)" >stdout.txt  # expanded before the redirection
ls -l /proc/self/fd >fds.txt  # what ls inherits (its stdout aside), and the folder it lists
cat >/proc/self/fd/3
EOF
  chmod +x bin/ffmpeg
  PATH="$PWD/bin:$PATH" "$K" render "$SCENE" "${small[@]}" --out seq --video v.mp4 || fail "render with the fake ffmpeg"
  [[ $(cat args.txt) == "-nostdin -hide_banner -loglevel error -y -f rawvideo -pix_fmt rgba -s 780x280 -framerate 30 -i pipe:0 "*" -c:v libx264 "*" -f mp4 file:/proc/self/fd/3" ]] ||
    fail "ffmpeg's arguments: $(cat args.txt)"
  local fds
  fds=$(sed -n 's/.* \([0-9]*\) -> \(.*\)/\1 \2/p' fds.txt | grep -v ' /proc/[0-9]*/fd$' |
        sed -e 's/ pipe:.*/ pipe/' -e 's| /memfd:ffmpeg stderr.*| memfd|' -e 's| .*/fds.txt$| fds.txt|' -e 's| .*/\.kaiten-[a-z0-9]\{8\}\.mp4$| temporary|')
  [[ $(cat stdout.txt) == /dev/null && $fds == $'0 pipe\n1 fds.txt\n2 memfd\n3 temporary' ]] ||
    fail "ffmpeg's descriptors are not just the pipe, /dev/null, its stderr and the temporary:"$'\n'"$(cat stdout.txt fds.txt)"
  [[ $(stat -c %s v.mp4) -eq $((6 * 780 * 280 * 4)) ]] || fail "v.mp4 is not 6 raw RGBA frames: $(stat -c %s v.mp4) bytes"
  if command -v ffmpeg >/dev/null; then  # the real one decodes the PNGs to compare: the same bytes, in order
    ffmpeg -nostdin -v error -i seq/euler-vs-slerp_%04d.png -f rawvideo -pix_fmt rgba frames.rgba || fail "decoding the PNGs"
    cmp -s frames.rgba v.mp4 || fail "the frames sent differ from the PNGs"
  fi
  no_temporaries
}

# ffmpeg failing, early (it stops reading: EPIPE, not a silent SIGPIPE death), at the end,
# or killed: one line with its last words, no video, no temporary; the PNGs are written.
def ffmpeg_fails
ffmpeg_fails() {
  mkdir early late killed
  printf '#!/bin/sh\nhead -c 1000 >/dev/null\necho "fake ffmpeg: the disk is on fire" >&2\nexit 1\n' >early/ffmpeg
  printf '#!/bin/sh\ncat >/dev/null\necho "fake ffmpeg: first line" >&2\necho "fake ffmpeg: cannot finish" >&2\nexit 3\n' >late/ffmpeg
  printf '#!/bin/sh\nhead -c 1000 >/dev/null\nkill -KILL $$\n' >killed/ffmpeg
  chmod +x early/ffmpeg late/ffmpeg killed/ffmpeg
  run 1 "v.mp4: ffmpeg stopped reading after [0-9]+ frames: ffmpeg exited with status 1: fake ffmpeg: the disk is on fire; no video was written" -- \
    env PATH="$PWD/early:$PATH" "$K" render "$SCENE" "${small[@]}" --out o1 --video v.mp4
  run 1 "v.gif: ffmpeg exited with status 3: fake ffmpeg: first line; fake ffmpeg: cannot finish; no video was written" -- \
    env PATH="$PWD/late:$PATH" "$K" render "$SCENE" "${small[@]}" --out o2 --video v.gif
  run 1 "v.webm: ffmpeg stopped reading after [0-9]+ frames: ffmpeg was ended by signal 9 \\(Killed\\): it printed nothing; no video was written" -- \
    env PATH="$PWD/killed:$PATH" "$K" render "$SCENE" "${small[@]}" --out o3 --video v.webm
  [[ ! -e v.mp4 && ! -e v.gif && ! -e v.webm ]] || fail "a failed ffmpeg left a video"
  [[ $(ls o2/*_*.png | wc -l) -eq 6 && -s o2/manifest.json && -s o2/sheet.png ]] || fail "a video failing at the end cost the frames"
  no_temporaries
}

# Killed mid-video (SIGTERM, SIGINT): no temporary and no video, even after ffmpeg, left
# reading end of file, has finished; --resume --video then makes the whole video, the same
# as an uninterrupted render's. The render is killed while a stand-in holds the real ffmpeg
# back, the video's temporary there for certain; it resumes a folder with frames done.
def killed_mid_video
killed_mid_video() {
  need_ffmpeg
  local real; real=$(command -v ffmpeg)
  local big=(--size 1170x420 --samples 1 --set timeline.frames=24)  # a frame of 1.9 MB: more than a pipe holds
  "$K" render "$SCENE" "${big[@]}" --quiet --out full --video full.mp4 || fail "full render"
  for sig in TERM INT; do
    "$K" render "$SCENE" "${big[@]}" --quiet --frames 0:8 --out "k-$sig" || fail "the first 8 frames"
    hold_ffmpeg "$PWD/hold-$sig" "$real"
    set -m  # job control: a background job of a script otherwise starts with SIGINT ignored
    PATH="$PWD/hold-$sig:$PATH" "$K" render "$SCENE" "${big[@]}" --quiet --resume --out "k-$sig" --video "k-$sig.mp4" &
    pid=$!
    set +m
    wait_held "hold-$sig" $pid
    [[ -n $(find . -maxdepth 1 -name '.kaiten-*.mp4') ]] || fail "no temporary video during the render: the kill tests nothing"
    kill -$sig $pid
    wait $pid; rc=$?
    [[ $rc -gt 128 ]] || fail "kaiten exited $rc after SIG$sig, not by the signal"
    no_temporaries  # kaiten removed its own, ffmpeg still held
    release_ffmpeg "hold-$sig"
    wait_gone "$(cat "hold-$sig/held")" || fail "ffmpeg still runs 120 s after SIG$sig: it never saw the end of its input"
    no_temporaries
    [[ ! -e k-$sig.mp4 ]] || fail "a partial video after SIG$sig"
  done
  out=$("$K" render "$SCENE" "${big[@]}" --out k-TERM --video resumed.mp4 --resume 2>/dev/null) || fail "resume"
  [[ $out == *"resumed: 8 frames were done already"* ]] || fail "the resumed render did not keep the 8 frames done: $out"
  [[ $(probe resumed.mp4) == h264,1170,420,30/1,24 ]] || fail "resumed.mp4: $(probe resumed.mp4)"
  cmp -s full.mp4 resumed.mp4 || fail "the resumed video differs from the uninterrupted one"
  no_temporaries
}

# Videos that play at their rate (issue 22): a GIF counts time in hundredths of a second and
# players show a frame of under 2 for 10, so at 60 frames/s ffmpeg's alternate 1/2 delays
# played a 2 s animation in 5.6 s. Above 50 frames/s the GIF is thinned evenly to 50, the
# first and the last frame kept, and says so; at 30 every delay is 3 or 4 and the whole is
# exact. Several --video outputs come from one pass of frames, each as long as the timeline
# (frames/fps: duration 2 at 60 frames/s is 121 frames, t = 0 and 1 both shown, 2.017 s).
def rates
rates() {
  need_ffmpeg
  local -a at60=(--size 480x270 --samples 1 --set timeline.fps=60 --set timeline.duration=2)
  "$K" render "$SCENE" "${at60[@]}" --quiet --out plain || fail "render without --video"
  out=$("$K" render "$SCENE" "${at60[@]}" --out seq --video v.gif --video v.mp4 --video v.webm 2>err.txt) || fail "three videos:"$'\n'"$(cat err.txt)"
  for f in plain/*; do cmp -s "$f" "seq/${f#plain/}" || fail "--video changed seq/${f#plain/}"; done
  [[ $(grep -c '^rendered 121 frames' <<<"$out") -eq 1 ]] || fail "not one pass of 121 frames:"$'\n'"$out"
  [[ $out == *"wrote v.gif (101 frames, 480x270 at 50 frames/s, 2.020 s)"* && $out == *"wrote v.mp4 (121 frames, 480x270 at 60 frames/s, 2.017 s)"* &&
     $out == *"wrote v.webm (121 frames, 480x270 at 60 frames/s, 2.017 s)"* ]] || fail "the videos are not said as written:"$'\n'"$out"
  grep -q "^kaiten: v.gif plays at 50 frames/s, not 60: a GIF counts time in hundredths of a second and players show a frame of under 2 for 10, so it holds 101 of the 121 frames, evenly spread" err.txt ||
    fail "the thinned GIF is not said:"$'\n'"$(cat err.txt)"
  delays=$(ffprobe -v error -select_streams v:0 -show_entries packet=duration -of csv=p=0 v.gif | sort -u | tr '\n' ' ')
  [[ $delays == "2 " ]] || fail "v.gif's delays are not all 2 hundredths: $delays"
  for v in v.gif v.mp4 v.webm; do  # within one frame (1/60 s) of the timeline's 121/60 s
    d=$(ffprobe -v error -show_entries format=duration -of csv=p=0 "$v")
    awk -v d="$d" 'BEGIN { exit !(d > 2.017 - 1/60 && d < 2.017 + 1/60) }' || fail "$v lasts $d s, not 2.017"
  done
  [[ $(probe v.mp4) == h264,480,270,60/1,121 && $(probe v.webm) == vp9,480,270,60/1,121 && $(probe v.gif) == gif,480,270,*,101 ]] ||
    fail "frames: $(probe v.mp4) / $(probe v.webm) / $(probe v.gif)"
  # The first and the last frame are kept; the GIF's frame 5 is the timeline's frame 6 (5 x 1.2).
  first_frame v.gif g0.png; close plain/euler-vs-slerp_0000.png g0.png 0.05 0.1 0.25
  for pair in 5:0006 100:0120; do
    ffmpeg -nostdin -v error -i v.gif -vf "select=eq(n\,${pair%%:*}),format=rgb24" -frames:v 1 "g${pair%%:*}.png" || fail "cannot decode GIF frame ${pair%%:*}"
    close "plain/euler-vs-slerp_${pair#*:}.png" "g${pair%%:*}.png" 0.05 0.1 0.3  # keys and bold words add rare colours: one may be off by 0.26
  done
  # 30 frames/s: every frame kept, delays of 3 and 4 hundredths, exact on average.
  "$K" render "$SCENE" --size 480x270 --samples 1 --set timeline.frames=31 --quiet --out s30 --video v30.gif 2>err.txt || fail "30 frames/s"
  [[ ! -s err.txt ]] || fail "a GIF at 30 frames/s said something:"$'\n'"$(cat err.txt)"
  delays=$(ffprobe -v error -select_streams v:0 -show_entries packet=duration -of csv=p=0 v30.gif | sort -u | tr '\n' ' ')
  [[ $delays == "3 4 " ]] || fail "v30.gif's delays: $delays"
  d=$(ffprobe -v error -show_entries format=duration -of csv=p=0 v30.gif)
  awk -v d="$d" 'BEGIN { exit !(d > 31 / 30 - 0.01 && d < 31 / 30 + 0.01) }' || fail "v30.gif lasts $d s, not 1.033"
  run 64 "--video ./v2.mp4 is given twice: each --video names another file" -- "$K" render "$SCENE" "${small[@]}" --out o --video v2.mp4 --video ./v2.mp4
  [[ ! -e o && ! -e v2.mp4 ]] || fail "the refused render wrote something"
  no_temporaries
}

run_cases "$@"
