#!/usr/bin/env python3
# Writes the PNG variants tests/renderer/io/png_test.cpp decodes (7x5 pixels each, every
# colour type and bit depth PNG has, palettes with and without tRNS, of 4 and 8 bits and one
# with indices past its palette, one Adam7-interlaced),
# by hand with zlib, so the expected samples are the formulas below and nothing else's
# decoder. Run from this folder: python3 make.py
import struct, zlib

W, H = 7, 5

def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff)

def sample(x, y, c, bits):
    if bits == 16: return (x * 9371 + y * 5923 + c * 17 + 1) % 65536
    if bits == 8: return (x * 37 + y * 59 + c * 91) % 256
    return (x + y * 3 + c) % (1 << bits)

def pack_row(values, bits):
    if bits == 16: return b"".join(struct.pack(">H", v) for v in values)
    if bits == 8: return bytes(values)
    out, acc, n = bytearray(), 0, 0
    for v in values:
        acc = (acc << bits) | v; n += bits
        if n == 8: out.append(acc); acc, n = 0, 0
    if n: out.append(acc << (8 - n))
    return bytes(out)

CHANNELS = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}

def rows_of(color, bits, xs, y):
    ch = CHANNELS[color]
    vals = []
    for x in xs:
        for c in range(ch):
            vals.append((x + y * W) % 16 if color == 3 else sample(x, y, c, bits))
    return pack_row(vals, bits)

def adam7(color, bits):
    passes = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2), (0, 1, 1, 2)]
    raw = b""
    for x0, y0, dx, dy in passes:
        xs = list(range(x0, W, dx))
        if not xs: continue
        for y in range(y0, H, dy): raw += b"\0" + rows_of(color, bits, xs, y)
    return raw

def write(name, color, bits, trns=None, palette=False, interlace=False, colours=16):
    ihdr = struct.pack(">IIBBBBB", W, H, bits, color, 0, 0, 1 if interlace else 0)
    body = chunk(b"IHDR", ihdr)
    if palette:
        body += chunk(b"PLTE", bytes(v for i in range(colours) for v in (i * 16, 255 - i * 16, (i * 40) % 256)))
    if trns is not None: body += chunk(b"tRNS", trns)
    raw = adam7(color, bits) if interlace else b"".join(b"\0" + rows_of(color, bits, range(W), y) for y in range(H))
    body += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    open(name, "wb").write(b"\x89PNG\r\n\x1a\n" + body)

for bits in (1, 2, 4, 8, 16): write("grey%d.png" % bits, 0, bits)
for bits in (8, 16):
    write("grey-alpha%d.png" % bits, 4, bits)
    write("rgb%d.png" % bits, 2, bits)
    write("rgba%d.png" % bits, 6, bits)
write("palette.png", 3, 8, palette=True)
write("palette-trns.png", 3, 8, palette=True, trns=bytes(i * 60 for i in range(4)))
write("palette4.png", 3, 4, palette=True)  # indices 0 to 15, four bits each
write("palette-short.png", 3, 8, palette=True, colours=12)  # indices up to 15 of 12 colours: damaged
write("grey-trns.png", 0, 8, trns=struct.pack(">H", sample(2, 1, 0, 8)))
write("rgb-trns.png", 2, 8, trns=struct.pack(">HHH", *(sample(3, 2, c, 8) for c in range(3))))
write("rgb-interlaced.png", 2, 8, interlace=True)
write("rgba16-interlaced.png", 6, 16, interlace=True)
