#!/usr/bin/env python3
"""Checks `sketch2face eval --drawings --json` on a committed set of drawings of
new faces (docs/independent_faces.md): the independent set
(tests/data/faces_independent, the default) or the held-out one
(tests/data/faces_heldout, drawn later by another drawer and never used to
choose a setting).

    check_eval_drawings.py SKETCH2FACE [independent|heldout]

Fails when the set is not read whole (60 faces, its five styles), a figure is
not finite, the true meshes do not rebuild (landmarks), the bilinear floor is
not below every style, infer is not nearer than the mean face on render's
sketches and on the average over the styles, or a style is worse than the
guard: its figure when the set was made (docs/independent_faces.md) plus 5%.
"""
import json
import math
import subprocess
import sys

import os

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data")
# Per set: its folder (None: eval's default), its styles, and the ICT mm
# (vertices 0-9408, all 60 faces) of infer (fitted in ICT's linear face
# space, its default) with the shipped weights (PixelShapeCNN of data version
# 2, trained on the shape inputs infer makes, 48 all-layer epochs); a retrained network or a
# better fit may beat them, not lose 5% on one.
SETS = {
    "independent": (None, ["cartoon", "clean", "detailed", "render", "sketchy"],
                    {"cartoon": 4.672, "clean": 4.061, "detailed": 6.636, "render": 3.094, "sketchy": 4.412}),
    "heldout": (os.path.join(DATA, "faces_heldout"), ["minimal", "offguide", "pencil", "portrait", "render"],
                {"minimal": 4.081, "offguide": 5.629, "pencil": 4.119, "portrait": 4.796, "render": 3.077}),
}


def main():
    name = sys.argv[2] if len(sys.argv) > 2 else "independent"
    if name not in SETS:
        sys.exit("unknown set %s (independent or heldout)" % name)
    folder, STYLES, MEASURED_ICT_MM = SETS[name]
    cmd = [sys.argv[1], "eval", "--drawings"] + ([folder] if folder else []) + ["--json"]
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit("eval --drawings failed (%d): %s" % (out.returncode, out.stderr.strip()))
    r = json.loads(out.stdout)
    bad = []

    def check(ok, what):
        print(("ok:   " if ok else "FAIL: ") + what)
        if not ok:
            bad.append(what)

    check(r["faces"] == 60 and r["ordinary"] + r["strong"] == 60, "60 faces read (%d)" % r["faces"])
    got = [s["style"] for s in r["styles"]]
    check(got == STYLES, "styles %s" % ", ".join(got))
    check(r["landmark_check_px"] < 0.05, "true meshes rebuild (landmarks within %.4f px)" % r["landmark_check_px"])
    figures = []
    for block in [s for s in r["styles"]] + [r["mean_face"], r["bilinear_floor"]]:
        for g in ("all", "ordinary", "strong"):
            figures += list(block[g].values())
    for s in r["styles"]:
        figures += s["per_face_ict_mm"] + [s["sketch_px"]]
        check(len(s["per_face_ict_mm"]) == 60, "%s: 60 faces scored" % s["style"])
    check(all(isinstance(x, (int, float)) and math.isfinite(x) and x > 0 for x in figures),
          "%d figures finite and positive" % len(figures))
    mean_face = r["mean_face"]["all"]["ict_mm"]
    floor = r["bilinear_floor"]["all"]["ict_mm"]
    by = {s["style"]: s["all"]["ict_mm"] for s in r["styles"]}
    check(all(floor < v for v in by.values()), "bilinear floor %.3f below every style" % floor)
    check(by.get("render", 1e9) < mean_face, "render: infer %.3f nearer than the mean face %.3f" %
          (by.get("render", float("nan")), mean_face))
    avg = sum(by.values()) / max(1, len(by))
    check(avg < mean_face, "styles' average: infer %.3f nearer than the mean face %.3f" % (avg, mean_face))
    for s, v in sorted(by.items()):
        if s in MEASURED_ICT_MM:
            check(v <= 1.05 * MEASURED_ICT_MM[s], "%s: %.3f ICT mm within 5%% of the measured %.3f" %
                  (s, v, MEASURED_ICT_MM[s]))
    if bad:
        sys.exit("%d check(s) failed" % len(bad))


if __name__ == "__main__":
    main()
