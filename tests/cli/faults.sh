#!/usr/bin/env bash
# Faults a command must survive (issue 21): killed mid-write, out of memory, a folder locked
# by a stopped process or deleted mid-run. Each is injected at a moment found by watching
# for it (a temporary that exists, a lock that is held), never by sleeping and hoping.
#   faults.sh --list | faults.sh KAITEN SOURCE_DIR WORK CASE
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/cases.sh"
if [[ ${1:-} != --list ]]; then
  K=$1 SRC=$2 WORK=$3 CASE=$4
fi

# renders DIR FRAMES: a folder of FRAMES rendered frames (a turning cube, 320x240) and its sheet.
renders() {
  printf '[timeline]\nframes = %d\n[canvas]\nsize = [320, 240]\nsamples = 1\n[[object]]\nname = "a"\nshape = "cube"\n' "$2" >"$1.toml"
  "$K" render "$1.toml" --out "$1" --quiet || fail "cannot render $1"
}

# stop_at PID GLOB: stops the process PID (SIGSTOP) at a moment a file matching GLOB
# exists, and leaves it stopped; false if the process ended before that moment came.
stop_at() {
  local pid=$1 glob=$2
  while kill -0 "$pid" 2>/dev/null; do
    if compgen -G "$glob" >/dev/null; then
      kill -STOP "$pid" 2>/dev/null || return 1
      compgen -G "$glob" >/dev/null && return 0  # still there now that nothing can move it
      kill -CONT "$pid"
    fi
  done
  return 1
}

# kill_at GLOB COMMAND...: runs COMMAND in the background until a file matching GLOB exists,
# then kills it (SIGKILL: nothing of it can clean up). Tries again from a clean start
# (CLEAN, a command) up to 20 times when a run finishes before the moment comes.
kill_at() {
  local glob=$1 pid i; shift
  for ((i = 0; i < 20; i++)); do
    "$@" >/dev/null 2>&1 & pid=$!
    if stop_at "$pid" "$glob"; then
      kill -KILL "$pid"; wait "$pid" 2>/dev/null
      return 0
    fi
    wait "$pid" 2>/dev/null
    $CLEAN
  done
  fail "$* never reached the moment ($glob) in 20 runs"
}

# A verify --update killed while a golden's temporary exists leaves that temporary in the
# golden folder: the next verify does not take it for a golden, the next update removes it
# once it is stale, and a leftover temporary in a render folder is never a render either.
def killed_update
killed_update() {
  renders r 120
  CLEAN="rm -rf g"
  kill_at 'g/.kaiten-*.png' "$K" verify r --golden g --update
  local left; left=$(compgen -G 'g/.kaiten-*.png') || fail "no temporary left by the killed update"
  out=$("$K" verify r --golden g 2>&1); rc=$?
  [[ $out != *.kaiten-* ]] || fail "verify took the temporary for an image:"$'\n'"$out"
  [[ $rc -eq 2 && $out == *"no golden image at"* ]] || fail "verify after the killed update exited $rc:"$'\n'"$out"
  # The update that follows writes the goldens still missing; the temporary, stale now
  # (a minute old, as a killed writer's is), goes with a line that says so.
  touch -d '1 minute ago' $left
  out=$("$K" verify r --golden g --update 2>&1) || fail "the next update failed:"$'\n'"$out"
  [[ $out == *"removed $PWD/$left, a temporary a killed kaiten left"* ]] || fail "the stale temporary was not removed:"$'\n'"$out"
  [[ -z $(compgen -G 'g/.kaiten-*') ]] || fail "a temporary stayed in the golden folder"
  run 0 "" -- "$K" verify r --golden g
  # Leftovers in a render folder: a complete copy of a frame and a killed render's empty
  # temporary. Neither is a render: no new golden, no error, no mention.
  cp r/r_0000.png r/.kaiten-abcd1234.png && : >r/.kaiten-0000zzzz.png
  out=$("$K" verify r --golden g --update 2>&1) || fail "update with leftovers in the render folder:"$'\n'"$out"
  [[ $out != *.kaiten-* && -z $(compgen -G 'g/.kaiten-*') ]] || fail "a leftover temporary was taken for a render:"$'\n'"$out"
  # A name that only looks like one is a user's file: an image like any other.
  cp r/r_0001.png r/.kaiten-notes.png
  out=$("$K" verify r --golden g --update 2>&1) || fail "update with .kaiten-notes.png:"$'\n'"$out"
  [[ -e g/.kaiten-notes.png ]] || fail ".kaiten-notes.png is not kaiten's name, yet it was skipped:"$'\n'"$out"
}

# A first update (into an empty golden folder) writes FINGERPRINT, marked unfinished, before
# its first golden; killed, it leaves the mark, and --tolerance auto refuses the goldens
# until an update finishes them, rather than choose the looser tolerance in silence.
def killed_first_update
killed_first_update() {
  renders r 120
  CLEAN="rm -rf g"
  kill_at 'g/r_0001.png' "$K" verify r --golden g --update
  [[ -e g/FINGERPRINT ]] || fail "a golden was written before FINGERPRINT"
  grep -q '^unfinished: ' g/FINGERPRINT || fail "FINGERPRINT does not say the update was unfinished:"$'\n'"$(cat g/FINGERPRINT)"
  run 2 "verify: .*g/FINGERPRINT: the first --update of these goldens was stopped before it finished; run verify --update again to finish it" -- \
    "$K" verify r --golden g --tolerance auto
  out=$("$K" verify r --golden g 2>&1); rc=$?  # the exact default (the user's own choice) compares anyway
  [[ $rc -eq 2 && $out == *"no golden image at"* ]] || fail "--tolerance exact after the killed update exited $rc:"$'\n'"$out"
  "$K" verify r --golden g --update >/dev/null || fail "the update that finishes"
  ! grep -q '^unfinished' g/FINGERPRINT || fail "the finished update left its mark"
  out=$("$K" verify r --golden g --tolerance auto 2>&1) || fail "verify after the finished update:"$'\n'"$out"
  [[ $out == *"tolerance: exact"* ]] || fail "the finished goldens are not this build's:"$'\n'"$out"
  # An unfinished FINGERPRINT another build began is not finished by this one.
  rm -rf g2 && mkdir g2 && cp r/r_0000.png g2/ && printf 'compiler another\nunfinished: a first kaiten verify --update is writing these goldens\n' >g2/FINGERPRINT
  run 2 "g2/FINGERPRINT: another build began the first --update of these goldens and did not finish it" -- "$K" verify r --golden g2 --update
}

# A first `verify --scenes --update` killed between a scene's frames: the update that finishes
# it writes every frame that scene stands for (first, middle and last), not only the ones the
# killed run had written, which would otherwise become the scene's golden frames for good.
# The killed run's folder is made as a kill -9 leaves it (the goldens are written back to back,
# the next frame rendered while one is judged, too close together to stop a run between them
# reliably): FINGERPRINT marked unfinished, and the scene's first frame alone.
def killed_first_scene_update
killed_first_scene_update() {
  mkdir -p scenes
  printf '[timeline]\nframes = 61\n[canvas]\nsize = [160, 120]\nsamples = 1\n[[object]]\nname = "a"\nshape = "cube"\n' >scenes/s.toml
  "$K" verify --scenes scenes --golden g --update >/dev/null || fail "the first update"
  rm g/s/s_0030.png g/s/s_0060.png
  printf 'unfinished: a first kaiten verify --update is writing these goldens\n' >>g/FINGERPRINT
  out=$("$K" verify --scenes scenes --golden g --update 2>&1) || fail "the update that finishes:"$'\n'"$out"
  for f in 0000 0030 0060; do [[ -e g/s/s_$f.png ]] || fail "the finished update left out frame $f:"$'\n'"$out"; done
  ! grep -q '^unfinished' g/FINGERPRINT || fail "the finished update left its mark"
  out=$("$K" verify --scenes scenes --golden g --tolerance auto 2>&1) || fail "verify after the finished update:"$'\n'"$out"
  [[ $out == *"3 passed"* ]] || fail "not the scene's three frames:"$'\n'"$out"
  # A finished folder keeps the frames its goldens name: one removed is not put back.
  rm g/s/s_0030.png
  out=$("$K" verify --scenes scenes --golden g --update 2>&1) || fail "an update of the finished folder:"$'\n'"$out"
  [[ ! -e g/s/s_0030.png ]] || fail "a frame the goldens no longer name was written again:"$'\n'"$out"
}

# locked DIR: until another process holds DIR's lock (flock).
locked() { until ! flock -n "$1" true; do sleep 0.01; done; }
# hold DIR: a process that takes DIR's lock itself and keeps it, with no child to inherit it
# (perl, which Debian always has); its pid in $holder.
hold() {
  perl -e 'use Fcntl qw(:flock O_RDONLY O_DIRECTORY); sysopen(my $d, $ARGV[0], O_RDONLY | O_DIRECTORY) or die; flock($d, LOCK_EX) or die; sleep 600' "$1" &
  holder=$!
  locked "$1"
}

# A folder whose lock another process holds: the render says at once who holds it, waits at
# most --wait seconds, and then stops with a line that names the holder — stopped, or no
# longer running — having written nothing; a holder that lets go in time lets it go on.
def stopped_holder
stopped_holder() {
  printf '[timeline]\nframes = 4\n[canvas]\nsize = [64, 48]\nsamples = 1\n[[object]]\nname = "a"\nshape = "cube"\n' >a.toml
  mkdir F
  local holder; hold F
  kill -STOP $holder
  local err rc t0=$SECONDS
  err=$(timeout 60 "$K" render a.toml --out F --wait 1 --quiet 2>&1 >/dev/null); rc=$?
  kill -CONT $holder; kill $holder; wait $holder 2>/dev/null
  [[ $rc -eq 1 ]] || fail "a render of a folder a stopped process holds exited $rc:"$'\n'"$err"
  [[ $((SECONDS - t0)) -lt 30 ]] || fail "it waited $((SECONDS - t0)) s with --wait 1"
  [[ $err == "kaiten: F's lock is held by process $holder (perl), which is stopped (SIGSTOP or Ctrl-Z; kill -CONT $holder lets it go on); waiting up to 1 s (--wait)"$'\n'"kaiten: error: F: its lock was held for 1 s by process $holder (perl), which is stopped"* ]] ||
    fail "the holder is not named, or not said to be stopped:"$'\n'"$err"
  [[ -z $(ls -A F) ]] || fail "the refused render wrote into F: $(ls -A F)"
  # The process that took the lock has ended, and the lock lives on in what it started.
  (exec {fd}<F && flock "$fd" && exec sleep 600) & local keeper=$!
  locked F
  err=$(timeout 60 "$K" render a.toml --out F --wait 0.5 --quiet 2>&1 >/dev/null); rc=$?
  kill $keeper; wait $keeper 2>/dev/null
  # (In a PID namespace other than the first, a container's, /proc/locks does not list it.)
  [[ $rc -eq 1 && ($err == *"its lock was held for 0.5 s by process "*", which is no longer running (a process it started may still hold the folder open)"* ||
     $err == *"its lock was held for 0.5 s by a process /proc/locks does not name (the one that took the lock has ended, or runs in another PID namespace; a process it started may still hold the folder open)"*) ]] ||
    fail "a lock whose taker has ended is not said so ($rc):"$'\n'"$err"
  # A holder that lets go while the render waits: the render goes on, and succeeds.
  hold F
  "$K" render a.toml --out F --wait 60 --quiet 2>waiting.txt & local render=$!
  until grep -q "waiting up to 60 s" waiting.txt; do kill -0 $render 2>/dev/null || fail "the render ended before it waited: $(cat waiting.txt)"; sleep 0.01; done
  kill $holder; wait $holder 2>/dev/null
  wait $render || fail "the render did not go on once the lock was let go: $(cat waiting.txt)"
  [[ $(ls F/a_*.png | wc -l) -eq 4 && -s F/sheet.png ]] || fail "the render that waited did not write its frames"
}

# A render's success means its frames are where it says: its folder removed while it runs
# (the render held still at its sixth frame, the folder removed, the render let go), or a
# frame of it removed, or the folder removed and made again, ends in exit 1 and a line
# that says so — never exit 0 over files that are gone.
def folder_removed
folder_removed() {
  printf '[timeline]\nframes = 120\n[canvas]\nsize = [320, 240]\nsamples = 1\n[[object]]\nname = "a"\nshape = "cube"\n' >a.toml
  local pid err rc
  for how in folder frame remade; do
    rm -rf F
    "$K" render a.toml --out F --quiet 2>err.txt & pid=$!
    stop_at $pid 'F/a_0005.png' || fail "the render ended before its sixth frame"
    case $how in
      folder) rm -rf F ;;
      frame) rm F/a_0001.png ;;
      remade) rm -rf F && mkdir F ;;
    esac
    kill -CONT $pid
    wait $pid; rc=$?; err=$(cat err.txt)
    [[ $rc -eq 1 ]] || fail "a render whose $how was removed mid-run exited $rc:"$'\n'"$err"
    case $how in
      folder) [[ $err == *"F was removed while the render ran, and its frames with it"* || $err == *"F: the folder was removed while the render ran"* ]] ;;
      frame) [[ $err == "kaiten: error: F: a_0001.png, which this render wrote, is gone: removed while it ran? (kaiten render --resume writes it again)" ]] ;;
      # (a folder made again may get the inode the removed one had: then its missing frames say it)
      remade) [[ $err == *"F: the folder was removed and made again while the render ran"* || $err == *"F was removed while the render ran"* ||
                 $err == *"F: "*" files this render wrote are gone (a_0000.png, ...): removed while it ran?"* ]] ;;
    esac || fail "a render whose $how was removed mid-run does not say so:"$'\n'"$err"
  done
  # And --resume makes the folder whole again.
  "$K" render a.toml --out F --resume --quiet || fail "the resume after the removal"
  [[ $(ls F/a_*.png | wc -l) -eq 120 ]] || fail "the resume left frames missing"
}

# A signal that ends a command leaves one line saying what stopped it and what stands,
# and the signal's own exit status: SIGTERM mid-render, SIGXFSZ when a frame passes
# `ulimit -f`, SIGHUP mid-update (SIGINT cannot be the one: a shell starts a background
# job with SIGINT ignored, and an ignored signal stays ignored).
def signals
signals() {
  printf '[timeline]\nframes = 120\n[canvas]\nsize = [320, 240]\nsamples = 1\n[[object]]\nname = "a"\nshape = "cube"\n' >a.toml
  local pid rc err note="every frame file in the folder is whole; those its manifest lists (rewritten every second) are what kaiten render --resume keeps"
  "$K" render a.toml --out F --quiet 2>err.txt & pid=$!
  stop_at $pid 'F/a_0005.png' || fail "the render ended before its sixth frame"
  kill -TERM $pid; kill -CONT $pid
  wait $pid 2>/dev/null; rc=$?; err=$(cat err.txt)
  [[ $rc -eq 143 ]] || fail "SIGTERM: exit $rc, not 128 + 15"
  [[ $err =~ ^"kaiten: stopped by SIGTERM; "([0-9]+" unfinished file"s?" removed; ")?"$note"$ ]] || fail "SIGTERM said:"$'\n'"$err"
  "$K" render a.toml --out F --resume --quiet || fail "the resume after SIGTERM"
  # 30 KiB: the sheet (about 49 KB) passes it, the frames (about 5 KB) and the manifest (23 KB) do not
  err=$( (ulimit -f 30 && exec "$K" render a.toml --out X --quiet) 2>&1); rc=$?
  [[ $rc -eq 153 && $err == *"kaiten: stopped by SIGXFSZ (a file passed the size limit, ulimit -f); 1 unfinished file removed; $note"* ]] ||
    fail "ulimit -f: exit $rc:"$'\n'"$err"
  [[ -z $(find X -name '.kaiten-*') ]] || fail "the file that passed ulimit -f was left"
  "$K" verify F --golden g --update >/dev/null 2>err.txt & pid=$!
  stop_at $pid 'g/a_0001.png' || fail "the update ended before its second golden"
  kill -HUP $pid; kill -CONT $pid
  wait $pid 2>/dev/null; rc=$?; err=$(cat err.txt)
  [[ $rc -eq 129 && $err =~ ^"kaiten: stopped by SIGHUP (its terminal closed); "([0-9]+" unfinished file"s?" removed; ")?"each golden written so far is whole; run the update again to finish it"$ ]] ||
    fail "SIGHUP mid-update: exit $rc:"$'\n'"$err"
}

# --resume in a folder whose manifest is lost, cut short or emptied: rebuilt from the frames
# on disk, each rendered again and compared with its file pixel for pixel; the manifest and
# sheet come out byte for byte as an uninterrupted render's. A frame that differs is not
# replaced (the folder has no whole manifest to say it is this render's), and nothing is
# written; a manifest.json that is not kaiten's is still refused.
def lost_manifest
lost_manifest() {
  local scene=$SRC/scenes/examples/euler-vs-slerp.toml err
  local -a o=(--size 480x270 --set timeline.frames=12 --quiet)
  "$K" render "$scene" "${o[@]}" --out orig || fail "the uninterrupted render"
  for how in deleted truncated emptied; do
    rm -rf F && cp -r orig F && rm F/euler-vs-slerp_0003.png
    case $how in
      deleted) rm F/manifest.json ;;
      truncated) head -c 200 orig/manifest.json >F/manifest.json ;;
      emptied) : >F/manifest.json ;;
    esac
    case $how in  # not without --resume, which the refusal names
      deleted) run 1 "F/euler-vs-slerp_0000.png: is a file in a folder with no manifest of kaiten's .*; kaiten will not replace it \\(if the folder is this scene's render and its manifest was lost, --resume rebuilds it\\)" -- "$K" render "$scene" "${o[@]}" --out F ;;
      *) run 1 "F/manifest.json: is damaged \\(empty, or cut short\\); kaiten render --resume rebuilds it from the frames on disk; nothing was written" -- "$K" render "$scene" "${o[@]}" --out F ;;
    esac
    err=$("$K" render "$scene" "${o[@]}" --out F --resume 2>&1) || fail "--resume with the manifest $how:"$'\n'"$err"
    [[ $err == "kaiten: F/manifest.json is "*": --resume rebuilds it from the 11 frames on disk, each rendered again and compared with its file pixel for pixel"* ]] ||
      fail "the rebuild of a $how manifest is not said:"$'\n'"$err"
    cmp -s F/manifest.json orig/manifest.json && cmp -s F/sheet.png orig/sheet.png && cmp -s F/euler-vs-slerp_0003.png orig/euler-vs-slerp_0003.png ||
      fail "the folder rebuilt from a $how manifest is not the uninterrupted render's"
  done
  rm F/manifest.json && cp F/euler-vs-slerp_0001.png F/euler-vs-slerp_0004.png && ls -l --time-style=full-iso F >before.txt
  err=$("$K" render "$scene" "${o[@]}" --out F --resume 2>&1 >/dev/null) && fail "a rebuild over a frame that differs went ahead"
  [[ $err == *$'\n'"kaiten: error: F/euler-vs-slerp_0004.png is not the frame of euler-vs-slerp as it renders now; with no whole manifest to say this folder is its render, kaiten will not replace it (remove it to render it again, or choose another --out); nothing was written" ]] ||
    fail "the frame that differs is not named:"$'\n'"$err"
  ls -l --time-style=full-iso F | cmp -s - before.txt || fail "the refused rebuild wrote into F"
  echo '{"mine": true' >F/manifest.json
  run 1 "F/manifest.json: is not a manifest kaiten wrote, so kaiten will not replace it" -- "$K" render "$scene" "${o[@]}" --out F --resume
  # A sheet.png that is no sheet of this scene's (here a frame, 480 x 270) is never replaced
  # by a rebuild, and the refusal comes before the rebuild is announced.
  rm -rf F && cp -r orig F && rm F/manifest.json && cp orig/euler-vs-slerp_0002.png F/sheet.png
  run 1 "^kaiten: error: F/sheet.png: is a file in a folder with no manifest of kaiten's .*; kaiten will not replace it; nothing was written$" -- \
    "$K" render "$scene" "${o[@]}" --out F --resume
  cmp -s F/sheet.png orig/euler-vs-slerp_0002.png && [[ ! -e F/manifest.json ]] || fail "the refused rebuild wrote into F"
  # Out of memory during a rebuild is said as out of memory, never as a frame that differs,
  # and the rebuild finishes once there is memory.
  for kib in 32768 35840 36096 36352 36864 40960 49152; do  # 35-36 MB: where the rebuild said matching frames differ
    rm -rf F && cp -r orig F && rm F/manifest.json
    limited "$kib" "$K" render "$scene" "${o[@]}" --out F --resume
    [[ $rc -eq 0 || ($rc -eq 1 && $out == *"out of memory"*) ]] || fail "the rebuild under ulimit -v $kib exited $rc:"$'\n'"$out"
    [[ $out != *"is not the frame of"* ]] || fail "under ulimit -v $kib a frame that matches was said to differ:"$'\n'"$out"
    "$K" render "$scene" "${o[@]}" --out F --resume >/dev/null 2>&1 || fail "the rebuild after ulimit -v $kib"
    cmp -s F/manifest.json orig/manifest.json && cmp -s F/sheet.png orig/sheet.png || fail "the rebuild after ulimit -v $kib is not the uninterrupted render"
  done
}

# What a hostile user found once the faults above were fixed: a file of the user's at a
# frame's name outside this run's --frames, in a folder with no manifest, is refused (the
# run's manifest made a later render take it for a stale frame and replace it); a run the
# scene stops at its first frame, or a verify --update with nothing to compare, leaves no
# folder, manifest or FINGERPRINT behind.
def leaves_nothing
leaves_nothing() {
  local scene=$SRC/scenes/examples/euler-vs-slerp.toml
  local -a o=(--size 480x270 --set timeline.frames=12 --quiet)
  mkdir F && echo mine >F/euler-vs-slerp_0010.png
  run 1 "F/euler-vs-slerp_0010.png: is a file in a folder with no manifest of kaiten's .*; nothing was written" -- \
    "$K" render "$scene" "${o[@]}" --frames 0:4 --out F
  [[ $(ls -A F) == euler-vs-slerp_0010.png && $(cat F/euler-vs-slerp_0010.png) == mine ]] || fail "the refused render wrote into F: $(ls -A F)"
  # The plot panel's box is too small at this size: found drawing the first frame.
  run 1 "panel speed: the plot's box is too small to draw in .*; nothing was written" -- \
    "$K" render "$scene" --size 240x135 --quiet --out made/deep
  [[ ! -e made ]] || fail "the stopped render left the folders it made: $(find made)"
  mkdir empty
  run 2 "verify: nothing to compare: no rendered images and no goldens in g/new" -- "$K" verify empty --golden g/new --update
  [[ ! -e g ]] || fail "the verify that compared nothing left $(find g)"
  run 4 "--mask nope.png: no such file" -- "$K" verify F --golden g --update --mask nope.png
  [[ ! -e g ]] || fail "the verify stopped by its mask left $(find g)"
}

# limited KIB COMMAND...: COMMAND under `ulimit -v KIB`; its exit code in $rc, its output in $out.
limited() {
  local kib=$1; shift
  out=$( (ulimit -v "$kib" && exec timeout 120 "$@") 2>&1); rc=$?
}

# Out of memory is a message, never a signal: each command under a table of address-space
# limits (ulimit -v), from 36 MB, where encoder threads could not start and render
# aborted, through 64 MB, the least the issue names, to 1 GB, ends in its own words and an
# exit code below 128 — no abort, no "terminate called", no segfault, no library's raw line —
# and leaves no temporary. At 64 MB each fails saying it ran out of memory and the bound it
# met (so the table tests something); at 1 GB each works; a render that stops says how many
# frames stand, and that many are there.
def memory_limits
memory_limits() {
  local scene=$SRC/scenes/examples/euler-vs-slerp.toml tutorial=$SRC/scenes/tutorial kib cmd
  "$K" render "$scene" --size 1920x1080 --set timeline.frames=4 --out big --quiet || fail "render big"
  "$K" verify big --golden gold --update >/dev/null || fail "goldens"
  local -a commands=(
    "render:$K render $scene --size 480x270 --out r --quiet"
    "verify:$K verify big --golden gold"
    "update:$K verify big --golden fresh --update"
    "diff:$K diff big/euler-vs-slerp_0000.png big/euler-vs-slerp_0001.png --heatmap heat.png"
    "figures:$K figures --scenes $tutorial --out f --quiet --no-video --only fig13-slerp-circle --only fig04-multiplication-table"
  )
  for kib in 36864 40960 65536 81920 98304 131072 196608 262144 1048576; do
    for cmd in "${commands[@]}"; do
      local name=${cmd%%:*}
      rm -rf r fresh f heat.png
      # shellcheck disable=SC2086  # the command's words, split
      limited "$kib" ${cmd#*:}
      [[ $rc -lt 128 ]] || fail "$name under ulimit -v $kib ended by a signal ($rc):"$'\n'"$out"
      echo "$name under ulimit -v $kib: exit $rc${out:+: ${out##*$'\n'}}"  # the last line, for the log
      [[ $out != *"terminate called"* && $out != *libgcc_s* && $out != *"libpng error"* && $out != *"No IDATs"* ]] ||
        fail "$name under ulimit -v $kib printed another library's words:"$'\n'"$out"
      [[ -z $(find . -name '.kaiten-*') ]] || fail "$name under ulimit -v $kib left a temporary"
      [[ $name != diff || $rc -ne 1 ]] || fail "diff under ulimit -v $kib exited 1, idiff's warning:"$'\n'"$out"
      if [[ $kib -eq 65536 ]]; then
        [[ $rc -ne 0 && $out == *"memory"*"ulimit -v 65536 (KiB)"* ]] || fail "$name under ulimit -v 65536 did not say it ran out of memory ($rc):"$'\n'"$out"
      elif [[ $kib -eq 1048576 && $name != diff ]]; then
        [[ $rc -eq 0 ]] || fail "$name under ulimit -v 1048576 exited $rc:"$'\n'"$out"
      elif [[ $kib -eq 1048576 ]]; then
        [[ $rc -eq 2 ]] || fail "diff of two different frames under ulimit -v 1048576 exited $rc:"$'\n'"$out"
      fi
      if [[ $rc -ne 0 && $name == render && $out == *"frames are in r"* ]]; then  # what stands is what it says
        local said=${out##*; } n f; n=${said%% of *}
        [[ $(grep -c '"index"' r/manifest.json) -eq $n ]] || fail "render said $n frames stand, its manifest lists $(grep -c '"index"' r/manifest.json):"$'\n'"$out"
        for f in $(grep -o '"file": "[^"]*"' r/manifest.json | cut -d'"' -f4); do
          [[ -f r/$f ]] || fail "render's manifest lists r/$f, which is not there:"$'\n'"$out"
        done
      fi
    done
  done
}

# A re-render that meets a full disk keeps the manifest's record of every frame still on
# disk, and says what the folder holds: a tmpfs of 3 MB in a mount namespace of the case's
# own (root, or skipped), a whole render, then the same render again uncompressed (each
# frame about 300 KB) with 200 KB left.
def disk_full_rerender
disk_full_rerender() {
  mkdir disk
  printf '[timeline]\nframes = 61\n[canvas]\nsize = [320, 240]\nsamples = 1\n[[object]]\nname = "a"\nshape = "cube"\n' >a.toml
  cat >inside.sh <<'SCRIPT'
set -u
K=$1
mount -t tmpfs -o size=3m tmpfs disk || { echo "skip: cannot mount a tmpfs"; exit 77; }
"$K" render a.toml --out disk/F --quiet || { echo "the first render failed"; exit 1; }
cp disk/F/manifest.json whole.json
free=$(df --output=avail -B1 disk | tail -1)
fallocate -l $((free - 200 * 1024)) disk/filler 2>/dev/null || head -c $((free - 200 * 1024)) /dev/zero >disk/filler
err=$("$K" render a.toml --out disk/F --compression 0 --quiet 2>&1); rc=$?
echo "$err" >err.txt
[[ $rc -ne 0 ]] || { echo "the render on a full disk exited 0"; exit 1; }
[[ $(grep -c '"file"' disk/F/manifest.json) -eq 61 ]] || { echo "the manifest lost its frames: $(grep -c '"file"' disk/F/manifest.json) of 61"; exit 1; }
[[ $err != *"manifest only"* && $err == *"61 of 61 frames are in disk/F and its manifest"* ]] || { echo "said: $err"; exit 1; }
[[ -z $(find disk -name '.kaiten-*') ]] || { echo "temporaries left"; exit 1; }
rm disk/filler
"$K" render a.toml --out disk/F --resume --quiet || { echo "the resume failed"; exit 1; }
cmp -s <(grep -v '"kaiten"' whole.json) <(grep -v '"kaiten"' disk/F/manifest.json) || { echo "the resumed manifest differs from the whole render's"; exit 1; }
SCRIPT
  local out rc
  out=$(in_mount_namespace inside.sh "$K" 2>&1); rc=$?
  [[ $rc -eq 77 ]] && skip "$out"
  [[ $rc -eq 0 ]] || fail "$out"$'\n'"$(cat err.txt 2>/dev/null)"
}

# A render whose folder is moved away mid-run, a link to another folder put at its name, says
# where the folder went (its frames with it) and writes nothing through the link.
def folder_moved
folder_moved() {
  printf '[timeline]\nframes = 120\n[canvas]\nsize = [320, 240]\nsamples = 1\n[[object]]\nname = "a"\nshape = "cube"\n' >a.toml
  local pid rc err
  "$K" render a.toml --out F --quiet 2>err.txt & pid=$!
  stop_at $pid 'F/a_0005.png' || fail "the render ended before its sixth frame"
  mkdir other && mv F moved && ln -s other F
  kill -CONT $pid
  wait $pid; rc=$?; err=$(cat err.txt)
  [[ $rc -eq 1 && $err == *"F: the folder was moved to $PWD/moved while the render ran, and a link to another folder put in its place; the frames written before went with it"* ]] ||
    fail "exit $rc:"$'\n'"$err"
  [[ -z $(ls -A other) ]] || fail "the render wrote through the link: $(ls -A other)"
  [[ $err != *removed* ]] || fail "moved frames were said to be removed: $err"
}

# A prune whose golden subfolder is swapped for a link to another folder while it removes
# (stopped after its first removal, the swap made, let go) removes nothing outside the golden
# folder: each golden left is an error case, and the other folder is as it was.
def prune_folder_swapped
prune_folder_swapped() {
  mkdir -p G/sub R victim
  cp "$SRC/tests/data/diff/base.png" R/a.png && cp R/a.png G/a.png
  local i
  for ((i = 0; i < 400; i++)); do printf -v f 'f%04d.png' $i; cp R/a.png G/sub/$f; cp R/a.png victim/$f; done
  local pid
  "$K" verify R --golden G --update --prune --prune-max 1000 >out.txt 2>&1 & pid=$!
  while kill -0 $pid 2>/dev/null && [[ -e G/sub/f0000.png ]]; do :; done
  kill -STOP $pid 2>/dev/null || skip "the prune finished before it could be stopped"
  [[ -e G/sub/f0399.png ]] || { kill -CONT $pid; wait $pid; skip "the prune was past its last golden when stopped"; }
  mv G/sub G/sub.moved && ln -s ../victim G/sub
  kill -CONT $pid; wait $pid; local rc=$?
  [[ $(ls victim | wc -l) -eq 400 ]] || fail "the prune removed $((400 - $(ls victim | wc -l))) files of the folder the link leads to (exit $rc)"
  [[ $rc -ne 0 ]] || fail "a prune that could not remove its goldens exited 0: $(tail -2 out.txt)"
  grep -q "not removed: G/sub became a link or a file while kaiten ran" out.txt || fail "the prune said: $(grep -v '^pruned' out.txt | head -3)"
}

# A verify report that meets a full disk takes its own images away again: no folder of a
# run's images with no page (a 600 KB tmpfs, in a mount namespace of the case's own).
def report_disk_full
report_disk_full() {
  mkdir -p tiny R G
  "$K" sheet marks -o big.png >/dev/null || fail "the sheet"
  local i
  for ((i = 0; i < 30; i++)); do cp big.png R/f$i.png; cp "$SRC/tests/data/diff/base.png" G/f$i.png; done
  cat >inside.sh <<'SCRIPT'
K=$1
mount -t tmpfs -o size=600k tmpfs tiny || { echo "skip: cannot mount a tmpfs"; exit 77; }
"$K" verify R --golden G --report tiny/rep >out.txt 2>err.txt; rc=$?
[[ $rc -eq 4 ]] || { echo "exit $rc, expected 4: $(cat err.txt)"; exit 1; }
grep -q "No space left on device" err.txt || { echo "said: $(cat err.txt)"; exit 1; }
left=$(find tiny -type f | wc -l)
[[ $left -eq 0 ]] || { echo "a failed report left $left files: $(find tiny | head)"; exit 1; }
SCRIPT
  local out rc
  out=$(in_mount_namespace inside.sh "$K" 2>&1); rc=$?
  [[ $rc -eq 77 ]] && skip "$out"
  [[ $rc -eq 0 ]] || fail "$out"
}

run_cases "$@"
