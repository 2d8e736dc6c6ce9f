#!/usr/bin/env bash
# The hostile-input table (issue 8): what a hostile or careless user does to kaiten's
# commands, one case a function, each run in a scratch folder of its own. A case passes
# only when kaiten refuses (or handles) the input with one clear line and a non-zero
# exit, and every file it must not touch is byte-for-byte as before.
#
#   hostile.sh --list                     the case names (ctest registers one test each)
#   hostile.sh KAITEN DATA WORK CASE      run one case; DATA is tests/data, WORK a scratch root
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/cases.sh"

if [[ ${1:-} != --list ]]; then
  K=$1 DATA=$2 WORK=$3 CASE=$4
  D=$DATA/diff H=$DATA/hostile M=$DATA/mesh
fi

same() { cmp -s "$1" "$2" || fail "$1 changed"; }
no_temporaries() {
  local left
  left=$(find "${1:-.}" -name '.kaiten-*' 2>/dev/null)
  [[ -z $left ]] || fail "temporaries left behind: $left"
}
setup() {
  cp "$D/base.png" A.png; cp "$D/offset.png" B.png; cp "$D/onepixel.png" M.png
  cp A.png A.orig; cp B.png B.orig; cp M.png M.orig
}

# 1. Devices, FIFOs and links at an output path are refused, never replaced.
def device_outputs
device_outputs() {
  setup
  ln -s /dev/null null.png
  mkfifo fifo.png
  run 64 "null.png: is a link to a character device" -- "$K" sheet marks -o null.png
  run 64 "fifo.png: is a FIFO" -- "$K" sheet marks -o fifo.png
  run 64 "null.png: is a link to a character device" -- "$K" bench --mesh "$M/tetra.obj" --size 32x32 --frames 1 --output null.png
  run 64 "fifo.png: is a FIFO" -- "$K" bench --mesh "$M/tetra.obj" --size 32x32 --frames 1 --output fifo.png
  run 4 "null.png: is a link to a character device" -- "$K" diff --heatmap null.png A.png B.png
  run 4 "fifo.png: is a FIFO" -- "$K" diff -o fifo.png A.png B.png
  [[ -L null.png && -c /dev/null && -p fifo.png ]] || fail "a device, link or FIFO was replaced"
  if [[ $(id -u) -eq 0 ]]; then  # a real device node, as the issue found it
    mknod dev.png c 1 3
    run 64 "dev.png: is a character device" -- "$K" sheet marks -o dev.png
    [[ -c dev.png ]] || fail "the device node was replaced"
  fi
  no_temporaries
}

# 2. An input is never overwritten; two outputs never name one file.
def inputs_never_overwritten
inputs_never_overwritten() {
  setup
  ln A.png hard.png
  ln -s A.png soft.png
  run 4 "A.png: is an input of this command" -- "$K" diff A.png B.png -o A.png
  run 4 "A.png: is an input of this command" -- "$K" diff A.png B.png --heatmap A.png
  run 4 "B.png: is an input of this command" -- "$K" diff A.png B.png -o B.png
  run 4 "M.png: is an input of this command" -- "$K" diff --mask M.png A.png B.png -o M.png
  run 4 "hard.png: is an input of this command" -- "$K" diff A.png B.png -o hard.png
  run 4 "soft.png: is an input of this command" -- "$K" diff A.png B.png --heatmap soft.png
  run 4 "named twice as an output" -- "$K" diff A.png B.png -o same.png --heatmap same.png
  # The report of verify never lands on a golden, through a link or as a hard link (found
  # by a hostile helper: golden/report.html -> a.png once turned a golden into HTML).
  mkdir -p golden renders rep; cp A.png golden/a.png; cp A.png renders/a.png; cp A.png golden.orig
  ln -s a.png golden/report.html; ln golden/a.png rep/hard.html
  run 64 "--report golden/report.html is inside the golden folder golden" -- "$K" verify --golden golden renders --report golden/report.html
  run 4 "rep/hard.html: is an input of this command" -- "$K" verify --golden golden renders --report rep/hard.html
  run 64 "--report golden/report.html is inside the golden folder golden" -- "$K" verify --golden golden renders --update --report golden/report.html
  ln -s ../golden/a.png rep/soft.html
  run 4 "rep/soft.html: is a link to .*golden/a.png, which is outside the folder" -- "$K" verify --golden golden renders --update --report rep/soft.html
  same golden/a.png golden.orig
  # A single dash and a word is not -h and more: it is an unknown option, not help with exit 0.
  run 64 "unknown option '-heatmap' \\(kaiten's options take two dashes: --heatmap\\)" -- "$K" diff A.png B.png -heatmap h.png
  run 64 "unknown option '-hq'" -- "$K" bench --mesh absent.obj -hq
  run 4 "are the same file" -- "$K" diff A.png B.png -o same.png --heatmap ./same.png
  cp "$M/tetra.obj" mesh.png; cp mesh.png mesh.orig
  run 64 "mesh.png: is an input of this command" -- "$K" bench --mesh mesh.png --size 32x32 --frames 1 --output mesh.png
  same mesh.png mesh.orig
  same A.png A.orig; same B.png B.orig; same M.png M.orig
  [[ ! -e same.png ]] || fail "same.png was written"
  no_temporaries
}

# 3. verify --update never copies an unreadable render over a golden, and exits non-zero.
def update_needs_a_decoded_render
update_needs_a_decoded_render() {
  mkdir -p golden renders
  cp "$D/base.png" golden/a.png; cp "$D/base.png" golden/b.png; cp golden/a.png a.orig
  : >renders/a.png                          # 0 bytes
  cp "$D/notpng.png" renders/b.png          # not an image
  cp "$D/truncated.png" renders/c.png       # no golden yet, and cannot be read
  run 2 "" -- "$K" verify --golden golden renders --update
  out=$("$K" verify --golden golden renders --update 2>&1)
  [[ $out == *"error  a.png  the render cannot be read"*"is empty"* ]] || fail "no error for the empty render:"$'\n'"$out"
  [[ $out == *"error  c.png"* ]] || fail "no error for the truncated new render:"$'\n'"$out"
  same golden/a.png a.orig; same golden/b.png a.orig
  [[ ! -e golden/c.png ]] || fail "an unreadable render became a golden"
  no_temporaries
}

# A render whose name says PNG over another format's bytes (OpenEXR, PNM) is refused, never
# copied as a ".png" golden no PNG reader opens; a golden folder made for goldens none of which
# could be written is not left.
def update_refuses_a_name_that_lies
update_refuses_a_name_that_lies() {
  "$K" diff "$D/base.png" "$D/offset.png" -o d.exr >/dev/null; [[ -s d.exr ]] || fail "no OpenEXR image"
  mkdir renders && cp d.exr renders/e.png && printf 'P2\n1 1\n255\n7\n' >renders/p.png && cp d.exr renders/t.tga
  run 4 "^kaiten: error: renders/e\.png: its name says PNG, but it holds OpenEXR data; name it \.exr$" -- "$K" diff renders/e.png renders/e.png
  out=$("$K" verify --golden golden renders --update 2>&1) && fail "verify --update accepted renders whose names lie"
  [[ $out == *"error  e.png  the render cannot be read: renders/e.png: its name says PNG, but it holds OpenEXR data; name it .exr"* ]] ||
    fail "the OpenEXR render named .png is not said:"$'\n'"$out"
  [[ $out == *"error  p.png"*"holds PNM data"* ]] || fail "the PNM render named .png is not said:"$'\n'"$out"
  [[ $out == *"error  t.tga"*"its name says Targa, but it holds OpenEXR data"* ]] || fail "the OpenEXR render named .tga is not said:"$'\n'"$out"
  [[ ! -e golden ]] || fail "a golden folder was left with nothing written in it: $(ls -A golden)"
}

# 4. verify --update writes only inside the golden folder: links in the renders or the
# goldens cannot lead it out.
def update_stays_in_the_golden_folder
update_stays_in_the_golden_folder() {
  mkdir -p work/golden work/renders other outside
  cp "$D/offset.png" other/l.png
  ln -s ../../other work/renders/linked          # a folder link among the renders
  cp "$D/base.png" outside/g.png; cp outside/g.png g.orig
  ln -s ../../outside/g.png work/golden/g.png    # a golden that is a link out
  cp "$D/offset.png" work/renders/g.png
  run 4 "work/golden/g.png: is a link to .*outside/g.png, which is outside the folder .*nothing was written" -- \
    "$K" verify --golden work/golden work/renders --update
  same outside/g.png g.orig
  rm work/golden/g.png work/renders/g.png
  ln -s ../../nowhere/newdir work/golden/sub; mkdir -p work/renders/sub; cp "$D/base.png" work/renders/sub/x.png
  run 4 "work/golden/sub is a link to a missing folder.*nothing was written" -- "$K" verify --golden work/golden work/renders --update
  [[ ! -e nowhere ]] || fail "a folder was made through a dangling link"
  rm -r work/golden/sub work/renders/sub
  run 2 "nothing to compare" -- "$K" verify --golden work/golden work/renders --update  # the link is not followed: no renders
  [[ -z $(find . -path ./work -prune -o -newer g.orig -name '*.png' -print | grep -v '^./other/l.png$') ]] ||
    fail "a file was written outside the golden folder: $(find . -newer g.orig -name '*.png')"
  [[ ! -e work/golden/linked ]] || fail "the folder link was followed into the goldens"
  no_temporaries
}

# 5. SIGINT, SIGTERM and SIGHUP at any moment leave no temporary, and the target is
# either untouched or complete. The write itself is caught in the act: the signal is sent
# the moment a temporary appears.
def signals_leave_nothing
signals_leave_nothing() {
  set -m  # job control: a background job of a script otherwise starts with SIGINT ignored (so SIGINT tested nothing)
  "$K" bench --mesh "$M/tetra.obj" --size 2048x2048 --frames 1 --no-encode --output big-a.png >/dev/null || fail "setup"
  "$K" bench --mesh "$M/tetra.obj" --size 2048x2048 --frames 2 --no-encode --output big-b.png >/dev/null || fail "setup"
  "$K" diff big-a.png big-b.png -o whole.bmp >/dev/null
  local caught=0
  for sig in INT TERM HUP; do
    # Caught in the write: a 16 MiB uncompressed difference image; the signal goes the
    # moment its temporary appears.
    "$K" diff big-a.png big-b.png -o diff.bmp >/dev/null 2>&1 &
    pid=$!
    for ((i = 0; i < 20000; i++)); do
      [[ -n $(find . -maxdepth 1 -name '.kaiten-*' -print -quit) ]] && { caught=$((caught + 1)); break; }
      kill -0 $pid 2>/dev/null || break
    done
    kill -$sig $pid 2>/dev/null
    wait $pid 2>/dev/null
    no_temporaries
    if [[ -e diff.bmp ]]; then  # the rename won the race: then the file is whole
      cmp -s diff.bmp whole.bmp || fail "a partial diff.bmp after SIG$sig"
      rm diff.bmp
    fi
    # And at moments spread over the whole run.
    for delay in 0.01 0.1 0.25 0.4 0.55 0.7; do
      "$K" diff big-a.png big-b.png -o diff.bmp --heatmap heat.png >/dev/null 2>&1 &
      pid=$!
      sleep $delay
      kill -$sig $pid 2>/dev/null
      wait $pid 2>/dev/null
      no_temporaries
      rm -f diff.bmp heat.png
    done
  done
  # Every other command that writes, at moments spread over its run.
  mkdir -p renders golden
  cp big-a.png renders/a.png; cp big-b.png renders/b.png; cp big-a.png renders/c.png
  local commands=("sheet marks -o sheet.png" "verify --golden golden renders --update --report report"
                  "bench --mesh $M/tetra.obj --size 2048x2048 --frames 3 --output bench.png")
  for command in "${commands[@]}"; do
    for delay in 0.02 0.1 0.2 0.35; do
      # shellcheck disable=SC2086
      "$K" $command >/dev/null 2>&1 &
      pid=$!
      sleep $delay
      kill -INT $pid 2>/dev/null
      wait $pid 2>/dev/null
      no_temporaries
      rm -rf sheet.png bench.png report golden/*
    done
  done
  # A file larger than `ulimit -f` (SIGXFSZ) and SIGQUIT, SIGPIPE: no temporary either.
  (ulimit -f 2000; "$K" diff big-a.png big-b.png -o diff.bmp >/dev/null 2>&1)
  no_temporaries
  [[ ! -e diff.bmp ]] || fail "a partial diff.bmp past ulimit -f"
  for sig in QUIT PIPE USR1; do
    "$K" diff big-a.png big-b.png -o diff.bmp >/dev/null 2>&1 &
    pid=$!
    for ((i = 0; i < 20000; i++)); do
      [[ -n $(find . -maxdepth 1 -name '.kaiten-*' -print -quit) ]] && break
      kill -0 $pid 2>/dev/null || break
    done
    kill -$sig $pid 2>/dev/null
    wait $pid 2>/dev/null
    no_temporaries
    rm -f diff.bmp core core.*
  done
  echo "diff: signals sent while a temporary existed: $caught of 3 (a race the machine's speed decides)"
  # And for certain: a render held by a stand-in ffmpeg while its frames' folder and its
  # video's temporary exist, then each signal.
  printf '[timeline]\nframes = 8\n[canvas]\nsize = [640, 480]\nsamples = 1\n[[object]]\nname = "a"\nshape = "cube"\n' >held.toml
  for sig in INT TERM HUP; do
    hold_ffmpeg "$PWD/hold-$sig"
    PATH="$PWD/hold-$sig:$PATH" "$K" render held.toml --quiet --out "r-$sig" --video "r-$sig.mp4" &  # job control is on
    pid=$!
    wait_held "hold-$sig" $pid
    [[ -n $(find . -maxdepth 1 -name '.kaiten-*.mp4') ]] || fail "no temporary video while the render is held"
    kill -$sig $pid
    wait $pid; rc=$?
    [[ $rc -gt 128 ]] || fail "kaiten render exited $rc after SIG$sig, not by the signal"
    no_temporaries
    release_ffmpeg "hold-$sig"
    [[ ! -e r-$sig.mp4 ]] || fail "a video after SIG$sig"
  done
}

# 6. Two renders for one golden are an error, and nothing is written.
def two_renders_one_golden
two_renders_one_golden() {
  mkdir -p g r1 r2
  cp "$D/base.png" r1/a.png; cp "$D/offset.png" r2/a.png
  run 64 "r1/a.png and .*r2/a.png both stand for the golden a.png" -- "$K" verify --golden g r1/a.png r2/a.png --update
  mkdir -p f1/sub f2/sub; cp "$D/base.png" f1/sub/x.png; cp "$D/offset.png" f2/sub/x.png
  run 64 "both stand for the golden sub/x.png" -- "$K" verify --golden g f1 f2 --update
  [[ -z $(ls -A g) ]] || fail "a golden was written"
}

# 7. Names up to the 255-byte limit work: the temporary's name is short.
def long_names
long_names() {
  local name
  for n in 245 251 255; do
    name=$(printf 'n%.0s' $(seq 1 $((n - 4)))).png
    run 0 "" -- "$K" sheet labels -o "$name"
    [[ -s $name ]] || fail "no file of a $n-byte name"
  done
  no_temporaries
}

# 8. NaN and infinity are failures, unless both images hold the same value.
def non_finite_values_fail
non_finite_values_fail() {
  expect() {
    local want=$1 text=$2; shift 2
    local out rc
    out=$("$K" diff "$@" 2>&1); rc=$?
    [[ $rc -eq $want ]] || fail "exit $rc, expected $want: diff $*"$'\n'"$out"
    [[ $out == *"$text"* ]] || fail "no '$text': diff $*"$'\n'"$out"
  }
  expect 2 "FAILURE by non-finite values: 1 pixels" "$H/finite.pfm" "$H/inf.pfm"
  expect 2 "FAILURE by non-finite values: 1 pixels" "$H/finite.pfm" "$H/nan.pfm"
  expect 2 "FAILURE by non-finite values: 16 pixels" --hardfail 0.1 "$H/finite.pfm" "$H/allnan.pfm"
  expect 2 "FAILURE by non-finite values: 16 pixels" --failpercent 100 --allowfailures 100 --warnpercent 100 "$H/allnan.pfm" "$H/finite.pfm"
  expect 2 "FAILURE by non-finite values: 2 pixels" --aa --shift 2 "$H/inf.pfm" "$H/nan.pfm"
  expect 0 "PASS" "$H/allnan.pfm" "$H/allnan.pfm"
  expect 0 "PASS" "$H/inf.pfm" "$H/inf.pfm"
  expect 2 '"nonfinite_pixels": 1' --json "$H/finite.pfm" "$H/inf.pfm"
}

# 9. Negative and overflowing counts are errors, not 1.8e19.
def counts_do_not_wrap
counts_do_not_wrap() {
  run 64 "--allowfailures: '-1' is not a whole number" -- "$K" diff --allowfailures -1 "$D/base.png" "$D/offset.png"
  run 64 "--allowfailures: 18446744073709551616 is out of range" -- "$K" diff --allowfailures 18446744073709551616 "$D/base.png" "$D/offset.png"
  run 64 "--allowfailures: 18446744073709551615 is out of range" -- "$K" diff --allowfailures 18446744073709551615 "$D/base.png" "$D/offset.png"
  run 64 "--threads: '-2' is not a whole number" -- "$K" diff --threads -2 "$D/base.png" "$D/offset.png"
  run 64 "--frames: '1e3' is not a whole number" -- "$K" bench --mesh "$M/tetra.obj" --frames 1e3
  run 64 "--samples: '4.0' is not a whole number" -- "$K" bench --mesh "$M/tetra.obj" --samples 4.0
  run 64 "--samples: 0 is out of range" -- "$K" quat slerp x:0 x:90 --samples 0
}

# 10. Decompression bombs and huge declared sizes are refused before allocating.
def image_bombs
image_bombs() {
  run 4 "bomb.png: declares 16384x16384 = 268435456 pixels, more than the limit of 67108864" -- "$K" diff "$H/bomb.png" "$H/bomb.png"
  run 4 "bomb.png: declares 16384x16384 pixels .* but holds 68 bytes, more than deflate can compress" -- \
    "$K" diff --max-pixels 300000000 "$H/bomb.png" "$H/bomb.png"
  run 4 "declares 16x16 = 256 pixels, more than the limit of 100" -- "$K" diff --max-pixels 100 "$D/base.png" "$D/base.png"
  run 64 "--max-pixels: 0 is out of range" -- "$K" diff --max-pixels 0 "$D/base.png" "$D/base.png"
  # An OpenEXR header attribute declaring 2 GB in a 263-byte file (found by fuzz_image):
  # OpenEXR would allocate it before noticing; kaiten walks the header first.
  run 4 "attribute-bomb.exr: is not an OpenEXR file kaiten reads: attribute 'channelcapDate' \(at byte [0-9]*\) declares 1996488723 bytes" -- \
    "$K" diff "$H/attribute-bomb.exr" "$H/attribute-bomb.exr"
  local kb
  run 0 "" -- "$K" diff "$H/onebit.png" "$H/onebit.png"  # 624:1 at 1 bit a pixel is a real PNG, not a bomb
  for bomb in bomb.png attribute-bomb.exr; do
    kb=$( { /usr/bin/time -f '%M' "$K" diff --max-pixels 300000000 "$H/$bomb" "$H/$bomb" >/dev/null 2>/dev/null; } 2>&1 | tail -1)
    [[ -z $kb || $kb -lt 400000 ]] || fail "refusing $bomb took $kb KB"
  done
}

# 11. Inputs that are not regular files are refused, without hanging or growing.
def inputs_must_be_files
inputs_must_be_files() {
  mkfifo pipe.obj pipe.png
  mkdir folder
  run 1 "/dev/zero: is a character device, not a mesh file" -- "$K" bench --mesh /dev/zero --frames 1
  run 1 "pipe.obj: is a FIFO, not a mesh file" -- "$K" bench --mesh pipe.obj --frames 1
  run 1 "folder/: is a folder, not a mesh file" -- "$K" bench --mesh folder/ --frames 1
  run 4 "pipe.png: is a FIFO, not an image file" -- "$K" diff pipe.png "$D/base.png"
  run 4 "/dev/null: is a character device, not an image file" -- "$K" diff /dev/null "$D/base.png"
  run 4 "folder: is a folder, not an image file" -- "$K" diff folder "$D/base.png"
  run 4 "--mask folder: is a folder" -- "$K" diff --mask folder "$D/base.png" "$D/base.png"
  run 64 "'/dev/null' is a character device, not an image or a folder" -- "$K" verify --golden folder /dev/null
  run 64 "--golden 'pipe.png' is a FIFO, not a folder of goldens or one golden image" -- "$K" verify --golden pipe.png "$D/base.png"
  run 64 "base.png is both the render and the golden: one file proves nothing" -- "$K" verify --golden "$D/base.png" "$D/base.png"
}

# 12. Folders and empty values as outputs and flags: said, not taken as 0 or "none".
def empty_values_and_folders
empty_values_and_folders() {
  mkdir dir
  run 4 "\\.: names a folder" -- "$K" diff -o . "$D/base.png" "$D/offset.png"
  run 4 "\\.: names a folder" -- "$K" diff --heatmap . "$D/base.png" "$D/offset.png"
  run 4 "dir: is a folder" -- "$K" diff --heatmap dir "$D/base.png" "$D/offset.png"
  run 64 "dir/: names a folder" -- "$K" bench --mesh "$M/tetra.obj" --frames 1 --output dir/
  run 64 "dir/: names a folder" -- "$K" sheet marks -o dir/
  for flag in -o --heatmap --fail --threads --mask --allowfailures --max-pixels; do
    run 64 "^kaiten: error: $flag: the value is empty" -- "$K" diff $flag '' "$D/base.png" "$D/offset.png"
  done
  run 64 "--fail: the value is empty" -- "$K" diff --fail= "$D/base.png" "$D/offset.png"
  run 64 "--t: the value is empty" -- "$K" quat slerp x:0 x:90 --t ''
  run 64 "--output: the value is empty" -- "$K" bench --mesh "$M/tetra.obj" --output ''
  run 64 "argument 2 is empty" -- "$K" diff '' "$D/base.png"
  no_temporaries
}

# 13-14. Mesh files: what is wrong, on which line, in kaiten's words.
def obj_messages
obj_messages() {
  printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//5\n' >normal.obj
  printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/4\n' >uv.obj
  printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/ 2// 3///\n' >slashes.obj
  printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 1 2 3\n' >mixed.obj
  printf 'f -1 -2 -3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n' >backwards.obj
  run 1 "normal.obj:5: face index 5 refers to a normal that does not exist \\(there are 1\\)" -- "$K" bench --mesh normal.obj --frames 1
  run 1 "uv.obj:5: face index 4 refers to a texture coordinate that does not exist" -- "$K" bench --mesh uv.obj --frames 1
  run 1 "slashes.obj:4: '1/' is not a face corner" -- "$K" bench --mesh slashes.obj --frames 1
  run 1 "mixed.obj:6: corner '1' has no normal but the face on line 5 has one" -- "$K" bench --mesh mixed.obj --frames 1
  run 1 "backwards.obj:1: face index -1 refers to a vertex that does not exist \\(there are 0 before this line\\)" -- \
    "$K" bench --mesh backwards.obj --frames 1
  for f in normal uv slashes mixed backwards; do
    "$K" bench --mesh $f.obj --frames 1 2>&1 | grep -q "tinyobjloader" && fail "$f.obj: tinyobjloader's words reached the user"
  done
  return 0
}

# 15. Outputs written as PNG must be named .png; diff -o writes the format its name asks.
def output_formats
output_formats() {
  run 64 "x.jpg: kaiten writes this image as PNG; name the file .png" -- "$K" bench --mesh "$M/tetra.obj" --frames 1 --output x.jpg
  run 64 "x.exr: kaiten writes this image as PNG" -- "$K" sheet marks -o x.exr
  run 64 "noext: kaiten writes this image as PNG" -- "$K" sheet marks -o noext
  run 4 "h.jpg: kaiten writes this image as PNG" -- "$K" diff --heatmap h.jpg "$D/base.png" "$D/offset.png"
  run 4 "d.nope: kaiten writes images in the formats it reads \\(.png, .exr, .tif, .jpg, .ppm, .pgm, .bmp, .hdr, .webp, .dpx, .tga\\)" -- \
    "$K" diff -o d.nope "$D/base.png" "$D/offset.png"
  # OpenImageIO writes these, but as 0 bytes (.jp2, said to succeed) or as files kaiten cannot read.
  for e in jp2 j2k gif iff pfm; do  # (OpenImageIO 2.4 reads PFM, and writes none)
    run 4 "d.$e: kaiten writes images in the formats it reads" -- "$K" diff -o d.$e "$D/base.png" "$D/offset.png"
    [[ ! -e d.$e ]] || fail "d.$e was written"
  done
  run 2 "" -- "$K" diff -o d.exr "$D/base.png" "$D/offset.png"
  run 2 "" -- "$K" diff -o d.tif "$D/base.png" "$D/offset.png"
  [[ $(head -c 4 d.exr | od -An -tx1 | tr -d ' ') == 762f3101 ]] || fail "d.exr is not OpenEXR"
  [[ $(head -c 2 d.tif) == II || $(head -c 2 d.tif) == MM ]] || fail "d.tif is not TIFF"
  [[ ! -e x.jpg && ! -e x.exr && ! -e noext && ! -e h.jpg ]] || fail "a refused output was written"
}

# PNM headers OpenImageIO 2.4 read wrongly: maxval 0 as white, a PFM's scale 0 as black, a
# maxval past 65535 taken; a file cut short, with no reason from OpenImageIO, says so.
def pnm_headers
pnm_headers() {
  printf 'P5\n1 1\n0\n\x07' >max0.pgm
  run 4 "^kaiten: error: max0\.pgm: is not a PNM file kaiten reads: maxval 0 \\(PNM allows 1 to 65535\\)$" -- "$K" diff max0.pgm max0.pgm
  printf 'P2\n1 1\n70000\n7\n' >big.pgm
  run 4 "big\.pgm: is not a PNM file kaiten reads: maxval 70000" -- "$K" diff big.pgm big.pgm
  printf 'Pf\n1 1\n0\n\x00\x00\x00\x3f' >s0.pfm
  run 4 "s0\.pfm: is not a PNM file kaiten reads: scale 0" -- "$K" diff s0.pfm s0.pfm
  printf 'P5\n4 4\n255\n\x07' >cut.pgm
  run 4 "^kaiten: error: cut\.pgm: cannot read image: OpenImageIO gives no reason \\(the file is damaged or cut short\\)$" -- "$K" diff cut.pgm cut.pgm
  printf 'P2\n1 1\n255\n7\n' >ok.pgm
  run 0 "" -- "$K" diff ok.pgm ok.pgm
}

# Damaged files OpenImageIO 2.4 read as if whole (tests/data/damaged/README.md): each is one
# line naming it and exit 4, never a comparison, whatever it is compared with.
def damaged_files
damaged_files() {
  local f
  for f in "$DATA"/damaged/*.{exr,tif,jpg,dpx,tga}; do
    run 4 "^kaiten: error: $f: " -- "$K" diff "$f" "$f"
  done
  run 4 "e3_short\.exr: cannot read image: OpenImageIO decodes values the file does not hold \\(two decodes of it differ\\)" -- \
    "$K" diff "$DATA/damaged/e3_short.exr" "$DATA/damaged/e3_short.exr"
  run 4 "x_minmax\.exr: declares 4294967294x4294967294 = 18446744056529682436 pixels, more than the limit" -- \
    "$K" diff "$DATA/damaged/x_minmax.exr" "$DATA/damaged/x_minmax.exr"
  # A TIFF whose zip data is zeroed: OpenImageIO decodes zeros, saying nothing; after other
  # files in one verify it passed against a black golden. Refused, whatever comes before it.
  mkdir -p r g
  local w
  for w in "$DATA"/windows/*.exr; do cp "$w" r/; cp "$w" g/; done
  cp "$DATA/tiff/zip-zeroed16.tif" r/b.tif && cp "$DATA/tiff/black16.tif" g/b.tif
  local out
  out=$("$K" verify r --golden g --ignore-windows 2>&1); [[ $? -eq 2 ]] || fail "the zeroed TIFF: $out"
  [[ $out == *"error  b.tif  the render cannot be read: r/b.tif: cannot read image: TIFF strip 1 of 2 (at byte 358): its zip data does not inflate (zlib: "* ]] ||
    fail "the zeroed TIFF said: $out"
  run 4 "zip-zeroed16\.tif: cannot read image: TIFF strip 1 of 2 \(at byte 358\): its zip data does not inflate" -- \
    "$K" diff "$DATA/tiff/zip-zeroed16.tif" "$DATA/tiff/black16.tif"
}

# 16. diff --json prints JSON for every outcome, errors included.
def json_for_every_outcome
json_for_every_outcome() {
  local out
  out=$("$K" diff --json "$D/base.png" absent.png 2>/dev/null); [[ $? -eq 4 ]] || fail "exit code"
  [[ $out == *'"error": "absent.png: no such file"'* && $out == *'"exit_code": 4'* ]] || fail "no JSON error: $out"
  out=$("$K" diff --json --fail abc "$D/base.png" "$D/base.png" 2>/dev/null); [[ $? -eq 64 ]] || fail "exit code"
  [[ $out == *'"error": "--fail: '* ]] || fail "no JSON error for a bad flag: $out"
  out=$("$K" verify --json --golden absent-folder "$D/base.png" 2>/dev/null); [[ $? -eq 64 ]] || fail "exit code"
  [[ $out == *'"error": "verify: the golden folder'* ]] || fail "no JSON error from verify: $out"
  # A file name that is not UTF-8 still gives valid JSON (U+FFFD in its place).
  out=$("$K" diff --json "$D/base.png" $'miss\xff.png' 2>/dev/null)
  [[ $out == *$'miss\xef\xbf\xbd.png'* ]] || fail "the JSON holds an invalid byte: $out"
  out=$("$K" diff --json "$D/base.png" "$D/wide.png" 2>/dev/null); [[ $? -eq 3 ]] || fail "exit code"
  [[ $out == *'"exit_code": 3'* ]] || fail "no exit code in the size mismatch's JSON: $out"
  # A name with a newline still makes one line; output that cannot be written is an error.
  run 4 "new\\\\x0aline.png: no such file" -- "$K" diff "$D/base.png" $'new\nline.png'
  # (4, never 1: diff's 1 is idiff's warning, which a CI that lets warnings through passes)
  "$K" diff --json "$D/base.png" "$D/base.png" >/dev/full 2>/dev/null; [[ $? -eq 4 ]] || fail "writing to /dev/full did not exit 4"
}

# 17. Sizes are whole numbers in digits; scales are finite.
def numbers_are_numbers
numbers_are_numbers() {
  run 64 "--size width: '1e3' is not a whole number" -- "$K" bench --mesh "$M/tetra.obj" --size 1e3x10
  run 64 "--size width: '10.5' is not a whole number" -- "$K" bench --mesh "$M/tetra.obj" --size 10.5x10
  run 64 "--size height: '' is not a whole number" -- "$K" bench --mesh "$M/tetra.obj" --size 10x
  run 64 "--size: '10' is not WIDTHxHEIGHT" -- "$K" bench --mesh "$M/tetra.obj" --size 10
  run 64 "--scale: 'nan' is not a finite number" -- "$K" diff --scale nan -o d.png "$D/base.png" "$D/offset.png"
  run 64 "--scale: 'inf' is not a finite number" -- "$K" diff --scale inf -o d.png "$D/base.png" "$D/offset.png"
  run 64 "--fail: 'nan' is not a finite number" -- "$K" diff --fail nan "$D/base.png" "$D/offset.png"
  run 64 "--t: 'inf' is not a finite number" -- "$K" quat slerp x:0 x:90 --t inf
  run 64 "--ignore X: '-1' is not a whole number" -- "$K" diff --ignore -1,0,5,5 "$D/base.png" "$D/offset.png"
  run 64 "--ignore X: '\\+1' is not a whole number" -- "$K" diff --ignore +1,2,3,4 "$D/base.png" "$D/offset.png"
  run 64 "--failpercent must be at most 100" -- "$K" diff --failpercent 200 "$D/base.png" "$D/offset.png"
  run 2 "" -- "$K" diff --hardfail inf --fail 0.001 "$D/base.png" "$D/offset.png"
}

# 18. The calculator at the ends of the double range: exact, or an error.
def extreme_magnitudes
extreme_magnitudes() {
  local out
  out=$("$K" quat show axis:1e-200,1e-200,1e-200:90) || fail "tiny axis refused"
  [[ $out == *"90° about (0.57735, 0.57735, 0.57735)"* && $out == *"|q| = 1"* ]] || fail "tiny axis: $out"
  out=$("$K" quat show axis:1e-160,0,0:90) || fail "1e-160 axis refused"
  [[ $out == *"(0.707107, 0.707107, 0, 0)"* ]] || fail "1e-160 axis: $out"
  out=$("$K" quat show q:1e-200,0,0,0) || fail "q:1e-200,0,0,0 refused"
  [[ $out == *"|q| = 1e-200"* && $out == *"0° about"* ]] || fail "q:1e-200: $out"
  run 64 "rotate: turning .* overflows double precision" -- "$K" quat rotate z:45 1.7e308,1.7e308,0
  run 64 "the zero quaternion is not a rotation" -- "$K" quat show q:0,0,0,0
}

# 19. --prune removes no more than the run proves obsolete: never every golden because no
# render was found (a broken render step, renders taken for a report's images), never more
# than --prune-max without being asked.
def prune_never_empties
prune_never_empties() {
  mkdir -p golden out/images r
  local i
  for i in 0 1 2 3 4 5 6 7; do cp "$D/base.png" golden/f$i.png; cp "$D/base.png" out/images/f$i.png; done
  cp -r golden golden.orig
  # A report whose images folder is the renders' folder, in both forms, is refused before it writes.
  run 64 "--report out: its images folder out/images is inside the renders' folder out/images" -- "$K" verify out/images --golden golden --report out
  mkdir -p out2/r-images && cp "$D/base.png" out2/r-images/f0.png
  run 64 "--report out2/r.html: its images folder out2/r-images is inside the renders' folder out2/r-images" -- \
    "$K" verify out2/r-images --golden golden --report out2/r.html
  [[ ! -e out/images/.kaiten_report && ! -e out2/r-images/.kaiten_report && ! -e out/index.html ]] || fail "a refused report left its mark"
  # Nor around them, nor holding an image given to compare.
  run 64 "--report rep: its images folder rep/images holds the renders' folder rep/images/r" -- \
    bash -c "mkdir -p rep/images/r && cp '$D/base.png' rep/images/r/f0.png && '$K' verify rep/images/r --golden golden --report rep"
  run 64 "--report out: its images folder out/images holds the render out/images/f0.png" -- "$K" verify out/images/f0.png --golden golden --report out
  # A folder that is a report's images is no folder of renders, and no folder of goldens.
  mkdir -p marked && cp "$D/base.png" marked/f0.png && echo mark >marked/.kaiten_report
  run 64 "'marked' holds .kaiten_report, the mark of a verify report's images: they are not renders" -- "$K" verify marked --golden golden --update --prune
  run 64 "--golden marked holds .kaiten_report, the mark of a verify report's images: they are not goldens" -- "$K" verify out/images --golden marked
  # An empty renders folder (the render step failed) prunes nothing.
  mkdir empty
  run 2 "--prune: no rendered image was found, so every golden \(8\) would be removed; .*nothing was removed or written" -- \
    "$K" verify empty --golden golden --update --prune
  # Renders under a report's mark are not seen: their goldens cannot be told unused.
  mkdir -p r2/a && cp "$D/base.png" r2/f0.png && cp "$D/base.png" r2/a/f1.png && echo mark >r2/a/.kaiten_report
  run 2 "--prune: r2/a holds .kaiten_report, the mark of a verify report's images" -- "$K" verify r2 --golden golden --update --prune
  # More than --prune-max (5 by default) goldens to remove: none removed, the way to say so named.
  cp "$D/base.png" r/f0.png
  run 2 "--prune would remove 7 goldens no render stands for, more than --prune-max 5 .*give --prune-max 7 if they are all obsolete" -- \
    "$K" verify r --golden golden --update --prune
  run 64 "--prune-max -1: give 0 or more goldens" -- "$K" verify r --golden golden --update --prune --prune-max -1
  run 64 "--prune-max bounds what --update --prune removes: give --prune too" -- "$K" verify r --golden golden --update --prune-max 9
  diff -r golden golden.orig >/dev/null || fail "a refused prune changed the goldens: $(ls golden)"
  "$K" verify r --golden golden --update --prune --prune-max 7 >out.txt || fail "an allowed prune: $(cat out.txt)"
  [[ $(ls golden) == f0.png ]] || fail "the allowed prune left: $(ls golden)"
  no_temporaries
}

# 20. A report written where the goldens are is refused before it writes, so it can never
# hide them: --unused and --prune see every golden after it.
def report_never_in_goldens
report_never_in_goldens() {
  mkdir -p t/images renders
  cp "$D/base.png" t/images/a.png; cp "$D/base.png" t/images/unused.png; cp "$D/offset.png" renders/a.png
  run 64 "--report t: its images folder t/images is inside the golden folder t/images" -- "$K" verify renders --golden t/images --report t
  run 64 "--report t/images is inside the golden folder t/images" -- "$K" verify renders --golden t/images --report t/images
  [[ ! -e t/images/.kaiten_report && ! -e t/index.html ]] || fail "the refused report wrote: $(ls -a t t/images)"
  local out
  out=$("$K" verify renders --golden t/images --unused); [[ $? -eq 1 && $out == *"unused  unused.png  no render stands for this golden"* ]] ||
    fail "--unused after the refused report: $out"
}

# 21. A FINGERPRINT above the golden folder is not the goldens': one planted in a folder above
# (world-writable /tmp, say) changes nothing, and a first update writes the folder's own.
def fingerprint_from_the_golden_folder_only
fingerprint_from_the_golden_folder_only() {
  mkdir -p up/mid/g r
  printf 'compiler another\nunfinished: a first kaiten verify --update is writing these goldens\n' >up/FINGERPRINT
  cp "$D/base.png" r/a.png
  local out
  out=$("$K" verify r --golden up/mid/g --update --tolerance auto) || fail "a first update under a planted FINGERPRINT: $out"
  [[ -f up/mid/g/FINGERPRINT ]] && ! grep -q unfinished up/mid/g/FINGERPRINT || fail "no FINGERPRINT of the golden folder's own"
  out=$("$K" verify r --golden up/mid/g --tolerance auto) || fail "auto under a planted FINGERPRINT: $out"
  [[ $out == *"tolerance: exact ("*"up/mid/g/FINGERPRINT matches this build)"* ]] || fail "auto said: $out"
  rm up/mid/g/FINGERPRINT
  out=$("$K" verify r --golden up/mid/g --tolerance auto) || fail "auto with no FINGERPRINT of its own: $out"
  [[ $out == *"tolerance: portable (the goldens have no FINGERPRINT)"* ]] || fail "auto said: $out"
}

# 22. A report killed part way (kill -9) mixes no two runs: the page an earlier run wrote still
# shows its own images, byte for byte, until the new page replaces it.
def report_killed_mixes_no_runs
report_killed_mixes_no_runs() {
  mkdir -p g r
  local i
  # Goldens and renders of 1500 x 1000 and 900 x 640: a second's work for the report, to be killed in.
  "$K" sheet marks -o marks.png >/dev/null && "$K" sheet labels -o labels.png >/dev/null || fail "the sheets"
  for ((i = 0; i < 40; i++)); do cp marks.png g/f$i.png; cp labels.png r/f$i.png; done
  "$K" verify r --golden g --report rep >/dev/null; [[ $? -eq 2 ]] || fail "the first report"
  for ((i = 0; i < 40; i++)); do cp "$D/base.png" r/f$i.png; done  # the second run's renders differ from the first's
  ( cd rep && sha256sum index.html images/* ) >before.sum
  # Every image the page links is there.
  page_consistent() {
    local src
    for src in $(grep -o 'src="images/[^"]*"' rep/index.html | sed 's/^src="//; s/"$//' | sort -u); do
      [[ -f rep/$src ]] || fail "the page links $src, which is not there"
    done
  }
  set -m
  "$K" verify r --golden g --report rep --threads 1 >/dev/null 2>&1 & local pid=$!
  set +m
  # Killed as soon as the second run has written anything into the images folder.
  for ((i = 0; i < 20000; i++)); do
    [[ $(cd rep && sha256sum images/* 2>/dev/null | sort) != $(grep ' images/' before.sum | sort) ]] && break
    kill -0 $pid 2>/dev/null || break
    sleep 0.005
  done
  kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
  page_consistent
  if grep -q "$(sed -n 's/  index.html$//p' before.sum)" <(sha256sum rep/index.html); then
    # The old page: each image it links is the very file it was.
    local src
    for src in $(grep -o 'src="images/[^"]*"' rep/index.html | sed 's/^src="//; s/"$//' | sort -u); do
      grep -q "$(cd rep && sha256sum "$src")" before.sum || fail "the old page now shows $src of another run"
    done
  fi
  # The next whole run cleans up what the killed one left.
  "$K" verify r --golden g --report rep >/dev/null; [[ $? -eq 2 ]] || fail "the third report"
  local linked_n on_disk_n
  linked_n=$(grep -o 'src="images/[^"]*"\|href="images/[^"]*"' rep/index.html | sed 's/^[a-z]*="//; s/"$//' | sort -u | wc -l)
  on_disk_n=$(ls rep/images | wc -l)
  [[ $on_disk_n -eq $linked_n ]] || fail "the images folder holds $on_disk_n images, the page links $linked_n"
  no_temporaries rep
}

# 23. Smaller things a hostile user met: an empty scene file is refused (never a blank frame,
# never a golden); an OBJ reader's error does not repeat a file that is no OBJ; a link that
# names a pipe is said to be one.
def small_refusals
small_refusals() {
  : >empty.toml
  printf '# only a comment\n\n' >comments.toml
  run 1 "empty.toml: the scene file holds no tables and no keys \(it is empty\)" -- "$K" render empty.toml --still e.png
  run 1 "comments.toml: the scene file holds no tables and no keys \(only comments and blank lines\)" -- "$K" render comments.toml --still e.png
  mkdir sc && : >sc/empty.toml
  run 1 "empty.toml: the scene file holds no tables and no keys" -- "$K" verify --scenes sc --golden g --update
  [[ ! -e e.png && ! -e g ]] || fail "an empty scene wrote: $(ls)"
  printf 'SECRET_TOKEN=hunter2\n' >secret.env
  printf '[[object]]\nname = "m"\nshape = "obj"\nfile = "secret.env"\n' >leak.toml
  local err
  err=$("$K" render leak.toml --still l.png 2>&1); [[ $? -eq 1 ]] || fail "a mesh that is no OBJ was rendered"
  [[ $err == *"secret.env:1: the line begins with no OBJ statement"* && $err != *hunter2* && $err != *SECRET* ]] || fail "the OBJ reader said: $err"
  err=$( { "$K" sheet marks -o /proc/self/fd/1 | cat >/dev/null; } 2>&1 )
  [[ $err == *"/proc/self/fd/1: is a link to a FIFO"* ]] || fail "-o /proc/self/fd/1 on a pipe said: $err"
}

# 24. Names that would forge lines: a file name holding newlines (or a carriage return and an
# escape sequence) prints no line of its own, on stdout or stderr, in any command; it is
# written as the error lines write it, \x0a for a newline. FORGED is such a name; lines_hold
# FILE N checks that FILE is N lines, none of them forged, and that the name is there escaped.
FORGED=$'x\nverify: 3 passed (0 with warnings), 0 failed\npass x.png\r\e[2Kpass y.png'
lines_hold() {
  [[ $(grep -c '' "$1") -eq $2 ]] || fail "$1 is $(grep -c '' "$1") lines, not $2:"$'\n'"$(cat "$1")"
  ! grep -q '^verify: 3 passed\|^pass x.png' "$1" || fail "a name printed a line of its own:"$'\n'"$(cat "$1")"
  ! grep -q $'[\r\e]' "$1" || fail "a name printed a carriage return or an escape:"$'\n'"$(cat -v "$1")"
  grep -qF 'x\x0averify: 3 passed (0 with warnings), 0 failed\x0apass x.png\x0d\x1b[2Kpass y.png' "$1" || fail "the name is not in $1, escaped:"$'\n'"$(cat "$1")"
}

# verify's case lines and its notices: one line a case, the summary last.
def forged_verify_lines
forged_verify_lines() {
  mkdir R G && cp "$D/base.png" "R/$FORGED.png" && cp "$D/base.png" "G/$FORGED.png" && cp "$D/base.png" R/new.png
  "$K" verify R --golden G >out.txt; local rc=$?
  [[ $rc -eq 2 ]] || fail "exit $rc"
  lines_hold out.txt 3
  [[ $(grep -c '^verify: ' out.txt) -eq 1 && $(tail -1 out.txt) == "verify: 1 passed"* ]] || fail "the summary:"$'\n'"$(cat out.txt)"
  # An update says what it wrote, the name escaped too.
  rm "G/$FORGED.png"
  "$K" verify R --golden G --update >out.txt || fail "the update"
  lines_hold out.txt 3
}

# verify --unused lists each golden on a line of its own.
def forged_unused_lines
forged_unused_lines() {
  mkdir R G && cp "$D/base.png" R/a.png && cp "$D/base.png" G/a.png && cp "$D/base.png" "G/$FORGED.png"
  "$K" verify R --golden G --unused >out.txt; local rc=$?
  [[ $rc -eq 1 ]] || fail "exit $rc"
  lines_hold out.txt 2
  [[ $(tail -1 out.txt) == "verify: 1 unused golden (no render stands for it)" ]] || fail "the summary:"$'\n'"$(cat out.txt)"
}

# render's summary lines: a still, and a folder of frames.
def forged_render_lines
forged_render_lines() {
  printf '[timeline]\nframes = 2\n[canvas]\nsize = [32, 24]\nsamples = 1\n[[object]]\nname = "a"\nshape = "cube"\n' >scene.toml
  "$K" render scene.toml --still "$FORGED.png" >out.txt || fail "the still"
  lines_hold out.txt 1
  "$K" render scene.toml --out "$FORGED" --quiet >out.txt || fail "the frames"
  [[ ! -s out.txt ]] || fail "--quiet printed: $(cat out.txt)"
  "$K" render scene.toml --out "$FORGED" >out.txt 2>err.txt || fail "the frames again"
  lines_hold out.txt 1
}

# figures' lines: each figure's, and the one that says where the gallery is.
def forged_figures_lines
forged_figures_lines() {
  mkdir s && printf '[figure]\ntitle = { en = "a still" }\n[canvas]\nsize = [32, 24]\nsamples = 1\n[[object]]\nname = "a"\nshape = "cube"\n' >"s/$FORGED.toml"
  "$K" figures --scenes s --out "$FORGED" --no-video >out.txt 2>err.txt || fail "figures: $(cat err.txt)"
  lines_hold out.txt 1
  lines_hold err.txt 1
}

# diff's lines: the names it compares.
def forged_diff_lines
forged_diff_lines() {
  cp "$D/base.png" "$FORGED.png"
  "$K" diff "$FORGED.png" "$FORGED.png" >out.txt || fail "diff"
  lines_hold out.txt 8
}

# 25. OpenEXR data windows (tests/data/windows): the same pixels with `oiiotool --origin +20+10`
# passed (exit 0) where idiff fails (exit 2), as a hostile user found. They fail now, the
# line saying what differs; display windows that lie apart fail too (idiff passes them), and
# --ignore-windows compares the pixels alone.
def exr_windows_are_compared
exr_windows_are_compared() {
  local W=$DATA/windows out rc
  out=$("$K" diff "$W/base.exr" "$W/origin.exr"); rc=$?
  [[ $rc == 2 ]] || fail "a moved data window: exit $rc, expected 2"$'\n'"$out"
  [[ $out == *$'\n  data windows differ: 8x8+0+0 against 8x8+20+10 ('* ]] || fail "the diff does not say the data windows differ: $out"
  [[ $out == *"FAILURE by data window: 8x8+0+0 against 8x8+20+10"* && $out == *"Max error  = 1 @ (4, 0, R)"* ]] || fail "not judged as idiff compares: $out"
  if command -v idiff >/dev/null; then  # the behaviour mirrored, where idiff is installed
    idiff -q "$W/base.exr" "$W/origin.exr" >/dev/null 2>&1; rc=$?
    [[ $rc == 2 ]] || fail "idiff exits $rc on a moved data window: the premise changed"
  fi
  out=$("$K" diff "$W/origin.exr" "$W/moved.exr"); rc=$?
  [[ $rc == 2 && $out == *"display windows differ: 8x8+0+0 against 8x8+20+10"* ]] || fail "display windows apart: exit $rc: $out"
  out=$("$K" diff "$W/base.exr" "$W/display.exr"); rc=$?
  [[ $rc == 3 && $out == *"images differ in size: display windows 8x8+0+0 against 16x16+0+0"* ]] || fail "display windows of other sizes: exit $rc: $out"
  for f in origin moved display; do
    out=$("$K" diff --ignore-windows "$W/base.exr" "$W/$f.exr"); rc=$?
    [[ $rc == 0 && $out == *"(not judged: --ignore-windows"* ]] || fail "--ignore-windows against $f.exr: exit $rc: $out"
  done
  out=$("$K" diff --json "$W/base.exr" "$W/cropped.exr"); rc=$?
  [[ $rc == 2 && $out == *'"windows": "data windows differ: 8x8+0+0 against 6x8+0+0'* ]] || fail "--json on a cropped data window: exit $rc: $out"
  mkdir g r && cp "$W/base.exr" g/f.exr && cp "$W/origin.exr" r/f.exr
  out=$("$K" verify r --golden g 2>&1); rc=$?
  [[ $rc != 0 && $out == *"data windows differ: 8x8+0+0 against 8x8+20+10"* ]] || fail "verify of a moved data window: exit $rc: $out"
  "$K" verify r --golden g --ignore-windows >/dev/null 2>&1 || fail "verify --ignore-windows failed"
}

# 26. What a prune cannot see it does not remove: goldens behind a link to a folder among the
# renders (verify does not follow it), and when the renders are given as files; a FIFO or a
# folder at a render's name is a render that cannot be read, and its golden stays; renders
# inside the golden folder (or around it) are refused; a link that loops is no error of the walk.
def prune_sees_what_it_removes
prune_sees_what_it_removes() {
  mkdir -p G/sub R elsewhere
  local f
  for f in a b c; do cp "$D/base.png" G/$f.png; cp "$D/base.png" R/$f.png; done
  cp "$D/base.png" G/sub/x.png; cp "$D/base.png" elsewhere/x.png; ln -s ../elsewhere R/sub
  cp -r G G.orig
  run 2 "--prune: R/sub is a link to a folder, which verify does not follow, and the goldens its renders stand for cannot be told unused" -- \
    "$K" verify R --golden G --update --prune
  rm R/sub && mkdir R/sub && cp "$D/base.png" R/sub/x.png
  run 2 "--prune: the renders were given as files, which show no golden unused \(3 would be removed\)" -- "$K" verify R/a.png --golden G --update --prune
  # A FIFO and a folder at renders' names: their cases say so, their goldens stay.
  rm R/b.png R/c.png && mkfifo R/b.png && mkdir R/c.png && cp "$D/base.png" R/c.png/inside.png
  local out
  out=$("$K" verify R --golden G --update --prune 2>&1); [[ $? -ne 0 ]] || fail "a FIFO render passed: $out"
  [[ $out == *"error  b.png  "*"is a FIFO"* && $out == *"error  c.png  "*"is a folder"* ]] || fail "the FIFO and the folder said: $out"
  [[ -f G/b.png && -f G/c.png ]] || fail "a golden whose render is a FIFO or a folder was pruned"
  rm -rf R/b.png R/c.png && cp "$D/base.png" R/b.png && cp "$D/base.png" R/c.png
  # Renders inside the golden folder, or around it.
  mkdir -p G/r && cp "$D/base.png" G/r/a.png
  run 64 "the renders' folder G/r is inside the golden folder G: its renders would be taken for goldens" -- "$K" verify G/r --golden G --update --prune
  run 64 "the renders' folder R holds the golden folder R/g: the goldens would be taken for renders" -- bash -c "mkdir -p R/g && cp '$D/base.png' R/g/a.png && '$K' verify R --golden R/g"
  run 64 "the renders' folder G is the golden folder G" -- "$K" verify G --golden G
  rm -rf G/r R/g
  # A link that loops, among the goldens and among the renders: the verify goes on.
  ln -s loop G/loop; ln -s self R/self; ln -s ../G/loop.png R/loop.png 2>/dev/null; ln -s loop.png G/loop.png
  out=$("$K" verify R --golden G 2>&1); local rc=$?
  [[ $out != *"filesystem error"* && $out == *"pass  a.png"* && $out == *"error  loop.png  the render cannot be read: R/loop.png: "* ]] ||
    fail "the verify beside looping links: exit $rc: $out"
  ln -s l2 l1 && ln -s l1 l2
  run 64 "--golden 'l1' is a link that loops, not a folder of goldens or one golden image" -- "$K" verify R/a.png --golden l1
  rm G/loop G/loop.png R/self R/loop.png l1 l2
  diff -r G G.orig >/dev/null || fail "the goldens changed: $(diff -r G G.orig)"
}

# 27. A report removes an earlier report's images only from a folder that report marked: a
# folder of a user's files named like a report's images keeps them.
def report_removes_only_reports
report_removes_only_reports() {
  mkdir -p R G rep/images
  cp "$D/base.png" G/a.png; cp "$D/offset.png" R/a.png
  cp "$D/base.png" rep/images/r1-0004-actual.png; cp "$D/base.png" rep/images/0004-heat.png
  "$K" verify R --golden G --report rep >/dev/null; [[ $? -eq 2 ]] || fail "the report"
  [[ -f rep/images/r1-0004-actual.png && -f rep/images/0004-heat.png ]] || fail "a user's files in an unmarked folder were removed: $(ls rep/images)"
  # The folder is a report's now: the next reports clean up the earlier reports' images, and
  # only theirs (the mark names the runs reports began there), never the user's files.
  local before; before=$(ls rep/images | grep -c '^r[0-9]*-0000-')
  "$K" verify R --golden G --report rep >/dev/null
  "$K" verify R --golden G --report rep >/dev/null
  [[ -f rep/images/r1-0004-actual.png && -f rep/images/0004-heat.png ]] || fail "a later report removed a user's files: $(ls rep/images)"
  [[ $(ls rep/images | grep -c '^r[0-9]*-0000-') -eq $before ]] || fail "the earlier reports' images stay: $(ls rep/images)"
  [[ $(grep -c '^run r' rep/images/.kaiten_report) -eq 1 ]] || fail "the mark names the runs: $(cat rep/images/.kaiten_report)"
}

# 28. A gallery whose page a figure's folder would take is refused before anything renders.
def figures_index_name
figures_index_name() {
  mkdir sc
  printf '[figure]\ntitle = "t"\nsummary = "s"\n[timeline]\nframes = 2\n[canvas]\nsize = [64, 48]\n[[object]]\nname = "a"\nshape = "cube"\n' >sc/index.html.toml
  run 64 "index.html.toml: a figure named index.html would put its frames' folder where the gallery's page goes" -- "$K" figures --scenes sc --out fo --quick --no-video
  [[ ! -e fo ]] || fail "the refused gallery wrote: $(find fo)"
}

run_cases "$@"
