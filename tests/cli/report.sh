#!/usr/bin/env bash
# kaiten verify --report: the page and its images as a person uses them.
#   report.sh KAITEN PROJECT_SOURCE_DIR WORK CASE
# (see cases.sh). `browser` drives the page in headless Chromium with playwright-core
# (tests/browser, installed by npm ci into WORK/node once); it is skipped, saying why, where
# Chromium, Node.js or the npm registry is not there.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/cases.sh"
if [[ ${1:-} != --list ]]; then
  K=$1 SRC=$2 WORK=$3 CASE=$4
fi

# Renders and goldens of one scene (euler-vs-slerp, 61 frames of 1560 x 560): the goldens the
# frames as rendered, the renders the same but three frames another moment of the motion
# (frames 10, 20, 30 show frames 40, 50, 5: every cube moved), frame 60's golden gone and one
# golden no frame stands for.
frames() {
  "$K" render "$SRC/scenes/examples/euler-vs-slerp.toml" --out R --quiet || fail "the render"
  rm R/manifest.json R/sheet.png
  mkdir G && cp R/*.png G/ || fail "the goldens"
  cp G/euler-vs-slerp_0040.png R/euler-vs-slerp_0010.png
  cp G/euler-vs-slerp_0050.png R/euler-vs-slerp_0020.png
  cp G/euler-vs-slerp_0005.png R/euler-vs-slerp_0030.png
  rm G/euler-vs-slerp_0060.png
  cp G/euler-vs-slerp_0001.png G/retired.png
}

# 61 frames: the page and its images under 5 MB, nothing inlined, full-size copies only of
# the cases that did not pass (their golden, render and heat map), a thumbnail of each; a
# second report into the folder leaves none of the first one's images it did not write.
def size
size() {
  frames
  "$K" verify R --golden G --report rep >out.txt; local rc=$?
  [[ $rc -eq 2 ]] || fail "exit $rc"
  grep -q "^verify: 57 passed (0 with warnings), 3 failed, 1 missing golden, 0 written, 0 unreadable, 1 with no render$" out.txt ||
    fail "the summary: $(tail -1 out.txt)"
  local bytes; bytes=$(du -sb rep | cut -f1)
  ((bytes < 5000000)) || fail "the report of 61 frames takes $bytes bytes"
  echo "report of 61 frames: $bytes bytes ($(stat -c %s rep/index.html) of them the page)"
  ! grep -q "data:image" rep/index.html || fail "the page inlines images"
  # 3 failures with 3 full images and 3 thumbnails; the new one and the missing one 1 and 1; 57 passes a thumbnail each
  [[ $(ls rep/images | wc -l) -eq $((3 * 6 + 2 * 2 + 57)) ]] || fail "the images: $(ls rep/images | wc -l)"
  cmp -s rep/images/r1-0010-actual.png R/euler-vs-slerp_0010.png || fail "a failure's full-size render is not the render's file"
  # every src and href of the page is a file that is there
  local link missing=0
  while read -r link; do
    [[ -f rep/$link ]] || { echo "no file for $link" >&2; missing=1; }
  done < <(grep -o '\(src\|href\)="[^"#]*"' rep/index.html | sed 's/^[a-z]*="//; s/"$//')
  ((missing == 0)) || fail "links to missing files"
  cp G/euler-vs-slerp_0005.png G/euler-vs-slerp_0030.png  # one failure less
  "$K" verify R --golden G --report rep >/dev/null
  [[ $(ls rep/images | wc -l) -eq $((2 * 6 + 2 * 2 + 58)) ]] || fail "the second report left the first one's images: $(ls rep/images | wc -l)"
  # A report that is a .html file keeps its images beside it, in NAME-images/.
  "$K" verify R --golden G --report page.html >/dev/null
  [[ -f page.html && -d page-images && $(ls page-images | wc -l) -eq 74 ]] || fail "page.html's images"
  # A user's files in the images folder stay, even named like kaiten's (four digits and a
  # dash), and a folder of a stale image's name does not stop the report.
  echo mine >rep/images/notes.png && cp R/euler-vs-slerp_0001.png rep/images/2024-holiday.png && cp R/euler-vs-slerp_0001.png rep/images/0001-mine.png
  mkdir rep/images/0099-actual.png
  "$K" verify R --golden G --report rep >out.txt; rc=$?
  [[ $rc -eq 2 ]] || fail "a report over a user's files: exit $rc: $(tail -2 out.txt)"
  [[ -f rep/images/notes.png && -f rep/images/2024-holiday.png && -f rep/images/0001-mine.png && -d rep/images/0099-actual.png ]] ||
    fail "a user's file in the images folder was removed: $(ls rep/images | grep -v '^00[0-9][0-9]-\(actual\|expected\|heat\)')"
  # The images are no renders or goldens of a later verify, even beside a render file.
  cp R/euler-vs-slerp_0010.png one.png && mkdir -p here && cp one.png here/
  "$K" verify here/one.png --golden R/euler-vs-slerp_0010.png --report here/one.html >/dev/null
  [[ -f here/one-images/.kaiten_report ]] || fail "the report's images folder is not marked"
  "$K" verify here --golden g2 --update >out.txt 2>&1; [[ $(grep -c '^pass\|^fail\|^new\|^missing' out.txt) -eq 1 && $(cd g2 && ls *.png) == one.png ]] ||
    fail "a later verify took the report's images for renders: $(cat out.txt)"
  # Never among the goldens or the renders, where the next verify would take its images for theirs.
  run 64 "--report G/rep is inside the golden folder G: its images would be taken for goldens" -- "$K" verify R --golden G --report G/rep
  run 64 "--report R/r.html is inside the renders' folder R: its images would be taken for renders" -- "$K" verify R --golden G --report R/r.html
  [[ ! -e G/rep && ! -e R/r-images ]] || fail "a refused report left a folder"
  # An update's report shows the golden it replaced, not the render it wrote over it.
  mkdir -p up/r up/g && cp R/euler-vs-slerp_0010.png up/r/f.png && cp G/euler-vs-slerp_0010.png up/g/f.png && cp up/g/f.png old.png
  "$K" verify up/r --golden up/g --update --report uprep >/dev/null || fail "the update with a report"
  cmp -s uprep/images/r1-0000-expected.png old.png || fail "the update's report shows the new golden as the expected image"
  cmp -s up/g/f.png up/r/f.png || fail "the update did not write the golden"
  # The images folder cannot be a link out of the report's folder, or a file.
  rm -rf rep2 && mkdir rep2 other && ln -s "$PWD/other" rep2/images
  run 4 "rep2/images" -- "$K" verify R --golden G --report rep2
  [[ -z $(ls other) ]] || fail "the report wrote through a link"
}

# Hostile names (a javascript: URL, spaces, %, # and ?, quotes and markup, non-ASCII): every
# src and href percent-encoded by the one function the gallery uses too, none starting with a
# scheme, each naming its own file; ids the same.
def hostile_names
hostile_names() {
  mkdir R G
  local name
  for name in 'javascript:alert(document.title)' 'a b 50% #1 ?x=1' '"><img src=x onerror=alert(1)>' 'café'; do
    cp "$SRC/tests/data/diff/base.png" "G/$name.png"
    cp "$SRC/tests/data/diff/offset.png" "R/$name.png"  # a failure: the report copies both, and a heat map
  done
  cp "$SRC/tests/data/diff/base.png" "R/pass $name.png" && cp "$SRC/tests/data/diff/base.png" "G/pass $name.png"  # a pass: linked in place
  "$K" verify R --golden G --report rep >/dev/null; local rc=$?
  [[ $rc -eq 2 ]] || fail "exit $rc"
  ! grep -q '\(href\|src\)="[a-z]*:' rep/index.html || fail "a URL starts with a scheme: $(grep -o '\(href\|src\)="[a-z]*:[^"]*"' rep/index.html)"
  ! grep -q '<img src=x' rep/index.html || fail "a name opened markup"
  grep -q '<section id="javascript%3Aalert%28document.title%29.png"' rep/index.html || fail "an id is not encoded"
  grep -q 'href="../R/pass%20caf%C3%A9.png"' rep/index.html || fail "the pass is not linked in place, encoded"
  local link file missing=0
  while read -r link; do
    [[ $link =~ ^[A-Za-z0-9./_~%-]*$ ]] || { echo "not encoded: $link" >&2; missing=1; }
    printf -v file '%b' "${link//%/\\x}"
    [[ -f rep/$file ]] || { echo "no file for $link ($file)" >&2; missing=1; }
  done < <(grep -o '\(src\|href\)="[^"]*"' rep/index.html | sed 's/^[a-z]*="//; s/"$//')
  ((missing == 0)) || fail "links that are not encoded, or lead to no file"
}

# The page in a real browser: the failure first, the passes folded; the slider dragged, the
# flip hovered and clicked, a thumbnail clicked (tests/browser/report.mjs).
def browser
browser() {
  playwright
  local node=$NODE
  frames
  "$K" verify R --golden G --report rep >/dev/null
  cp "$SRC/tests/browser/report.mjs" "$node/"
  timeout 120 node "$node/report.mjs" "$PWD/rep/index.html" euler-vs-slerp_0010.png euler-vs-slerp_0000.png ${KAITEN_REPORT_SHOTS:-} ||
    fail "the report in Chromium"
}

run_cases "$@"
