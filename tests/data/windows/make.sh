#!/bin/sh
# Writes the OpenEXR files of this folder with oiiotool (Debian: openimageio-tools, 2.4.7).
set -e
cd "$(dirname "$0")"
o() { oiiotool --nosoftwareattrib "$@"; }
o --pattern checker:width=4:height=4 8x8 3 -d half -o base.exr  # data and display 8x8+0+0
o base.exr --origin +20+10 -o origin.exr                        # data 8x8+20+10, display 8x8+0+0
o base.exr --fullsize 16x16+0+0 -o display.exr                  # data 8x8+0+0, display 16x16+0+0
o base.exr --origin +20+10 --fullsize 8x8+20+10 -o moved.exr    # both windows at +20+10
o base.exr --crop 6x8+0+0 -o cropped.exr                        # data 6x8+0+0, display 8x8+0+0
