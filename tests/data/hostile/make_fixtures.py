#!/usr/bin/env python3
"""Writes the hostile-input fixtures of tests/cli/hostile.sh (committed; rerun to remake).

finite.pfm   4x4 RGB floats, every value 0.5
inf.pfm      finite.pfm with one value +inf (pixel 1,2, green)
nan.pfm      finite.pfm with one value NaN (pixel 3,0, red)
allnan.pfm   every value NaN
bomb.png     a 68-byte PNG declaring 16384 x 16384 RGB at 16 bits (1.5 GiB of pixels)

Not made here: attribute-bomb.exr, 263 bytes found by fuzz_image, whose header attribute
declares 1,996,488,723 bytes (OpenEXR 3.1 allocated them before noticing the end).
"""
import math, struct, zlib

def pfm(name, values):  # values[y][x] = (r, g, b), rows top to bottom
    h, w = len(values), len(values[0])
    with open(name, "wb") as f:
        f.write(b"PF\n%d %d\n-1.0\n" % (w, h))
        for row in reversed(values):  # PFM stores the bottom row first
            for px in row:
                f.write(struct.pack("<3f", *px))

base = [[(0.5, 0.5, 0.5) for _ in range(4)] for _ in range(4)]
pfm("finite.pfm", base)
inf = [list(r) for r in base]; inf[2][1] = (0.5, math.inf, 0.5); pfm("inf.pfm", inf)
nan = [list(r) for r in base]; nan[0][3] = (math.nan, 0.5, 0.5); pfm("nan.pfm", nan)
pfm("allnan.pfm", [[(math.nan,) * 3 for _ in range(4)] for _ in range(4)])

def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
ihdr = struct.pack(">IIBBBBB", 16384, 16384, 16, 2, 0, 0, 0)
png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(b"\0" * 16, 9)) + chunk(b"IEND", b"")
open("bomb.png", "wb").write(png)
print(len(png), "bytes in bomb.png")

# onebit.png: a valid 1000 x 1000 PNG at 1 bit a pixel, all black (202 bytes, 624:1): it must
# pass the deflate bound, which counts bits, not bytes.
rows = b"".join(b"\0" + b"\0" * 125 for _ in range(1000))
ihdr = struct.pack(">IIBBBBB", 1000, 1000, 1, 0, 0, 0, 0)
png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b"")
open("onebit.png", "wb").write(png)
print(len(png), "bytes in onebit.png")
