#!/usr/bin/env python3
"""Records sessions by drawing in the real window: tests/data/sessions/app_*.json
and tests/ui/desktop/recordings/app_*.json; app_gestures also writes
tests/data/gestures_app.json (the gesture pen's strokes as the window took them).

For each session below this starts an X server (Xvfb, Mesa's software OpenGL),
starts `sketch2face ui --record EVENTS.json --save-session SESSION.json` (no
--replay: the window takes the X server's input like any other start) and
drives it with xdotool: the pointer moves along pen paths (mousemove,
mousedown, mouseup) at 100-200 samples a second with an uneven speed (slow at
the ends and in bends) and a small tremor; keys pick modes, tools, views,
radii, undo and redo (ui/desktop/shortcuts.cpp); Ctrl+S and a typed file name
save the session in the app, Ctrl+Q closes the window. The strokes are drawn
by this scripted pointer through the X server into the real window, not by a
person's hand.

The faces come from the small drawer below (silhouette, brows, eyes, nose,
mouth, ears, wrinkles from a few proportions per session). It shares nothing
with the training-data generator (geom/sketch/) nor with the synthetic
sessions (tests/engine/session_driver.h).

Between actions the script waits for the app's autosave file (--autosave) to
hold one more operation, so each stroke meets the engine idle, as a replay
does (docs/system.md, "The desktop app"): the recording then replays to the
same session.

Afterwards: each saved session is checked headlessly (`sketch2face session
check`), the recording gets its NAME.expect.json for the window test
(check_window.cpp: the operations the app sent, ink places, mode, files).

xdotool is a maintainer's tool for this step only (apt-get install xdotool);
scripts/setup.sh does not install it and no test needs it.

  python3 scripts/record_app_sessions.py [--bin build/sketch2face] [--only NAME] [--keep DIR]
"""
import argparse
import json
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
W, H = 1600, 900


def canvas_rect():
    """The canvas in window pixels: ui/desktop/tools.cpp layout_compute, both panes, not kiosk."""
    bar, status = 64.0, 26.0
    h = max(1.0, H - bar - status)
    half = math.floor(W / 2)
    side = max(16.0, min(half, h) - 16)
    scale = max(0.25, math.floor(side / 256 * 4) / 4)
    s = scale * 256
    return math.floor((half - s) / 2), math.floor(bar + (h - s) / 2), scale


# ---- the face drawer (canvas pixels, 256 x 256, rows downwards)

def arc(cx, cy, rx, ry, a0, a1, n=24, tilt=0.0):
    """Points of an elliptic arc, angles in degrees (0 = right, 90 = down)."""
    out = []
    ct, st = math.cos(math.radians(tilt)), math.sin(math.radians(tilt))
    for k in range(n + 1):
        a = math.radians(a0 + (a1 - a0) * k / n)
        x, y = rx * math.cos(a), ry * math.sin(a)
        out.append((cx + ct * x - st * y, cy + st * x + ct * y))
    return out


def bezier(p0, p1, p2, p3, n=20):
    out = []
    for k in range(n + 1):
        t = k / n
        u = 1 - t
        out.append(tuple(u * u * u * a + 3 * u * u * t * b + 3 * u * t * t * c + t * t * t * d
                         for a, b, c, d in zip(p0, p1, p2, p3)))
    return out


def silhouette(f):
    """Top of the head round, down the left cheek, jaw, chin, up the right side (one closed stroke)."""
    cx, top, chin, hw = f["cx"], f["top"], f["chin"], f["half_width"]
    cy = (top + chin) / 2
    b = (chin - top) / 2
    pts = []
    n = 90
    for k in range(n + 1):
        th = 2 * math.pi * k / n
        s, c = -math.sin(th), math.cos(th)          # starts at the top, goes left first
        lower = max(0.0, -c)                         # 0 above the middle, 1 at the chin
        w = hw * (1 - f["jaw_taper"] * lower ** f["jaw_power"])
        x = cx + w * math.copysign(abs(s) ** (2 / f["squareness"]), s)
        y = cy - b * c
        pts.append((x, y))
    return pts


def face_strokes(f):
    """The strokes of a face, in a drawing order, each a list of canvas points, with a name."""
    cx = f["cx"]
    ey, es, ew, eh = f["eye_y"], f["eye_spacing"], f["eye_w"], f["eye_h"]
    out = [("silhouette", silhouette(f))]
    for side in (-1, 1):
        bx = cx + side * es
        by = ey - f["brow_gap"]
        inner, outer = (bx - side * ew * 0.9, by + 2), (bx + side * ew * 1.1, by + 1 + f["brow_drop"])
        out.append(("brow", bezier(inner, (bx - side * ew * 0.3, by - f["brow_arch"]),
                                   (bx + side * ew * 0.5, by - f["brow_arch"]), outer, 14)))
    for side in (-1, 1):
        x0 = cx + side * es
        # upper lid from the inner corner to the outer, then the lower lid back
        out.append(("eye_upper", arc(x0, ey, ew, eh, 180, 360, 16) if side < 0 else arc(x0, ey, ew, eh, 360, 180, 16)))
        out.append(("eye_lower", arc(x0, ey, ew, eh * 0.8, 180, 0, 14) if side < 0 else arc(x0, ey, ew, eh * 0.8, 0, 180, 14)))
    ny, nl, nw = f["nose_y"], f["nose_len"], f["nose_w"]
    out.append(("nose", bezier((cx - 3, ny - nl), (cx - 4, ny - nl * 0.4), (cx - nw, ny + 2), (cx + nw * 0.9, ny + 1), 16)))
    my, mw, sm = f["mouth_y"], f["mouth_w"], f["smile"]
    out.append(("mouth_upper", bezier((cx - mw, my - sm), (cx - mw * 0.4, my + 1), (cx + mw * 0.4, my + 1), (cx + mw, my - sm), 18)))
    if f.get("open_mouth"):
        out.append(("mouth_lower", bezier((cx - mw, my - sm), (cx - mw * 0.3, my + f["open_mouth"]),
                                          (cx + mw * 0.3, my + f["open_mouth"]), (cx + mw, my - sm), 18)))
    if f.get("ears"):
        for side in (-1, 1):
            x = cx + side * f["half_width"] * 0.97
            out.append(("ear", arc(x, ey + 8, 9, 17, -80 if side > 0 else 260, 80 if side > 0 else 100, 16)))
    return out


def wrinkle_strokes(f):
    cx = f["cx"]
    out = []
    for k, y in enumerate(f.get("forehead_lines", [])):
        out.append(("forehead", bezier((cx - 30 + 3 * k, y + 2), (cx - 10, y - 2), (cx + 10, y - 2), (cx + 28 - 2 * k, y + 1), 16)))
    if f.get("smile_folds"):
        for side in (-1, 1):
            x = cx + side * (f["nose_w"] + 8)
            out.append(("fold", bezier((x, f["nose_y"] - 4), (x + side * 8, f["nose_y"] + 8),
                                       (x + side * 9, f["mouth_y"] - 4), (x + side * 5, f["mouth_y"] + 10), 14)))
    return out


# ---- gestures (docs/gestures.md: line, region, < >, rolls above or below a baseline)

def roll(x0, y0, loops, width, up=True, loop_h=14):
    """k cursive loops along a baseline: a prolate cycloid, loops above (up) or hanging below."""
    pts = []
    n = 30 * loops + 20
    r = width / (loops * 2 * math.pi + 2.5)
    for k in range(n + 1):
        t = -0.6 + (loops * 2 * math.pi + 1.2) * k / n
        x = x0 + r * t - loop_h * 0.55 * math.sin(t)
        y = y0 - (1 if up else -1) * loop_h * 0.5 * (1 + math.cos(t))  # the loops (t near 0) on the top
        pts.append((x, y))
    return pts


def chevron(cx, cy, size, left=True, opening=70):
    a = math.radians(opening / 2)
    d = -1 if left else 1
    tip = (cx + d * size * 0.4, cy)
    p0 = (tip[0] - d * size * math.cos(a), cy - size * math.sin(a))
    p2 = (tip[0] - d * size * math.cos(a), cy + size * math.sin(a))
    arm1 = [(p0[0] + (tip[0] - p0[0]) * k / 12, p0[1] + (tip[1] - p0[1]) * k / 12) for k in range(13)]
    arm2 = [(tip[0] + (p2[0] - tip[0]) * k / 12, tip[1] + (p2[1] - tip[1]) * k / 12) for k in range(1, 13)]
    return arm1 + arm2


def lasso(cx, cy, rx, ry):
    return arc(cx, cy, rx, ry, -100, 262, 40, tilt=8)


def line(p0, p1, bow=2.0):
    n = 14
    nx, ny = -(p1[1] - p0[1]), p1[0] - p0[0]
    ln = math.hypot(nx, ny) or 1
    return [(p0[0] + (p1[0] - p0[0]) * k / n + bow * math.sin(math.pi * k / n) * nx / ln,
             p0[1] + (p1[1] - p0[1]) * k / n + bow * math.sin(math.pi * k / n) * ny / ln) for k in range(n + 1)]


def scrub(cx, cy, length, across, turns=3):
    """An eraser path: back and forth across a line."""
    pts = []
    for k in range(turns * 8 + 1):
        u = k / (turns * 8)
        pts.append((cx + across * math.sin(2 * math.pi * turns * u), cy - length / 2 + length * u))
    return pts


# ---- the pen: time, speed and tremor

def densify(pts, step=0.5):
    out = [pts[0]]
    for a, b in zip(pts, pts[1:]):
        d = math.hypot(b[0] - a[0], b[1] - a[1])
        m = max(1, int(d / step))
        for k in range(1, m + 1):
            out.append((a[0] + (b[0] - a[0]) * k / m, a[1] + (b[1] - a[1]) * k / m))
    return out


def pen_samples(pts, rng, speed):
    """(window x, window y, dt before it) along a path: a bell-shaped speed along the stroke, slower in
    bends, swinging with slow noise; samples every 5-10 ms; tremor of about a window pixel."""
    ox, oy, scale = canvas_rect()
    d = densify(pts)
    # time per dense step
    n = len(d)
    cost = []
    phase = rng.uniform(0, 6.3)
    for i in range(n):
        u = i / max(1, n - 1)
        bell = 0.25 + 0.75 * math.sin(math.pi * min(1.0, max(0.0, u))) ** 0.7
        a, b, c = d[max(0, i - 3)], d[i], d[min(n - 1, i + 3)]
        v1, v2 = (b[0] - a[0], b[1] - a[1]), (c[0] - b[0], c[1] - b[1])
        turn = 0.0
        if math.hypot(*v1) > 1e-6 and math.hypot(*v2) > 1e-6:
            turn = abs(math.atan2(v1[0] * v2[1] - v1[1] * v2[0], v1[0] * v2[0] + v1[1] * v2[1]))
        swing = 1 + 0.25 * math.sin(phase + 7 * u) + 0.1 * math.sin(phase * 2 + 23 * u)
        cost.append(0.5 / (speed * bell * swing) * (1 + 2.5 * turn))
    times = [0.0]
    for c in cost[1:]:
        times.append(times[-1] + c)
    out, t, j = [], 0.0, 0
    trem_phase = rng.uniform(0, 6.3)
    drift = [0.0, 0.0]
    last, pending = None, 0.0
    while True:
        dt = rng.uniform(0.005, 0.010)
        t += dt
        pending += dt
        if t >= times[-1]:
            t = times[-1]
        while j + 1 < n and times[j + 1] < t:
            j += 1
        if j + 1 < n:
            f = (t - times[j]) / max(1e-9, times[j + 1] - times[j])
            p = (d[j][0] + (d[j + 1][0] - d[j][0]) * f, d[j][1] + (d[j + 1][1] - d[j][1]) * f)
        else:
            p = d[-1]
        drift[0] = 0.9 * drift[0] + rng.gauss(0, 0.15)
        drift[1] = 0.9 * drift[1] + rng.gauss(0, 0.15)
        tr = 0.5 * math.sin(trem_phase + 2 * math.pi * 9.5 * t)
        x = round(ox + scale * p[0] + drift[0] + tr)
        y = round(oy + scale * p[1] + drift[1] + 0.7 * tr)
        if (x, y) != last:  # the pointer did not move: no event, the time runs on
            out.append((x, y, pending))
            last, pending = (x, y), 0.0
        if t >= times[-1]:
            break
    return out


# ---- driving the window

class App:
    def __init__(self, args, name, work):
        self.args, self.name, self.work = args, name, work
        self.rng = random.Random(sum(map(ord, name)))  # the same pen for the same session
        self.autosave = os.path.join(work, "autosave.json")
        self.env = dict(os.environ, DISPLAY=args.display, LIBGL_ALWAYS_SOFTWARE="1")
        self.log = []
        self.ops_done = 0

    def xdo(self, *cmd):
        subprocess.run(["xdotool", *map(str, cmd)], env=self.env, check=True)

    def ops(self):
        try:
            with open(self.autosave) as f:
                return len(json.load(f)["ops"])
        except (OSError, ValueError, KeyError):
            return 0

    def settle(self, want_op=True, timeout=90, pause=(0.35, 0.9)):
        """Waits until the autosave holds one more operation (the engine took it), then a human pause."""
        if want_op:
            t0 = time.time()
            while self.ops() <= self.ops_done and time.time() - t0 < timeout:
                time.sleep(0.05)
            got = self.ops()
            if got <= self.ops_done:
                print(f"  {self.name}: no operation after {timeout} s (the app refused it?)")
            self.ops_done = got
        time.sleep(self.rng.uniform(*pause))

    def key(self, spec, op=False):
        self.xdo("key", "--delay", self.rng.randint(60, 120), spec)
        self.settle(op, timeout=30, pause=(0.25, 0.6))

    def stroke(self, pts, speed=260.0, op=True, timeout=90):
        """One pen stroke through the X server: move to the start, press, move along, release."""
        s = pen_samples(pts, self.rng, speed * self.rng.uniform(0.8, 1.2))
        cmd = ["mousemove", s[0][0], s[0][1], "sleep", round(self.rng.uniform(0.08, 0.2), 3), "mousedown", "1",
               "sleep", round(self.rng.uniform(0.03, 0.09), 3)]
        for x, y, dt in s[1:]:
            cmd += ["mousemove", x, y, "sleep", round(dt, 4)]
        cmd += ["sleep", round(self.rng.uniform(0.03, 0.08), 3), "mouseup", "1"]
        self.xdo(*cmd)
        self.settle(op, timeout=timeout)


def draw_face(app, f, names=None):
    for what, pts in face_strokes(f):
        if names is None or what in names:
            app.stroke(pts, speed=f.get("speed", 260))


# ---- the sessions

LONG_NARROW = dict(cx=128, top=18, chin=236, half_width=60, squareness=2.2, jaw_taper=0.35, jaw_power=1.6,
                   eye_y=108, eye_spacing=27, eye_w=12, eye_h=5, brow_gap=13, brow_arch=4, brow_drop=2,
                   nose_y=160, nose_len=34, nose_w=9, mouth_y=190, mouth_w=19, smile=2, speed=240)
ROUND_SMILE = dict(cx=127, top=34, chin=222, half_width=82, squareness=2.0, jaw_taper=0.18, jaw_power=2.0,
                   eye_y=110, eye_spacing=30, eye_w=13, eye_h=6, brow_gap=14, brow_arch=5, brow_drop=0,
                   nose_y=148, nose_len=24, nose_w=11, mouth_y=176, mouth_w=30, smile=9, open_mouth=12,
                   forehead_lines=[70], speed=280)
WRINKLED = dict(cx=129, top=24, chin=228, half_width=70, squareness=2.6, jaw_taper=0.28, jaw_power=1.4,
                eye_y=112, eye_spacing=28, eye_w=12, eye_h=4, brow_gap=11, brow_arch=2, brow_drop=4,
                nose_y=158, nose_len=30, nose_w=12, mouth_y=186, mouth_w=22, smile=-2,
                forehead_lines=[62, 74], smile_folds=True, speed=220)
EARS = dict(cx=128, top=28, chin=226, half_width=72, squareness=2.3, jaw_taper=0.25, jaw_power=1.8,
            eye_y=110, eye_spacing=29, eye_w=12, eye_h=5, brow_gap=13, brow_arch=4, brow_drop=1,
            nose_y=154, nose_len=28, nose_w=10, mouth_y=182, mouth_w=24, smile=4, ears=True,
            forehead_lines=[66], speed=300)


def session_initial(app):
    """A long narrow face: every stroke in initial mode; a mouth drawn too long, its end erased, a brow redrawn."""
    f = LONG_NARROW
    strokes = face_strokes(f)
    for what, pts in strokes:
        if what == "mouth_upper":
            pts = pts + [(pts[-1][0] + 4 * k, pts[-1][1] - 1.5 * k) for k in range(1, 6)]   # runs on too far
        app.stroke(pts, speed=f["speed"])
    app.key("e")                                              # eraser
    mx = f["cx"] + f["mouth_w"] + 12
    app.stroke(scrub(mx, f["mouth_y"] - 6, 12, 4, 2), speed=160)
    app.key("p")                                              # pen again: a fuller right brow
    g = dict(f, brow_arch=6)
    app.stroke([p for w, p in face_strokes(g) if w == "brow"][1], speed=f["speed"])
    return dict(mode="initial", face=True)


def session_follow_up(app):
    """A round face with a big smile; in follow-up mode the left jaw and the left brow erased and
    redrawn, a forehead wrinkle added."""
    f = ROUND_SMILE
    draw_face(app, f)
    app.key("2", op=True)
    app.key("e")
    for _ in range(3):
        app.key("bracketright")                                # a wider eraser
    # the left jaw: across the silhouette where the cheek turns to the jaw
    jaw = silhouette(f)[30]
    app.stroke(scrub(jaw[0], jaw[1], 14, 6, 2), speed=150, timeout=60)
    # the left brow
    brow = [p for w, p in face_strokes(f) if w == "brow"][0]
    mid = brow[len(brow) // 2]
    app.stroke(scrub(mid[0], mid[1] + 1, 6, 8, 2), speed=150, timeout=60)
    app.key("p")
    sil = silhouette(f)
    app.stroke(sil[22:40], speed=200)                          # the jaw again, over the gap
    app.stroke(brow, speed=220)                                # the brow again
    for _, pts in wrinkle_strokes(f):
        app.stroke(pts, speed=200)                             # a forehead wrinkle
    return dict(mode="follow_up", face=True)


def session_refine(app):
    """A squarer face with low heavy brows, then refinement by gestures drawn with the pen: the nose tip brushed as
    handles, two up-loops (bulge 2), "<" (undo), ">" (redo), a lasso, a down-loop (depress 1), a line;
    Ctrl+Z and Ctrl+Y."""
    f = WRINKLED
    draw_face(app, f)
    app.key("3", op=True)
    app.key("b")
    tip = (f["cx"], f["nose_y"] - 4)
    app.stroke([tip, (tip[0] + 2, tip[1] + 1), (tip[0] + 1, tip[1] + 3)], speed=60)
    app.key("g")
    app.stroke(roll(150, 60, 2, 80, up=True, loop_h=22), speed=260)
    app.stroke(chevron(200, 60, 45, left=True, opening=60), speed=240)
    app.stroke(chevron(60, 60, 45, left=False, opening=60), speed=240)
    app.stroke(lasso(tip[0], tip[1] + 4, 34, 30), speed=260)
    app.stroke(roll(150, 230, 1, 60, up=False, loop_h=28), speed=240)
    app.stroke(line(tip, (tip[0] + 31, tip[1] - 24), bow=0.5), speed=200)
    app.key("ctrl+z", op=True)
    app.key("ctrl+y", op=True)
    return dict(mode="refine", face=True)


def session_mixed(app):
    """A face with ears; follow-up wrinkles with undo and redo; refinement in the side view (a line
    gesture on the profile) and back in the front view; back to follow-up, and that undone."""
    f = EARS
    draw_face(app, f)
    app.key("ctrl+z", op=True)                                 # the last ear undone
    app.key("ctrl+y", op=True)                                 # and back
    app.key("2", op=True)
    for _, pts in wrinkle_strokes(f):
        app.stroke(pts, speed=220)
    app.key("3", op=True)
    app.key("s", op=True)                                      # side view
    app.key("g")
    app.stroke(line((222, 112), (246, 160), bow=0.5), speed=200)   # along the profile, brow to nose
    app.key("f", op=True)                                      # front view
    app.key("b")
    tip = (f["cx"] - 20, f["eye_y"] + 30)                      # a cheek
    app.stroke([tip, (tip[0] + 3, tip[1] + 2), (tip[0] + 5, tip[1] - 1)], speed=60)
    app.key("g")
    app.stroke(roll(140, 228, 1, 70, up=True, loop_h=26), speed=240)
    app.key("2", op=True)
    app.key("ctrl+z", op=True)                                 # the switch to follow-up undone: refine again
    return dict(mode="refine", face=True)


GESTURE_SET = os.path.join(ROOT, "tests", "data", "gestures_independent.json")
NON_ARROWS = ["line", "region", "up_roll_1", "up_roll_2", "up_roll_3", "down_roll_1", "down_roll_2", "down_roll_3"]


def independent_pick():
    """Strokes of the independent gesture set (scripts/draw_gestures_independent.py, whose drawer shares no code
    with the training generator): 4 of each class, taken so that a class's 4 differ in style and the rolls'
    styles spread over all ten, and 20 non-gestures (two of each kind). Returns {class: [stroke, ...]}."""
    with open(GESTURE_SET) as f:
        strokes = json.load(f)["strokes"]
    by = {}
    for i, st in enumerate(strokes):
        by.setdefault(st["class"], []).append(dict(st, index=i))
    order = NON_ARROWS[:2] + ["left_arrow", "right_arrow"] + NON_ARROWS[2:]
    pick = {c: [by[c][(m * 11 + i) % len(by[c])] for m in range(4)] for i, c in enumerate(order)}
    pick["none"] = by["none"][:20]
    return pick


def session_gestures(app):
    """Refinement by gestures only, on the template face: the independent set's strokes (independent_pick)
    drawn with the gesture pen through the window, each where its drawer placed it. Each round draws the
    eight gestures that are not arrows, a "<" and a ">" after the fourth (undo, redo: there is always
    something to undo), and five non-gestures between them. The intended class of every stroke is kept
    (app.intents) for tests/data/gestures_app.json."""
    pick = independent_pick()
    app.key("t", op=True)                                      # from the template face
    app.key("3", op=True)
    app.key("b")
    app.stroke([(112, 150), (128, 156), (144, 150)], speed=80)  # handles marked: bulges and lines move them
    app.key("g")
    app.intents = []
    nones = iter(pick["none"])

    def draw(st):
        app.intents.append((st["class"], st["style"], st["index"]))
        pts = [tuple(p) for p in st["points"]]
        app.stroke(pts, speed=260, timeout=4 if st["class"] == "none" else 20)

    for m in range(4):
        for i, c in enumerate(NON_ARROWS):
            draw(pick[c][m])
            if i == 3:
                draw(pick["left_arrow"][m])
                draw(pick["right_arrow"][m])
            if i % 2 == 1:
                draw(next(nones))
        draw(next(nones))
    return dict(mode="refine", face=True)


SESSIONS = {"app_initial": session_initial, "app_follow_up": session_follow_up,
            "app_refine": session_refine, "app_mixed": session_mixed,
            "app_gestures": session_gestures}


def record(args, name, work):
    app = App(args, name, work)
    events, saved = os.path.join(work, "events.json"), os.path.join(work, "closing.session.json")
    cmd = [args.bin, "ui", "--record", events, "--save-session", saved, "--autosave", app.autosave,
           "--size", f"{W}x{H}", "--layout", os.path.join(work, "layout.json")]
    if args.model:
        cmd += ["--model", args.model]
    out = open(os.path.join(work, "stdout.txt"), "w")
    proc = subprocess.Popen(cmd, cwd=work, env=app.env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    ready = threading.Event()

    def pump():
        for ln in proc.stdout:
            out.write(ln)
            out.flush()
            if ln.startswith("sketch2face ui: ready"):
                ready.set()
    threading.Thread(target=pump, daemon=True).start()
    if not ready.wait(300):
        proc.kill()
        sys.exit(f"{name}: the app did not say it was ready")
    time.sleep(0.5)
    app.xdo("mousemove", W // 4, H // 2)
    time.sleep(0.3)
    expect = SESSIONS[name](app)
    if hasattr(app, "intents"):
        expect["intents"] = app.intents
    app.key("ctrl+s")                                          # save in the app: the dialog, a typed name
    time.sleep(0.4)
    app.xdo("type", "--delay", 70, name + ".saved.json")
    time.sleep(0.2)
    app.xdo("key", "Return")
    t0 = time.time()
    while not os.path.exists(os.path.join(work, name + ".saved.json")) and time.time() - t0 < 30:
        time.sleep(0.1)
    time.sleep(0.8)
    app.xdo("key", "ctrl+q")                                   # saved: closes without asking
    proc.wait(120)
    return events, os.path.join(work, name + ".saved.json"), saved, expect


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "sketch2face"))
    ap.add_argument("--model", default="")
    ap.add_argument("--only", action="append")
    ap.add_argument("--display", default=":71")
    ap.add_argument("--keep", default="")
    args = ap.parse_args()
    for tool in ("xdotool", "Xvfb"):
        if not shutil.which(tool):
            sys.exit(f"record_app_sessions: needs {tool} (apt-get install xdotool xvfb)")
    xvfb = subprocess.Popen(["Xvfb", args.display, "-screen", "0", f"{W}x{H}x24", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(1.5)
    try:
        for name in args.only or SESSIONS:
            work = args.keep and os.path.join(args.keep, name) or tempfile.mkdtemp(prefix=name + ".")
            os.makedirs(work, exist_ok=True)
            for f in os.listdir(work):
                os.remove(os.path.join(work, f))
            print(f"{name}: drawing ({work})")
            events, saved, closing, expect = record(args, name, work)
            with open(saved) as f:
                sess = json.load(f)
            with open(closing) as f:
                if json.load(f) != sess:
                    sys.exit(f"{name}: the session saved in the app differs from the one saved at the close")
            r = subprocess.run([args.bin, "session", "check", saved] + (["--model", args.model] if args.model else []),
                               capture_output=True, text=True)
            print("  " + (r.stdout or r.stderr).strip())
            if r.returncode:
                sys.exit(f"{name}: session check failed")
            shutil.copy(saved, os.path.join(ROOT, "tests", "data", "sessions", name + ".json"))
            with open(events) as f:
                rec = json.load(f)
            with open(os.path.join(ROOT, "tests", "ui", "desktop", "recordings", name + ".json"), "w") as f:
                json.dump(rec, f, indent=0)
                f.write("\n")
            intents = expect.pop("intents", None)
            write_expect(name, sess, expect)
            if intents is not None:
                with open(os.path.join(work, "layout.json")) as f:
                    write_gesture_set(rec, json.load(f), sess, intents)
            kinds = {}
            for o in sess["ops"]:
                k = o["op"] if o["op"] != "gesture" else "gesture " + o["class"]
                kinds[k] = kinds.get(k, 0) + 1
            print(f"  {len(rec['events'])} events, {len(sess['ops'])} operations: {kinds}")
    finally:
        xvfb.terminate()
        xvfb.wait()


def posted_strokes(events, layout):
    """The strokes the canvas took from a recording, in canvas pixels, as ui/desktop/app.cpp (pointer_press,
    pointer_move) and tools.cpp (tools_press, tools_move, tools_release) make them: a left press inside the
    canvas rectangle and not over the bars starts one; every move adds the pointer's canvas position clamped
    to [0, 256] unless it repeats the last point; the release ends it. One entry per press in the canvas
    (the window sends on only those of two points or more)."""
    cx, cy, cw, ch = layout["canvas"]
    scale = layout["canvas_scale"]
    bars = [layout["toolbar"], layout["status"]]

    def inside(r, x, y):
        return r[0] <= x < r[0] + r[2] and r[1] <= y < r[1] + r[3]

    def to_canvas(x, y):
        return [min(max((x - cx) / scale, 0.0), 256.0), min(max((y - cy) / scale, 0.0), 256.0)]

    out, cur, mx, my = [], None, 0.0, 0.0
    for e in events:
        if e["type"] == "move":
            mx, my = e["x"], e["y"]
            if cur is not None:
                q = to_canvas(mx, my)
                if q != cur[-1]:
                    cur.append(q)
        elif e["type"] == "button" and e["button"] == 0:
            if e["action"] and not any(inside(b, mx, my) for b in bars) and inside((cx, cy, cw, ch), mx, my):
                cur = [to_canvas(mx, my)]
            elif not e["action"] and cur is not None:
                out.append(cur)
                cur = None
    return out


def write_gesture_set(rec, layout, sess, intents):
    """tests/data/gestures_app.json: the gesture pen's strokes as the window took them, with the class their
    drawer meant and its index in the independent set; checked against the points of the gestures the app
    applied."""
    strokes = posted_strokes(rec["events"], layout)[1:]       # the first is the handle brush
    if len(strokes) != len(intents):
        sys.exit(f"app_gestures: {len(strokes)} strokes in the recording, {len(intents)} drawn")
    kept = [(i, pts) for i, pts in zip(intents, strokes) if len(pts) >= 2]
    if len(kept) < len(strokes):
        print(f"  {len(strokes) - len(kept)} strokes of one point (a dot) never reached the engine: left out")
    intents, strokes = [k[0] for k in kept], [k[1] for k in kept]
    applied = [o for o in sess["ops"] if o["op"] == "gesture"]
    rounded = [[[round(v, 4) for v in p] for p in st] for st in strokes]
    for o in applied:
        pts = [[round(v, 4) for v in p] for p in o["points"]]
        if pts not in rounded:
            sys.exit("app_gestures: a gesture the app applied is not among the strokes read from the recording")
    out = {"version": 1, "generator": "scripts/record_app_sessions.py --only app_gestures",
           "source": "the strokes of tests/data/gestures_independent.json drawn with the gesture pen in "
                     "`sketch2face ui` through the X server (tests/ui/desktop/recordings/app_gestures.json)",
           "strokes": [{"class": c, "style": "app_" + st, "index": i, "points": [[round(v, 4) for v in p] for p in pts]}
                       for (c, st, i), pts in zip(intents, strokes)]}
    with open(os.path.join(ROOT, "tests", "data", "gestures_app.json"), "w") as f:
        json.dump(out, f, separators=(",", ":"))
        f.write("\n")
    print(f"  tests/data/gestures_app.json: {len(strokes)} strokes, {len(applied)} applied as gestures")


def write_expect(name, sess, expect):
    """NAME.expect.json for check_window: the operations (without their clock), ink, mode, files."""
    ops = []
    for o in sess["ops"]:
        ops.append({k: v for k, v in o.items() if k not in ("times", "pressure")})
    strokes = [o for o in sess["ops"] if o["op"] == "stroke"]
    ox, oy, scale = canvas_rect()
    ex = dict(expect)
    if expect["mode"] == "initial":
        ex["ink"] = [s["points"][len(s["points"]) // 2] for s in strokes[:6]]
    ex.update({"files": [name + ".saved.json"], "session_file": f"tests/data/sessions/{name}.json", "kiosk": False,
               "canvas": [ox, oy, 256 * scale, 256 * scale], "canvas_scale": scale, "ops": ops})
    with open(os.path.join(ROOT, "tests", "ui", "desktop", "recordings", name + ".expect.json"), "w") as f:
        json.dump(ex, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
