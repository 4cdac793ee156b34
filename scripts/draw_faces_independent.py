#!/usr/bin/env python3
"""Draws the independent face test styles (docs/independent_faces.md).

Reads only a face set written by `sketch2face faces sample` (its header gives
the canvas convention: 256 x 256, dark ink on white paper; the faces' 68
Multi-PIE landmarks and frontal outline in canvas pixels) and draws each face
in several styles a person might use. Nothing here comes from the project's
sketch renderer: the pen, the curves and the styles are this file's own, so
the drawings test the networks on lines they were never trained on.

    python3 scripts/draw_faces_independent.py FACES.json OUT_DIR [--seed S]
        [--styles clean,sketchy,cartoon,detailed] [--montage DIR [--montage-faces N]]
        [--ablate-detailed]

Writes OUT_DIR/<style>/<face id>.png. Deterministic for a seed. --montage
writes DIR/<style>.png: the first N faces of each style in a row at half
size (and of any other style folder already in OUT_DIR, e.g. render's).
--ablate-detailed also writes the detailed style with each of its extras
left out in turn (OUT_DIR/detailed_no_<extra>/) and with none but the jaw and
hairline (OUT_DIR/detailed_plain/), a diagnosis for `sketch2face eval
--drawings OUT_DIR` (FACES.json copied in as OUT_DIR/faces.json).
"""
import argparse
import json
import math
import os
import random
import struct
import sys
import zlib

# ---------------------------------------------------------------- images


class Canvas:
    def __init__(self, w, h, paper=255):
        self.w, self.h = w, h
        self.px = bytearray([paper]) * (w * h)

    def dab_segment(self, a, b, width, ink=0):
        """Inks every pixel whose centre is within width / 2 of segment ab."""
        r = width / 2.0
        x0, x1 = min(a[0], b[0]) - r, max(a[0], b[0]) + r
        y0, y1 = min(a[1], b[1]) - r, max(a[1], b[1]) + r
        c0, c1 = max(0, int(math.floor(x0))), min(self.w - 1, int(math.ceil(x1)))
        r0, r1 = max(0, int(math.floor(y0))), min(self.h - 1, int(math.ceil(y1)))
        dx, dy = b[0] - a[0], b[1] - a[1]
        L2 = dx * dx + dy * dy
        rr = r * r
        for row in range(r0, r1 + 1):
            base = row * self.w
            for col in range(c0, c1 + 1):
                px, py = col - a[0], row - a[1]
                t = 0.0 if L2 == 0 else max(0.0, min(1.0, (px * dx + py * dy) / L2))
                ex, ey = px - t * dx, py - t * dy
                if ex * ex + ey * ey <= rr:
                    self.px[base + col] = ink

    def stroke(self, pts, width, closed=False):
        if len(pts) == 1:
            self.dab_segment(pts[0], pts[0], width)
        for i in range(len(pts) - 1):
            self.dab_segment(pts[i], pts[i + 1], width)
        if closed and len(pts) > 2:
            self.dab_segment(pts[-1], pts[0], width)


def png_bytes(width, height, grey_rows):
    """8-bit grey PNG (colour type 0), every row filter 0."""
    def chunk(tag, data):
        c = struct.pack(">I", len(data)) + tag + data
        return c + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)
    raw = bytearray()
    for row in grey_rows:
        raw.append(0)
        raw.extend(row)
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(bytes(raw), 9)) +
            chunk(b"IEND", b""))


def write_png(path, canvas):
    rows = [canvas.px[r * canvas.w:(r + 1) * canvas.w] for r in range(canvas.h)]
    with open(path, "wb") as f:
        f.write(png_bytes(canvas.w, canvas.h, rows))


def read_png_grey(path):
    """8-bit grey, grey+alpha, RGB or RGBA PNG (not interlaced) -> (w, h, grey bytes)."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(path + ": not a PNG")
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        n = struct.unpack(">I", data[pos:pos + 4])[0]
        tag, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        if tag == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or interlace or ctype not in (0, 2, 4, 6):
                raise ValueError(path + ": only 8-bit non-interlaced grey or RGB PNGs")
        elif tag == b"IDAT":
            idat += body
        pos += 12 + n
    bpp = {0: 1, 2: 3, 4: 2, 6: 4}[ctype]
    raw, stride = zlib.decompress(idat), w * bpp
    out, prev = bytearray(), bytearray(stride)
    for r in range(h):
        f, line = raw[r * (stride + 1)], bytearray(raw[r * (stride + 1) + 1:(r + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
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
        prev = line
        for x in range(w):
            out.append(line[x * bpp] if bpp < 3 else (line[x * bpp] + line[x * bpp + 1] + line[x * bpp + 2]) // 3)
    return w, h, out


# ---------------------------------------------------------------- curves


def lerp(a, b, t):
    return (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t)


def add(a, b, s=1.0):
    return (a[0] + s * b[0], a[1] + s * b[1])


def dist(a, b):
    return math.hypot(a[0] - b[0], a[1] - b[1])


def mean(pts):
    return (sum(p[0] for p in pts) / len(pts), sum(p[1] for p in pts) / len(pts))


def spline(pts, closed=False, per_px=0.5):
    """Centripetal-ish Catmull-Rom through pts, about one sample every 1 / per_px pixels."""
    n = len(pts)
    if n < 3:
        return list(pts)
    out = []
    segs = n if closed else n - 1
    for i in range(segs):
        p0 = pts[(i - 1) % n] if closed else pts[max(i - 1, 0)]
        p1, p2 = pts[i], pts[(i + 1) % n]
        p3 = pts[(i + 2) % n] if closed else pts[min(i + 2, n - 1)]
        k = max(2, int(dist(p1, p2) * per_px) + 1)
        for j in range(k):
            t = j / k
            t2, t3 = t * t, t * t * t
            out.append(tuple(0.5 * ((2 * p1[d]) + (-p0[d] + p2[d]) * t + (2 * p0[d] - 5 * p1[d] + 4 * p2[d] - p3[d]) * t2 +
                                    (-p0[d] + 3 * p1[d] - 3 * p2[d] + p3[d]) * t3) for d in range(2)))
    if not closed:
        out.append(pts[-1])
    return out


def arc_length(pts):
    return sum(dist(pts[i], pts[i + 1]) for i in range(len(pts) - 1))


def sub_curve(pts, s0, s1):
    """The part of polyline pts between arc lengths s0 and s1."""
    out, s = [], 0.0
    for i in range(len(pts) - 1):
        L = dist(pts[i], pts[i + 1])
        if L == 0:
            continue
        a, b = s, s + L
        if b >= s0 and a <= s1:
            t0, t1 = max(0.0, (s0 - a) / L), min(1.0, (s1 - a) / L)
            p = lerp(pts[i], pts[i + 1], t0)
            if not out or dist(out[-1], p) > 1e-9:
                out.append(p)
            out.append(lerp(pts[i], pts[i + 1], t1))
        s = b
    return out


def normal_at(pts, i):
    a, b = pts[max(i - 1, 0)], pts[min(i + 1, len(pts) - 1)]
    dx, dy = b[0] - a[0], b[1] - a[1]
    L = math.hypot(dx, dy) or 1.0
    return (-dy / L, dx / L)


def smooth(pts, closed, passes=3):
    """[1 2 1] / 4 averaging, `passes` times (ends kept on open curves)."""
    n = len(pts)
    for _ in range(passes):
        q = []
        for i in range(n):
            if not closed and (i == 0 or i == n - 1):
                q.append(pts[i])
                continue
            a, b, c = pts[(i - 1) % n], pts[i], pts[(i + 1) % n]
            q.append(((a[0] + 2 * b[0] + c[0]) / 4, (a[1] + 2 * b[1] + c[1]) / 4))
        pts = q
    return pts


def wobble(pts, rng, amp, wavelength):
    """Displaces a polyline along its normals by a slow random wave (a hand's unsteadiness)."""
    ph1, ph2 = rng.uniform(0, 2 * math.pi), rng.uniform(0, 2 * math.pi)
    out, s = [], 0.0
    for i, p in enumerate(pts):
        if i:
            s += dist(pts[i - 1], p)
        n = normal_at(pts, i)
        d = amp * (0.7 * math.sin(2 * math.pi * s / wavelength + ph1) +
                   0.3 * math.sin(2 * math.pi * s / (0.37 * wavelength) + ph2))
        out.append(add(p, n, d))
    return out


# ---------------------------------------------------------------- the face's parts


class Face:
    """Named parts of one face from its landmarks and outline (canvas pixels)."""

    def __init__(self, rec):
        L = [tuple(p) for p in rec["landmarks"]]
        self.L = L
        self.outline_closed = bool(rec.get("outline_closed", True))
        # a hand follows the outline's shape, not the mesh's small steps along it
        self.outline = smooth([tuple(p) for p in rec["outline"]], self.outline_closed, passes=4)
        self.jaw = L[0:17]
        self.brow_r, self.brow_l = L[17:22], L[22:27]
        self.bridge, self.base = L[27:31], L[31:36]
        self.eye_r, self.eye_l = L[36:42], L[42:48]
        self.lips_outer, self.lips_inner = L[48:60], L[60:68]
        self.eye_dist = dist(mean(self.eye_r), mean(self.eye_l))
        self.mouth_open = dist(L[62], L[66]) > 2.0

    def eye_contour(self, eye):
        # 6 landmarks: corner, two upper, corner, two lower
        return spline(eye, closed=True, per_px=0.8)

    def upper_lid(self, eye):
        return spline(eye[0:4], per_px=0.8)

    def lower_lid(self, eye):
        return spline([eye[3], eye[4], eye[5], eye[0]], per_px=0.8)

    def brow(self, b):
        return spline(b, per_px=0.6)

    def nose_base(self):
        b = self.base
        w = dist(b[0], b[4])
        up = (0.0, -0.35 * w)
        wing_r = add(add(b[0], (-0.18 * w, 0.0)), up)   # the nostril wings curl up beside the base
        wing_l = add(add(b[4], (0.18 * w, 0.0)), up)
        return spline([wing_r, add(b[0], (-0.1 * w, 0.05 * w)), b[1], b[2], b[3], add(b[4], (0.1 * w, 0.05 * w)), wing_l],
                      per_px=0.8)

    def nose_bridge(self, side=-1):
        # one side of the bridge: from under the inner brow down towards the wing
        w = dist(self.base[0], self.base[4])
        top = add(self.bridge[0], (side * 0.12 * w, 0.0))
        mid = add(self.bridge[2], (side * 0.22 * w, 0.0))
        low = add(self.base[0 if side < 0 else 4], (side * 0.05 * w, -0.45 * w))
        return spline([top, mid, low], per_px=0.6)

    def mouth_line(self):
        L = self.L
        return spline([L[48], L[61], L[62], L[63], L[54]], per_px=0.8)

    def mouth_mid(self):
        L = self.L
        return spline([L[48], mean([L[61], L[67]]), mean([L[62], L[66]]), mean([L[63], L[65]]), L[54]], per_px=0.8)

    def lower_inner(self):
        L = self.L
        return spline([L[54], L[65], L[66], L[67], L[48]], per_px=0.8)

    def lips(self):
        return spline(self.lips_outer, closed=True, per_px=0.8)

    def outline_curve(self):
        return self.outline + ([self.outline[0]] if self.outline_closed else [])

    def face_only_outline(self):
        """The outline below a hairline (a brow height above the brows): open at the top."""
        brow_top = min(p[1] for p in self.brow_r + self.brow_l)
        chin = max(p[1] for p in self.outline)
        hair = brow_top - 0.28 * (chin - brow_top)
        pts = self.outline
        n = len(pts)
        inside = [p[1] > hair for p in pts]
        if all(inside) or not any(inside):
            return pts
        start = next(i for i in range(n) if inside[i] and not inside[i - 1])
        run = []
        i = start
        while inside[i % n] and len(run) < n:
            run.append(pts[i % n])
            i += 1
        return run


# ---------------------------------------------------------------- styles


def style_clean(face, rng, cv):
    """One steady line per part: outline, brows, closed almond eyes, nose bridge and base, lips."""
    w = 2.0
    cv.stroke(face.outline_curve(), w)
    for b in (face.brow_r, face.brow_l):
        cv.stroke(face.brow(b), w)
    for e in (face.eye_r, face.eye_l):
        cv.stroke(face.eye_contour(e), w, closed=True)
    cv.stroke(face.nose_bridge(-1), w)
    cv.stroke(face.nose_base(), w)
    cv.stroke(face.lips(), w, closed=True)
    cv.stroke(face.mouth_line(), w)
    if face.mouth_open:
        cv.stroke(face.lower_inner(), w)


def sketchy_strokes(cv, pts, rng, width, closed=False, gap_p=0.12):
    """Short overlapping strokes with jitter along a curve; some broken off, some drawn twice."""
    if closed:
        pts = pts + [pts[0]]
    L = arc_length(pts)
    s = rng.uniform(-4.0, 0.0)
    while s < L:
        seg = rng.uniform(10.0, 26.0)
        a, b = max(0.0, s), min(L, s + seg)
        if b - a > 2.0 and rng.random() > gap_p:
            part = sub_curve(pts, a, b)
            for _ in range(2 if rng.random() < 0.35 else 1):   # overdrawn now and then
                off = (rng.gauss(0, 0.9), rng.gauss(0, 0.9))
                ang = rng.gauss(0, 0.05)
                c = mean(part)
                rot = []
                for p in part:
                    dx, dy = p[0] - c[0], p[1] - c[1]
                    rot.append((c[0] + dx * math.cos(ang) - dy * math.sin(ang) + off[0],
                                c[1] + dx * math.sin(ang) + dy * math.cos(ang) + off[1]))
                cv.stroke(wobble(rot, rng, 0.5, 9.0), width)
        s += seg - rng.uniform(1.0, 5.0)   # overlap with the next stroke (or a small gap when negative)


def style_sketchy(face, rng, cv):
    """Short hairy strokes, jittered, broken and overdrawn; some parts left out."""
    w = rng.choice([1.5, 2.0])
    parts = [(face.outline_curve(), False)]
    for b in (face.brow_r, face.brow_l):
        if rng.random() > 0.1:
            parts.append((face.brow(b), False))
    for e in (face.eye_r, face.eye_l):
        parts.append((face.upper_lid(e), False))
        if rng.random() > 0.3:
            parts.append((face.lower_lid(e), False))
    if rng.random() > 0.4:
        parts.append((face.nose_bridge(rng.choice([-1, 1])), False))
    parts.append((face.nose_base(), False))
    parts.append((face.mouth_line(), False))
    L = face.L
    parts.append((spline([L[48], L[49], L[50], L[51], L[52], L[53], L[54]], per_px=0.8), False))   # upper lip
    if rng.random() > 0.35:
        parts.append((spline([L[54], L[55], L[56], L[57], L[58], L[59], L[48]], per_px=0.8), False))   # lower lip
    for pts, closed in parts:
        sketchy_strokes(cv, pts, rng, w, closed)


def style_cartoon(face, rng, cv):
    """Thick pen, few lines: face only (open at the top), arcs for brows and eyes, a hooked nose, one mouth line."""
    w = rng.choice([3.0, 3.5, 4.0])
    cv.stroke(spline(face.face_only_outline()[::2] or face.outline, per_px=0.5), w)
    for b in (face.brow_r, face.brow_l):
        cv.stroke(spline([b[0], b[2], b[4]], per_px=0.5), w)
    for e in (face.eye_r, face.eye_l):
        cv.stroke(face.upper_lid(e), w)
    nw = dist(face.base[0], face.base[4])
    hook = [face.bridge[1], add(face.bridge[3], (0.25 * nw, 0.0)), add(face.base[2], (0.1 * nw, 0.0)),
            add(face.base[1], (-0.15 * nw, -0.15 * nw))]
    cv.stroke(spline(hook, per_px=0.5), w)
    cv.stroke(face.mouth_mid(), w)


# The detailed style's extras, each of which --ablate-detailed leaves out in
# turn: which of them the networks misread.
DETAILED_EXTRAS = ("jaw", "hairline", "double_brows", "creases", "irises", "nostrils", "second_bridge", "folds")


def style_detailed(face, rng, cv, leave_out=()):
    """A careful drawing with extras the renderer never draws: double brows, lid creases, irises,
    nostrils, nasolabial folds, the jaw from the landmarks instead of the outline, a hairline arc.
    leave_out names extras to leave out (the jaw: the outline is drawn instead)."""
    w = 1.5
    if "jaw" in leave_out:
        cv.stroke(face.outline_curve(), w)
    else:
        jaw = spline(face.jaw, per_px=0.5)
        cv.stroke(jaw, w)
        top = min(p[1] for p in face.brow_r + face.brow_l)
        chin = face.jaw[8][1]
        hair_y = top - 0.30 * (chin - top)
        a, b = face.jaw[0], face.jaw[16]
        temple_r = (a[0] + 0.02 * face.eye_dist, (a[1] + hair_y) / 2)
        temple_l = (b[0] - 0.02 * face.eye_dist, (b[1] + hair_y) / 2)
        if "hairline" not in leave_out:
            cv.stroke(spline([a, temple_r, ((a[0] + b[0]) / 2, hair_y), temple_l, b], per_px=0.5), w)
    for br in (face.brow_r, face.brow_l):
        up = spline(br, per_px=0.6)
        cv.stroke(up, w)
        if "double_brows" not in leave_out:
            lo = spline([add(p, (0.0, 0.06 * face.eye_dist * (1 - abs(i - 2) / 3.0))) for i, p in enumerate(br)],
                        per_px=0.6)
            cv.stroke(lo, w)
    for e in (face.eye_r, face.eye_l):
        cv.stroke(face.eye_contour(e), w, closed=True)
        if "creases" not in leave_out:
            crease = [add(p, (0.0, -0.09 * face.eye_dist)) for p in e[0:4]]
            cv.stroke(spline(crease, per_px=0.6)[2:-2], w)
        if "irises" not in leave_out:
            c = mean(e)
            r = 0.4 * dist(mean(e[1:3]), mean(e[4:6])) + 0.5
            circle = [(c[0] + r * math.cos(t * math.pi / 8), c[1] + r * math.sin(t * math.pi / 8)) for t in range(16)]
            cv.stroke(circle, w, closed=True)
    cv.stroke(face.nose_base(), w)
    nw = dist(face.base[0], face.base[4])
    if "nostrils" not in leave_out:
        for k, s in ((1, -1), (3, 1)):   # nostrils: small ovals above the base beside its middle
            c = add(face.base[k], (0.05 * s * nw, -0.12 * nw))
            cv.stroke([(c[0] + 0.12 * nw * math.cos(t * math.pi / 4), c[1] + 0.06 * nw * math.sin(t * math.pi / 4))
                       for t in range(8)], 1.0, closed=True)
    cv.stroke(face.nose_bridge(-1), w)
    if "second_bridge" not in leave_out:
        cv.stroke(face.nose_bridge(1), w)
    cv.stroke(face.lips(), w, closed=True)
    cv.stroke(face.mouth_line(), w)
    if face.mouth_open:
        cv.stroke(face.lower_inner(), w)
    if "folds" not in leave_out:
        for wing, corner, s in ((face.base[0], face.L[48], -1), (face.base[4], face.L[54], 1)):   # nasolabial folds
            p0 = add(wing, (s * 0.35 * nw, -0.1 * nw))
            p2 = add(corner, (s * 0.3 * nw, 0.1 * nw))
            p1 = add(lerp(p0, p2, 0.5), (s * 0.2 * nw, 0.0))
            cv.stroke(spline([p0, p1, p2], per_px=0.5), 1.0)


STYLES = {"clean": style_clean, "sketchy": style_sketchy, "cartoon": style_cartoon, "detailed": style_detailed}


# ---------------------------------------------------------------- main


def montage(out_path, pngs):
    """The drawings side by side at half size (each 2 x 2 block's darkest pixel, so thin lines stay)."""
    cells = [read_png_grey(p) for p in pngs]
    cw = max(c[0] for c in cells) // 2
    ch = max(c[1] for c in cells) // 2
    gap = 2
    W, H = len(cells) * cw + (len(cells) - 1) * gap, ch
    img = bytearray([160]) * (W * H)
    for k, (w, h, g) in enumerate(cells):
        x0 = k * (cw + gap)
        for r in range(h // 2):
            for c in range(w // 2):
                i = 2 * r * w + 2 * c
                img[r * W + x0 + c] = min(g[i], g[i + 1], g[i + w], g[i + w + 1])
    rows = [img[r * W:(r + 1) * W] for r in range(H)]
    with open(out_path, "wb") as f:
        f.write(png_bytes(W, H, rows))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("faces")
    ap.add_argument("out_dir")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--styles", default=",".join(STYLES))
    ap.add_argument("--montage", default="")
    ap.add_argument("--montage-faces", type=int, default=8)
    ap.add_argument("--ablate-detailed", action="store_true",
                    help="also write detailed_no_<extra>/ for each extra, and detailed_plain/ with only the jaw and hairline")
    a = ap.parse_args()
    try:
        doc = json.load(open(a.faces))
        canvas = doc["header"]["canvas"]
        W, H = int(canvas["width"]), int(canvas["height"])
        faces = doc["faces"]
    except (OSError, ValueError, KeyError, TypeError) as e:
        sys.exit("draw_faces_independent: %s: not a readable face set (%s)" % (a.faces, e))
    styles = [s for s in a.styles.split(",") if s]
    for s in styles:
        if s not in STYLES:
            sys.exit("draw_faces_independent: unknown style %r (have %s)" % (s, ", ".join(STYLES)))
    # (folder, style whose seed it takes, drawing function)
    jobs = [(s, s, STYLES[s]) for s in styles]
    if a.ablate_detailed:
        def leaving_out(names):
            return lambda face, rng, cv: style_detailed(face, rng, cv, names)
        jobs += [("detailed_no_" + x, "detailed", leaving_out((x,))) for x in DETAILED_EXTRAS]
        jobs.append(("detailed_plain", "detailed", leaving_out(DETAILED_EXTRAS[2:])))
    for folder, s, draw in jobs:
        os.makedirs(os.path.join(a.out_dir, folder), exist_ok=True)
        for rec in faces:
            rng = random.Random("%d/%s/%s" % (a.seed, s, rec["id"]))
            cv = Canvas(W, H)
            draw(Face(rec), rng, cv)
            write_png(os.path.join(a.out_dir, folder, rec["id"] + ".png"), cv)
        print("%s: %d faces" % (os.path.join(a.out_dir, folder), len(faces)))
    if a.montage:
        os.makedirs(a.montage, exist_ok=True)
        ids = [rec["id"] for rec in faces[:a.montage_faces]]
        for s in sorted(os.listdir(a.out_dir)):
            d = os.path.join(a.out_dir, s)
            pngs = [os.path.join(d, i + ".png") for i in ids]
            if os.path.isdir(d) and all(os.path.exists(p) for p in pngs):
                montage(os.path.join(a.montage, s + ".png"), pngs)
                print("montage: %s" % os.path.join(a.montage, s + ".png"))


if __name__ == "__main__":
    main()
