#!/usr/bin/env node
// draw_faces_heldout.mjs -- held-out face-sketch drawer.
//
// Written from the canvas convention and the 68-point landmark scheme alone
// (the header of the faces file: 256x256 binary greyscale, ink 0 on paper 255,
// pixel (c, r) centred on the integer point, Multi-PIE / iBUG 300-W order),
// without reference to any other drawing code.  It uses only the landmarks and
// the head outline of each face.
//
// Styles:
//   pencil   - construction sketch: every feature curve is laid down as short
//              (10-30 px), overlapping, slightly bowed strokes, each offset by
//              about 1 px, turned by up to ~3 degrees, some overshooting the
//              curve's ends; pen 1-1.5 px.
//   minimal  - few thick lines (pen 2.75 px): Fourier-smoothed closed head
//              outline, one arc per brow, almond eyes with a filled pupil, one
//              nose-base curve, one mouth line along the meeting of the lips.
//   portrait - fuller careful drawing, pen 1.75 px: outline, brows as thin
//              closed shapes, lids + iris + pupil + lid crease, nose base,
//              nostrils and both bridge sides, outer lips and the meeting
//              line, C-shaped ears, a hair mass (outer hair line 3-8 px
//              outside the crown, a few strands) and two neck lines.
//   offguide - a clean 2 px tracing of the portrait curves without hair, neck,
//              irises and creases, moved off the guide per face by a random
//              shift (<= 8 px each way), scale (0.92-1.08 about (128, 128))
//              and turn (<= 4 degrees), redrawn when ink would leave the
//              canvas; written to offguide/placement.json.
//
// --ablate-portrait additionally writes OUTDIR/<name>/<id>.png for each portrait
// ablation: portrait_no_hair, _no_neck, _no_ears, _no_irises, _no_creases,
// _no_bridge, _no_nostrils, portrait_single_brows (centre-line brows) and
// portrait_plain (all of these at once).  Each is the portrait drawing with the
// same random draws, only the named part's rasterisation skipped (or swapped),
// so every part kept is pixel-identical to the full portrait.
//
// Usage: node scripts/draw_faces_heldout.mjs FACES.json OUTDIR [--seed S] [--styles a,b] [--ablate-portrait]
// Deterministic: the same seed gives the same bytes.  Node built-ins only.

import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';

const W = 256;
const H = 256;
const ALL_STYLES = ['pencil', 'minimal', 'portrait', 'offguide'];

// ---------------------------------------------------------------- PRNG ------

function hashString(str) {
  // FNV-1a followed by a final avalanche, 32 bit.
  let h = 0x811c9dc5;
  for (let i = 0; i < str.length; i++) {
    h ^= str.charCodeAt(i);
    h = Math.imul(h, 0x01000193) >>> 0;
  }
  h ^= h >>> 16;
  h = Math.imul(h, 0x85ebca6b) >>> 0;
  h ^= h >>> 13;
  h = Math.imul(h, 0xc2b2ae35) >>> 0;
  h ^= h >>> 16;
  return h >>> 0;
}

function mulberry32(seed) {
  let a = seed >>> 0;
  const next = () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  return {
    next,
    uni: (lo, hi) => lo + (hi - lo) * next(),
    int: (lo, hi) => lo + Math.floor(next() * (hi - lo + 1)),
    chance: (p) => next() < p,
  };
}

// ---------------------------------------------------------------- PNG -------

const CRC_TABLE = (() => {
  const t = new Uint32Array(256);
  for (let n = 0; n < 256; n++) {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    t[n] = c >>> 0;
  }
  return t;
})();

function crc32(buf) {
  let c = 0xffffffff;
  for (let i = 0; i < buf.length; i++) c = CRC_TABLE[(c ^ buf[i]) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

function pngChunk(type, data) {
  const len = Buffer.alloc(4);
  len.writeUInt32BE(data.length, 0);
  const td = Buffer.concat([Buffer.from(type, 'ascii'), data]);
  const crc = Buffer.alloc(4);
  crc.writeUInt32BE(crc32(td), 0);
  return Buffer.concat([len, td, crc]);
}

// 8-bit greyscale PNG; each row gets filter None or Up, whichever is cheaper.
function encodePNG(img) {
  const raw = Buffer.alloc((W + 1) * H);
  for (let y = 0; y < H; y++) {
    const o = y * (W + 1);
    let costNone = 0;
    let costUp = 0;
    for (let x = 0; x < W; x++) {
      const v = img[y * W + x];
      const up = y > 0 ? img[(y - 1) * W + x] : 0;
      const d = (v - up) & 0xff;
      costNone += v < 128 ? v : 256 - v;
      costUp += d < 128 ? d : 256 - d;
    }
    if (costUp < costNone) {
      raw[o] = 2;
      for (let x = 0; x < W; x++) {
        const up = y > 0 ? img[(y - 1) * W + x] : 0;
        raw[o + 1 + x] = (img[y * W + x] - up) & 0xff;
      }
    } else {
      raw[o] = 0;
      for (let x = 0; x < W; x++) raw[o + 1 + x] = img[y * W + x];
    }
  }
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(W, 0);
  ihdr.writeUInt32BE(H, 4);
  ihdr[8] = 8; // bit depth
  ihdr[9] = 0; // greyscale
  ihdr[10] = 0;
  ihdr[11] = 0;
  ihdr[12] = 0;
  const idat = zlib.deflateSync(raw, { level: 9, memLevel: 9, strategy: zlib.constants.Z_DEFAULT_STRATEGY });
  return Buffer.concat([
    Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]),
    pngChunk('IHDR', ihdr),
    pngChunk('IDAT', idat),
    pngChunk('IEND', Buffer.alloc(0)),
  ]);
}

// ---------------------------------------------------------------- raster ----

class Canvas {
  constructor() {
    this.px = new Uint8Array(W * H).fill(255);
  }
  // Ink every pixel whose centre lies within r of the segment a-b (a capsule).
  capsule(ax, ay, bx, by, r) {
    const x0 = Math.max(0, Math.floor(Math.min(ax, bx) - r));
    const x1 = Math.min(W - 1, Math.ceil(Math.max(ax, bx) + r));
    const y0 = Math.max(0, Math.floor(Math.min(ay, by) - r));
    const y1 = Math.min(H - 1, Math.ceil(Math.max(ay, by) + r));
    if (x0 > x1 || y0 > y1) return;
    const dx = bx - ax;
    const dy = by - ay;
    const ll = dx * dx + dy * dy;
    const r2 = r * r + 1e-9;
    for (let y = y0; y <= y1; y++) {
      for (let x = x0; x <= x1; x++) {
        let t = ll > 0 ? ((x - ax) * dx + (y - ay) * dy) / ll : 0;
        if (t < 0) t = 0;
        else if (t > 1) t = 1;
        const ex = ax + t * dx - x;
        const ey = ay + t * dy - y;
        if (ex * ex + ey * ey <= r2) this.px[y * W + x] = 0;
      }
    }
  }
  polyline(pts, r, closed = false) {
    if (pts.length === 0) return;
    if (pts.length === 1) {
      this.capsule(pts[0][0], pts[0][1], pts[0][0], pts[0][1], r);
      return;
    }
    for (let i = 0; i + 1 < pts.length; i++) this.capsule(pts[i][0], pts[i][1], pts[i + 1][0], pts[i + 1][1], r);
    if (closed) {
      const a = pts[pts.length - 1];
      this.capsule(a[0], a[1], pts[0][0], pts[0][1], r);
    }
  }
  disc(cx, cy, r) {
    this.capsule(cx, cy, cx, cy, r);
  }
}

// ---------------------------------------------------------------- geometry --

const add = (a, b) => [a[0] + b[0], a[1] + b[1]];
const sub = (a, b) => [a[0] - b[0], a[1] - b[1]];
const mul = (a, s) => [a[0] * s, a[1] * s];
const lerp = (a, b, t) => [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t];
const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1]);
const mean = (pts) => {
  let x = 0;
  let y = 0;
  for (const p of pts) {
    x += p[0];
    y += p[1];
  }
  return [x / pts.length, y / pts.length];
};
const clamp = (v, lo, hi) => Math.max(lo, Math.min(hi, v));

// Centripetal Catmull-Rom through pts, sampled about every `step` px.
function catmullRom(pts, closed = false, step = 0.5) {
  const n = pts.length;
  if (n < 2) return pts.map((p) => [p[0], p[1]]);
  const get = (i) => {
    if (closed) return pts[((i % n) + n) % n];
    if (i < 0) return sub(mul(pts[0], 2), pts[1]);
    if (i >= n) return sub(mul(pts[n - 1], 2), pts[n - 2]);
    return pts[i];
  };
  const out = [];
  const segs = closed ? n : n - 1;
  for (let i = 0; i < segs; i++) {
    const p0 = get(i - 1);
    const p1 = get(i);
    const p2 = get(i + 1);
    const p3 = get(i + 2);
    const t0 = 0;
    const t1 = t0 + Math.pow(Math.max(dist(p0, p1), 1e-4), 0.5);
    const t2 = t1 + Math.pow(Math.max(dist(p1, p2), 1e-4), 0.5);
    const t3 = t2 + Math.pow(Math.max(dist(p2, p3), 1e-4), 0.5);
    const m = Math.max(1, Math.ceil(dist(p1, p2) / step));
    for (let k = 0; k < m; k++) {
      const t = t1 + ((t2 - t1) * k) / m;
      const a1 = add(mul(p0, (t1 - t) / (t1 - t0)), mul(p1, (t - t0) / (t1 - t0)));
      const a2 = add(mul(p1, (t2 - t) / (t2 - t1)), mul(p2, (t - t1) / (t2 - t1)));
      const a3 = add(mul(p2, (t3 - t) / (t3 - t2)), mul(p3, (t - t2) / (t3 - t2)));
      const b1 = add(mul(a1, (t2 - t) / (t2 - t0)), mul(a2, (t - t0) / (t2 - t0)));
      const b2 = add(mul(a2, (t3 - t) / (t3 - t1)), mul(a3, (t - t1) / (t3 - t1)));
      out.push(add(mul(b1, (t2 - t) / (t2 - t1)), mul(b2, (t - t1) / (t2 - t1))));
    }
  }
  if (!closed) out.push([pts[n - 1][0], pts[n - 1][1]]);
  return out;
}

function arcLengths(pts, closed) {
  const s = [0];
  for (let i = 1; i < pts.length; i++) s.push(s[i - 1] + dist(pts[i - 1], pts[i]));
  const total = closed ? s[s.length - 1] + dist(pts[pts.length - 1], pts[0]) : s[s.length - 1];
  return { s, total };
}

// Resample a polyline at (about) equal arc-length spacing.
function resample(pts, spacing, closed) {
  const src = closed ? pts.concat([pts[0]]) : pts;
  const { s } = arcLengths(src, false);
  const total = s[s.length - 1];
  const n = Math.max(2, Math.round(total / spacing));
  const out = [];
  let j = 0;
  const count = closed ? n : n + 1;
  for (let i = 0; i < count; i++) {
    const target = (total * i) / n;
    while (j < s.length - 2 && s[j + 1] < target) j++;
    const segLen = s[j + 1] - s[j];
    const t = segLen > 0 ? (target - s[j]) / segLen : 0;
    out.push(lerp(src[j], src[j + 1], clamp(t, 0, 1)));
  }
  return out;
}

// Gaussian smoothing of an equally spaced polyline (sigma in samples).
function gaussSmooth(pts, sigma, closed) {
  const n = pts.length;
  const rad = Math.ceil(3 * sigma);
  const w = [];
  for (let k = -rad; k <= rad; k++) w.push(Math.exp(-(k * k) / (2 * sigma * sigma)));
  const out = [];
  for (let i = 0; i < n; i++) {
    let x = 0;
    let y = 0;
    let ws = 0;
    for (let k = -rad; k <= rad; k++) {
      let j = i + k;
      if (closed) j = ((j % n) + n) % n;
      else if (j < 0 || j >= n) continue;
      const wk = w[k + rad];
      x += wk * pts[j][0];
      y += wk * pts[j][1];
      ws += wk;
    }
    out.push([x / ws, y / ws]);
  }
  if (!closed) {
    out[0] = [pts[0][0], pts[0][1]];
    out[n - 1] = [pts[n - 1][0], pts[n - 1][1]];
  }
  return out;
}

// Low-order Fourier fit of a closed curve (harmonics -K..K of the
// arc-length-resampled complex signal).
function fourierFit(pts, K, nOut) {
  const N = 256;
  const r = resample(pts, 1, true);
  const src = resample(r, arcLengths(r, true).total / N, true).slice(0, N);
  const n = src.length;
  const coef = [];
  for (let k = -K; k <= K; k++) {
    let re = 0;
    let im = 0;
    for (let j = 0; j < n; j++) {
      const a = (-2 * Math.PI * k * j) / n;
      const c = Math.cos(a);
      const s = Math.sin(a);
      re += src[j][0] * c - src[j][1] * s;
      im += src[j][0] * s + src[j][1] * c;
    }
    coef.push([k, re / n, im / n]);
  }
  const out = [];
  for (let j = 0; j < nOut; j++) {
    let x = 0;
    let y = 0;
    for (const [k, re, im] of coef) {
      const a = (2 * Math.PI * k * j) / nOut;
      const c = Math.cos(a);
      const s = Math.sin(a);
      x += re * c - im * s;
      y += re * s + im * c;
    }
    out.push([x, y]);
  }
  return out;
}

// Unit normals of a polyline (left-hand normal of the local tangent).
function normals(pts, closed) {
  const n = pts.length;
  const out = [];
  for (let i = 0; i < n; i++) {
    let a;
    let b;
    if (closed) {
      a = pts[(i - 1 + n) % n];
      b = pts[(i + 1) % n];
    } else {
      a = pts[Math.max(0, i - 1)];
      b = pts[Math.min(n - 1, i + 1)];
    }
    const t = sub(b, a);
    const l = Math.hypot(t[0], t[1]) || 1;
    out.push([t[1] / l, -t[0] / l]);
  }
  return out;
}

function pointInPolygon(p, poly) {
  let inside = false;
  for (let i = 0, j = poly.length - 1; i < poly.length; j = i++) {
    const a = poly[i];
    const b = poly[j];
    if (a[1] > p[1] !== b[1] > p[1]) {
      const x = a[0] + ((p[1] - a[1]) * (b[0] - a[0])) / (b[1] - a[1]);
      if (p[0] < x) inside = !inside;
    }
  }
  return inside;
}

// x of the closed curve at row y on one side (side -1: leftmost crossing
// left of midX, +1: rightmost crossing right of midX).
function outlineXAt(curve, y, side, midX) {
  let best = null;
  const n = curve.length;
  for (let i = 0; i < n; i++) {
    const a = curve[i];
    const b = curve[(i + 1) % n];
    if ((a[1] - y) * (b[1] - y) > 0 || a[1] === b[1]) continue;
    const x = a[0] + ((y - a[1]) * (b[0] - a[0])) / (b[1] - a[1]);
    if (side < 0 && x < midX && (best === null || x < best)) best = x;
    if (side > 0 && x > midX && (best === null || x > best)) best = x;
  }
  return best;
}

// Lower y of the closed curve in column x (the jaw side of the outline).
function outlineLowYAt(curve, x) {
  let best = null;
  const n = curve.length;
  for (let i = 0; i < n; i++) {
    const a = curve[i];
    const b = curve[(i + 1) % n];
    if ((a[0] - x) * (b[0] - x) > 0 || a[0] === b[0]) continue;
    const y = a[1] + ((x - a[0]) * (b[1] - a[1])) / (b[0] - a[0]);
    if (best === null || y > best) best = y;
  }
  return best;
}

// Sub-range [f0, f1] (fractions of arc length) of an open polyline.
function subCurve(pts, f0, f1) {
  const { s, total } = arcLengths(pts, false);
  const a = f0 * total;
  const b = f1 * total;
  const out = [];
  const at = (target) => {
    let j = 0;
    while (j < s.length - 2 && s[j + 1] < target) j++;
    const L = s[j + 1] - s[j];
    return lerp(pts[j], pts[j + 1], L > 0 ? clamp((target - s[j]) / L, 0, 1) : 0);
  };
  out.push(at(a));
  for (let i = 0; i < pts.length; i++) if (s[i] > a && s[i] < b) out.push(pts[i]);
  out.push(at(b));
  return out;
}

// ---------------------------------------------------------------- features --

const LM = {
  jaw: [0, 16],
  brow_right: [17, 21],
  brow_left: [22, 26],
  nose_bridge: [27, 30],
  nose_base: [31, 35],
  eye_right: [36, 41],
  eye_left: [42, 47],
  lips_outer: [48, 59],
  lips_inner: [60, 67],
};
const pick = (L, idx) => idx.map((i) => L[i]);

// Head outline, lightly smoothed (data points zig-zag by a pixel or two).
function headOutline(face) {
  const closed = face.outline_closed !== false;
  const r = resample(face.outline, 1, closed);
  return { pts: gaussSmooth(r, 3, closed), closed };
}

// Each lid / lip half as an open spline, so corners stay pointed.
function eyeLids(L, side) {
  const [a] = side === 'right' ? LM.eye_right : LM.eye_left;
  const outerOrInner0 = L[a];
  const upper = catmullRom([L[a], L[a + 1], L[a + 2], L[a + 3]]);
  const lower = catmullRom([L[a + 3], L[a + 4], L[a + 5], outerOrInner0]);
  return { upper, lower };
}

function lipHalves(L) {
  const upperOuter = catmullRom(pick(L, [48, 49, 50, 51, 52, 53, 54]));
  const lowerOuter = catmullRom(pick(L, [54, 55, 56, 57, 58, 59, 48]));
  const upperInner = catmullRom(pick(L, [60, 61, 62, 63, 64]));
  const lowerInner = catmullRom(pick(L, [64, 65, 66, 67, 60]));
  return { upperOuter, lowerOuter, upperInner, lowerInner };
}

function browCentre(L, side) {
  // ordered tail (outer end) -> head (inner end)
  const idx = side === 'right' ? [17, 18, 19, 20, 21] : [26, 25, 24, 23, 22];
  return catmullRom(pick(L, idx));
}

// Brow as a thin closed shape: upper/lower edges about 2-3 px apart, pointed
// at the tail, blunt at the head.
function browShape(L, side) {
  const c = browCentre(L, side);
  const nrm = normals(c, false);
  const { s, total } = arcLengths(c, false);
  const up = [];
  const lo = [];
  for (let i = 0; i < c.length; i++) {
    const u = s[i] / total;
    let h = 1.0 + 0.5 * u; // half separation 1.0 (tail) .. 1.5 (head)
    if (u < 0.15) h *= Math.sqrt(u / 0.15);
    let n = nrm[i];
    if (n[1] > 0) n = mul(n, -1); // point upwards
    up.push(add(c[i], mul(n, h)));
    lo.push(sub(c[i], mul(n, h)));
  }
  return up.concat(lo.reverse()); // closed polygon
}

function eyeInfo(L, side) {
  const [a] = side === 'right' ? LM.eye_right : LM.eye_left;
  const centre = mean([L[a + 1], L[a + 2], L[a + 4], L[a + 5]]);
  const width = dist(L[a], L[a + 3]);
  const open = (L[a + 4][1] + L[a + 5][1] - L[a + 1][1] - L[a + 2][1]) / 2;
  return { centre, width, open };
}

// Lid crease: a curve a few px above the upper lid, following it.
function lidCrease(L, side) {
  const { upper } = eyeLids(L, side);
  const info = eyeInfo(L, side);
  // upper runs outer->inner for the right eye, inner->outer for the left eye
  const part = side === 'right' ? subCurve(upper, 0.06, 0.86) : subCurve(upper, 0.14, 0.94);
  const nrm = normals(part, false);
  const dc = clamp(0.19 * info.width, 3.5, 6);
  const { s, total } = arcLengths(part, false);
  return part.map((p, i) => {
    const u = s[i] / total;
    let n = nrm[i];
    if (n[1] > 0) n = mul(n, -1);
    const d = dc * (0.55 + 0.45 * Math.sin(Math.PI * u));
    return add(p, mul(n, d));
  });
}

function noseBase(L) {
  return catmullRom(pick(L, [31, 32, 33, 34, 35]));
}

// Nostrils: a small arc over each nostril opening, resting on the base line.
function nostrils(L) {
  const w = dist(L[31], L[35]);
  const hgt = clamp(0.11 * w, 1.8, 3.5);
  const right = catmullRom([
    lerp(L[31], L[32], 0.15),
    add(lerp(L[31], L[32], 0.5), [0, -hgt]),
    add(lerp(L[32], L[33], 0.35), [0, -hgt * 0.35]),
  ]);
  const left = catmullRom([
    add(lerp(L[33], L[34], 0.65), [0, -hgt * 0.35]),
    add(lerp(L[34], L[35], 0.5), [0, -hgt]),
    lerp(L[34], L[35], 0.85),
  ]);
  return [right, left];
}

// Both sides of the nose bridge, roughly parallel to 27-30, slightly diverging.
function bridgeSides(L) {
  const w = dist(L[31], L[35]);
  const side = (sgn) => {
    const offs = [0.17, 0.15, 0.165, 0.21];
    const pts = [27, 28, 29, 30].map((i, k) => [L[i][0] + sgn * w * offs[k], L[i][1] + (k === 0 ? 3 : 0)]);
    return catmullRom(pts);
  };
  return [side(-1), side(1)];
}

// C-shaped ear against the outline between brow and nose-base height.
function ears(outline, L) {
  const yTop = mean(pick(L, [17, 18, 19, 20, 21, 22, 23, 24, 25, 26]))[1];
  const yBot = mean(pick(L, [31, 32, 33, 34, 35]))[1];
  const midX = (L[0][0] + L[16][0]) / 2;
  const h = yBot - yTop;
  const b = clamp(0.2 * h, 7, 14);
  const prof = [
    [0.03, 0.0],
    [-0.04, 0.45],
    [0.14, 0.88],
    [0.38, 1.0],
    [0.62, 0.82],
    [0.85, 0.5],
    [0.97, 0.12],
    [1.0, 0.0],
  ];
  const res = [];
  for (const side of [-1, 1]) {
    const pts = [];
    let ok = true;
    for (const [fy, fu] of prof) {
      const y = yTop + fy * h;
      const x = outlineXAt(outline, y, side, midX);
      if (x === null) {
        ok = false;
        break;
      }
      pts.push([x + side * fu * b, y]);
    }
    if (ok) res.push(catmullRom(pts));
  }
  return res;
}

// ---------------------------------------------------------------- pencil ----

// Lay a curve down as short, overlapping, jittered strokes.
function pencilCurve(cv, curve, closed, rng) {
  let pts = resample(curve, 1, closed);
  if (closed) pts = pts.concat([pts[0]]);
  const { s, total } = arcLengths(pts, false);
  if (total < 2) return;
  const at = (target) => {
    // extrapolate linearly past the ends (overshoot)
    if (target <= 0) {
      const t = sub(pts[1], pts[0]);
      const l = Math.hypot(t[0], t[1]) || 1;
      return add(pts[0], mul(t, target / l));
    }
    if (target >= total) {
      const m = pts.length;
      const t = sub(pts[m - 1], pts[m - 2]);
      const l = Math.hypot(t[0], t[1]) || 1;
      return add(pts[m - 1], mul(t, (target - total) / l));
    }
    let lo = 0;
    let hi = s.length - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (s[mid] <= target) lo = mid;
      else hi = mid;
    }
    const L = s[hi] - s[lo];
    return lerp(pts[lo], pts[hi], L > 0 ? (target - s[lo]) / L : 0);
  };
  // split into pieces of 10-30 px (13-24 px plus 3-6 px overlap at each join)
  const bounds = [0];
  let pos = 0;
  while (total - pos > 26) {
    pos += rng.uni(13, 24);
    bounds.push(pos);
  }
  if (total - pos < 8 && bounds.length > 1) bounds.pop();
  bounds.push(total);
  for (let k = 0; k + 1 < bounds.length; k++) {
    let a = bounds[k];
    let b = bounds[k + 1];
    const first = k === 0;
    const last = k + 2 === bounds.length;
    if (!first || closed) a -= rng.uni(3, 6);
    if (!last || closed) b += rng.uni(3, 6);
    if (!closed && first && rng.chance(0.5)) a -= rng.uni(1.5, 4);
    if (!closed && last && rng.chance(0.5)) b += rng.uni(1.5, 4);
    const m = Math.max(2, Math.ceil((b - a) / 0.7));
    let seg = [];
    for (let i = 0; i <= m; i++) {
      let t = a + ((b - a) * i) / m;
      if (closed) t = ((t % total) + total) % total;
      seg.push(at(t));
    }
    // jitter: perpendicular offset, small turn, slight bow
    const p0 = seg[0];
    const p1 = seg[seg.length - 1];
    const dir = sub(p1, p0);
    const dl = Math.hypot(dir[0], dir[1]) || 1;
    const nrm = [dir[1] / dl, -dir[0] / dl];
    const off = (rng.chance(0.5) ? -1 : 1) * rng.uni(0.5, 1.3);
    const ang = ((rng.chance(0.5) ? -1 : 1) * rng.uni(1, 4) * Math.PI) / 180;
    const bow = rng.uni(-0.9, 0.9);
    const c = mean([p0, p1]);
    const ca = Math.cos(ang);
    const sa = Math.sin(ang);
    seg = seg.map((p, i) => {
      const u = i / m;
      const q = add(p, mul(nrm, off + bow * Math.sin(Math.PI * u)));
      const d = sub(q, c);
      return [c[0] + ca * d[0] - sa * d[1], c[1] + sa * d[0] + ca * d[1]];
    });
    cv.polyline(seg, rng.uni(0.5, 0.75));
  }
}

function drawPencil(face, rng) {
  const cv = new Canvas();
  const L = face.landmarks;
  const out = headOutline(face);
  pencilCurve(cv, out.pts, out.closed, rng);
  for (const side of ['right', 'left']) {
    pencilCurve(cv, browCentre(L, side), false, rng);
    const lids = eyeLids(L, side);
    pencilCurve(cv, lids.upper, false, rng);
    pencilCurve(cv, lids.lower, false, rng);
  }
  pencilCurve(cv, catmullRom(pick(L, [27, 28, 29, 30])), false, rng);
  pencilCurve(cv, noseBase(L), false, rng);
  const lips = lipHalves(L);
  for (const k of ['upperOuter', 'lowerOuter', 'upperInner', 'lowerInner']) pencilCurve(cv, lips[k], false, rng);
  return cv;
}

// ---------------------------------------------------------------- minimal ---

function drawMinimal(face) {
  const cv = new Canvas();
  const L = face.landmarks;
  const r = 1.375; // 2.75 px pen
  const closed = face.outline_closed !== false;
  if (closed) cv.polyline(fourierFit(face.outline, 6, 400), r, true);
  else cv.polyline(gaussSmooth(resample(face.outline, 1, false), 8, false), r, false);
  for (const side of ['right', 'left']) {
    cv.polyline(browCentre(L, side), r);
    const lids = eyeLids(L, side);
    cv.polyline(lids.upper, r);
    cv.polyline(lids.lower, r);
    const info = eyeInfo(L, side);
    if (info.open > 2.5) cv.disc(info.centre[0], info.centre[1], clamp(0.38 * info.open, 1.2, 2.4));
  }
  cv.polyline(noseBase(L), r);
  const mouth = catmullRom([L[60], lerp(L[61], L[67], 0.5), lerp(L[62], L[66], 0.5), lerp(L[63], L[65], 0.5), L[64]]);
  cv.polyline(mouth, r);
  return cv;
}

// ---------------------------------------------------------------- portrait --

// The clean curve set shared by portrait and offguide.
function cleanCurves(face) {
  const L = face.landmarks;
  const out = headOutline(face);
  const curves = [{ pts: out.pts, closed: out.closed, part: 'outline' }];
  for (const side of ['right', 'left']) {
    curves.push({ pts: browShape(L, side), closed: true, part: 'brows', side });
    const lids = eyeLids(L, side);
    curves.push({ pts: lids.upper, closed: false, part: 'lids' });
    curves.push({ pts: lids.lower, closed: false, part: 'lids' });
  }
  curves.push({ pts: noseBase(L), closed: false, part: 'nosebase' });
  for (const n of nostrils(L)) curves.push({ pts: n, closed: false, part: 'nostrils' });
  for (const b of bridgeSides(L)) curves.push({ pts: b, closed: false, part: 'bridge' });
  const lips = lipHalves(L);
  for (const k of ['upperOuter', 'lowerOuter', 'upperInner', 'lowerInner']) curves.push({ pts: lips[k], closed: false, part: 'lips' });
  for (const e of ears(out.pts, L)) curves.push({ pts: e, closed: false, part: 'ears' });
  return { curves, outline: out.pts };
}

function hairCurves(outline, L, rng) {
  // The top of the outline, from temple (brow height) to temple over the crown.
  const yTemple = Math.min(L[17][1], L[26][1]) + 2;
  const n = outline.length;
  let top = 0;
  for (let i = 1; i < n; i++) if (outline[i][1] < outline[top][1]) top = i;
  let i0 = top;
  while (outline[(i0 - 1 + n) % n][1] < yTemple && (top - i0) < n - 2) i0--;
  let i1 = top;
  while (outline[(i1 + 1) % n][1] < yTemple && (i1 - top) < n - 2) i1++;
  const arc = [];
  for (let i = i0; i <= i1; i++) arc.push(outline[((i % n) + n) % n]);
  if (arc.length < 10) return [];
  const centre = mean(outline);
  const nrm = normals(arc, false).map((nv, i) => {
    // make each normal point away from the head centre
    const away = sub(arc[i], centre);
    return nv[0] * away[0] + nv[1] * away[1] < 0 ? mul(nv, -1) : nv;
  });
  const { s, total } = arcLengths(arc, false);
  const res = [];
  // outer hair line: 3 px at the temples, up to ~7-8 px over the crown
  const crownD = rng.uni(6, 8);
  const ph = rng.uni(0, 2 * Math.PI);
  const hairLine = arc.map((p, i) => {
    const u = s[i] / total;
    let d = 3 + (crownD - 3) * Math.pow(Math.sin(Math.PI * u), 0.8) + 0.5 * Math.sin(ph + 9 * u);
    d = clamp(d, 3, 8);
    const nv = nrm[i];
    if (nv[1] < -0.05) d = Math.min(d, Math.max(0, (p[1] - 1.2) / -nv[1]));
    if (nv[0] < -0.05) d = Math.min(d, Math.max(0, (p[0] - 1.2) / -nv[0]));
    if (nv[0] > 0.05) d = Math.min(d, Math.max(0, (W - 2.2 - p[0]) / nv[0]));
    return add(p, mul(nv, d));
  });
  res.push(hairLine);
  // a few strands inside the hair mass, sweeping from a parting to the sides
  const parting = rng.uni(0.4, 0.6);
  const nStrands = rng.int(4, 6);
  for (let k = 0; k < nStrands; k++) {
    const toRight = k % 2 === 0;
    const j = k >> 1; // 0, 1, 2 on each side: strands fan out inwards
    const u0 = parting + (toRight ? 1 : -1) * rng.uni(0, 0.05);
    const u1 = toRight ? rng.uni(0.7, 0.9) - 0.04 * j : rng.uni(0.1, 0.3) + 0.04 * j;
    const d0 = 2.5 + 1.5 * j + rng.uni(0, 1);
    const d1 = 5 + 4.5 * j + rng.uni(-1, 1.5);
    const m = 24;
    const pts = [];
    for (let j = 0; j <= m; j++) {
      const t = j / m;
      const u = u0 + (u1 - u0) * t;
      const target = u * total;
      let q = 0;
      while (q < s.length - 2 && s[q + 1] < target) q++;
      const p = arc[q];
      const nv = nrm[q];
      const d = d0 + (d1 - d0) * Math.pow(t, 1.3);
      pts.push(sub(p, mul(nv, d)));
    }
    res.push(gaussSmooth(pts, 1.5, false));
  }
  return res;
}

function neckLines(outline, L) {
  const faceW = L[16][0] - L[0][0];
  const cx = (L[0][0] + L[16][0]) / 2;
  const half = 0.35 * faceW;
  const res = [];
  for (const sgn of [-1, 1]) {
    const xs = cx + sgn * half;
    const ys = outlineLowYAt(outline, xs);
    if (ys === null || ys > H - 12) continue;
    const yEnd = H - 1.5;
    const pts = [
      [xs, ys + 0.5],
      [xs - sgn * 1.0, ys + 0.45 * (yEnd - ys)],
      [xs + sgn * 1.5, ys + 0.8 * (yEnd - ys)],
      [xs + sgn * 5.0, yEnd],
    ];
    res.push(catmullRom(pts));
  }
  return res;
}

// Portrait ablations: name -> parts left out ('singleBrows' swaps the closed
// brow shapes for single centre lines).
const PORTRAIT_ABLATIONS = [
  ['portrait_no_hair', ['hair']],
  ['portrait_no_neck', ['neck']],
  ['portrait_no_ears', ['ears']],
  ['portrait_no_irises', ['irises']],
  ['portrait_no_creases', ['creases']],
  ['portrait_no_bridge', ['bridge']],
  ['portrait_no_nostrils', ['nostrils']],
  ['portrait_single_brows', ['singleBrows']],
  ['portrait_plain', ['hair', 'neck', 'ears', 'irises', 'creases', 'bridge', 'nostrils', 'singleBrows']],
];

// `omit` only skips rasterisation: every curve is still computed and every
// random value drawn in the same order, so the parts kept match the full
// portrait pixel for pixel.
function drawPortrait(face, rng, omit = new Set()) {
  const cv = new Canvas();
  const L = face.landmarks;
  const r = 0.875; // 1.75 px pen
  const { curves, outline } = cleanCurves(face);
  for (const c of curves) {
    if (omit.has(c.part)) continue;
    if (c.part === 'brows' && omit.has('singleBrows')) cv.polyline(browCentre(L, c.side), r, false);
    else cv.polyline(c.pts, r, c.closed);
  }
  for (const side of ['right', 'left']) {
    const crease = lidCrease(L, side);
    if (!omit.has('creases')) cv.polyline(crease, r);
    if (omit.has('irises')) continue;
    // iris circle and pupil, hidden where the lids cover them
    const lids = eyeLids(L, side);
    const eyePoly = lids.upper.concat(lids.lower);
    const info = eyeInfo(L, side);
    const ir = clamp(0.21 * info.width, 3, 7);
    const circ = [];
    for (let k = 0; k <= 72; k++) {
      const a = (2 * Math.PI * k) / 72;
      circ.push([info.centre[0] + ir * Math.cos(a), info.centre[1] + ir * Math.sin(a)]);
    }
    let run = [];
    for (const p of circ) {
      if (pointInPolygon(p, eyePoly)) run.push(p);
      else {
        if (run.length > 1) cv.polyline(run, r);
        run = [];
      }
    }
    if (run.length > 1) cv.polyline(run, r);
    if (info.open > 2.5) {
      const pr = clamp(0.3 * info.open, 1.0, 1.8);
      for (let y = Math.floor(info.centre[1] - pr); y <= Math.ceil(info.centre[1] + pr); y++)
        for (let x = Math.floor(info.centre[0] - pr); x <= Math.ceil(info.centre[0] + pr); x++)
          if ((x - info.centre[0]) ** 2 + (y - info.centre[1]) ** 2 <= pr * pr && pointInPolygon([x, y], eyePoly) && x >= 0 && y >= 0 && x < W && y < H)
            cv.px[y * W + x] = 0;
    }
  }
  const hair = hairCurves(outline, L, rng);
  if (!omit.has('hair')) for (const h of hair) cv.polyline(h, r);
  const neck = neckLines(outline, L);
  if (!omit.has('neck')) for (const nk of neck) cv.polyline(nk, r);
  return cv;
}

// ---------------------------------------------------------------- offguide --

// The placement is drawn at random within the stated ranges; a draw that
// would push ink off the canvas is redrawn (up to 64 times, keeping the draw
// with the least overflow when none fits, e.g. when the outline itself already
// touches the canvas edge).
function drawOffguide(face, rng) {
  const { curves } = cleanCurves(face);
  const pen = 1.0; // 2 px pen
  const makeTf = (dx, dy, scale, angle) => {
    const a = (angle * Math.PI) / 180;
    const ca = Math.cos(a);
    const sa = Math.sin(a);
    return (p) => {
      const x = p[0] - 128;
      const y = p[1] - 128;
      return [128 + scale * (ca * x - sa * y) + dx, 128 + scale * (sa * x + ca * y) + dy];
    };
  };
  let best = null;
  for (let tries = 0; tries < 64; tries++) {
    const dx = rng.uni(-8, 8);
    const dy = rng.uni(-8, 8);
    const scale = rng.uni(0.92, 1.08);
    const angle = rng.uni(-4, 4);
    const tf = makeTf(dx, dy, scale, angle);
    let over = 0;
    for (const c of curves) {
      for (const p of c.pts) {
        const q = tf(p);
        over = Math.max(over, pen - q[0], q[0] - (W - 1 - pen), pen - q[1], q[1] - (H - 1 - pen));
      }
    }
    if (best === null || over < best.over) best = { over, dx, dy, scale, angle, tf };
    if (over <= 0) break;
  }
  const cv = new Canvas();
  for (const c of curves) cv.polyline(c.pts.map(best.tf), pen, c.closed);
  const r6 = (v) => Math.round(v * 1e6) / 1e6;
  return { cv, placement: { shift: [r6(best.dx), r6(best.dy)], scale: r6(best.scale), angle_deg: r6(best.angle) } };
}

// ---------------------------------------------------------------- main ------

function parseArgs(argv) {
  const pos = [];
  let seed = '1';
  let styles = ALL_STYLES.slice();
  let ablatePortrait = false;
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === '--ablate-portrait') ablatePortrait = true;
    else if (a === '--seed') seed = argv[++i];
    else if (a.startsWith('--seed=')) seed = a.slice(7);
    else if (a === '--styles') styles = argv[++i].split(',').map((s) => s.trim()).filter(Boolean);
    else if (a.startsWith('--styles=')) styles = a.slice(9).split(',').map((s) => s.trim()).filter(Boolean);
    else pos.push(a);
  }
  if (pos.length !== 2 || seed === undefined) {
    console.error('usage: node draw_faces_heldout.mjs FACES.json OUTDIR [--seed S] [--styles a,b] [--ablate-portrait]');
    process.exit(2);
  }
  for (const s of styles) {
    if (!ALL_STYLES.includes(s)) {
      console.error(`unknown style "${s}" (known: ${ALL_STYLES.join(', ')})`);
      process.exit(2);
    }
  }
  const n = Number(seed);
  if (seed.trim() !== '' && Number.isFinite(n)) seed = String(n);
  return { facesPath: pos[0], outDir: pos[1], seed, styles, ablatePortrait };
}

function main() {
  const { facesPath, outDir, seed, styles, ablatePortrait } = parseArgs(process.argv.slice(2));
  const data = JSON.parse(fs.readFileSync(facesPath, 'utf8'));
  const faces = data.faces;
  for (const style of styles) {
    const dir = path.join(outDir, style);
    fs.mkdirSync(dir, { recursive: true });
    const placement = {};
    for (const face of faces) {
      const rng = mulberry32(hashString(`${seed}|${style}|${face.id}`));
      let cv;
      if (style === 'pencil') cv = drawPencil(face, rng);
      else if (style === 'minimal') cv = drawMinimal(face);
      else if (style === 'portrait') cv = drawPortrait(face, rng);
      else {
        const res = drawOffguide(face, rng);
        cv = res.cv;
        placement[face.id] = res.placement;
      }
      fs.writeFileSync(path.join(dir, `${face.id}.png`), encodePNG(cv.px));
    }
    if (style === 'offguide') {
      const doc = {
        seed,
        centre: [128, 128],
        transform:
          'p\' = centre + scale * R(angle) * (p - centre) + shift, in (column, row) pixels with rows downwards; ' +
          'R(a) = [[cos a, -sin a], [sin a, cos a]], so a positive angle turns the drawing clockwise on screen',
        faces: placement,
      };
      fs.writeFileSync(path.join(dir, 'placement.json'), JSON.stringify(doc, null, 1) + '\n');
    }
  }
  if (ablatePortrait) {
    for (const [name, parts] of PORTRAIT_ABLATIONS) {
      const dir = path.join(outDir, name);
      fs.mkdirSync(dir, { recursive: true });
      const omit = new Set(parts);
      for (const face of faces) {
        // the portrait's own stream, so hair and everything else kept match it
        const rng = mulberry32(hashString(`${seed}|portrait|${face.id}`));
        const cv = drawPortrait(face, rng, omit);
        fs.writeFileSync(path.join(dir, `${face.id}.png`), encodePNG(cv.px));
      }
    }
    console.log(`wrote ${faces.length} faces x ${styles.length} styles + ${PORTRAIT_ABLATIONS.length} portrait ablations to ${outDir}`);
  } else console.log(`wrote ${faces.length} faces x ${styles.length} styles to ${outDir}`);
}

main();
