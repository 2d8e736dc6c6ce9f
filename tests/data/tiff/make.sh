#!/usr/bin/env bash
# Writes the files of this folder with oiiotool (Debian's openimageio-tools).
set -euo pipefail
cd "$(dirname "$0")"
oiiotool --pattern checker:color1=0.1,0.2,0.3:color2=0.9,0.8,0.7 64x64 3 -d uint16 -o whole16.tif
oiiotool --pattern constant:color=0,0,0 64x64 3 -d uint16 -o black16.tif
n=$(stat -c %s whole16.tif)
{ head -c $((n / 2)) whole16.tif; head -c $((n - n / 2)) /dev/zero; } >zip-zeroed16.tif  # its second half zeroed
rm whole16.tif
