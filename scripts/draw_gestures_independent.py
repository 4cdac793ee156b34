#!/usr/bin/env python3
"""Independent test-set drawer for the pen-gesture classifier.

This is an INDEPENDENT drawer, written from the written class definitions
only (line, region, left/right arrow, up/down roll with 1-3 loops, and
non-gestures).  It shares no code and no construction ideas-by-copy with the
project's training stroke generator (engine/offline/gesture_strokes.*, engine/gesture*,
nn/): none of those files were read while writing it.  Its purpose is to give
the classifier strokes that it has not been shaped around.

Python 3 standard library only.  Deterministic from --seed.

Canvas: 256 x 256 px, x right, y DOWN, origin top-left.  Internally the roll
constructors work in "math" coordinates (y up) and are flipped at the end.

Usage:
  draw_gestures_independent.py [--seed 7] [--out tests/data/gestures_independent.json]
                               [--png-dir DIR] [--check]
"""

import argparse
import bisect
import json
import math
import os
import random
import struct
import sys
import zlib

CANVAS = 256
TAU = 2.0 * math.pi
HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_OUT = os.path.normpath(os.path.join(HERE, "..", "tests", "data", "gestures_independent.json"))

GESTURE_CLASSES = ["line", "region", "left_arrow", "right_arrow",
                   "up_roll_1", "up_roll_2", "up_roll_3",
                   "down_roll_1", "down_roll_2", "down_roll_3"]
PER_CLASS = 40
NONE_TYPES = ["tick", "short_dash", "dot", "s_curve", "spiral", "zigzag_hatch",
              "mw_wave", "long_wander", "face_oval", "letter_z"]
PER_NONE_TYPE = 12


# --------------------------------------------------------------------------
# small geometry toolbox
# --------------------------------------------------------------------------

def lerp(a, b, t):
    return (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t)


def dist(a, b):
    return math.hypot(b[0] - a[0], b[1] - a[1])


def smoothstep(t):
    t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
    return t * t * (3.0 - 2.0 * t)


def path_length(pts):
    return sum(dist(pts[i], pts[i + 1]) for i in range(len(pts) - 1))


def bbox(pts):
    xs = [p[0] for p in pts]
    ys = [p[1] for p in pts]
    return min(xs), min(ys), max(xs), max(ys)


def extent(pts):
    x0, y0, x1, y1 = bbox(pts)
    return max(x1 - x0, y1 - y0)


def centroid(pts):
    n = float(len(pts))
    return (sum(p[0] for p in pts) / n, sum(p[1] for p in pts) / n)


def rotate(pts, ang, c=(0.0, 0.0)):
    ca, sa = math.cos(ang), math.sin(ang)
    return [(c[0] + (x - c[0]) * ca - (y - c[1]) * sa,
             c[1] + (x - c[0]) * sa + (y - c[1]) * ca) for x, y in pts]


def scale_to_extent(pts, size):
    x0, y0, x1, y1 = bbox(pts)
    e = max(x1 - x0, y1 - y0, 1e-9)
    s = size / e
    cx, cy = (x0 + x1) / 2.0, (y0 + y1) / 2.0
    return [((x - cx) * s, (y - cy) * s) for x, y in pts]


def densify(pts, step=0.5):
    """Linear subdivision so that no segment is longer than `step`."""
    out = [pts[0]]
    for i in range(len(pts) - 1):
        a, b = pts[i], pts[i + 1]
        d = dist(a, b)
        if d < 1e-9:
            continue
        n = max(1, int(math.ceil(d / step)))
        for j in range(1, n + 1):
            out.append(lerp(a, b, j / float(n)))
    return out


def cubic(p0, p1, p2, p3, n):
    out = []
    for i in range(n + 1):
        t = i / float(n)
        u = 1.0 - t
        a, b, c, d = u * u * u, 3 * u * u * t, 3 * u * t * t, t * t * t
        out.append((a * p0[0] + b * p1[0] + c * p2[0] + d * p3[0],
                    a * p0[1] + b * p1[1] + c * p2[1] + d * p3[1]))
    return out


def quad(p0, p1, p2, n):
    out = []
    for i in range(n + 1):
        t = i / float(n)
        u = 1.0 - t
        out.append((u * u * p0[0] + 2 * u * t * p1[0] + t * t * p2[0],
                    u * u * p0[1] + 2 * u * t * p1[1] + t * t * p2[1]))
    return out


def spline_through(ctrl, closed=False, per=24):
    """Centripetal Catmull-Rom through the via points (no cusps, no spurious loops)."""
    P = list(ctrl)
    if closed:
        ext = [P[-1]] + P + [P[0], P[1]]
        nseg = len(P)
    else:
        first = (2 * P[0][0] - P[1][0], 2 * P[0][1] - P[1][1])
        last = (2 * P[-1][0] - P[-2][0], 2 * P[-1][1] - P[-2][1])
        ext = [first] + P + [last]
        nseg = len(P) - 1
    out = []
    for s in range(nseg):
        p0, p1, p2, p3 = ext[s], ext[s + 1], ext[s + 2], ext[s + 3]
        t0 = 0.0
        t1 = t0 + max(dist(p0, p1), 1e-6) ** 0.5
        t2 = t1 + max(dist(p1, p2), 1e-6) ** 0.5
        t3 = t2 + max(dist(p2, p3), 1e-6) ** 0.5
        for i in range(per):
            t = t1 + (t2 - t1) * i / float(per)
            a1 = lerp(p0, p1, (t - t0) / (t1 - t0))
            a2 = lerp(p1, p2, (t - t1) / (t2 - t1))
            a3 = lerp(p2, p3, (t - t2) / (t3 - t2))
            b1 = lerp(a1, a2, (t - t0) / (t2 - t0))
            b2 = lerp(a2, a3, (t - t1) / (t3 - t1))
            out.append(lerp(b1, b2, (t - t1) / (t2 - t1)))
    out.append(P[0] if closed else P[-1])
    return out


def arclen_table(pts):
    s = [0.0]
    for i in range(len(pts) - 1):
        s.append(s[-1] + dist(pts[i], pts[i + 1]))
    return s


def at_arclen(pts, s, pos):
    if pos <= 0:
        return pts[0]
    if pos >= s[-1]:
        return pts[-1]
    i = bisect.bisect_right(s, pos) - 1
    i = min(max(i, 0), len(pts) - 2)
    seg = s[i + 1] - s[i]
    t = 0.0 if seg < 1e-12 else (pos - s[i]) / seg
    return lerp(pts[i], pts[i + 1], t)


# --------------------------------------------------------------------------
# pen simulation: tremor, non-uniform speed sampling, placement
# --------------------------------------------------------------------------

def add_tremor(rng, pts, amp, fine=False):
    """Low-frequency wobble as a function of travelled distance (about `amp` px at most)."""
    s = arclen_table(pts)
    comps = []
    for axis in (0, 1):
        ws = [rng.uniform(0.3, 1.0) for _ in range(3)]
        tot = sum(ws)
        for w in ws:
            comps.append((axis, amp * w / tot, rng.uniform(14.0, 65.0), rng.uniform(0, TAU)))
        if fine:  # a faster, smaller shake on top (nervous hand)
            comps.append((axis, amp * 0.3, rng.uniform(4.5, 9.0), rng.uniform(0, TAU)))
    out = []
    for (x, y), si in zip(pts, s):
        d = [0.0, 0.0]
        for axis, a, lam, ph in comps:
            d[axis] += a * math.sin(TAU * si / lam + ph)
        out.append((x + d[0], y + d[1]))
    return out


def local_curvature(pts, s, half=3.0):
    """|turning| per px, measured over a window of +-half px of path."""
    n = len(pts)
    kap = [0.0] * n
    j0 = 0
    j1 = 0
    for i in range(n):
        while s[i] - s[j0] > half and j0 < i:
            j0 += 1
        if j1 < i:
            j1 = i
        while j1 < n - 1 and s[j1] - s[i] < half:
            j1 += 1
        if j0 == i or j1 == i:
            continue
        h1 = math.atan2(pts[i][1] - pts[j0][1], pts[i][0] - pts[j0][0])
        h2 = math.atan2(pts[j1][1] - pts[i][1], pts[j1][0] - pts[i][0])
        dt = (h2 - h1 + math.pi) % TAU - math.pi
        kap[i] = abs(dt) / max(s[j1] - s[j0], 1e-6) * 2.0
    # a little smoothing
    sm = kap[:]
    for i in range(n):
        a, b = max(0, i - 3), min(n, i + 4)
        sm[i] = sum(kap[a:b]) / float(b - a)
    return sm


def pen_sample(rng, pts, vmax, vmin=1.0, jitter=0.15):
    """Resample a dense path like a digitiser would: one point per time tick, the pen
    being slow in curvy parts and at the start/end, fast on straight runs."""
    pts = densify(pts, 0.5)
    s = arclen_table(pts)
    L = s[-1]
    if L < 1e-6:
        return [pts[0]]
    kap = local_curvature(pts, s)
    k0 = 1.0 / 30.0
    la = rng.uniform(5.0, 18.0)
    lb = rng.uniform(4.0, 14.0)
    mlam = rng.uniform(40.0, 120.0)
    mph = rng.uniform(0, TAU)
    mamp = rng.uniform(0.05, 0.2)

    def speed(pos):
        i = min(bisect.bisect_right(s, pos), len(kap) - 1)
        k = max(kap[i], 1e-6)
        v = vmax * min(1.0, (k0 / k) ** (1.0 / 3.0))
        v *= (0.45 + 0.55 * smoothstep(pos / la)) * (0.5 + 0.5 * smoothstep((L - pos) / lb))
        v *= 1.0 + mamp * math.sin(TAU * pos / mlam + mph)
        return v

    out = [pts[0]]
    pos = 0.0
    while True:
        step = speed(pos) * rng.uniform(1.0 - jitter, 1.0 + jitter)
        step = min(4.0, max(vmin, step))
        pos += step
        if pos >= L - 0.6:
            break
        out.append(at_arclen(pts, s, pos))
    out.append(pts[-1])
    # digitiser quantisation noise
    return [(x + rng.gauss(0, 0.06), y + rng.gauss(0, 0.06)) for x, y in out]


def place(rng, pts, margin=3.0):
    """Translate (not centre!) to a random spot of the canvas where the stroke fits."""
    x0, y0, x1, y1 = bbox(pts)
    room = CANVAS - 2 * margin - 0.5
    e = max(x1 - x0, y1 - y0)
    if e > room:
        cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
        f = room / e
        pts = [(cx + (x - cx) * f, cy + (y - cy) * f) for x, y in pts]
        x0, y0, x1, y1 = bbox(pts)
    tx = rng.uniform(margin - x0, CANVAS - margin - 0.5 - x1)
    ty = rng.uniform(margin - y0, CANVAS - margin - 0.5 - y1)
    return [(x + tx, y + ty) for x, y in pts]


def pen(rng, path, tremor=(0.3, 0.9), fine=False, vmax=(2.6, 3.6)):
    """path is already in pixel units (any position); returns a placed pen stroke."""
    d = densify(path, 0.5)
    d = add_tremor(rng, d, rng.uniform(*tremor), fine)
    p = pen_sample(rng, d, rng.uniform(*vmax))
    return place(rng, p)


def sample_size(rng, lo=50.0, hi=120.0, small=35.0, big=150.0):
    r = rng.random()
    if r < 0.1:
        return rng.uniform(small, lo)
    if r < 0.2:
        return rng.uniform(hi, big)
    return rng.uniform(lo, hi)


# --------------------------------------------------------------------------
# self-intersections
# --------------------------------------------------------------------------

def _orient(a, b, c):
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def crossings(pts, cell=8.0):
    """Proper crossings between non-adjacent segments; list of (i, j), i < j segment indices."""
    grid = {}
    nseg = len(pts) - 1
    for i in range(nseg):
        a, b = pts[i], pts[i + 1]
        cx0, cx1 = int(min(a[0], b[0]) // cell), int(max(a[0], b[0]) // cell)
        cy0, cy1 = int(min(a[1], b[1]) // cell), int(max(a[1], b[1]) // cell)
        for gx in range(cx0, cx1 + 1):
            for gy in range(cy0, cy1 + 1):
                grid.setdefault((gx, gy), []).append(i)
    found = set()
    for segs in grid.values():
        m = len(segs)
        for u in range(m):
            i = segs[u]
            a, b = pts[i], pts[i + 1]
            for v in range(u + 1, m):
                j = segs[v]
                if j - i < 2 or (i, j) in found:
                    continue
                c, d = pts[j], pts[j + 1]
                if max(a[0], b[0]) < min(c[0], d[0]) or max(c[0], d[0]) < min(a[0], b[0]):
                    continue
                if max(a[1], b[1]) < min(c[1], d[1]) or max(c[1], d[1]) < min(a[1], b[1]):
                    continue
                d1, d2 = _orient(c, d, a), _orient(c, d, b)
                d3, d4 = _orient(a, b, c), _orient(a, b, d)
                if d1 * d2 < 0 and d3 * d4 < 0:
                    found.add((i, j))
    return sorted(found)


def stable_crossings(rng, pts, k, trials=3, jit=0.35):
    """No near-touches: the crossing count must not change when every point is moved
    by a fraction of a pixel (so another resampler sees the same k loops)."""
    for _ in range(trials):
        q = [(x + rng.uniform(-jit, jit), y + rng.uniform(-jit, jit)) for x, y in pts]
        if len(crossings(q)) != k:
            return False
    return True


def polygon_area(pts):
    a = 0.0
    for i in range(len(pts)):
        x0, y0 = pts[i - 1]
        x1, y1 = pts[i]
        a += x0 * y1 - x1 * y0
    return abs(a) / 2.0


def roll_loops_ok(pts, k, up, min_round=0.12):
    """Exactly k crossings, each closing a separate (non-nested), open (not a sliver)
    loop that lies on the requested side of the first->last chord.  (ok, message)."""
    cr = crossings(pts)
    if len(cr) != k:
        return False, "crossings=%d (want %d)" % (len(cr), k)
    for a, b in zip(cr, cr[1:]):
        if b[0] < a[1]:
            return False, "nested/overlapping loops"
    for (i, j) in cr:
        loop = pts[i + 1:j + 1]
        e = extent(loop)
        if polygon_area(loop) < min_round * e * e:
            return False, "loop %d-%d is a thin sliver" % (i, j)
    f, l = pts[0], pts[-1]
    dx, dy = l[0] - f[0], l[1] - f[1]
    n = math.hypot(dx, dy)
    if n < 1e-6:
        return False, "start == end"
    dx, dy = dx / n, dy / n
    nx, ny = dy, -dx              # one normal
    if ny > 0:                    # make it point up on the screen (smaller y)
        nx, ny = -nx, -ny
    sign = 1.0 if up else -1.0
    for (i, j) in cr:
        loop = pts[i + 1:j + 1]
        h = [sign * ((p[0] - f[0]) * nx + (p[1] - f[1]) * ny) for p in loop]
        if sum(h) / len(h) <= 1.0:
            return False, "loop %d-%d not on the %s side" % (i, j, "upper" if up else "lower")
        if min(h) < -2.0:
            return False, "loop %d-%d dips %.1f px across the chord" % (i, j, -min(h))
    return True, "ok"


# --------------------------------------------------------------------------
# rolls.  Constructors return paths in math coords (y up), travelling left to
# right with the loops ABOVE the travel line, arbitrary units.
# --------------------------------------------------------------------------

def _ellipse_pt(cx, cy, rx, ry, th):
    return (cx + rx * math.cos(th), cy + ry * math.sin(th))


def _ellipse_tan(rx, ry, th):
    tx, ty = -rx * math.sin(th), ry * math.cos(th)
    n = math.hypot(tx, ty)
    return (tx / n, ty / n)


def loop_dims(rng, shape):
    """(rx, ry) of one loop for a shape family, unit ~ 10."""
    U = 10.0
    if shape == "round":
        rx = U * rng.uniform(0.9, 1.1)
        ry = rx * rng.uniform(0.9, 1.15)
    elif shape == "tall":
        rx = U * rng.uniform(0.6, 0.85)
        ry = rx * rng.uniform(1.8, 2.8)
    elif shape == "flat":
        ry = U * rng.uniform(0.55, 0.8)
        rx = ry * rng.uniform(1.6, 2.4)
    else:
        rx = U * rng.uniform(0.8, 1.15)
        ry = rx * rng.uniform(0.75, 1.7)
    return rx, ry


def roll_ellipse_connected(rng, k, shape="any", unequal=False, conn=(0.3, 1.3),
                           lead=(0.5, 1.6), tail=(0.5, 1.6)):
    """Elliptic loops sitting on a flat baseline, each entered by a rising curve from
    the baseline and left by a falling one that crosses it, joined by straight
    baseline connectors."""
    U = 10.0
    pts = [(0.0, 0.0)]
    x = rng.uniform(*lead) * U
    prev_b = None
    prev_over = 0.0
    for i in range(k):
        sc = rng.uniform(0.55, 1.5) if unequal else rng.uniform(0.9, 1.1)
        rx, ry = loop_dims(rng, shape)
        rx *= sc
        ry *= sc
        u = rng.uniform(0.45, 0.95)
        v = rng.uniform(0.45, 0.95)
        if prev_b is not None:
            need = prev_over + (1.0 - u) * rx + 0.15 * U
            c = rng.uniform(*conn) * U
            x = prev_b + max(c, need)
        ax = x
        cx = ax + u * rx
        g = rng.uniform(0.25, 0.8) * ry
        cy = g + ry
        thE = math.radians(rng.uniform(-75.0, -25.0))
        thX = math.radians(rng.uniform(205.0, 250.0))
        E = _ellipse_pt(cx, cy, rx, ry, thE)
        X = _ellipse_pt(cx, cy, rx, ry, thX)
        tE = _ellipse_tan(rx, ry, thE)
        tX = _ellipse_tan(rx, ry, thX)
        bx = cx + v * rx
        A = (ax, 0.0)
        B = (bx, 0.0)
        h1 = dist(A, E) * rng.uniform(0.25, 0.4)
        h2 = dist(X, B) * rng.uniform(0.25, 0.4)
        pts.append(A)
        pts += cubic(A, (A[0] + h1, 0.0), (E[0] - tE[0] * h1, E[1] - tE[1] * h1), E, 24)[1:]
        n = 60
        pts += [_ellipse_pt(cx, cy, rx, ry, thE + (thX - thE) * t / float(n)) for t in range(1, n + 1)]
        pts += cubic(X, (X[0] + tX[0] * h2, X[1] + tX[1] * h2), (B[0] - h2, 0.0), B, 24)[1:]
        prev_b = bx
        prev_over = (1.0 - v) * rx
    pts.append((prev_b + rng.uniform(*tail) * U, 0.0))
    return pts


class Turtle(object):
    def __init__(self):
        self.x, self.y, self.h = 0.0, 0.0, 0.0
        self.pts = [(0.0, 0.0)]

    def fwd(self, L):
        n = max(1, int(L / 0.3))
        for _ in range(n):
            self.x += L / n * math.cos(self.h)
            self.y += L / n * math.sin(self.h)
            self.pts.append((self.x, self.y))

    def arc(self, dth, R):
        """turn by dth (positive = counter-clockwise) along a circle of radius R"""
        n = max(2, int(abs(dth) * R / 0.3) + 1)
        d = dth / n
        chord = 2.0 * R * math.sin(abs(d) / 2.0)
        for _ in range(n):
            hm = self.h + d / 2.0
            self.x += chord * math.cos(hm)
            self.y += chord * math.sin(hm)
            self.h += d
            self.pts.append((self.x, self.y))


def turtle_loop(t, rng, sc=1.0, shape="any"):
    """One counter-clockwise loop drawn with arcs and straights: rise, swing over the
    top, fall back across the rising leg, and settle onto the starting height."""
    U = 10.0 * sc
    alpha = math.radians(rng.uniform(35.0, 70.0))
    beta = math.radians(rng.uniform(40.0, 75.0))
    r1 = rng.uniform(0.3, 0.9) * U
    r3 = rng.uniform(0.3, 0.9) * U
    if shape == "tall":
        r2 = rng.uniform(0.45, 0.65) * U
        l1 = rng.uniform(1.6, 2.6) * U
    elif shape == "round":
        r2 = rng.uniform(0.8, 1.0) * U
        l1 = rng.uniform(0.3, 0.7) * U
    else:
        r2 = rng.uniform(0.6, 1.1) * U
        l1 = rng.uniform(0.4, 1.3) * U
    y0 = t.y
    t.arc(alpha, r1)
    t.fwd(l1)
    t.arc(TAU - alpha - beta, r2)
    l2 = (t.y - y0 - r3 * (1.0 - math.cos(beta))) / math.sin(beta)
    if l2 < 0.15 * U:
        l2 = 0.15 * U
    t.fwd(l2)
    t.arc(beta, r3)
    t.h = 0.0


def roll_turtle(rng, k, unequal=False, lead=(0.3, 1.2), tail=(0.3, 1.2), conn=(0.0, 0.8),
                shape="any"):
    """k turtle loops on one baseline.  Each loop bulges back over its own start, so the
    next one is pushed right far enough that its body clears the previous loop's body."""
    U = 10.0
    pts = [(0.0, 0.0)]
    x = rng.uniform(*lead) * U
    prev_body_right = None
    for i in range(k):
        sc = rng.uniform(0.55, 1.45) if unequal else rng.uniform(0.9, 1.1)
        t = Turtle()
        turtle_loop(t, rng, sc, shape)
        lp = t.pts
        top = max(p[1] for p in lp)
        body = [p[0] for p in lp if p[1] > 0.3 * top]
        if prev_body_right is not None:
            c = rng.uniform(*conn) * U
            x = max(x + c, prev_body_right - min(body) + 0.12 * U)
        pts += [(x + px, py) for px, py in lp]
        prev_body_right = x + max(body)
        x = x + lp[-1][0]
    pts.append((x + rng.uniform(*tail) * U, 0.0))
    return pts


def roll_trochoid(rng, k, lam=(1.4, 2.4), yscale=(0.9, 1.3), slant_deg=0.0, lead=(0.0, 1.2),
                  tail=(0.0, 1.2), loop_gain=(1.0, 1.0)):
    """Cursive handwriting loops: a looping trochoid x = t - lam sin t, y = lam cos t,
    starting and ending in the valleys between loops, optionally slanted.  loop_gain
    stretches everything above the crossing height (a monotone map of y, so the
    crossings stay exactly the same): tall "l" ascenders over short connecting valleys."""
    lm = rng.uniform(*lam)
    ys = rng.uniform(*yscale)
    gain = rng.uniform(*loop_gain)
    # crossing parameter: t = lm sin t on (0, pi), by bisection
    lo_, hi_ = 1e-3, math.pi
    for _ in range(60):
        mid = (lo_ + hi_) / 2
        if mid - lm * math.sin(mid) < 0:
            lo_ = mid
        else:
            hi_ = mid
    yc = lm * math.cos(lo_)

    def fy(y):
        return ys * (y if y < yc else yc + (y - yc) * gain)
    t0 = -math.pi + rng.uniform(0.0, 0.5)
    t1 = TAU * (k - 1) + math.pi - rng.uniform(0.0, 0.5)
    n = int((t1 - t0) / 0.02)
    pts = []
    for i in range(n + 1):
        t = t0 + (t1 - t0) * i / float(n)
        pts.append((t - lm * math.sin(t), fy(lm * math.cos(t))))
    # horizontal lead-in / tail (the valleys run horizontally)
    li = rng.uniform(*lead)
    ta = rng.uniform(*tail)
    if li > 0.05:
        d = (pts[1][0] - pts[0][0], pts[1][1] - pts[0][1])
        dn = math.hypot(*d)
        pts.insert(0, (pts[0][0] - li * d[0] / dn, pts[0][1] - li * d[1] / dn))
    if ta > 0.05:
        d = (pts[-1][0] - pts[-2][0], pts[-1][1] - pts[-2][1])
        dn = math.hypot(*d)
        pts.append((pts[-1][0] + ta * d[0] / dn, pts[-1][1] + ta * d[1] / dn))
    if slant_deg:
        ymin = min(p[1] for p in pts)
        sh = math.tan(math.radians(slant_deg))
        pts = [(x + sh * (y - ymin), y) for x, y in pts]
    return pts


ROLL_STYLES = ["flat_connectors", "leadin_tail", "unequal", "rtl_mirrored", "rtl_reversed",
               "cursive_e_slant", "cursive_l_slant", "round_loops", "tall_narrow_loops",
               "flat_wide_loops"]


def roll_base(rng, k, style, idx):
    """Math-coord path (y up, loops above), left-to-right unless the style says otherwise."""
    if style == "flat_connectors":
        return roll_ellipse_connected(rng, k, "any", conn=(0.3, 1.2))
    if style == "leadin_tail":
        if k == 1:
            return roll_turtle(rng, 1, lead=(1.8, 4.5), tail=(1.8, 4.5))
        return roll_turtle(rng, k, lead=(1.2, 3.0), tail=(1.2, 3.0), conn=(0.0, 0.4))
    if style == "unequal":
        if idx % 2 == 0:
            return roll_turtle(rng, k, unequal=True, conn=(0.0, 2.2))
        return roll_ellipse_connected(rng, k, "any", unequal=True, conn=(0.2, 2.5))
    if style in ("rtl_mirrored", "rtl_reversed"):
        which = idx % 3
        if which == 0:
            p = roll_ellipse_connected(rng, k, "any")
        elif which == 1:
            p = roll_turtle(rng, k)
        else:
            p = roll_trochoid(rng, k, slant_deg=rng.uniform(-15, 15))
        if style == "rtl_mirrored":
            return [(-x, y) for x, y in p]     # travels leftwards, loops turn the other way
        return p[::-1]                          # the same figure, drawn backwards
    if style == "cursive_e_slant":
        sl = rng.uniform(8, 25) * (1 if idx % 2 == 0 else -1)
        return roll_trochoid(rng, k, lam=(2.2, 3.0), yscale=(0.5, 0.8), slant_deg=sl)
    if style == "cursive_l_slant":
        sl = rng.uniform(8, 25) * (1 if idx % 2 == 0 else -1)
        return roll_trochoid(rng, k, lam=(1.9, 2.6), yscale=(0.8, 1.1), slant_deg=sl,
                             loop_gain=(1.6, 2.5))
    if style == "round_loops":
        return roll_ellipse_connected(rng, k, "round") if idx % 2 == 0 else \
            roll_turtle(rng, k, shape="round")
    if style == "tall_narrow_loops":
        return roll_ellipse_connected(rng, k, "tall", conn=(0.2, 1.0)) if idx % 2 == 0 else \
            roll_turtle(rng, k, shape="tall")
    if style == "flat_wide_loops":
        if idx % 2 == 0:
            return roll_ellipse_connected(rng, k, "flat", conn=(0.3, 1.2))
        return roll_trochoid(rng, k, lam=(2.8, 3.6), yscale=(0.25, 0.38))
    raise ValueError(style)


def make_roll(rng, k, up, style, idx):
    lo, hi = {1: (40.0, 100.0), 2: (50.0, 120.0), 3: (60.0, 135.0)}[k]
    for _ in range(400):
        p = roll_base(rng, k, style, idx)
        # to image coords: up-roll loops must end up at smaller y
        p = [(x, -y) for x, y in p] if up else list(p)
        size = sample_size(rng, lo, hi, 35.0 if k == 1 else 45.0, 150.0)
        p = scale_to_extent(p, size)
        # nobody draws a roll whose loops are specks: make the smallest loop >= ~16-22 px
        cr = crossings(p)
        if len(cr) == k:
            smallest = min(extent(p[i + 1:j + 1]) for i, j in cr)
            want = rng.uniform(16.0, 22.0)
            if smallest < want:
                f = min(want / smallest, 150.0 / extent(p))
                p = [(x * f, y * f) for x, y in p]
        p = rotate(p, math.radians(rng.uniform(-15.0, 15.0)))
        s = [(round(x, 2), round(y, 2)) for x, y in
             pen(rng, p, tremor=(0.3, 1.2), fine=rng.random() < 0.25)]
        if roll_loops_ok(s, k, up, min_round=0.15)[0] and stable_crossings(rng, s, k):
            return s
    raise RuntimeError("could not draw %s roll k=%d" % (style, k))


# --------------------------------------------------------------------------
# lines
# --------------------------------------------------------------------------

LINE_STYLES = ["neat", "hurried", "shaky", "gently_curved"]


def make_line(rng, style):
    L = sample_size(rng, 50.0, 120.0, 40.0, 150.0)
    if style == "gently_curved":
        bow = rng.uniform(0.035, 0.07) * L
    elif style == "hurried":
        bow = rng.uniform(0.0, 0.04) * L
    else:
        bow = rng.uniform(0.0, 0.025) * L
    bow *= rng.choice((-1, 1))
    skew = rng.uniform(0.7, 1.4)
    n = 60
    p = [(L * i / n, bow * math.sin(math.pi * (i / float(n)) ** skew)) for i in range(n + 1)]
    if style == "hurried" and rng.random() < 0.7:
        # a small flick at the end where the pen lifts off
        hook = rng.uniform(2.0, 5.0)
        ang = math.radians(rng.uniform(30, 70)) * rng.choice((-1, 1))
        end = p[-1]
        p += [(end[0] + hook * math.cos(ang * t / 4.0) * t / 4.0,
               end[1] + hook * math.sin(ang * t / 4.0) * t / 4.0) for t in range(1, 5)]
    p = rotate(p, rng.uniform(0, TAU))
    if style == "shaky":
        return pen(rng, p, tremor=(0.9, 1.5), fine=True, vmax=(2.2, 3.2))
    if style == "hurried":
        return pen(rng, p, tremor=(0.3, 0.7), vmax=(3.6, 4.3))
    return pen(rng, p, tremor=(0.3, 0.7), vmax=(2.6, 3.6))


# --------------------------------------------------------------------------
# closed lassos (also used for the face-outline oval non-gesture)
# --------------------------------------------------------------------------

def closed_shape(rng, kind, aspect=(1.0, 2.0)):
    """A closed dense polygon around the origin, unit size."""
    n = 240
    if kind == "ellipse":
        a = 1.0
        b = 1.0 / rng.uniform(*aspect)
        return [(a * math.cos(TAU * i / n), b * math.sin(TAU * i / n)) for i in range(n)]
    if kind == "blob":
        terms = [(m, rng.uniform(0.0, 0.13), rng.uniform(0, TAU)) for m in (2, 3, 4)]
        b = 1.0 / rng.uniform(1.0, 1.6)
        out = []
        for i in range(n):
            th = TAU * i / n
            r = 1.0 + sum(a * math.cos(m * th + ph) for m, a, ph in terms)
            out.append((r * math.cos(th), b * r * math.sin(th)))
        return out
    if kind == "irregular":
        m = rng.randint(5, 9)
        # vertices roughly evenly spread in angle, at random radii
        ths = [TAU * i / m + rng.uniform(-0.3, 0.3) * TAU / m for i in range(m)]
        via = [(r * math.cos(t), r * math.sin(t)) for t, r in
               ((t, rng.uniform(0.6, 1.15)) for t in ths)]
        return spline_through(via, closed=True, per=30)[:-1]
    raise ValueError(kind)


def lasso_from(rng, ring, mode, overshoot_px=(3.0, 14.0), loose=False):
    """Open stroke that goes once around a (pixel-sized) closed ring.
    mode 'gap': stops a few px short; 'cross': runs past the start and crosses the
    first bit of the stroke; 'inside': runs past the start but stays inside it."""
    ring = densify(ring + [ring[0]], 0.5)[:-1]
    start = rng.randrange(len(ring))
    ring = ring[start:] + ring[:start]
    if rng.random() < 0.5:
        ring = [ring[0]] + ring[:0:-1]
    c = centroid(ring)
    closed = ring + [ring[0]]
    s = arclen_table(closed)
    P = s[-1]

    def radial(p, off):
        dx, dy = p[0] - c[0], p[1] - c[1]
        d = math.hypot(dx, dy) or 1.0
        return (p[0] + dx / d * off, p[1] + dy / d * off)

    out = []
    if mode == "gap":
        gap = rng.uniform(1.0, 5.0)
        drift = rng.uniform(-2.5, 2.5)
        endpos = P - gap
        n = int(endpos / 0.5)
        for i in range(n + 1):
            pos = endpos * i / float(n)
            out.append(radial(at_arclen(closed, s, pos), drift * smoothstep(pos / P)))
        return out
    ov = rng.uniform(*overshoot_px)
    w = rng.uniform(0.15, 0.3) * P
    e_in = rng.uniform(2.0, 5.0) if loose else rng.uniform(1.5, 4.0)
    if mode == "cross":
        e_out = rng.uniform(2.5, 5.5) if loose else rng.uniform(0.8, 3.0)
    else:
        e_out = -rng.uniform(0.5, 1.5)
    endpos = P + ov
    n = int(endpos / 0.5)
    for i in range(n + 1):
        pos = endpos * i / float(n)
        if pos < P - w:
            off = 0.0
        elif pos < P:
            off = -e_in * smoothstep((pos - (P - w)) / w)
        else:
            off = -e_in + (e_out + e_in) * (pos - P) / ov
        q = at_arclen(closed, s, pos % P) if pos > P else at_arclen(closed, s, pos)
        out.append(radial(q, off))
    return out


REGION_STYLES = ["neat_ellipse", "blob", "irregular", "hurried_overlap"]


def closure_gap(pts):
    """How far the end of the stroke is from its first quarter (0 when it overlaps)."""
    L = path_length(pts)
    s = arclen_table(pts)
    head = [p for p, si in zip(pts, s) if si < 0.25 * L]
    return min(dist(pts[-1], p) for p in head)


def make_region(rng, style, idx):
    for _ in range(100):
        pts = draw_region(rng, style, idx)
        if closure_gap(pts) <= 6.0:
            return pts
    raise RuntimeError("could not draw a closed region")


def draw_region(rng, style, idx):
    size = sample_size(rng, 50.0, 120.0, 40.0, 150.0)
    mode = ["gap", "cross", "inside"][idx % 3]
    if style == "neat_ellipse":
        ring = closed_shape(rng, "ellipse", (1.0, 2.0))
        tremor, vmax = (0.3, 0.7), (2.4, 3.4)
    elif style == "blob":
        ring = closed_shape(rng, "blob")
        tremor, vmax = (0.4, 1.0), (2.6, 3.6)
    elif style == "irregular":
        ring = closed_shape(rng, "irregular")
        tremor, vmax = (0.4, 1.2), (2.6, 3.6)
    else:
        ring = closed_shape(rng, "ellipse" if idx % 2 else "blob", (1.3, 2.4))
        tremor, vmax = (0.3, 1.0), (3.5, 4.3)
        mode = "cross"
    ring = rotate(ring, rng.uniform(0, TAU))
    ring = scale_to_extent(ring, size)
    ov = (10.0, 25.0) if style == "hurried_overlap" else (3.0, 12.0)
    p = lasso_from(rng, ring, mode, ov, loose=style == "hurried_overlap")
    return pen(rng, p, tremor=tremor, vmax=vmax)


# --------------------------------------------------------------------------
# chevrons
# --------------------------------------------------------------------------

ARROW_STYLES = ["neat", "rounded_apex", "hurried_unequal", "shaky"]


def make_arrow(rng, style, apex_right):
    half = math.radians(rng.uniform(20.0, 55.0))
    # a shaky hand makes a very small chevron illegible, so its arms start a bit longer
    L1 = rng.uniform(35.0 if style == "shaky" else 25.0, 80.0)
    if style == "hurried_unequal":
        L2 = L1 * rng.choice((rng.uniform(0.55, 0.8), rng.uniform(1.25, 1.7)))
    else:
        L2 = L1 * rng.uniform(0.85, 1.15)
    L2 = min(80.0, max(35.0 if style == "shaky" else 25.0, L2))
    # image coords, apex at the origin on the LEFT, arms opening to the right
    U = (L1 * math.cos(half), -L1 * math.sin(half))
    D = (L2 * math.cos(half), L2 * math.sin(half))
    O = (0.0, 0.0)

    def arm(a, b, bow):
        # gently bowed straight-ish arm from a to b
        m = lerp(a, b, 0.5)
        dx, dy = b[0] - a[0], b[1] - a[1]
        L = math.hypot(dx, dy)
        ctrl = (m[0] - dy / L * bow * L, m[1] + dx / L * bow * L)
        return quad(a, ctrl, b, 30)

    bow_max = 0.06 if style == "hurried_unequal" else 0.02
    if style == "rounded_apex":
        rho = rng.uniform(4.0, min(11.0, 0.35 * min(L1, L2)))
    else:
        rho = rng.uniform(0.3, 1.5)
    a1 = lerp(O, U, rho / L1)
    a2 = lerp(O, D, rho / L2)
    p = arm(U, a1, rng.uniform(-bow_max, bow_max))
    p += quad(a1, O, a2, 16)[1:]
    p += arm(a2, D, rng.uniform(-bow_max, bow_max))[1:]
    if style == "hurried_unequal" and rng.random() < 0.5:
        # the pen flicks as it leaves the paper
        e = p[-1]
        h = rng.uniform(2.0, 5.0)
        ang = math.atan2(D[1], D[0]) + math.radians(rng.uniform(35, 80)) * rng.choice((-1, 1))
        p += [(e[0] + h * t / 3.0 * math.cos(ang), e[1] + h * t / 3.0 * math.sin(ang)) for t in (1, 2, 3)]
    if rng.random() < 0.5:
        p = p[::-1]                     # lower end -> apex -> upper end
    if apex_right:
        p = [(-x, y) for x, y in p]
    p = rotate(p, math.radians(rng.uniform(-15.0, 15.0)))
    if style == "shaky":
        return pen(rng, p, tremor=(0.9, 1.5), fine=True, vmax=(2.2, 3.2))
    if style == "hurried_unequal":
        return pen(rng, p, tremor=(0.3, 0.8), vmax=(3.5, 4.3))
    return pen(rng, p, tremor=(0.3, 0.7), vmax=(2.5, 3.5))


# --------------------------------------------------------------------------
# non-gestures
# --------------------------------------------------------------------------

def make_none(rng, kind, idx):
    """A plausible non-gesture.  Everything except the face oval (whose ends may
    overlap) is redrawn until the pen path does not cross itself."""
    for _ in range(100):
        pts = rounded(draw_none(rng, kind, idx))
        if kind in ("dot", "short_dash", "face_oval") or stable_crossings(rng, pts, 0, 2):
            return pts
    raise RuntimeError("could not draw non-gesture " + kind)


def draw_none(rng, kind, idx):
    if kind == "tick":
        a = rng.uniform(8.0, 20.0)
        b = rng.uniform(22.0, 55.0)
        t1 = math.radians(rng.uniform(35.0, 60.0))      # short arm goes down-right
        t2 = math.radians(rng.uniform(45.0, 72.0))      # long arm goes up-right
        S = (-a * math.cos(t1), -a * math.sin(t1))
        E = (b * math.cos(t2), -b * math.sin(t2))
        p = densify([S, (0.0, 0.0)], 1.0) + quad((0.0, 0.0), (0.5, 0.0), lerp((0, 0), E, 0.05), 4)[1:] + \
            densify([lerp((0, 0), E, 0.05), E], 1.0)[1:]
        p = rotate(p, math.radians(rng.uniform(-15, 15)))
        return pen(rng, p, tremor=(0.3, 0.6), vmax=(3.2, 4.2))
    if kind == "short_dash":
        L = rng.uniform(3.0, 9.0)
        ang = math.radians(rng.uniform(-35, 35)) + (math.pi if rng.random() < 0.3 else 0.0)
        n = max(2, int(L / rng.uniform(1.0, 1.8)) + 1)
        x0, y0 = rng.uniform(10, 240), rng.uniform(10, 240)
        return [(x0 + L * i / (n - 1) * math.cos(ang) + rng.gauss(0, 0.1),
                 y0 + L * i / (n - 1) * math.sin(ang) + rng.gauss(0, 0.1)) for i in range(n)]
    if kind == "dot":
        x0, y0 = rng.uniform(5, 250), rng.uniform(5, 250)
        n = rng.randint(2, 6)
        out = []
        for _ in range(n):
            r = rng.uniform(0.0, 0.95)
            t = rng.uniform(0, TAU)
            out.append((x0 + r * math.cos(t), y0 + r * math.sin(t)))
        return out
    if kind == "s_curve":
        if idx % 3 != 2:   # letter S, top right -> bottom left
            via = [(0.85, 0.12), (0.5, 0.0), (0.15, 0.15), (0.22, 0.4), (0.5, 0.5),
                   (0.8, 0.62), (0.85, 0.86), (0.5, 1.0), (0.12, 0.88)]
            w = rng.uniform(0.55, 0.9)
            via = [(x * w + rng.uniform(-0.03, 0.03), y + rng.uniform(-0.03, 0.03)) for x, y in via]
            p = spline_through(via, per=20)
            if rng.random() < 0.25:
                p = p[::-1]
            p = rotate(p, math.radians(rng.uniform(-15, 15)))
        else:              # a lying S: one full, strong sine period
            amp = rng.uniform(0.18, 0.3)
            p = [(i / 100.0, amp * math.sin(TAU * i / 100.0)) for i in range(101)]
            p = rotate(p, rng.uniform(0, TAU))
        p = scale_to_extent(p, sample_size(rng, 40.0, 120.0, 35.0, 140.0))
        return pen(rng, p, tremor=(0.3, 0.8))
    if kind == "spiral":
        turns = rng.uniform(3.0, 4.5)
        R = rng.uniform(25.0, 60.0)
        r0 = rng.uniform(1.0, 4.0)
        asp = rng.uniform(0.8, 1.2)
        sgn = rng.choice((-1, 1))
        th0 = rng.uniform(0, TAU)
        n = int(turns * 200)
        p = []
        for i in range(n + 1):
            u = i / float(n)
            r = r0 + (R - r0) * u
            t = th0 + sgn * TAU * turns * u
            p.append((r * math.cos(t), asp * r * math.sin(t)))
        if rng.random() < 0.5:
            p = p[::-1]
        return pen(rng, p, tremor=(0.3, 0.8))
    if kind == "zigzag_hatch":
        m = rng.randint(5, 9)
        H = rng.uniform(18.0, 50.0)
        adv = rng.uniform(5.0, 14.0)
        lean = rng.uniform(-0.4, 0.4) * H
        via = []
        x = 0.0
        for i in range(m + 1):
            top = (i % 2 == 0)
            y = (0.0 if top else H) + rng.uniform(-0.08, 0.08) * H
            via.append((x + (lean if top else 0.0), y))
            x += adv * rng.uniform(0.8, 1.2)
        p = []
        for i in range(len(via) - 1):   # sharp but not razor corners
            a, b = via[i], via[i + 1]
            p += densify([lerp(a, b, 0.04), lerp(a, b, 0.96)], 1.0)
            if i + 2 < len(via):
                c = via[i + 2]
                p += quad(lerp(a, b, 0.96), b, lerp(b, c, 0.04), 4)[1:-1]
        if rng.random() < 0.5:
            p = p[::-1]
        p = rotate(p, math.radians(rng.uniform(-25, 25)))
        return pen(rng, p, tremor=(0.3, 0.8), vmax=(3.2, 4.2))
    if kind == "mw_wave":
        humps = rng.randint(2, 4)
        wh = rng.uniform(15.0, 35.0)
        hh = wh * rng.uniform(0.5, 1.2)
        pw = rng.uniform(0.75, 1.0)
        letter_m = idx % 2 == 0
        n = humps * 50
        p = []
        for i in range(n + 1):
            x = wh * humps * i / float(n)
            y = hh * abs(math.sin(math.pi * x / wh)) ** pw
            p.append((x, -y if letter_m else y))   # m: arches up, w: bowls down
        # small entry upstroke like handwriting
        p = [(-3.0, 2.0 if letter_m else -2.0)] + p
        p = rotate(p, math.radians(rng.uniform(-15, 15)))
        return pen(rng, p, tremor=(0.3, 0.9))
    if kind == "long_wander":
        for _ in range(500):
            L = rng.uniform(260.0, 450.0)
            comps = [(rng.uniform(0.004, 0.02), rng.uniform(60.0, 220.0), rng.uniform(0, TAU))
                     for _ in range(3)]
            h = rng.uniform(0, TAU)
            x = y = 0.0
            p = [(0.0, 0.0)]
            ds = 1.0
            s = 0.0
            while s < L:
                k = sum(a * math.sin(TAU * s / lam + ph) for a, lam, ph in comps)
                h += k * ds
                x += ds * math.cos(h)
                y += ds * math.sin(h)
                p.append((x, y))
                s += ds
            e = extent(p)
            if e < 150.0 or e > 240.0 or dist(p[0], p[-1]) < 80.0:
                continue
            st = pen(rng, p, tremor=(0.3, 1.0), vmax=(3.0, 4.2))
            if not crossings(st):
                return st
        raise RuntimeError("wander")
    if kind == "face_oval":
        H = rng.uniform(185.0, 240.0)
        W = H * rng.uniform(0.68, 0.88)
        chin = rng.uniform(0.0, 0.12)
        ring = []
        for i in range(240):
            t = TAU * i / 240.0
            y = math.sin(t)
            x = math.cos(t) * (1.0 - chin * max(0.0, y))   # narrower towards the chin (y down)
            ring.append((x * W / 2.0, y * H / 2.0))
        ring = rotate(ring, math.radians(rng.uniform(-8, 8)))
        p = lasso_from(rng, ring, ["gap", "cross", "inside"][idx % 3], (4.0, 15.0))
        return pen(rng, p, tremor=(0.4, 1.2), vmax=(3.0, 4.0))
    if kind == "letter_z":
        W = rng.uniform(25.0, 70.0)
        H = rng.uniform(30.0, 80.0)
        sl = rng.uniform(-0.2, 0.2) * H
        A, B = (sl, 0.0), (W + sl, rng.uniform(-2, 2))
        C, D = (rng.uniform(-3, 3), H), (W * rng.uniform(0.9, 1.15), H + rng.uniform(-2, 2))
        p = densify([A, lerp(A, B, 0.95)], 1.0) + quad(lerp(A, B, 0.95), B, lerp(B, C, 0.04), 5)[1:] + \
            densify([lerp(B, C, 0.04), lerp(B, C, 0.96)], 1.0)[1:] + \
            quad(lerp(B, C, 0.96), C, lerp(C, D, 0.05), 5)[1:] + densify([lerp(C, D, 0.05), D], 1.0)[1:]
        p = rotate(p, math.radians(rng.uniform(-10, 10)))
        return pen(rng, p, tremor=(0.3, 0.8))
    raise ValueError(kind)


# --------------------------------------------------------------------------
# data set
# --------------------------------------------------------------------------

def rounded(pts):
    return [(round(x, 2), round(y, 2)) for x, y in pts]


def without_crossings(rng, draw):
    """Lines and chevrons never cross themselves; redraw the rare one that does."""
    for _ in range(100):
        pts = rounded(draw())
        if stable_crossings(rng, pts, 0, 2):
            return pts
    raise RuntimeError("could not draw a stroke without self-crossings")


def stroke_rng(seed, cls_index, i):
    return random.Random(seed * 1000003 + cls_index * 10007 + i * 31 + 17)


def generate(seed):
    strokes = []
    for ci, cls in enumerate(GESTURE_CLASSES):
        for i in range(PER_CLASS):
            rng = stroke_rng(seed, ci, i)
            if cls == "line":
                style = LINE_STYLES[i % len(LINE_STYLES)]
                pts = without_crossings(rng, lambda: make_line(rng, style))
            elif cls == "region":
                style = REGION_STYLES[i % len(REGION_STYLES)]
                pts = make_region(rng, style, i // len(REGION_STYLES))
            elif cls.endswith("_arrow"):
                style = ARROW_STYLES[i % len(ARROW_STYLES)]
                pts = without_crossings(rng, lambda: make_arrow(rng, style, cls == "right_arrow"))
            else:
                k = int(cls[-1])
                up = cls.startswith("up_")
                style = ROLL_STYLES[i % len(ROLL_STYLES)]
                pts = make_roll(rng, k, up, style, i // len(ROLL_STYLES))
            strokes.append({"class": cls, "style": style, "points": pts})
    for i in range(len(NONE_TYPES) * PER_NONE_TYPE):
        rng = stroke_rng(seed, 99, i)
        kind = NONE_TYPES[i % len(NONE_TYPES)]
        strokes.append({"class": "none", "style": kind,
                        "points": make_none(rng, kind, i // len(NONE_TYPES))})
    for st in strokes:
        st["points"] = [[round(x, 2), round(y, 2)] for x, y in st["points"]]
    return {"version": 1, "generator": "scripts/draw_gestures_independent.py",
            "seed": seed, "strokes": strokes}


# --------------------------------------------------------------------------
# PNG output (own rasteriser + zlib/struct encoder)
# --------------------------------------------------------------------------

def rasterise(pts, width=2.5, size=CANVAS, scale=1.0, img=None, ink=0):
    if img is None:
        img = bytearray([255]) * (size * size)
    r = width / 2.0
    P = [(x * scale, y * scale) for x, y in pts]
    segs = list(zip(P, P[1:])) if len(P) > 1 else [(P[0], P[0])]
    for a, b in segs:
        x0 = max(0, int(math.floor(min(a[0], b[0]) - r - 1)))
        x1 = min(size - 1, int(math.ceil(max(a[0], b[0]) + r + 1)))
        y0 = max(0, int(math.floor(min(a[1], b[1]) - r - 1)))
        y1 = min(size - 1, int(math.ceil(max(a[1], b[1]) + r + 1)))
        dx, dy = b[0] - a[0], b[1] - a[1]
        ll = dx * dx + dy * dy
        for py in range(y0, y1 + 1):
            cy = py + 0.5
            row = py * size
            for px in range(x0, x1 + 1):
                cx = px + 0.5
                if ll > 1e-12:
                    t = ((cx - a[0]) * dx + (cy - a[1]) * dy) / ll
                    t = 0.0 if t < 0 else (1.0 if t > 1 else t)
                else:
                    t = 0.0
                d = math.hypot(cx - a[0] - t * dx, cy - a[1] - t * dy)
                cov = r + 0.5 - d
                if cov <= 0:
                    continue
                cov = 1.0 if cov > 1 else cov
                v = int(round(255 - (255 - ink) * cov))
                if v < img[row + px]:
                    img[row + px] = v
    return img


def png_bytes(w, h, gray):
    raw = b"".join(b"\x00" + bytes(gray[y * w:(y + 1) * w]) for y in range(h))

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + \
            struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def write_pngs(data, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    for i, st in enumerate(data["strokes"]):
        width = 2.0 + (i * 0.37) % 1.0
        img = rasterise(st["points"], width)
        with open(os.path.join(out_dir, "%d_%s.png" % (i, st["class"])), "wb") as f:
            f.write(png_bytes(CANVAS, CANVAS, img))


# --------------------------------------------------------------------------
# self-check
# --------------------------------------------------------------------------

def check(data):
    problems = []
    counts = {}
    spacing = {}
    for i, st in enumerate(data["strokes"]):
        cls, style = st["class"], st["style"]
        pts = [tuple(p) for p in st["points"]]
        counts.setdefault(cls, {}).setdefault(style, 0)
        counts[cls][style] += 1
        tag = "#%d %s/%s" % (i, cls, style)
        if not pts:
            problems.append(tag + ": empty")
            continue
        for x, y in pts:
            if not (0.0 <= x < CANVAS and 0.0 <= y < CANVAS):
                problems.append(tag + ": point (%.2f, %.2f) off canvas" % (x, y))
                break
        if len(pts) > 2:
            ds = sorted(dist(pts[j], pts[j + 1]) for j in range(len(pts) - 1))
            spacing.setdefault(cls, []).append(ds[len(ds) // 2])
        ncr = len(crossings(pts)) if len(pts) > 3 else 0
        if "_roll_" in cls:
            k = int(cls[-1])
            ok, msg = roll_loops_ok(pts, k, cls.startswith("up_"))
            if not ok:
                problems.append(tag + ": " + msg)
        elif cls == "line":
            L = dist(pts[0], pts[-1])
            if not (35.0 <= L <= 155.0):
                problems.append(tag + ": chord %.1f" % L)
            if ncr:
                problems.append(tag + ": line crosses itself")
        elif cls == "region":
            # the end must come back to the beginning of the stroke (gap or overlap)
            g = closure_gap(pts)
            e = extent(pts)
            if g > 7.0:
                problems.append(tag + ": not closed (end %.1f px from the start)" % g)
            if not (38.0 <= e <= 156.0):
                problems.append(tag + ": extent %.1f" % e)
        elif cls.endswith("_arrow"):
            f, l = pts[0], pts[-1]
            # apex = the point farthest from the chord between the ends
            cx, cy = l[0] - f[0], l[1] - f[1]
            n = math.hypot(cx, cy)
            apex = max(pts, key=lambda p: abs((p[0] - f[0]) * cy - (p[1] - f[1]) * cx) / n)
            if cls == "left_arrow" and not apex[0] < min(f[0], l[0]) - 5:
                problems.append(tag + ": apex not on the left")
            if cls == "right_arrow" and not apex[0] > max(f[0], l[0]) + 5:
                problems.append(tag + ": apex not on the right")
            if ncr:
                problems.append(tag + ": arrow crosses itself")
        else:
            if style == "dot":
                c = centroid(pts)
                if max(dist(c, p) for p in pts) > 2.0:
                    problems.append(tag + ": dot too big")
            elif style == "short_dash":
                if path_length(pts) >= 10.0:
                    problems.append(tag + ": dash too long")
            elif style == "face_oval":
                if extent(pts) <= 180.0:
                    problems.append(tag + ": face oval too small")
                if ncr > 1:
                    problems.append(tag + ": face oval crossings %d" % ncr)
            elif ncr:
                problems.append(tag + ": non-gesture %s crosses itself %d times" % (style, ncr))
    print("counts per class and style:")
    for cls in GESTURE_CLASSES + ["none"]:
        per = counts.get(cls, {})
        print("  %-12s %3d  %s" % (cls, sum(per.values()),
                                   ", ".join("%s=%d" % kv for kv in sorted(per.items()))))
    print("median point spacing (px), min/mean/max over strokes:")
    for cls in GESTURE_CLASSES + ["none"]:
        v = spacing.get(cls, [])
        if v:
            print("  %-12s %.2f / %.2f / %.2f" % (cls, min(v), sum(v) / len(v), max(v)))
    if problems:
        print("%d PROBLEMS:" % len(problems))
        for p in problems:
            print("  " + p)
        return False
    print("self-check passed: %d strokes" % len(data["strokes"]))
    return True


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--out", default=DEFAULT_OUT)
    ap.add_argument("--png-dir", default=None)
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args(argv)
    data = generate(args.seed)
    d = os.path.dirname(os.path.abspath(args.out))
    os.makedirs(d, exist_ok=True)
    with open(args.out, "w") as f:
        json.dump(data, f, separators=(",", ":"))
        f.write("\n")
    print("wrote %d strokes to %s" % (len(data["strokes"]), args.out))
    if args.png_dir:
        write_pngs(data, args.png_dir)
        print("wrote PNGs to %s" % args.png_dir)
    if args.check:
        with open(args.out) as f:
            ok = check(json.load(f))
        return 0 if ok else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
