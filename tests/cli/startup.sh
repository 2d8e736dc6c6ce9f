#!/usr/bin/env bash
# kaiten starts without OpenImageIO (issue 20): PNG is read and written through libpng, and
# OpenImageIO is opened, in kaiten's module, only for another format; without the module,
# PNG still works and another format says what is missing, in one line.
#   startup.sh --list | startup.sh KAITEN SOURCE_DIR WORK CASE
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/cases.sh"
if [[ ${1:-} != --list ]]; then
  K=$1 SRC=$2 WORK=$3 CASE=$4
  D=$SRC/tests/data/diff
fi

# The libraries a command loaded, as the dynamic loader reports them.
loaded() { LD_DEBUG=libs "$@" 2>&1 >/dev/null | grep -o 'calling init: [^ ]*' | sed 's/calling init: //'; }

def png_never_loads_openimageio
png_never_loads_openimageio() {
  command -v readelf >/dev/null || skip "readelf (binutils) is not installed"
  readelf -d "$K" | grep -q 'NEEDED.*libpng' || fail "kaiten does not link libpng: the check looks at the wrong binary"
  ! readelf -d "$K" | grep -q 'NEEDED.*OpenImageIO' || fail "kaiten links OpenImageIO"
  local libs
  libs=$(loaded "$K" diff "$D/base.png" "$D/offset.png" -o d.png)
  [[ $libs == *libpng* ]] || fail "LD_DEBUG shows no library loading: $libs"
  [[ $libs != *OpenImageIO* ]] || fail "a PNG diff loaded OpenImageIO"
  [[ -s d.png ]] || fail "no difference image"
  libs=$(loaded "$K" --help)
  [[ $libs != *OpenImageIO* ]] || fail "--help loaded OpenImageIO"
}

def other_formats_open_the_module
other_formats_open_the_module() {
  "$K" diff "$D/base.png" "$D/offset.png" -o d.exr >/dev/null
  [[ -s d.exr ]] || fail "no OpenEXR difference image"
  local libs
  libs=$(loaded "$K" diff d.exr d.exr)
  [[ $libs == *libkaiten_oiio* && $libs == *OpenImageIO* ]] || fail "reading OpenEXR did not open the module: $libs"
  "$K" diff d.exr d.exr >/dev/null || fail "an OpenEXR image differs from itself"
}

def without_the_module_png_works_and_others_say_so
without_the_module_png_works_and_others_say_so() {
  "$K" diff "$D/base.png" "$D/offset.png" -o d.exr >/dev/null
  export KAITEN_OIIO_MODULE=$PWD/nowhere/libkaiten_oiio.so
  "$K" diff "$D/base.png" "$D/same.png" >/dev/null || fail "a PNG diff failed without the module"
  run 4 "d\.exr: these files are read and written through OpenImageIO, in kaiten's module libkaiten_oiio\.so, which did not load \(KAITEN_OIIO_MODULE=.*nowhere/libkaiten_oiio\.so: no such file\)" -- \
    "$K" diff d.exr d.exr
  printf 'not a library' >bad.so
  export KAITEN_OIIO_MODULE=$PWD/bad.so
  run 4 "d\.exr: .*which did not load \(.*bad\.so: " -- "$K" diff d.exr d.exr
  mkfifo fifo.so  # dlopen would block on it for ever
  export KAITEN_OIIO_MODULE=$PWD/fifo.so
  run 4 "d\.exr: .*which did not load \(.*fifo\.so: is a FIFO, not a library\)" -- "$K" diff d.exr d.exr
  export KAITEN_OIIO_MODULE=$(ldd "$K" | awk '/libpng/ {print $3}')  # a real library, not kaiten's module
  run 4 "d\.exr: .*which did not load \(.*libpng.* is not kaiten's module\)" -- "$K" diff d.exr d.exr
  run 4 "x\.tif: .*which did not load" -- "$K" diff "$D/base.png" "$D/offset.png" -o x.tif
  [[ ! -e x.tif ]] || fail "a difference image was written although it could not be encoded"
}

run_cases "$@"
