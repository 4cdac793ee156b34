#!/usr/bin/env python3
"""Writes the bad (and tricky but good) input files of tests/cli/bad_inputs.tsv
into tests/cli/data/ (committed; rerun only to change them). Standard library only.
  python3 tests/cli/make_fixtures.py"""
import os, random, struct, zlib

root = os.path.dirname(os.path.abspath(__file__))
out = os.path.join(root, "data")
os.makedirs(out, exist_ok=True)


def chunk(kind, data):
    c = kind + data
    return struct.pack(">I", len(data)) + c + struct.pack(">I", zlib.crc32(c) & 0xFFFFFFFF)


def png(path, w, h, channels, rows):
    ctype = {1: 0, 2: 4, 3: 2, 4: 6}[channels]
    raw = b"".join(b"\0" + bytes(r) for r in rows)
    data = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, ctype, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
    open(path, "wb").write(data)


def read_grey_png(path):
    b = open(path, "rb").read()
    pos, idat, w, h = 8, b"", 0, 0
    while pos < len(b):
        n, kind = struct.unpack(">I4s", b[pos:pos + 8])
        body = b[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and ctype == 0, "grey 8-bit only"
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, rows, prev = zlib.decompress(idat), [], [0] * w
    for y in range(h):
        f, line = raw[y * (w + 1)], list(raw[y * (w + 1) + 1:(y + 1) * (w + 1)])
        for x in range(w):
            a = line[x - 1] if x else 0
            up, ul = prev[x], prev[x - 1] if x else 0
            if f == 1: line[x] = (line[x] + a) & 255
            elif f == 2: line[x] = (line[x] + up) & 255
            elif f == 3: line[x] = (line[x] + (a + up) // 2) & 255
            elif f == 4:
                p = a + up - ul
                pa, pb, pc = abs(p - a), abs(p - up), abs(p - ul)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else up if pb <= pc else ul)) & 255
        rows.append(line)
        prev = line
    return w, h, rows


S = 256
w, h, smile = read_grey_png(os.path.join(root, "..", "..", "docs", "freehand", "smile.png"))
assert (w, h) == (S, S)
rng = random.Random(20261215)
png(f"{out}/black.png", S, S, 1, [[0] * S for _ in range(S)])
png(f"{out}/white.png", S, S, 1, [[255] * S for _ in range(S)])
png(f"{out}/noise.png", S, S, 1, [[rng.choice((0, 255)) for _ in range(S)] for _ in range(S)])
png(f"{out}/specks.png", S, S, 1, [[0 if rng.random() < 0.03 else 255 for _ in range(S)] for _ in range(S)])
png(f"{out}/smile_inverted.png", S, S, 1, [[255 - v for v in r] for r in smile])
# Black lines on a transparent background (what drawing apps export): black
# RGBA (0, 0, 0, 0) where nothing is drawn, which reads as all black without alpha.
png(f"{out}/smile_transparent.png", S, S, 4, [sum(([0, 0, 0, 255 - v] for v in r), []) for r in smile])
png(f"{out}/small.png", 64, 64, 1, [[255] * 64 for _ in range(64)])
# small.png with one byte of its image data changed and the CRC left as it was.
bad = bytearray(open(f"{out}/small.png", "rb").read())
bad[bad.index(b"IDAT") + 8] ^= 0x01
open(f"{out}/bad_crc.png", "wb").write(bytes(bad))
# Only the signature and IHDR: no image data.
open(f"{out}/ihdr_only.png", "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", S, S, 8, 0, 0, 0, 0)))
# A header claiming 64 x 16,121,920 pixels over a few bytes of data (fuzz_png
# found that the decoder allocated and cleared 4 GB for it).
open(f"{out}/huge_dims.png", "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 64, 16121920, 8, 0, 0, 0, 0))
                                     + chunk(b"IDAT", zlib.compress(bytes(65 * 4))) + chunk(b"IEND", b""))
# A chunk header claiming 1.6 GB of image data in a 141-byte file (fuzz_png:
# the decoder allocated it before finding the data missing).
open(f"{out}/huge_chunk.png", "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", S, S, 8, 0, 0, 0, 0))
                                      + struct.pack(">I", 0x64000054) + b"IDAT" + zlib.compress(bytes(64)))
# An empty IDAT chunk (fuzz_png: stb_image copied it into a null buffer).
open(f"{out}/empty_idat.png", "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 64, 64, 8, 0, 0, 0, 0))
                                      + chunk(b"IDAT", b"") + chunk(b"IDAT", zlib.compress(bytes(65 * 64))) + chunk(b"IEND", b""))
# A last chunk cut off after its 8-byte header, whose length claims 1 GB
# (fuzz_png: the decoder allocated 2 GB for it before reading on).
open(f"{out}/cut_chunk.png", "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 64, 64, 8, 0, 0, 0, 0))
                                     + chunk(b"IDAT", zlib.compress(bytes(65 * 64))) + struct.pack(">I", 0x41000000) + b"IDAT")
# A good 64 x 64 picture with its IEND chunk cut off.
open(f"{out}/no_iend.png", "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 64, 64, 8, 0, 0, 0, 0))
                                    + chunk(b"IDAT", zlib.compress(bytes(65 * 64))))
open(f"{out}/empty.png", "wb").write(b"")
open(f"{out}/text.png", "wb").write(b"this is not a picture\n")
# Stroke JSON: good, lax and hostile.
open(f"{out}/stroke_ok.json", "w").write('{"points": [[60, 128], [100, 128], [140, 128], [196, 128]]}\n')
open(f"{out}/stroke_trailing_garbage.json", "w").write('{"points": [[60, 128], [196, 128]]} xyz\n')
open(f"{out}/stroke_trailing_comma.json", "w").write('{"points": [[60, 128], [196, 128],]}\n')
open(f"{out}/stroke_hex.json", "w").write('{"points": [[0x10, 128], [196, 128]]}\n')
open(f"{out}/stroke_huge.json", "w").write('{"points": [[-1.7e308, 128], [1.7e308, 128]]}\n')
open(f"{out}/stroke_overflow.json", "w").write('{"points": [[1e999, 128], [196, 128]]}\n')
open(f"{out}/stroke_not_object.json", "w").write('[[60, 128], [196, 128]]\n')
open(f"{out}/stroke_deep.json", "w").write('{"points": ' + "[" * 20000 + "]" * 20000 + "}\n")
# A key twice: nlohmann-json alone keeps the last "ops"; the readers refuse it.
open(f"{out}/session_twice.json", "w").write('{"format":"sketch2face-session","version":1,"canvas":256,"ops":[],'
                                             '"ops":[{"op":"undo"}],"mesh_hash":"0000000000000000"}\n')
# Training logs (engine/offline/plot_curves): values the log axis cannot span.
head = "stage,step,epoch,loss,val_rms_mm,lr,seconds\n"
for name, val in (("huge", "1e200"), ("tiny", "1e-200"), ("inf", "inf"), ("nan", "nan")):
    open(f"{out}/log_{name}.csv", "w").write(head + "".join(f"3,{s},1,{1.0 / s},{val},0.01,1\n" for s in range(1, 6)))
open(f"{out}/log_no_header.csv", "w").write("1,2,3\n")
open(f"{out}/log_bad_row.csv", "w").write(head + "3,x,1,1,1,0.01,1\n")
# OBJ: a face index past 2^32 (it wrapped to vertex 3), a NaN vertex.
open(f"{out}/wrap.obj", "w").write("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4294967299\n")
open(f"{out}/nan.obj", "w").write("v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
open(f"{out}/small.obj", "w").write("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
open(f"{out}/modes_junk.txt", "wb").write(bytes(range(256)) * 4)
print("wrote", out)
