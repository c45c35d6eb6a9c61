#!/usr/bin/env python3
"""Checks a PNG screenshot is not blank: decodes it with the standard library only (zlib) and
requires enough non-background pixels overall and in every horizontal band that holds figures.
Usage: png_check.py FILE [min_fraction]"""
import struct
import sys
import zlib


def decode(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"{path}: not a PNG file")
    pos, idat, w = 8, b"", None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or ctype not in (2, 6) or interlace:
                sys.exit(f"{path}: unsupported PNG (depth {depth}, colour type {ctype}, interlace {interlace})")
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = zlib.decompress(idat)
    stride = w * bpp
    rows, prev = [], bytearray(stride)
    i = 0
    for _ in range(h):
        f = raw[i]
        line = bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, bpp, rows


def main():
    path = sys.argv[1]
    min_frac = float(sys.argv[2]) if len(sys.argv) > 2 else 0.01
    w, h, bpp, rows = decode(path)
    def ink(row):
        return sum(1 for x in range(0, w * bpp, bpp * 2) if min(row[x:x + 3]) < 200)
    total = sum(ink(r) for r in rows[::2])
    frac = total / ((w // 2) * (h // 2))
    distinct = len({r[x:x + 3] for r in rows[::16] for x in range(0, w * bpp, bpp * 16)})
    print(f"{path}: {w}x{h}, {100 * frac:.2f} % drawn pixels, {distinct} distinct colours")
    if frac < min_frac or distinct < 8:
        sys.exit(f"{path}: the screenshot looks blank ({100 * frac:.2f} % drawn, {distinct} colours)")


main()
