#!/usr/bin/env python3
"""Draws the gesture validation set (tests/data/gestures_validation.json).

A second outside set, written only from the class definitions in
docs/gestures.md ("line: a roughly straight stroke", "region: a closed
lasso", "<", ">", "k cursive loops above the baseline", "the same loops
hanging below"); it shares no code with the training generator or with
scripts/draw_gestures_independent.py. Choices about the classifier are made
on it and on the generator's calibration set; the independent set only
measures.

Every stroke is drawn as a pen moving in time: a path is built as a spline
through key points, the pen's speed along it varies (slow into corners, by
the two-thirds power law, with uneven bursts), the tablet samples it at a
fixed rate, and a tremor of the hand (8-12 Hz) and sensor noise are added.
Styles: tablet (tremor, uneven speed), hurried (fast, sparse samples,
narrow loops, long tails), overshoot (ends run past where they should stop),
tiny (35-70 px) and large (150-240 px); all placed anywhere on the
256 x 256 canvas. Standard library only, deterministic for --seed.

    python3 scripts/draw_gestures_validation.py [--seed 11] [-o tests/data/gestures_validation.json]
        [--picture docs/gesture_validation.png]
"""
import argparse
import json
import math
import random

CANVAS = 256.0
CLASSES = ["line", "region", "left_arrow", "right_arrow",
           "up_roll_1", "up_roll_2", "up_roll_3",
           "down_roll_1", "down_roll_2", "down_roll_3"]
STYLES = ["tablet", "hurried", "overshoot", "tiny", "large"]


# ---------------------------------------------------------------- paths

def catmull_rom(keys, per_span=24, closed=False):
    """A smooth path through the key points (centripetal-free, uniform)."""
    pts = list(keys)
    if closed:
        ext = [pts[-1]] + pts + [pts[0], pts[1]]
    else:
        ext = [pts[0]] + pts + [pts[-1]]
    out = []
    for i in range(1, len(ext) - 2):
        p0, p1, p2, p3 = ext[i - 1], ext[i], ext[i + 1], ext[i + 2]
        for j in range(per_span):
            t = j / per_span
            t2, t3 = t * t, t * t * t
            out.append(tuple(0.5 * ((2 * p1[d]) + (-p0[d] + p2[d]) * t
                                    + (2 * p0[d] - 5 * p1[d] + 4 * p2[d] - p3[d]) * t2
                                    + (-p0[d] + 3 * p1[d] - 3 * p2[d] + p3[d]) * t3)
                             for d in range(2)))
    out.append(ext[-2])
    return out


def densify(path, step=0.5):
    """Points at most `step` apart along the polyline."""
    out = [path[0]]
    for a, b in zip(path, path[1:]):
        d = math.dist(a, b)
        n = max(1, int(d / step))
        for i in range(1, n + 1):
            out.append((a[0] + (b[0] - a[0]) * i / n, a[1] + (b[1] - a[1]) * i / n))
    return out


def transform(path, scale, angle, shift):
    c, s = math.cos(angle), math.sin(angle)
    return [(shift[0] + scale * (c * x - s * y), shift[1] + scale * (s * x + c * y)) for x, y in path]


def bbox(path):
    xs = [p[0] for p in path]
    ys = [p[1] for p in path]
    return min(xs), min(ys), max(xs), max(ys)


def place(path, size, rnd):
    """Scales the path (y up, any units) so its larger side is `size` px,
    flips it to canvas rows (y down) and puts it anywhere on the canvas."""
    x0, y0, x1, y1 = bbox(path)
    k = size / max(1e-9, max(x1 - x0, y1 - y0))
    p = [((x - x0) * k, (y1 - y) * k) for x, y in path]
    w, h = (x1 - x0) * k, (y1 - y0) * k
    ox = rnd.uniform(3, max(3.0, CANVAS - 3 - w))
    oy = rnd.uniform(3, max(3.0, CANVAS - 3 - h))
    return [(x + ox, y + oy) for x, y in p]


# ---------------------------------------------------------------- the pen

def pen_trace(path, style, rnd):
    """Samples the path as a tablet would: speed along it, fixed rate, tremor."""
    p = densify(path, 0.5)
    n = len(p)
    # Curvature at each point (turn per unit length over a short window).
    curv = [0.0] * n
    w = 6
    for i in range(w, n - w):
        a = (p[i][0] - p[i - w][0], p[i][1] - p[i - w][1])
        b = (p[i + w][0] - p[i][0], p[i + w][1] - p[i][1])
        ang = abs(math.atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1]))
        curv[i] = ang / max(1e-6, math.hypot(*a) + math.hypot(*b))
    fast = style == "hurried"
    v_mean = rnd.uniform(600, 1200) if fast else rnd.uniform(200, 700)  # px/s
    burst_f, burst_ph = rnd.uniform(1, 4), rnd.uniform(0, 2 * math.pi)
    times = [0.0]
    for i in range(1, n):
        s = i / (n - 1)
        ramp = 0.35 + 0.65 * math.sin(math.pi * min(1.0, max(0.0, s))) ** 0.5
        power = (1.0 / (1.0 + 25.0 * curv[i])) ** (1.0 / 3.0)  # slow into corners
        burst = 1.0 + 0.45 * math.sin(2 * math.pi * burst_f * s + burst_ph)
        v = max(30.0, v_mean * ramp * power * burst)
        times.append(times[-1] + math.dist(p[i], p[i - 1]) / v)
    rate = rnd.choice([60.0, 90.0, 120.0]) if fast else rnd.choice([100.0, 133.0, 200.0, 240.0])
    amp = 0.25 if fast else rnd.uniform(0.3, 1.3) if style == "tablet" else rnd.uniform(0.2, 0.7)
    f1, f2 = rnd.uniform(8, 12), rnd.uniform(8, 12)
    ph1, ph2 = rnd.uniform(0, 6.3), rnd.uniform(0, 6.3)
    out = []
    t, j, T = 0.0, 0, times[-1]
    while t <= T:
        while j + 1 < n and times[j + 1] < t:
            j += 1
        if j + 1 < n:
            f = (t - times[j]) / max(1e-12, times[j + 1] - times[j])
            x = p[j][0] + (p[j + 1][0] - p[j][0]) * f
            y = p[j][1] + (p[j + 1][1] - p[j][1]) * f
        else:
            x, y = p[-1]
        x += amp * math.sin(2 * math.pi * f1 * t + ph1) + rnd.gauss(0, 0.2)
        y += amp * math.sin(2 * math.pi * f2 * t + ph2) + rnd.gauss(0, 0.2)
        out.append((x, y))
        t += 1.0 / rate
    out.append(p[-1])
    return [(round(min(CANVAS - 1, max(0.0, x)), 2), round(min(CANVAS - 1, max(0.0, y)), 2)) for x, y in out]


def size_for(style, rnd):
    if style == "tiny":
        return rnd.uniform(35, 70)
    if style == "large":
        return rnd.uniform(150, 240)
    return rnd.uniform(55, 150)


# ---------------------------------------------------------------- gestures (y up)

def draw_line(style, rnd):
    length = 1.0
    bend = rnd.uniform(-0.04, 0.04)
    keys = [(0, 0), (0.33, bend + rnd.uniform(-0.015, 0.015)),
            (0.66, bend + rnd.uniform(-0.015, 0.015)), (1, 0)]
    if style == "overshoot":  # the pen runs on and drifts off its course at the end
        keys.append((1.08, rnd.choice([-1, 1]) * rnd.uniform(0.01, 0.04)))
    path = catmull_rom(keys, 30)
    return transform(path, length, rnd.uniform(0, 2 * math.pi), (0, 0))


def draw_region(style, rnd):
    m = rnd.randint(4, 9)
    aspect = math.exp(rnd.uniform(math.log(0.35), math.log(1.0)))
    squareness = rnd.uniform(0, 1)  # 0 round, 1 like a rounded box
    keys = []
    start = rnd.uniform(0, 2 * math.pi)
    for i in range(m):
        a = start + 2 * math.pi * i / m
        c, s = math.cos(a), math.sin(a)
        # A superellipse radius pulls a round lasso towards a box.
        e = 2 + 4 * squareness
        r = (abs(c) ** e + abs(s) ** e) ** (-1 / e)
        r *= rnd.uniform(0.8, 1.15)
        keys.append((r * c, aspect * r * s))
    loop = catmull_rom(keys, 20, closed=True)
    # Where the pen ends: short of the start (a gap) or past it.
    if style == "overshoot":
        extra = rnd.uniform(0.1, 0.3)
    else:
        extra = rnd.uniform(-0.06, 0.1)
    n = len(loop) - 1
    cut = int(n * (1 + extra))
    path = [loop[i % n] for i in range(max(8, cut))]
    if rnd.random() < 0.5:
        path.reverse()
    return transform(path, 1.0, rnd.uniform(0, 2 * math.pi), (0, 0))


def draw_arrow(left, style, rnd):
    """"<" (apex on the left) or ">"; drawn from either arm's end."""
    opening = math.radians(rnd.uniform(35, 115))
    arm1, arm2 = rnd.uniform(0.7, 1.2), rnd.uniform(0.7, 1.2)
    tilt = math.radians(rnd.uniform(-15, 15))
    dx = 1 if left else -1
    top = (dx * arm1 * math.cos(opening / 2 + tilt), arm1 * math.sin(opening / 2 + tilt))
    bot = (dx * arm2 * math.cos(opening / 2 - tilt), -arm2 * math.sin(opening / 2 - tilt))
    apex = (0.0, 0.0)
    roundness = rnd.uniform(0.0, 0.12)
    near_top = (top[0] * roundness, top[1] * roundness)
    near_bot = (bot[0] * roundness, bot[1] * roundness)
    mid_top = (top[0] * 0.5 + rnd.uniform(-0.04, 0.04), top[1] * 0.5 + rnd.uniform(-0.04, 0.04))
    mid_bot = (bot[0] * 0.5 + rnd.uniform(-0.04, 0.04), bot[1] * 0.5 + rnd.uniform(-0.04, 0.04))
    if roundness > 0.04:
        corner = [near_top, (apex[0] - dx * roundness * 0.3, 0.0), near_bot]
        keys = [top, mid_top] + corner + [mid_bot, bot]
        path = catmull_rom(keys, 16)
    else:
        path = catmull_rom([top, mid_top, apex], 16)[:-1] + catmull_rom([apex, mid_bot, bot], 16)
    if style == "overshoot":  # the second arm runs on past where it should stop
        end, before = path[-1], path[-5]
        ext = rnd.uniform(0.08, 0.2)
        path.append((end[0] + (end[0] - before[0]) * ext * 8, end[1] + (end[1] - before[1]) * ext * 8))
    if rnd.random() < 0.5:
        path.reverse()
    return path


def loop_keys(x, width, height, lean):
    """One cursive loop above y = 0 drawn left to right, counter-clockwise:
    up and forward, over the top backwards, down across the upstroke, on."""
    return [(x + 0.55 * width + lean, 0.45 * height),
            (x + 0.5 * width + lean * 1.5, 0.95 * height),
            (x + 0.1 * width + lean * 1.5, 0.8 * height),
            (x + 0.05 * width + lean, 0.35 * height),
            (x + 0.4 * width, 0.02 * height)]


def draw_roll(loops, up, style, rnd):
    height = rnd.uniform(0.6, 1.6) if style != "hurried" else rnd.uniform(1.2, 2.4)
    width = rnd.uniform(0.6, 1.3) if style != "hurried" else rnd.uniform(0.4, 0.8)
    lean = rnd.uniform(-0.15, 0.3)
    keys = [(0.0, 0.0)]
    x = rnd.uniform(0.1, 0.8) if rnd.random() < 0.8 else 0.02  # lead-in along the baseline
    keys.append((x, rnd.uniform(-0.03, 0.03)))
    for k in range(loops):
        w = width * rnd.uniform(0.75, 1.25)
        h = height * rnd.uniform(0.75, 1.25)
        keys += loop_keys(x, w, h, lean)
        x += w * rnd.uniform(0.7, 1.3)
        keys.append((x, rnd.uniform(-0.03, 0.05)))
    tail = rnd.uniform(0.2, 1.0) * (2.0 if style in ("overshoot", "hurried") else 1.0)
    keys.append((x + tail, rnd.uniform(-0.05, 0.1)))
    path = catmull_rom(keys, 14)
    if not up:
        path = [(px, -py) for px, py in path]
    if rnd.random() < 0.5:  # written right to left: mirrored, so the loops keep their side
        path = [(-px, py) for px, py in path]
    ang = math.radians(rnd.uniform(-12, 12))
    return transform(path, 1.0, ang, (0, 0))


def draw_gesture(cls, style, rnd):
    if cls == "line":
        return draw_line(style, rnd)
    if cls == "region":
        return draw_region(style, rnd)
    if cls in ("left_arrow", "right_arrow"):
        return draw_arrow(cls == "left_arrow", style, rnd)
    loops = int(cls[-1])
    return draw_roll(loops, cls.startswith("up"), style, rnd)


def turns(path):
    """Net turning of a path in full turns (to check a roll has its loops)."""
    q = [path[0]]
    for p in path[1:]:
        if math.dist(p, q[-1]) >= 3:
            q.append(p)
    total = 0.0
    for a, b, c in zip(q, q[1:], q[2:]):
        u = (b[0] - a[0], b[1] - a[1])
        v = (c[0] - b[0], c[1] - b[1])
        total += math.atan2(u[0] * v[1] - u[1] * v[0], u[0] * v[0] + u[1] * v[1])
    return abs(total) / (2 * math.pi)


# ---------------------------------------------------------------- non-gestures (y up)

def ng_jaw(rnd):
    """A face outline from ear to ear under the chin (open, U-shaped)."""
    w, h = 1.0, rnd.uniform(0.8, 1.4)
    chin = rnd.uniform(0.15, 0.4)
    keys = [(-w, h * 0.2), (-w * 0.95, -h * 0.3), (-w * 0.6, -h * 0.8), (-chin, -h), (chin, -h),
            (w * 0.6, -h * 0.8), (w * 0.95, -h * 0.3), (w, h * 0.2)]
    return catmull_rom(keys, 16)


def ng_brow(rnd):
    """An eyebrow or a mouth: a clearly curved arc (sagitta 0.2-0.45 of the chord)."""
    sag = rnd.uniform(0.2, 0.45) * rnd.choice([-1, 1])
    keys = [(-1, 0), (-0.5, sag * 0.8), (0, sag), (0.5, sag * 0.75), (1, rnd.uniform(-0.1, 0.1))]
    return transform(catmull_rom(keys, 18), 1.0, math.radians(rnd.uniform(-25, 25)), (0, 0))


def ng_nose(rnd):
    """A nose: down the bridge, a hook round the tip, back to the nostril."""
    d = rnd.choice([-1, 1])
    keys = [(0, 1), (d * 0.1, 0.3), (d * 0.25, -0.3), (d * 0.15, -0.55), (-d * 0.1, -0.5), (-d * 0.3, -0.35)]
    return catmull_rom(keys, 18)


def ng_check(rnd):
    """A tick: a short arm down, a long arm up."""
    keys = [(-0.5, 0.2), (-0.15, -0.4), (0.9, 0.8 + rnd.uniform(-0.2, 0.2))]
    return catmull_rom([keys[0], ((keys[0][0] + keys[1][0]) / 2, (keys[0][1] + keys[1][1]) / 2), keys[1]], 12)[:-1] + \
        catmull_rom([keys[1], ((keys[1][0] + keys[2][0]) / 2, (keys[1][1] + keys[2][1]) / 2), keys[2]], 12)


def ng_vee(rnd):
    """A "V" or a caret "^": an arrow that points up or down, not left or right."""
    sgn = rnd.choice([-1, 1])
    a = math.radians(rnd.uniform(25, 55))
    return [(-math.sin(a), sgn * math.cos(a)), (0, 0), (math.sin(a), sgn * math.cos(a))]


def ng_hair(rnd):
    """Hair or a fringe: a wavy run of bumps without loops."""
    n = rnd.randint(3, 7)
    keys = []
    for i in range(2 * n + 1):
        keys.append((i / (2 * n), (0.12 if i % 2 else -0.02) * rnd.uniform(0.6, 1.4)))
    return transform(catmull_rom(keys, 10), 1.0, math.radians(rnd.uniform(-30, 30)), (0, 0))


def ng_letter_m(rnd):
    """An "m" or "n": arches without loops."""
    n = rnd.randint(2, 3)
    keys = [(0, 0), (0, 0.8)]
    for i in range(n):
        keys += [(i + 0.5, 1.0), (i + 1, 0.6), (i + 1, 0.0)]
        if i + 1 < n:
            keys.append((i + 1, 0.6))
    return catmull_rom(keys, 10)


def ng_star(rnd):
    """A five-pointed star in one stroke."""
    start = rnd.uniform(0, 2 * math.pi)
    pts = [(math.cos(start + 4 * math.pi * i / 5), math.sin(start + 4 * math.pi * i / 5)) for i in range(6)]
    out = [pts[0]]
    for a, b in zip(pts, pts[1:]):
        for j in range(1, 9):
            out.append((a[0] + (b[0] - a[0]) * j / 8, a[1] + (b[1] - a[1]) * j / 8))
    return out


def ng_eight(rnd):
    """A figure eight (two loops turning opposite ways)."""
    return [(math.sin(2 * math.pi * t / 200), 0.6 * math.sin(4 * math.pi * t / 200)) for t in range(201)]


def ng_coil(rnd):
    """A coil of 4-6 loops along a line: more loops than a roll has."""
    n = rnd.randint(4, 6)
    return [(t / 60 - 0.9 * math.sin(2 * math.pi * t / 60 * 1.0),
             1.0 - 0.9 * math.cos(2 * math.pi * t / 60)) for t in range(60 * n + 1)]


def ng_hatch(rnd):
    """Shading: back-and-forth strokes across a patch."""
    n = rnd.randint(4, 9)
    keys = []
    for i in range(n):
        keys.append(((i % 2) * 1.0 + rnd.uniform(-0.1, 0.1), i * 0.15 + rnd.uniform(-0.03, 0.03)))
    out = [keys[0]]
    for a, b in zip(keys, keys[1:]):
        for j in range(1, 11):
            out.append((a[0] + (b[0] - a[0]) * j / 10, a[1] + (b[1] - a[1]) * j / 10))
    return out


def ng_letter_c(rnd):
    """A "c" or a half circle: an open arc of 160-250 degrees."""
    span = math.radians(rnd.uniform(160, 250))
    a0 = rnd.uniform(0, 2 * math.pi)
    return [(math.cos(a0 + span * t / 60), math.sin(a0 + span * t / 60)) for t in range(61)]


def ng_ear(rnd):
    """An ear: a "C" with a small curl inside at its end."""
    out = [(0.5 * math.cos(math.pi / 2 - math.pi * t / 40), math.sin(math.pi / 2 - math.pi * t / 40)) for t in range(41)]
    out += [(0.1 + 0.2 * math.cos(-math.pi / 2 + math.pi * 0.8 * t / 20), -0.6 + 0.3 * math.sin(-math.pi / 2 + math.pi * 0.8 * t / 20))
            for t in range(1, 21)]
    return out


NON_GESTURES = [ng_jaw, ng_brow, ng_nose, ng_check, ng_vee, ng_hair, ng_letter_m, ng_star,
                ng_eight, ng_coil, ng_hatch, ng_letter_c, ng_ear]


# ---------------------------------------------------------------- the set

def finish(path, style, rnd, size=None):
    size = size if size is not None else size_for(style, rnd)
    return pen_trace(place(path, size, rnd), style, rnd)


def write_picture(path, strokes, cell=128):
    """A PNG (zlib, no libraries): one row per style, one column per class,
    the first of each; then a row of non-gestures. Strokes where they lie."""
    import struct
    import zlib
    rows = []
    for style in STYLES:
        rows.append([next(s for s in strokes if s["class"] == c and s["style"] == style) for c in CLASSES])
    rows.append([s for s in strokes if s["class"] == "none"][:len(CLASSES)])
    W, H = cell * len(CLASSES), cell * len(rows)
    img = bytearray([255]) * (W * H)
    k = CANVAS / cell
    for r, row in enumerate(rows):
        for c, s in enumerate(row):
            ox, oy = c * cell, r * cell
            for i in range(cell):
                img[oy * W + ox + i] = 200
                img[(oy + i) * W + ox] = 200
            pts = s["points"]
            for a, b in zip(pts, pts[1:]):
                n = max(1, int(max(abs(b[0] - a[0]), abs(b[1] - a[1])) / k) + 1)
                for i in range(n + 1):
                    x = int((a[0] + (b[0] - a[0]) * i / n) / k)
                    y = int((a[1] + (b[1] - a[1]) * i / n) / k)
                    if 0 <= x < cell and 0 <= y < cell:
                        img[(oy + y) * W + ox + x] = 0
    raw = b"".join(b"\x00" + bytes(img[y * W:(y + 1) * W]) for y in range(H))

    def chunk(tag, body):
        return struct.pack(">I", len(body)) + tag + body + struct.pack(">I", zlib.crc32(tag + body) & 0xFFFFFFFF)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, 0, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--per-class", type=int, default=40)
    ap.add_argument("--non-gestures", type=int, default=156)
    ap.add_argument("-o", "--out", default="tests/data/gestures_validation.json")
    ap.add_argument("--picture", help="also write a PNG of the styles and classes")
    a = ap.parse_args()
    rnd = random.Random(a.seed)
    strokes = []
    for cls in CLASSES:
        for i in range(a.per_class):
            style = STYLES[i % len(STYLES)]
            for _ in range(30):  # a roll whose spline lost (or gained) a loop is drawn again
                path = draw_gesture(cls, style, rnd)
                if not cls[-1].isdigit() or abs(turns(transform(path, 100, 0, (0, 0))) - int(cls[-1])) < 0.35:
                    break
            strokes.append({"class": cls, "style": style, "points": finish(path, style, rnd)})
    for i in range(a.non_gestures):
        style = STYLES[i % len(STYLES)]
        fn = NON_GESTURES[i % len(NON_GESTURES)]
        # Face parts at the size they have in a face sketch (the jaw large).
        size = rnd.uniform(140, 240) if fn is ng_jaw else None
        strokes.append({"class": "none", "style": style + "/" + fn.__name__[3:],
                        "points": finish(fn(rnd), style, rnd, size)})
    doc = {"version": 1, "generator": "scripts/draw_gestures_validation.py", "seed": a.seed, "strokes": strokes}
    with open(a.out, "w") as f:
        json.dump(doc, f, separators=(",", ":"))
        f.write("\n")
    print("wrote %s: %d strokes" % (a.out, len(strokes)))
    if a.picture:
        write_picture(a.picture, strokes)
        print("wrote %s" % a.picture)


if __name__ == "__main__":
    main()
