#!/usr/bin/env python3
"""Lays PNG frames side by side into one strip (docs/render_repetition.png), standard library only.

Reads 8-bit RGB/RGBA non-interlaced PNGs (what render/png_io.h writes), keeps every Nth frame,
crops each to a fraction of its width and height, shrinks it by an integer factor (box filter)
and writes one RGB PNG.
Usage: png-strip.py [--every N] [--scale K] [--crop X0,Y0,X1,Y1] OUT.png FRAME.png...
"""
import argparse
import struct
import zlib


def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise SystemExit(f"{path}: not a PNG")
    pos, idat, width, height, channels = 8, b"", 0, 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour not in (2, 6) or interlace:
                raise SystemExit(f"{path}: only 8-bit RGB/RGBA non-interlaced PNGs")
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return width, height, channels, rows


def shrink(width, height, channels, rows, crop, k):
    x0, y0 = int(crop[0] * width), int(crop[1] * height)
    x1, y1 = int(crop[2] * width), int(crop[3] * height)
    out_w, out_h = (x1 - x0) // k, (y1 - y0) // k
    out = []
    for oy in range(out_h):
        line = bytearray()
        for ox in range(out_w):
            for ch in range(3):
                s = 0
                for dy in range(k):
                    row = rows[y0 + oy * k + dy]
                    for dx in range(k):
                        s += row[(x0 + ox * k + dx) * channels + ch]
                line.append(s // (k * k))
        out.append(line)
    return out_w, out_h, out


def write_png(path, width, height, rows):
    raw = b"".join(b"\x00" + bytes(r) for r in rows)
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(
            ">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    open(path, "wb").write(png)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--every", type=int, default=1)
    parser.add_argument("--scale", type=int, default=1)
    parser.add_argument("--crop", default="0,0,1,1")
    parser.add_argument("out")
    parser.add_argument("frames", nargs="+")
    args = parser.parse_args()
    crop = [float(v) for v in args.crop.split(",")]
    tiles = [shrink(*read_png(f), crop, args.scale) for f in sorted(args.frames)[::args.every]]
    height = tiles[0][1]
    rows = [bytearray().join(t[2][y] for t in tiles) for y in range(height)]
    write_png(args.out, sum(t[0] for t in tiles), height, rows)


if __name__ == "__main__":
    main()
