#!/usr/bin/env python3
"""Rasterises hand-typed pen strokes into a 256 x 256 sketch PNG (black on
white, canvas convention of docs/system.md) with a pen unlike the renderer's:
3 px wide, control points joined by Catmull-Rom curves. Standard library only.

usage: draw_strokes.py STROKES.txt OUT.png
STROKES.txt: one stroke per line, "x,y x,y ..." in canvas pixels; '#' comments.
"""
import struct
import sys
import zlib


def catmull(points, steps=8):
    if len(points) < 3:
        return points
    p = [points[0]] + points + [points[-1]]
    out = []
    for i in range(1, len(p) - 2):
        p0, p1, p2, p3 = p[i - 1], p[i], p[i + 1], p[i + 2]
        for s in range(steps):
            t = s / steps
            out.append(tuple(0.5 * ((2 * p1[k]) + (-p0[k] + p2[k]) * t + (2 * p0[k] - 5 * p1[k] + 4 * p2[k] - p3[k]) * t * t
                                    + (-p0[k] + 3 * p1[k] - 3 * p2[k] + p3[k]) * t ** 3) for k in range(2)))
    out.append(points[-1])
    return out


def draw(img, pts, width=3.0):
    r = width / 2
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        for y in range(int(min(y0, y1) - r) - 1, int(max(y0, y1) + r) + 2):
            for x in range(int(min(x0, x1) - r) - 1, int(max(x0, x1) + r) + 2):
                if not (0 <= x < 256 and 0 <= y < 256):
                    continue
                dx, dy = x1 - x0, y1 - y0
                L = dx * dx + dy * dy
                t = 0 if L == 0 else max(0, min(1, ((x - x0) * dx + (y - y0) * dy) / L))
                if (x - x0 - t * dx) ** 2 + (y - y0 - t * dy) ** 2 <= r * r:
                    img[y][x] = 0


def write_png(path, img):
    raw = b"".join(b"\x00" + bytes(row) for row in img)
    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 256, 256, 8, 0, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    img = [[255] * 256 for _ in range(256)]
    for line in open(sys.argv[1]):
        line = line.split("#")[0].strip()
        if line:
            draw(img, catmull([tuple(float(v) for v in p.split(",")) for p in line.split()]))
    write_png(sys.argv[2], img)


if __name__ == "__main__":
    main()
