#include "geom/sketch/render_sketch.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

#include "geom/mesh/per_vertex_normals.h"
#include "geom/sketch/rasterize_sketch.h"

namespace s2f::geom {

namespace {

constexpr int kHandleSmoothing = 3;  // rounds of (1/4, 1/2, 1/4) on projected handles
// Neutral contours at least this share of the threshold mark their triangles static.
constexpr double kStaticFraction = 0.5;

using Polygon2 = std::vector<Eigen::Vector2d>;

Polygon2 curve_xy(const Eigen::MatrixXd& V, const CurveHandle& c) {
  Polygon2 p;
  for (int v : c.vertices) p.emplace_back(V(v, 0), V(v, 1));
  return p;
}

bool inside(const Polygon2& poly, const Eigen::Vector2d& q) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    if ((a.y() > q.y()) != (b.y() > q.y()) &&
        q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

double distance_to(const Polygon2& poly, bool closed, const Eigen::Vector2d& q) {
  double best = INFINITY;
  const size_t n = poly.size(), segs = closed ? n : n - 1;
  for (size_t i = 0; i < segs; ++i) {
    const Eigen::Vector2d a = poly[i], d = poly[(i + 1) % n] - a;
    const double dd = d.squaredNorm();
    const double t = dd > 0 ? std::clamp((q - a).dot(d) / dd, 0.0, 1.0) : 0.0;
    best = std::min(best, (q - a - t * d).norm());
  }
  return best;
}

bool check_mesh(const Eigen::MatrixXd& V, int n_vertices, std::string& error) {
  if (V.rows() != n_vertices || V.cols() != 3) {
    error = "mesh has " + std::to_string(V.rows()) + " vertices, the template has " +
            std::to_string(n_vertices);
    return false;
  }
  if (!V.allFinite()) {
    error = "mesh has non-finite vertex coordinates";
    return false;
  }
  return true;
}

// Vertex normals over a subset of triangles (area weighted, as per_vertex_normals).
void subset_normals(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                    const Eigen::VectorXi& faces, const Eigen::VectorXi& verts,
                    Eigen::MatrixXd& N) {
  for (long k = 0; k < verts.size(); ++k) N.row(verts(k)).setZero();
  for (long k = 0; k < faces.size(); ++k) {
    const int f = faces(k);
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::RowVector3d n = (b - a).cross(c - a).transpose();
    for (int j = 0; j < 3; ++j) N.row(F(f, j)) += n;
  }
  for (long k = 0; k < verts.size(); ++k) {
    const double len = N.row(verts(k)).norm();
    if (len > 0) N.row(verts(k)) /= len;
  }
}

Eigen::VectorXi to_vector(const std::vector<int>& v) {
  return Eigen::Map<const Eigen::VectorXi>(v.data(), long(v.size()));
}

// Triangles having a vertex in `mark`.
std::vector<int> faces_touching(const Eigen::MatrixXi& F, const std::vector<char>& mark) {
  std::vector<int> out;
  for (int f = 0; f < F.rows(); ++f)
    if (mark[F(f, 0)] || mark[F(f, 1)] || mark[F(f, 2)]) out.push_back(f);
  return out;
}

std::vector<char> vertices_of(const Eigen::MatrixXi& F, const std::vector<int>& faces, int n) {
  std::vector<char> mark(n, 0);
  for (int f : faces)
    for (int j = 0; j < 3; ++j) mark[F(f, j)] = 1;
  return mark;
}

// Suggestive contours of V restricted to data's region, before chaining.
void wrinkle_segments(const SketchRenderData& data, const Eigen::MatrixXd& V,
                      const SuggestiveContourParams& params, ContourSegments& seg) {
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(V.rows(), 3);
  subset_normals(V, data.F, data.normal_faces, data.normal_vertices, N);
  Eigen::MatrixXd PD1, PD2;
  Eigen::VectorXd PV1, PV2;
  principal_curvature(data.curvature, V, N, PD1, PD2, PV1, PV2);
  const Eigen::VectorXd kr = radial_curvature(N, PD1, PD2, PV1, PV2, params.view);
  suggestive_contours(V, data.F, N, kr, data.wrinkle_faces, params, seg);
}

// Chains segments sharing an edge point into polylines; keeps those at least
// min_length long (in the mesh's units).
std::vector<Eigen::MatrixX3d> chain_segments(const ContourSegments& seg, double min_length) {
  const long m = seg.size();
  auto key = [](int a, int b) { return (uint64_t(uint32_t(a)) << 32) | uint32_t(b); };
  std::unordered_map<uint64_t, std::vector<long>> at;  // edge -> segments ending on it
  at.reserve(size_t(2 * m));
  for (long k = 0; k < m; ++k) {
    at[key(seg.edge_a(k, 0), seg.edge_a(k, 1))].push_back(k);
    at[key(seg.edge_b(k, 0), seg.edge_b(k, 1))].push_back(k);
  }
  auto other_end = [&](long k, uint64_t from) {
    return from == key(seg.edge_a(k, 0), seg.edge_a(k, 1))
               ? key(seg.edge_b(k, 0), seg.edge_b(k, 1))
               : key(seg.edge_a(k, 0), seg.edge_a(k, 1));
  };
  auto point_at = [&](long k, uint64_t e) -> Eigen::RowVector3d {
    return e == key(seg.edge_a(k, 0), seg.edge_a(k, 1)) ? seg.A.row(k) : seg.B.row(k);
  };
  auto next_seg = [&](long k, uint64_t e) -> long {
    for (long j : at[e])
      if (j != k) return j;
    return -1;
  };
  std::vector<char> used(size_t(m), 0);
  std::vector<Eigen::MatrixX3d> chains;
  // Open chains start at an end with one segment; the rest are loops.
  for (int pass = 0; pass < 2; ++pass)
    for (long s = 0; s < m; ++s) {
      if (used[size_t(s)]) continue;
      uint64_t start = key(seg.edge_a(s, 0), seg.edge_a(s, 1));
      if (pass == 0) {
        const uint64_t eb = key(seg.edge_b(s, 0), seg.edge_b(s, 1));
        if (at[start].size() == 1) {
        } else if (at[eb].size() == 1) {
          start = eb;
        } else {
          continue;
        }
      }
      std::vector<Eigen::RowVector3d> pts = {point_at(s, start)};
      long k = s;
      uint64_t e = start;
      while (k >= 0 && !used[size_t(k)]) {
        used[size_t(k)] = 1;
        e = other_end(k, e);
        pts.push_back(point_at(k, e));
        k = next_seg(k, e);
      }
      double len = 0;
      for (size_t i = 1; i < pts.size(); ++i) len += (pts[i] - pts[i - 1]).norm();
      if (len < min_length) continue;
      Eigen::MatrixX3d P(long(pts.size()), 3);
      for (size_t i = 0; i < pts.size(); ++i) P.row(long(i)) = pts[i];
      chains.push_back(P);
    }
  return chains;
}

// Canvas polyline of a handle: its vertices projected, then smoothed a little
// (mesh edges zigzag across an outline by a pixel or two; a pen does not).
// Ends of open curves stay put, so eye and mouth corners stay shared.
Eigen::MatrixX2d project(const Eigen::MatrixXd& V, const std::vector<int>& ids, bool closed) {
  const long n = long(ids.size());
  Eigen::MatrixX2d P(n, 2);
  for (long k = 0; k < n; ++k)
    P.row(k) = canvas_from_model(V(ids[size_t(k)], 0), V(ids[size_t(k)], 1)).transpose();
  if (n < 3) return P;
  Eigen::MatrixX2d Q = P;
  for (int it = 0; it < kHandleSmoothing; ++it) {
    for (long k = 0; k < n; ++k) {
      if (!closed && (k == 0 || k == n - 1)) continue;
      Q.row(k) = 0.5 * P.row(k) + 0.25 * (P.row((k + n - 1) % n) + P.row((k + 1) % n));
    }
    P = Q;
  }
  return P;
}

}  // namespace

bool render_sketch_precompute(const Eigen::MatrixXd& V0, const Eigen::MatrixXi& F,
                              const CurveHandles& handles, SketchRenderData& data,
                              std::string& error, double strength_quantile) {
  error.clear();
  const int n = int(V0.rows());
  if (handles.n_vertices != n || !check_mesh(V0, n, error)) {
    if (error.empty()) error = "curve handles are for another template";
    error = "sketch precompute: " + error;
    return false;
  }
  if (!curve_handles_validate(handles, F, error)) return false;
  data = SketchRenderData();
  data.handles = handles;
  data.F = F;
  data.n_vertices = n;
  const Eigen::MatrixXd N0 = per_vertex_normals(V0, F);

  // Face region, from the template's handles: inside the silhouette and away
  // from it (the turning cheeks and the chin would draw it twice), front
  // facing, and not on the eyes, the nose or the lips, whose own lines the
  // handles draw.
  const Polygon2 sil = curve_xy(V0, handles.curves[handles.find("silhouette")]);
  const Polygon2 lips = curve_xy(V0, handles.curves[handles.find("lip_outer")]);
  Polygon2 eye_l = curve_xy(V0, handles.curves[handles.find("eye_left_upper")]);
  Polygon2 eye_r = curve_xy(V0, handles.curves[handles.find("eye_right_upper")]);
  for (const char* name : {"eye_left_lower", "eye_right_lower"}) {
    const Polygon2 low = curve_xy(V0, handles.curves[handles.find(name)]);
    Polygon2& e = name[4] == 'l' ? eye_l : eye_r;
    e.insert(e.end(), low.rbegin(), low.rend());
  }
  const Polygon2 nose = curve_xy(V0, handles.curves[handles.find("nose")]);
  double nx0 = INFINITY, nx1 = -INFINITY, ny0 = INFINITY;
  for (const auto& p : nose) {
    nx0 = std::min(nx0, p.x());
    nx1 = std::max(nx1, p.x());
    ny0 = std::min(ny0, p.y());
  }
  double eye_y = 0;
  for (const auto& p : eye_l) eye_y += p.y() / double(eye_l.size());
  std::vector<char> in_region(n, 0);
  for (int v = 0; v < n; ++v) {
    const Eigen::Vector2d q(V0(v, 0), V0(v, 1));
    if (N0(v, 2) < 0.2 || !inside(sil, q) || distance_to(sil, true, q) < 1.2) continue;
    if (inside(lips, q) || distance_to(lips, true, q) < 0.3) continue;
    if (inside(eye_l, q) || inside(eye_r, q) || distance_to(eye_l, true, q) < 0.4 ||
        distance_to(eye_r, true, q) < 0.4)
      continue;
    if (q.x() > nx0 - 0.3 && q.x() < nx1 + 0.3 && q.y() > ny0 - 0.3 && q.y() < eye_y) continue;
    // Behind the face (ears, the back of the head) never shows in front.
    if (V0(v, 2) < 0) continue;
    in_region[v] = 1;
  }
  std::vector<int> wf;
  for (int f = 0; f < F.rows(); ++f)
    if (in_region[F(f, 0)] && in_region[F(f, 1)] && in_region[F(f, 2)]) wf.push_back(f);
  if (wf.empty()) {
    error = "sketch precompute: empty face region (handles do not fit the template?)";
    return false;
  }
  data.wrinkle_faces = to_vector(wf);
  // Curvature at the region's vertices needs all triangles around them, and
  // normals at those triangles' vertices need the triangles around those.
  const std::vector<int> curv_faces = faces_touching(F, vertices_of(F, wf, n));
  const std::vector<char> curv_verts = vertices_of(F, curv_faces, n);
  const std::vector<int> norm_faces = faces_touching(F, curv_verts);
  std::vector<int> nv;
  for (int v = 0; v < n; ++v)
    if (curv_verts[v]) nv.push_back(v);
  data.normal_faces = to_vector(norm_faces);
  data.normal_vertices = to_vector(nv);
  principal_curvature_precompute(F, n, to_vector(curv_faces), data.curvature);

  // Thresholds relative to the neutral: the strength threshold is a quantile
  // of the neutral's strengths, and where the neutral itself has suggestive
  // contours (nose wings, chin, cheek bones: the shape, not a fold) the
  // triangles and their neighbours leave the region.
  SuggestiveContourParams p = data.contour;
  p.min_strength = 0;
  ContourSegments seg;
  wrinkle_segments(data, V0, p, seg);
  std::vector<double> s(seg.strength.data(), seg.strength.data() + seg.size());
  std::sort(s.begin(), s.end());
  data.contour.min_strength =
      s.empty() ? 0.0 : s[std::min(s.size() - 1, size_t(strength_quantile * double(s.size())))];
  std::vector<char> static_vert(n, 0);
  for (long k = 0; k < seg.size(); ++k)
    if (seg.strength(k) >= kStaticFraction * data.contour.min_strength)
      for (int j = 0; j < 3; ++j) static_vert[data.F(seg.face(k), j)] = 1;
  std::vector<int> kept_faces;
  for (int f : wf)
    if (!static_vert[F(f, 0)] && !static_vert[F(f, 1)] && !static_vert[F(f, 2)])
      kept_faces.push_back(f);
  data.wrinkle_faces = to_vector(kept_faces);
  data.static_faces = long(wf.size() - kept_faces.size());
  wrinkle_segments(data, V0, data.contour, seg);
  long kept = 0;
  for (const auto& c : chain_segments(seg, data.min_line_length)) kept += c.rows() - 1;
  data.neutral_segments = kept;
  return true;
}

bool sketch_handle_lines(const CurveHandles& handles, const Eigen::MatrixXd& V, SketchLines& lines,
                         std::string& error) {
  // Only the handles' vertices are read, so only they must be finite: the
  // fit projects a face some twenty times, and the whole mesh's check cost
  // more than the projections.
  if (V.rows() != handles.n_vertices || V.cols() != 3) return check_mesh(V, handles.n_vertices, error);
  lines.clear();
  for (size_t i = 0; i < handles.curves.size(); ++i) {
    const CurveHandle& c = handles.curves[i];
    if (c.kind == CurveKind::wrinkle) continue;
    SketchCurve sc;
    sc.kind = c.kind;
    sc.handle = int(i);
    sc.closed = c.closed;
    sc.points = project(V, c.vertices, c.closed);
    if (!sc.points.allFinite()) {
      lines.clear();
      return error = "mesh has non-finite vertex coordinates on curve handle '" + c.name + "'", false;
    }
    lines.push_back(std::move(sc));
  }
  return true;
}

bool sketch_lines(const SketchRenderData& data, const Eigen::MatrixXd& V,
                  const SketchOptions& options, SketchLines& lines, std::string& error) {
  if (!check_mesh(V, data.n_vertices, error)) return false;
  Rng rng(options.seed);
  Eigen::MatrixXd Vv;
  const Eigen::MatrixXd* Vp = &V;
  if (options.augment) {
    Vv = apply_view_noise(random_view_noise(options.augment_params, rng), V);
    Vp = &Vv;
  }
  const Eigen::MatrixXd& W = *Vp;
  lines.clear();
  for (size_t i = 0; i < data.handles.curves.size(); ++i) {
    const CurveHandle& c = data.handles.curves[i];
    if (c.kind == CurveKind::wrinkle && !options.wrinkles) continue;
    SketchCurve sc;
    sc.kind = c.kind;
    sc.handle = int(i);
    sc.closed = c.closed;
    sc.points = project(W, c.vertices, c.closed);
    lines.push_back(std::move(sc));
  }
  if (options.wrinkles) {
    ContourSegments seg;
    wrinkle_segments(data, W, data.contour, seg);
    for (const Eigen::MatrixX3d& chain : chain_segments(seg, data.min_line_length)) {
      SketchCurve sc;
      sc.kind = CurveKind::wrinkle;
      sc.points.resize(chain.rows(), 2);
      for (long k = 0; k < chain.rows(); ++k)
        sc.points.row(k) = canvas_from_model(chain(k, 0), chain(k, 1)).transpose();
      lines.push_back(std::move(sc));
    }
  }
  if (options.augment) augment_lines(options.augment_params, rng, lines);
  if (options.augment && options.conventions) {
    Rng crng(convention_seed(options.seed));  // its own stream: the augmentation's draws stay as they were
    const Eigen::MatrixX2d jaw = data.jaw.empty() ? Eigen::MatrixX2d() : project(W, data.jaw, false);
    drawing_conventions(options.convention_params, data.handles, jaw, crng, lines);
  }
  return true;
}

std::vector<int> jaw_landmarks(const std::vector<int>& landmarks68) {
  if (landmarks68.size() < 17) return {};
  return std::vector<int>(landmarks68.begin(), landmarks68.begin() + 17);
}

void sketch_strokes(const SketchRenderData& data, const SketchOptions& options, SketchLines& lines) {
  if (!options.augment || !options.conventions) return;
  Rng rng(convention_seed(options.seed) + 1);
  drawing_strokes(options.convention_params, data.handles, rng, lines);
}

void rasterize_sketch_lines(const SketchLines& lines, Image& sketch) {
  const uint8_t ink[3] = {kInk, kInk, kInk};
  for (const SketchCurve& c : lines)
    if (c.width > 0)
      rasterize_polyline(c.points, c.closed, c.width, sketch, ink);
    else
      rasterize_stroke(c.points, c.closed, sketch);
}

bool render_sketch(const SketchRenderData& data, const Eigen::MatrixXd& V,
                   const SketchOptions& options, Image& sketch, std::string& error) {
  SketchLines lines;
  if (!sketch_lines(data, V, options, lines, error)) return false;
  sketch_strokes(data, options, lines);
  sketch = sketch_canvas();
  rasterize_sketch_lines(lines, sketch);
  return true;
}

}  // namespace s2f::geom
