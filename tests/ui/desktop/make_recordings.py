#!/usr/bin/env python3
"""Writes the window tests' event recordings (tests/ui/desktop/recordings/).

Each recording drives `sketch2face ui --replay` through the same event queue
as the mouse and keyboard: strokes taken from the engine's recorded sessions
(tests/data/sessions/), rounded to half canvas pixels so that window pixel =
canvas origin + scale * canvas point is exact both ways, keys for modes and
tools, typed paths in the app's file dialog. Beside each, NAME.expect.json
says what check_window.cpp looks for: the operations the app must have sent
to the session (exact points), ink places, mode, files.

  python3 tests/ui/desktop/make_recordings.py     (rerun after changing the layout)
"""
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
OUT = os.path.join(HERE, "recordings")
W, H = 1600, 900

# GLFW key codes and modifier bits.
KEY = {"1": 49, "2": 50, "3": 51, "B": 66, "E": 69, "G": 71, "L": 76, "U": 85, "P": 80, "O": 79, "S": 83, "Z": 90, "M": 77, "F12": 301,
       "Y": 89, "Q": 81, "[": 91, "]": 93, "=": 61, "-": 45, "ENTER": 257, "N": 78, "DELETE": 261, "TAB": 258}
SHIFT, CTRL = 1, 2


def layout(kiosk):
    """The canvas rectangle and scale: ui/desktop/tools.cpp layout_compute, panes both."""
    bar, status = (110.0, 40.0) if kiosk else (64.0, 26.0)
    h = max(1.0, H - bar - status)
    half = math.floor(W / 2)
    side = max(16.0, min(half, h) - 16)
    scale = max(0.25, math.floor(side / 256 * 4) / 4)
    s = scale * 256
    return (math.floor((half - s) / 2), math.floor(bar + (h - s) / 2), s, s), scale


def session_ops(name):
    with open(os.path.join(ROOT, "tests", "data", "sessions", name + ".json")) as f:
        return json.load(f)["ops"]


def half_px(points):
    """Rounded to half pixels, consecutive repeats dropped (the pen tool drops them too)."""
    out = []
    for x, y in points:
        p = [round(x * 2) / 2, round(y * 2) / 2]
        if not out or out[-1] != p:
            out.append(p)
    return out


class Rec:
    def __init__(self, kiosk=False):
        self.kiosk = kiosk
        self.canvas, self.scale = layout(kiosk)
        self.events, self.frame, self.t = [], 0, 0.0
        self.ops = []           # what the session must receive, in order
        self.eraser, self.brush, self.strength = 6.0, 6.0, 1

    def ev(self, **e):
        e.setdefault("frame", self.frame)
        e.setdefault("t", round(self.t, 6))
        self.events.append(e)

    def step(self, frames=1, dt=1 / 60):
        self.frame += frames
        self.t += dt * frames

    def win(self, p):
        return [self.canvas[0] + self.scale * p[0], self.canvas[1] + self.scale * p[1]]

    def key(self, name, mods=0):
        self.ev(type="key", key=KEY[name], action=1, mods=mods)
        self.step()
        self.ev(type="key", key=KEY[name], action=0, mods=mods)
        self.step()

    def type_text(self, text):
        for ch in text:
            self.ev(type="char", codepoint=ord(ch))
        self.step()
        self.key("ENTER")

    def stroke(self, points, button=0, mods=0, pressure=None):
        """Pointer strokes in canvas pixels (already rounded); with `pressure`
        (one value per point) the events carry a pen's pressure, the press
        that of the first point."""
        at = (lambda k: {"pressure": pressure[k]}) if pressure else (lambda k: {})
        x, y = self.win(points[0])
        self.ev(type="move", x=x, y=y, **at(0))
        self.step()
        self.ev(type="button", button=button, action=1, mods=mods, **at(0))
        self.step()
        for k, p in enumerate(points[1:]):
            x, y = self.win(p)
            self.ev(type="move", x=x, y=y, **at(k + 1))
            if k % 2 == 1:
                self.step(dt=1 / 120)
        self.step()
        self.ev(type="button", button=button, action=0, mods=mods, **at(len(points) - 1))
        self.step()

    def draw(self, points, pressure=None):
        self.stroke(points, pressure=pressure)
        op = {"op": "stroke", "points": points}
        if pressure:
            op["pressure"] = pressure
        self.ops.append(op)

    def radius_to(self, want, tool):
        attr = "brush" if tool == "brush" else "eraser"
        while getattr(self, attr) != want:
            up = getattr(self, attr) < want
            self.key("]" if up else "[")
            r = getattr(self, attr) * (1.25 if up else 0.8)
            setattr(self, attr, min(40.0, max(1.0, round(r * 2) / 2)))

    def strength_to(self, want):
        while self.strength != want:
            self.key("=" if self.strength < want else "-")
            self.strength += 1 if self.strength < want else -1

    def wait(self, seconds):
        self.ev(type="wait", seconds=seconds)
        self.step()
        self.t += seconds

    def write(self, name, expect):
        rec = {"format": "sketch2face-events", "version": 1, "window": [W, H], "events": self.events}
        with open(os.path.join(OUT, name + ".json"), "w") as f:
            json.dump(rec, f, indent=0)
            f.write("\n")
        if expect is None:
            return
        expect = dict(expect)
        expect.update({"kiosk": self.kiosk, "canvas": list(self.canvas), "canvas_scale": self.scale, "ops": self.ops})
        with open(os.path.join(OUT, name + ".expect.json"), "w") as f:
            json.dump(expect, f, indent=1)
            f.write("\n")


def strokes_of(name, count):
    return [half_px(o["points"]) for o in session_ops(name) if o["op"] == "stroke"][:count]


def ink_of(strokes):
    """A few canvas points on the drawn lines where the screenshot must show ink."""
    pts = []
    for s in strokes:
        pts.append(s[len(s) // 2])
    return pts


def gesture_up_roll_2():
    with open(os.path.join(ROOT, "tests", "data", "gestures_independent.json")) as f:
        s = json.load(f)["strokes"][201]  # up_roll_2, "leadin_tail" style: the CNN reads it at 0.996
    assert s["class"] == "up_roll_2"
    xs, ys = [p[0] for p in s["points"]], [p[1] for p in s["points"]]
    cx, cy = (min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2
    return half_px([[x - cx + 128, y - cy + 150] for x, y in s["points"]])


def initial():
    r = Rec()
    strokes = strokes_of("refine", 10)
    for s in strokes:
        r.draw(s)
    r.write("initial", {"mode": "initial", "strokes": len(strokes), "ink": ink_of(strokes), "face": True})


def follow_up():
    r = Rec()
    ops = session_ops("follow_up")
    drawn = []
    for o in ops:
        if o["op"] == "stroke":
            s = half_px(o["points"])
            r.draw(s)
            drawn.append(s)
        elif o["op"] == "mode" and o["mode"] == "follow_up" and not any(x["op"] == "mode" for x in r.ops):
            r.key("2")
            r.ops.append({"op": "mode", "mode": "follow_up"})
        elif o["op"] == "erase":
            r.key("E")
            r.radius_to(o["radius"], "eraser")
            p = half_px(o["points"])
            r.stroke(p)
            r.ops.append({"op": "erase", "points": p, "radius": r.eraser})
            r.key("P")
        elif o["op"] == "mode":
            break  # the rest of that session only switches modes back and forth
    r.write("follow_up", {"mode": "follow_up", "ink": ink_of(drawn[-2:]), "face": True})


def refine():
    r = Rec()
    for s in strokes_of("refine", 10):
        r.draw(s)
    r.key("3")
    r.ops.append({"op": "mode", "mode": "refine"})
    ops = session_ops("refine")
    brush = next(o for o in ops if o["op"] == "brush")
    r.key("B")
    r.radius_to(brush["radius"], "brush")
    p = half_px(brush["points"])
    r.stroke(p)
    r.ops.append({"op": "brush", "points": p, "radius": r.brush, "erase": False})
    r.strength_to(2)
    r.key("U")
    r.ops.append({"op": "bulge", "strength": 2})
    lasso = half_px(next(o for o in ops if o["op"] == "lasso")["points"])
    r.key("L")
    r.stroke(lasso)
    r.ops.append({"op": "lasso", "points": lasso})
    g = gesture_up_roll_2()
    r.key("G")
    r.stroke(g)
    r.ops.append({"op": "gesture", "class": "up_roll_2", "points": g})
    r.key("M")                       # the colour map: how far the gesture moved the face
    r.write("refine", {"mode": "refine", "gesture": "up_roll_2", "face": True, "marked_handles": True})


def undo_export():
    r = Rec()
    strokes = strokes_of("refine", 4)
    for s in strokes:
        r.draw(s)
    r.key("Z", CTRL)
    r.ops.append({"op": "undo"})
    r.key("Z", CTRL)
    r.ops.append({"op": "undo"})
    r.key("Y", CTRL)
    r.ops.append({"op": "redo"})
    r.key("E", CTRL)                 # export dialog: the path typed replaces the default
    r.type_text("ui_export_face.glb")
    r.key("S", CTRL)                 # no file yet: the save dialog
    r.type_text("ui_saved_in_app.json")
    r.key("F12")                     # a screenshot through the app's own dialog
    r.type_text("ui_in_app_shot.png")
    r.key("O", CTRL)                 # a malformed session file: refused, the work stays
    r.type_text("bad_session.json")
    r.write("undo_export", {"mode": "initial", "strokes": 3, "ink": ink_of(strokes[:3]), "face": True,
                            "files": ["ui_export_face.glb", "ui_saved_in_app.json", "ui_in_app_shot.png"],
                            "message_contains": "could not open bad_session.json"})


def kiosk():
    r = Rec(kiosk=True)
    strokes = strokes_of("refine", 3)
    for s in strokes:
        r.draw(s)
    r.key("E", CTRL)                 # kiosk export: into --export-dir only, no dialog
    r.key("Q", CTRL)                 # nothing a visitor does quits
    r.ev(type="close")
    r.step()
    r.key("O", CTRL)                 # no file menu: no dialog opens
    r.wait(8)                        # past --idle-reset 5: back to a blank canvas
    r.ops = []                       # the session after the reset is empty
    r.write("kiosk", {"mode": "initial", "strokes": 0, "blank": True, "face": True, "hint": True, "kiosk_resets": 1,
                      "export_dir_files": ["face-001.glb"]})


def pen_pressure():
    """A face drawn with a pen: every pointer event carries a pressure (Xvfb
    has no tablet, so the recording stands in for one). The outline's
    pressure grows from its top (light) to the chin (hard), the other strokes
    ramp from 0.3 to 0.7; values in 1/64 steps, exact in JSON. The saved
    session must hold them, and the canvas's ink must be thicker at the chin
    than at the top (ink_width: canvas points on horizontal runs of the
    outline, with the pressure there)."""
    r = Rec()
    strokes = strokes_of("refine", 10)
    q = lambda p: round(p * 64) / 64
    for i, s in enumerate(strokes):
        if i == 0:
            top, chin = min(p[1] for p in s), max(p[1] for p in s)
            pressure = [q(0.05 + 0.9 * (p[1] - top) / (chin - top)) for p in s]
        else:
            pressure = [q(0.3 + 0.4 * k / (len(s) - 1)) for k in range(len(s))]
        r.draw(s, pressure)
    outline = r.ops[0]
    places = []
    for want in ([133.0, 16.5], [127.0, 220.0]):  # the top and the chin, both running across
        k = outline["points"].index(want)
        places.append({"at": want, "pressure": outline["pressure"][k]})
    r.write("pen_pressure", {"mode": "initial", "strokes": len(strokes), "ink": ink_of(strokes), "face": True,
                             "ink_width": places, "stdout_contains": ["sketch2face ui: pen pressure: XInput 2.",
                                                                      "no pressure device"]})


def recover():
    """The recovery offer (window/run_recover_test.sh): recover_draw draws and is
    killed after it; recover_accept answers the offer at the next start with
    Enter, recover_decline with N. Only the answers have expect files."""
    r = Rec()
    strokes = strokes_of("refine", 4)
    for s in strokes:
        r.draw(s)
    r.write("recover_draw", None)
    a = Rec()
    a.key("ENTER")
    a.ops = r.ops                    # the session recovered is the one drawn
    a.write("recover_accept", {"mode": "initial", "strokes": len(strokes), "ink": ink_of(strokes), "face": True,
                               "message_contains": "recovered 4 operations"})
    d = Rec()
    d.key("N")
    d.write("recover_decline", {"mode": "initial", "strokes": 0, "blank": True, "face": True})


def reference():
    """A picture to trace (`ui --reference`, window/reference.png: 64 x 32 px,
    its top half red on the left and blue on the right, its bottom half
    green), fitted to the canvas (4 canvas px to its pixel, rows 64-192),
    then moved 32 px down by a Ctrl+drag, which draws no stroke.
    canvas_colour: where each colour must show through the paper at the
    picture's opacity of 0.4, and where the paper stays bare."""
    r = Rec()
    r.wait(0.3)
    r.stroke([[128.0, 100.0], [128.0, 108.0], [128.0, 116.0], [128.0, 124.0], [128.0, 132.0]], mods=CTRL)
    r.wait(0.3)
    mix = lambda c: [round(0.6 * p + 0.4 * q) for p, q in zip((252, 252, 248), c)]
    colours = [{"at": [10.0, 110.0], "rgb": mix((255, 0, 0))}, {"at": [246.0, 110.0], "rgb": mix((0, 0, 255))},
               {"at": [10.0, 200.0], "rgb": mix((0, 200, 0))}, {"at": [10.0, 40.0], "rgb": [252, 252, 248]},
               {"at": [10.0, 240.0], "rgb": [252, 252, 248]}]
    r.write("reference", {"mode": "initial", "strokes": 0, "face": True,
                          "reference": "tests/ui/desktop/window/reference.png", "canvas_colour": colours})


if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    for make in (initial, follow_up, refine, undo_export, kiosk, pen_pressure, recover, reference):
        make()
