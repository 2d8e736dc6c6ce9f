#!/usr/bin/env bash
# kaiten render --watch: a preview rendered again when the scene (or what it reads) changes,
# and a page that reloads itself, seen in headless Chromium. One case a function.
#   watch.sh --list | watch.sh KAITEN SOURCE_DIR WORK CASE
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/cases.sh"
if [[ ${1:-} != --list ]]; then
  K=$1 SRC=$2 WORK=$3 CASE=$4
fi

# A scene of its own beside an include it reads, so both can be edited.
scene() {
  mkdir -p style
  printf '[material.m]\ncolor = "#1c7ed6"\n' >style/look.toml
  printf 'include = "style/look.toml"\n[timeline]\nframes = 9\n[canvas]\nsize = [240, 160]\nsamples = 1\n[[track]]\nname = "k"\nkeys = [{ t = 0, axis = [0, 1, 0], angle = 0 }, { t = 1, axis = [0, 1, 0], angle = 90 }]\n[[object]]\nname = "box"\nshape = "cube"\nmaterial = "m"\ntrack = "k"\n' >s.toml
}
# start_watch: kaiten render --watch in the background, its pid in $watcher (job control on:
# a script's background job otherwise starts with SIGINT ignored, and Ctrl-C is the test).
start_watch() {
  set -m
  "$K" render s.toml --watch --out out >watch.out 2>watch.err & watcher=$!
  set +m
  trap 'kill "$watcher" 2>/dev/null' EXIT  # a failed case leaves no watch running
}
# version N: until the preview's status.js says version N (false if the watch ended first).
version() {
  local i
  for ((i = 0; i < 1000; i++)); do
    grep -q "\"version\": $1," out/status.js 2>/dev/null && return 0
    kill -0 "$watcher" 2>/dev/null || return 1
    sleep 0.02
  done
  return 1
}
# images_past N: until status.js names images newer than version N (false if the watch ended first).
images_past() {
  newer() { (($(sed -n 's/^ *"images": \([0-9]*\),$/\1/p' out/status.js 2>/dev/null || echo 0) + 0 > $1)); }
  until_ok newer "$1"
}
stop_watch() {
  kill -INT "$watcher" 2>/dev/null
  wait "$watcher"
  local rc=$?
  trap - EXIT
  return $rc
}
# until COMMAND... succeeds: false after 20 s, or once the watch has ended and it still fails.
until_ok() {
  local i
  for ((i = 0; i < 1000; i++)); do
    "$@" && return 0
    kill -0 "$watcher" 2>/dev/null || { "$@"; return; }
    sleep 0.02
  done
  return 1
}

# Each save renders again: the scene itself, the file it includes, an editor's save by
# renaming a new file into place; an error is said and shown, and the watch goes on.
def rebuilds
rebuilds() {
  scene
  start_watch
  version 1 || fail "no first preview:"$'\n'"$(cat watch.out watch.err)"
  [[ -s out/preview.png && -s out/sheet.png && -s out/index.html ]] || fail "the preview's files: $(ls out)"
  grep -q '^watching s.toml: the preview is out/index.html (Ctrl-C stops)$' watch.out || fail "the start is not said: $(cat watch.out)"
  grep -q '^rendered s: frame 8 of 9 (t = 1.000) and the sheet of 9 frames, 240x160, in ' watch.out || fail "the render is not said: $(cat watch.out)"
  cp out/preview.png first.png
  sed -i 's/#1c7ed6/#e03131/' style/look.toml  # the include
  version 2 || fail "the include's change was not seen"
  cmp -s first.png out/preview.png && fail "the preview did not change with the include"
  sed 's/angle = 90/angle = 45/' s.toml >s.new && mv s.new s.toml  # saved by a rename
  version 3 || fail "a save by rename was not seen"
  echo 'frames = "many"' >>s.toml
  version 4 || fail "the broken scene was not seen"
  grep -q '"error": "s.toml:' out/status.js || fail "the error is not on the page: $(cat out/status.js)"
  grep -q '^kaiten: error: s.toml:' watch.err || fail "the error is not said: $(cat watch.err)"
  kill -0 $watcher || fail "the watch ended at the scene's error"
  sed -i '$d' s.toml
  version 5 || fail "the mended scene was not seen"
  ! grep -q '"error"' out/status.js || fail "the mended scene still shows an error"
  stop_watch; rc=$?
  [[ $rc -eq 130 ]] || fail "Ctrl-C: exit $rc, not 130"
  grep -q "^kaiten: stopped by SIGINT" watch.err || fail "the stop is not said: $(cat watch.err)"
  [[ -z $(find . -name '.kaiten-*') ]] || fail "temporaries left: $(find . -name '.kaiten-*')"
  run 64 "--watch writes a preview \\(a still and a sheet\\) into its own folder" -- "$K" render s.toml --watch --still x.png
  run 64 "--watch writes a preview" -- "$K" render s.toml --watch --video x.mp4
}

# The page in a real browser: headless Chromium, left open on it, shows each version in its
# title (read through the remote-debugging port) and so proves it reloaded itself; the
# error of a broken save is in the page.
def browser
browser() {
  command -v chromium >/dev/null || skip "chromium is not installed (apt-get install chromium)"
  scene
  start_watch
  version 1 || fail "no first preview"
  local port=$((20000 + RANDOM % 20000))
  set -m  # Chromium in a process group of its own, so all of it can be stopped
  chromium --headless=new --no-sandbox --disable-gpu --no-first-run --user-data-dir="$PWD/profile" \
    --remote-debugging-port=$port "file://$PWD/out/index.html" >chromium.log 2>&1 & local browser=$!
  set +m
  titles() {
    { exec {c}<>"/dev/tcp/127.0.0.1/$port"; } 2>/dev/null || return 1
    printf 'GET /json/list HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n' >&$c
    timeout 2 cat <&$c | grep -o '"title": "kaiten preview[^"]*"'
    exec {c}<&-
  }
  shows() {  # until the open page's title is "kaiten preview $1"
    local i
    for ((i = 0; i < 300; i++)); do
      [[ $(titles) == *"\"kaiten preview $1\""* ]] && return 0
      sleep 0.05
    done
    return 1
  }
  shows 1 || { kill -- -$browser; fail "the page does not show version 1: $(titles)"$'\n'"$(tail -5 chromium.log)"; }
  sed -i 's/angle = 90/angle = 30/' s.toml
  version 2 && shows 2 || { kill -- -$browser; fail "the open page did not reload itself to version 2: $(titles)"; }
  echo 'frames = "many"' >>s.toml
  version 3 && shows "3 (error)" || { kill -- -$browser; fail "the open page does not show the error: $(titles)"; }
  kill -- -$browser; wait $browser 2>/dev/null
  # What a reader sees: the error over the last good images.
  chromium --headless=new --no-sandbox --disable-gpu --user-data-dir="$PWD/profile2" --virtual-time-budget=3000 --dump-dom \
    "file://$PWD/out/index.html" 2>/dev/null >dom.html
  grep -q '<pre id="error" style="display: block;">s.toml:' dom.html || fail "the error is not shown on the page"
  grep -q 'src="preview.png?v=2"' dom.html || fail "the page does not keep the last good still: $(grep -o '<img[^>]*>' dom.html)"
  stop_watch
}

# What a hostile user tried: the preview never writes over a file the scene reads or a
# user's, nor into a render's folder; one watch a folder; an include's folder moved away
# and back is an error, then a render, never the end of the watch.
def refuses
refuses() {
  scene
  mkdir mine && echo mine >mine/index.html
  run 64 "--out mine: holds files of a preview's names .* that no kaiten preview wrote" -- "$K" render s.toml --watch --out mine
  [[ $(cat mine/index.html) == mine ]] || fail "a user's index.html was replaced"
  "$K" render s.toml --out frames --quiet || fail "render"
  run 64 "--out frames: holds a render \\(its manifest.json\\); --watch writes its preview into a folder of its own" -- "$K" render s.toml --watch --out frames
  run 64 "nodir/x.toml: its folder .*nodir is not there, so there is nothing to watch" -- "$K" render nodir/x.toml --watch --out never
  [[ ! -e never ]] || fail "a refused watch made its folder"
  run 64 "--watch renders a preview of the whole animation: --part belongs to a farm's render" -- "$K" render s.toml --watch --part 0/2 --out p
  start_watch
  version 1 || fail "no first preview"
  run 1 "out: is locked by .*, which writes there: one watch a preview folder \\(stop the other, or give this one another --out\\)" -- "$K" render s.toml --watch --out out
  ! "$K" render s.toml --watch --out out --wait 3 2>&1 | grep -q -- "--wait\|held for 0 s" || fail "a second watch is told of --wait"
  mv style style.away
  version 2 || fail "the include's folder moved away was not seen"
  kill -0 $watcher || fail "the watch ended when the include's folder went away: $(cat watch.err)"
  grep -q '"error": ' out/status.js || fail "the missing include is not on the page"
  mv style.away style
  version 3 || fail "the include's folder back was not seen"
  ! grep -q '"error"' out/status.js || fail "the include back still shows an error"
  stop_watch
}

# The folder is checked before every write, as render checks its own: swapped for a link to
# another folder, it is written through never (that folder's images stay, no status.js
# appears there); each round says so and the watch goes on. The link removed, the folder
# is made again with its page and the last images.
def folder_link
folder_link() {
  scene
  start_watch
  version 1 || fail "no first preview"
  mkdir other && echo mine >other/preview.png && echo mine >other/sheet.png
  # In one process, so the watch cannot come between the two and make its folder again.
  python3 -c 'import os; os.rename("out", "out.away"); os.symlink("other", "out")' || fail "cannot swap the folder"
  sed -i 's/angle = 90/angle = 45/' s.toml
  said_or_written() { grep -q '^kaiten: error: out: ' watch.err || [[ -e other/status.js ]]; }
  until_ok said_or_written || fail "the link is not said: $(cat watch.err)"
  [[ $(cat other/preview.png) == mine && $(cat other/sheet.png) == mine && ! -e other/status.js && ! -e other/index.html ]] ||
    fail "written through the link into other: $(ls other)"
  grep -q '^kaiten: error: out: was replaced by a link to .*other; nothing is written through it' watch.err || fail "the error: $(cat watch.err)"
  kill -0 $watcher || fail "the watch ended at the link: $(cat watch.err)"
  rm out
  until_ok test -f out/status.js -a -f out/index.html -a -f out/preview.png -a ! -L out || fail "the folder was not made again: $(ls -la out 2>&1)"
  grep -q '^kaiten: out: the preview.s folder was removed; made again, with its page and the last images$' watch.err || fail "the notice: $(cat watch.err)"
  [[ $(cat other/preview.png) == mine && ! -e other/status.js ]] || fail "written into other: $(ls other)"
  stop_watch
}

# A scene that is a link: a save of the file it names renders again, a broken one is said,
# and the link pointed elsewhere is seen too.
def linked_scene
linked_scene() {
  scene
  mkdir real && mv s.toml real/s.toml && ln -s real/s.toml s.toml  # its include stays beside the link
  start_watch
  version 1 || fail "no first preview: $(cat watch.err)"
  sed -i 's/angle = 90/angle = 45/' real/s.toml
  version 2 || fail "a save of the linked file was not seen"
  echo 'frames = "many"' >>real/s.toml
  version 3 || fail "a broken save of the linked file was not seen"
  grep -q '"error": "s.toml:' out/status.js || fail "the error is not on the page: $(cat out/status.js)"
  sed '$d' real/s.toml >real/other.toml && ln -sfn real/other.toml s.toml
  version 4 || fail "the link pointed at another file was not seen"
  ! grep -q '"error"' out/status.js || fail "the other file still shows an error: $(cat out/status.js)"
  sed -i 's/angle = 45/angle = 30/' real/other.toml
  version 5 || fail "a save of the file the link names now was not seen"
  stop_watch
}

# The files watched are those each attempt read or tried, whether it rendered or not: an
# include broken from the start and mended, an include named that is missing and then
# written, one in a folder that is not there yet.
def include_mended
include_mended() {
  scene
  echo 'color = ' >>style/look.toml
  start_watch
  version 1 || fail "no first round"
  grep -q '"error": "style/look.toml:' out/status.js || fail "the broken include is not said: $(cat out/status.js)"
  sed -i '$d' style/look.toml
  version 2 || fail "the include mended was not seen"
  ! grep -q '"error"' out/status.js || fail "the include mended still shows an error: $(cat out/status.js)"
  sed -i 's#style/look.toml#style/new.toml#' s.toml
  version 3 || fail "the scene's change was not seen"
  grep -q '"error": "s.toml:1:11: include \\"style/new.toml\\"' out/status.js || fail "the missing include is not said: $(cat out/status.js)"
  printf '[material.m]\ncolor = "#2f9e44"\n' >style/new.toml
  version 4 || fail "the missing include, written, was not seen"
  ! grep -q '"error"' out/status.js || fail "the include written still shows an error: $(cat out/status.js)"
  sed -i 's#style/new.toml#more/x.toml#' s.toml
  version 5 || fail "the scene's change was not seen"
  mkdir more && printf '[material.m]\ncolor = "#f08c00"\n' >more/x.toml
  images_past 4 || fail "the include in a new folder was not seen: $(cat out/status.js)"
  stop_watch
}

# A scene removed and written again slowly (an editor that deletes, then writes) is read only
# once whole: no render of the half, published as good.
def slow_write
slow_write() {
  scene
  # The canvas last: the half before it is a scene too, of another size.
  printf 'include = "style/look.toml"\n[timeline]\nframes = 9\n[[track]]\nname = "k"\nkeys = [{ t = 0, axis = [0, 1, 0], angle = 0 }, { t = 1, axis = [0, 1, 0], angle = 90 }]\n[[object]]\nname = "box"\nshape = "cube"\nmaterial = "m"\ntrack = "k"\n' >first.toml
  printf '[canvas]\nsize = [240, 160]\nsamples = 1\n' >last.toml
  cat first.toml last.toml >s.toml
  start_watch
  version 1 || fail "no first preview"
  cp out/preview.png first.png
  rm s.toml
  { cat first.toml; sleep 1; cat last.toml; } >s.toml
  images_past 1 || fail "the scene written again was not rendered: $(cat watch.out watch.err)"
  ! grep '^rendered' watch.out | grep -v ', 240x160, in ' || fail "the half-written scene was rendered: $(cat watch.out)"
  ! grep -q '"error"' out/status.js || fail "the whole scene shows an error: $(cat out/status.js)"
  cmp -s first.png out/preview.png || fail "the preview differs from the whole scene's"
  stop_watch
}

# The folder removed while the watch runs: made again, with its page and the last images,
# said in one line, and the watch goes on.
def folder_lost
folder_lost() {
  scene
  start_watch
  version 1 || fail "no first preview"
  cp out/preview.png first.png
  rm -rf out
  until_ok test -f out/status.js -a -f out/index.html -a -f out/preview.png -a -f out/sheet.png || fail "the folder was not made again: $(cat watch.err)"
  grep -q '^kaiten: out: the preview.s folder was removed; made again, with its page and the last images$' watch.err || fail "the notice: $(cat watch.err)"
  cmp -s first.png out/preview.png || fail "the folder made again does not show the last still"
  local shown
  shown=$(sed -n 's/^ *"images": \([0-9]*\),$/\1/p' out/status.js)
  sed -i 's/angle = 90/angle = 45/' s.toml
  images_past "$shown" || fail "the save after was not rendered: $(cat watch.err)"
  cmp -s first.png out/preview.png && fail "the preview did not change with the save"
  [[ $(grep -c 'made again' watch.err) -eq 1 ]] || fail "said more than once: $(cat watch.err)"
  stop_watch; rc=$?
  [[ $rc -eq 130 ]] || fail "the watch ended with $rc: $(cat watch.err)"
}

# A status.js that became a folder is said, each round, and left alone; the watch goes on,
# and writes it again once it is gone.
def status_folder
status_folder() {
  scene
  start_watch
  version 1 || fail "no first preview"
  rm out/status.js && mkdir out/status.js
  sed -i 's/angle = 90/angle = 45/' s.toml
  until_ok grep -q '^kaiten: error: out/status.js: ' watch.err || fail "the folder at status.js is not said: $(cat watch.err)"
  grep -q '^kaiten: error: out/status.js: is a folder, not a file; left alone (the page learns of no new render until it is gone)$' watch.err || fail "the error: $(cat watch.err)"
  kill -0 $watcher || fail "the watch ended: $(cat watch.err)"
  [[ -d out/status.js ]] || fail "the folder at status.js was replaced"
  rmdir out/status.js
  sed -i 's/angle = 45/angle = 30/' s.toml
  until_ok test -f out/status.js || fail "status.js was not written again: $(cat watch.err)"
  grep -q '"error"' out/status.js && fail "status.js shows an error: $(cat out/status.js)"
  stop_watch
}

run_cases "$@"
