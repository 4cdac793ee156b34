#include "geom/sketch/curve_handles.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <queue>
#include <set>
#include <sstream>

#include "base/file.h"
#include "geom/mesh/per_vertex_normals.h"

namespace s2f::geom {

const char* const kCurveNames[kCurveCount] = {
    "silhouette",     "brow_left",       "brow_right",      "eye_left_upper",
    "eye_left_lower", "eye_right_upper", "eye_right_lower", "mouth_upper",
    "mouth_lower",    "ear_left",        "ear_right",       "nose",
    "lip_outer"};

CurveKind curve_kind(int i) {
  return i == 0                 ? CurveKind::silhouette
         : i == kCurveCount - 1 ? CurveKind::wrinkle
                                : CurveKind::feature;
}
bool curve_closed(int i) { return i == 0 || i == kCurveCount - 1; }

std::vector<int> curve_handle_vertices(const CurveHandles& handles) {
  std::vector<int> v;
  for (const CurveHandle& c : handles.curves) v.insert(v.end(), c.vertices.begin(), c.vertices.end());
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

Eigen::Vector2d curve_handle_normal(const CurveHandle& c, const Eigen::MatrixXd& V, int k) {
  const int n = int(c.vertices.size());
  const int a = c.closed ? (k + n - 1) % n : std::max(k - 1, 0), b = c.closed ? (k + 1) % n : std::min(k + 1, n - 1);
  const Eigen::Vector2d tangent(V(c.vertices[size_t(b)], 0) - V(c.vertices[size_t(a)], 0),
                                V(c.vertices[size_t(b)], 1) - V(c.vertices[size_t(a)], 1));
  if (!(tangent.norm() > 1e-9)) return Eigen::Vector2d::Zero();
  return Eigen::Vector2d(-tangent.y(), tangent.x()).normalized();
}

int CurveHandles::find(const std::string& name) const {
  for (size_t i = 0; i < curves.size(); ++i)
    if (curves[i].name == name) return int(i);
  return -1;
}

namespace {

const char* kind_name(CurveKind k) {
  return k == CurveKind::silhouette ? "silhouette"
         : k == CurveKind::feature  ? "feature"
                                    : "wrinkle";
}

using Adjacency = std::vector<std::vector<int>>;

Adjacency adjacency(const Eigen::MatrixXi& F, int n) {
  Adjacency adj(n);
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if (a < 0 || b < 0 || a >= n || b >= n) continue;
      adj[a].push_back(b);
      adj[b].push_back(a);
    }
  for (auto& l : adj) {
    std::sort(l.begin(), l.end());
    l.erase(std::unique(l.begin(), l.end()), l.end());
  }
  return adj;
}

bool adjacent(const Adjacency& adj, int a, int b) {
  return std::binary_search(adj[a].begin(), adj[a].end(), b);
}

}  // namespace

bool curve_handles_validate(const CurveHandles& h, const Eigen::MatrixXi& F, std::string& error) {
  if (h.n_vertices <= 0) {
    error = "curve handles: no vertex count";
    return false;
  }
  if (int(h.curves.size()) != kCurveCount) {
    error = "curve handles: " + std::to_string(h.curves.size()) + " curves, expected " +
            std::to_string(kCurveCount);
    return false;
  }
  Adjacency adj;
  if (F.size()) {
    if (F.maxCoeff() >= h.n_vertices || F.minCoeff() < 0) {
      error = "curve handles: faces do not match the handles' " + std::to_string(h.n_vertices) +
              " vertices";
      return false;
    }
    adj = adjacency(F, h.n_vertices);
  }
  for (int i = 0; i < kCurveCount; ++i) {
    const CurveHandle& c = h.curves[i];
    const std::string where = "curve handles: " + c.name + ": ";
    if (c.name != kCurveNames[i]) {
      error = "curve handles: curve " + std::to_string(i) + " is '" + c.name + "', expected '" +
              kCurveNames[i] + "'";
      return false;
    }
    if (c.kind != curve_kind(i) || c.closed != curve_closed(i)) {
      error = where + "wrong kind or closedness";
      return false;
    }
    if (c.vertices.size() < (c.closed ? 3u : 2u)) {
      error = where + "too few vertices";
      return false;
    }
    std::set<int> seen;
    for (size_t k = 0; k < c.vertices.size(); ++k) {
      const int v = c.vertices[k];
      if (v < 0 || v >= h.n_vertices) {
        error = where + "vertex id " + std::to_string(v) + " out of range";
        return false;
      }
      if (!seen.insert(v).second) {
        error = where + "vertex " + std::to_string(v) + " repeated";
        return false;
      }
    }
    if (!adj.empty()) {
      const size_t n = c.vertices.size(), segs = c.closed ? n : n - 1;
      for (size_t k = 0; k < segs; ++k) {
        const int a = c.vertices[k], b = c.vertices[(k + 1) % n];
        if (!adjacent(adj, a, b)) {
          error = where + "vertices " + std::to_string(a) + " and " + std::to_string(b) +
                  " are not joined by an edge";
          return false;
        }
      }
    }
  }
  for (int up : {3, 5, 7}) {
    const auto& a = h.curves[up].vertices;
    const auto& b = h.curves[up + 1].vertices;
    if (a.front() != b.front() || a.back() != b.back()) {
      error = "curve handles: " + h.curves[up].name + " and " + h.curves[up + 1].name +
              " do not share their corners";
      return false;
    }
  }
  return true;
}

bool read_curve_handles(const std::string& path, const Eigen::MatrixXi& F, CurveHandles& handles,
                        std::string& error) {
  std::string bytes;
  if (!read_whole_file(path, bytes, error)) return false;
  std::istringstream in(bytes);
  std::string line;
  int line_no = 0;
  auto fail = [&](const std::string& what) {
    error = path + ":" + std::to_string(line_no) + ": " + what;
    return false;
  };
  CurveHandles h;
  int n_curves = -1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    if (n_curves < 0) {
      std::string magic;
      int version = 0;
      if (!(ls >> magic >> version >> h.n_vertices >> n_curves) || magic != "curve_handles")
        return fail("expected 'curve_handles 1 <n_vertices> <n_curves>'");
      if (version != 1) return fail("unsupported version " + std::to_string(version));
      if (h.n_vertices <= 0 || n_curves <= 0 || n_curves > 1000)
        return fail("bad vertex or curve count");
      continue;
    }
    CurveHandle c;
    std::string kind, closed;
    long count = 0;
    if (!(ls >> c.name >> kind >> closed >> count))
      return fail("expected '<name> <kind> <open|closed> <count> ids...'");
    if (kind == "silhouette")
      c.kind = CurveKind::silhouette;
    else if (kind == "feature")
      c.kind = CurveKind::feature;
    else if (kind == "wrinkle")
      c.kind = CurveKind::wrinkle;
    else
      return fail("unknown kind '" + kind + "'");
    if (closed != "open" && closed != "closed") return fail("expected open or closed");
    c.closed = closed == "closed";
    if (count < 0 || count > h.n_vertices) return fail("bad vertex count");
    c.vertices.resize(size_t(count));
    for (long k = 0; k < count; ++k)
      if (!(ls >> c.vertices[size_t(k)])) return fail("curve " + c.name + " truncated");
    std::string extra;
    if (ls >> extra) return fail("trailing text in curve " + c.name);
    h.curves.push_back(std::move(c));
  }
  if (n_curves < 0) {
    error = path + ": empty (no curve_handles header)";
    return false;
  }
  if (int(h.curves.size()) != n_curves) {
    error = path + ": " + std::to_string(h.curves.size()) + " curves, header says " +
            std::to_string(n_curves) + " (truncated?)";
    return false;
  }
  if (!curve_handles_validate(h, F, error)) {
    error = path + ": " + error;
    return false;
  }
  handles = std::move(h);
  return true;
}

bool write_curve_handles(const std::string& path, const CurveHandles& h, const std::string& comment,
                         std::string& error) {
  std::ostringstream out;
  out << "# sketch2face curve handles (geom/sketch/curve_handles.h)\n";
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) out << "# " << line << "\n";
  out << "curve_handles 1 " << h.n_vertices << " " << h.curves.size() << "\n";
  for (const CurveHandle& c : h.curves) {
    out << c.name << " " << kind_name(c.kind) << " " << (c.closed ? "closed" : "open") << " "
        << c.vertices.size();
    for (int v : c.vertices) out << " " << v;
    out << "\n";
  }
  return write_file_atomically(path, out.str(), error);
}

// ---------------------------------------------------------------------------
// Generation on the template.

namespace {

// Shortest edge path from a to b over vertices with allowed[v] (a, b always
// allowed), Euclidean edge lengths. Empty when unreachable.
std::vector<int> shortest_path(const Adjacency& adj, const Eigen::MatrixXd& V,
                               const std::vector<char>& allowed, int a, int b) {
  const int n = int(adj.size());
  std::vector<double> dist(n, INFINITY);
  std::vector<int> prev(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  dist[a] = 0;
  q.push({0, a});
  while (!q.empty()) {
    auto [d, u] = q.top();
    q.pop();
    if (d > dist[u]) continue;
    if (u == b) break;
    for (int w : adj[u]) {
      if (!allowed[w] && w != b) continue;
      const double nd = d + (V.row(u) - V.row(w)).norm();
      if (nd < dist[w]) {
        dist[w] = nd;
        prev[w] = u;
        q.push({nd, w});
      }
    }
  }
  if (a != b && prev[b] < 0) return {};
  std::vector<int> path;
  for (int v = b; v != -1; v = prev[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

// Joins waypoints by shortest paths (closing the loop when `closed`).
bool chain_paths(const Adjacency& adj, const Eigen::MatrixXd& V, const std::vector<char>& allowed,
                 const std::vector<int>& waypoints, bool closed, std::vector<int>& out) {
  out.clear();
  const size_t n = waypoints.size();
  const size_t segs = closed ? n : n - 1;
  for (size_t k = 0; k < segs; ++k) {
    const int a = waypoints[k], b = waypoints[(k + 1) % n];
    if (a == b) continue;
    std::vector<int> p = shortest_path(adj, V, allowed, a, b);
    if (p.empty()) return false;
    if (out.empty()) out.push_back(p.front());
    out.insert(out.end(), p.begin() + 1, p.end());
  }
  if (closed && out.size() > 1 && out.back() == out.front()) out.pop_back();
  return !out.empty();
}

// Removes detours that come back to a vertex already on the curve, so every
// vertex occurs once; for closed curves the shorter side of a repeat goes.
void remove_repeats(std::vector<int>& c, bool closed) {
  for (bool changed = true; changed;) {
    changed = false;
    std::map<int, size_t> first;
    for (size_t k = 0; k < c.size(); ++k) {
      auto it = first.find(c[k]);
      if (it == first.end()) {
        first[c[k]] = k;
        continue;
      }
      const size_t i = it->second, j = k;  // c[i] == c[j], i < j
      if (closed && (j - i) * 2 > c.size()) {
        // Keep the inner part i..j-1: the loop through the outside is the detour.
        c = std::vector<int>(c.begin() + long(i), c.begin() + long(j));
      } else {
        c.erase(c.begin() + long(i), c.begin() + long(j));
      }
      changed = true;
      break;
    }
  }
}

// Boundary loops of the triangle mesh (each as an ordered vertex list).
std::vector<std::vector<int>> boundary_loops(const Eigen::MatrixXi& F, int n) {
  std::map<std::pair<int, int>, int> count;
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      count[{std::min(a, b), std::max(a, b)}]++;
    }
  // Directed boundary edges keep the face orientation, so each vertex has one successor.
  std::vector<int> next(n, -1);
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if (count[{std::min(a, b), std::max(a, b)}] == 1) next[a] = b;
    }
  std::vector<std::vector<int>> loops;
  std::vector<char> seen(n, 0);
  for (int s = 0; s < n; ++s) {
    if (next[s] < 0 || seen[s]) continue;
    std::vector<int> loop;
    for (int v = s; v >= 0 && !seen[v]; v = next[v]) {
      seen[v] = 1;
      loop.push_back(v);
    }
    loops.push_back(loop);
  }
  return loops;
}

Eigen::RowVector3d mean_of(const Eigen::MatrixXd& V, const std::vector<int>& ids) {
  Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
  for (int v : ids) c += V.row(v);
  return c / double(std::max<size_t>(1, ids.size()));
}

// Splits a boundary loop at its vertices of smallest and largest x into the
// upper and lower arcs, both running from the smaller-x corner to the other.
bool split_loop(const Eigen::MatrixXd& V, const std::vector<int>& loop, std::vector<int>& upper,
                std::vector<int>& lower) {
  const size_t n = loop.size();
  size_t ia = 0, ib = 0;
  for (size_t k = 0; k < n; ++k) {
    if (V(loop[k], 0) < V(loop[ia], 0)) ia = k;
    if (V(loop[k], 0) > V(loop[ib], 0)) ib = k;
  }
  if (ia == ib) return false;
  std::vector<int> fwd, bwd;
  for (size_t k = ia;; k = (k + 1) % n) {
    fwd.push_back(loop[k]);
    if (k == ib) break;
  }
  for (size_t k = ia;; k = (k + n - 1) % n) {
    bwd.push_back(loop[k]);
    if (k == ib) break;
  }
  const bool fwd_up = mean_of(V, fwd)(1) > mean_of(V, bwd)(1);
  upper = fwd_up ? fwd : bwd;
  lower = fwd_up ? bwd : fwd;
  return upper.size() >= 2 && lower.size() >= 2;
}

// ICT template: the ears are vertices 6706..7432 (face's left, +X) and
// 7433..8159 (right), mirror images (found by inspecting the template; both
// lie outside |x| > 6.38 cm).
constexpr int kEarLeftBegin = 6706, kEarRightBegin = 7433, kEarEnd = 8160;
// Vertices 0..6705: the narrow face area (ICT README).
constexpr int kNarrowFaceEnd = 6706;

}  // namespace

bool curve_handles_generate(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                            const std::vector<int>& lm, CurveHandles& handles, std::string& error) {
  const int n = int(V.rows());
  if (n < kEarEnd || V.cols() != 3 || !V.allFinite() || F.cols() != 3 || F.rows() == 0 ||
      F.maxCoeff() >= n || F.minCoeff() < 0) {
    error = "curve handles: need the template mesh (" + std::to_string(kEarEnd) +
            "+ finite vertices, triangles)";
    return false;
  }
  if (lm.size() != 68) {
    error = "curve handles: need the 68 landmarks";
    return false;
  }
  for (int v : lm)
    if (v < 0 || v >= n) {
      error = "curve handles: landmark vertex out of range";
      return false;
    }
  const Adjacency adj = adjacency(F, n);
  const Eigen::MatrixXd N = per_vertex_normals(V, F);
  auto is_ear = [](int v) { return v >= kEarLeftBegin && v < kEarEnd; };
  std::vector<char> narrow(n, 0), no_ears(n, 0), ear_left(n, 0), ear_right(n, 0);
  for (int v = 0; v < n; ++v) {
    narrow[v] = v < kNarrowFaceEnd;
    no_ears[v] = !is_ear(v);
    ear_left[v] = v >= kEarLeftBegin && v < kEarRightBegin;
    ear_right[v] = v >= kEarRightBegin && v < kEarEnd;
  }

  CurveHandles h;
  h.n_vertices = n;
  h.curves.resize(kCurveCount);
  for (int i = 0; i < kCurveCount; ++i) {
    h.curves[i].name = kCurveNames[i];
    h.curves[i].kind = curve_kind(i);
    h.curves[i].closed = curve_closed(i);
  }
  auto landmark_path = [&](std::initializer_list<int> ids, bool closed, std::vector<int>& out) {
    std::vector<int> w;
    for (int i : ids) w.push_back(lm[size_t(i)]);
    if (!chain_paths(adj, V, narrow, w, closed, out)) return false;
    remove_repeats(out, closed);
    return true;
  };

  // Brows: landmarks 17..21 are on the face's right (-X), 22..26 on its left.
  // Each runs from smaller to larger x.
  if (!landmark_path({17, 18, 19, 20, 21}, false, h.curves[2].vertices) ||
      !landmark_path({22, 23, 24, 25, 26}, false, h.curves[1].vertices)) {
    error = "curve handles: no path between brow landmarks";
    return false;
  }
  // Outer lip contour: landmarks 48..59 around the lips.
  if (!landmark_path({48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59}, true,
                     h.curves[12].vertices)) {
    error = "curve handles: no path around the outer lip landmarks";
    return false;
  }

  // Eyes: the boundary loops of the eye openings nearest their landmarks.
  const std::vector<std::vector<int>> loops = boundary_loops(F, n);
  auto nearest_loop = [&](std::initializer_list<int> ids) -> const std::vector<int>* {
    std::vector<int> verts;
    for (int i : ids) verts.push_back(lm[size_t(i)]);
    const Eigen::RowVector3d c = mean_of(V, verts);
    const std::vector<int>* best = nullptr;
    double best_d = 2.0;  // cm: an opening farther away is not this one
    for (const auto& l : loops) {
      const double d = (mean_of(V, l) - c).norm();
      if (l.size() >= 6 && d < best_d) {
        best_d = d;
        best = &l;
      }
    }
    return best;
  };
  const std::vector<int>* eye_l = nearest_loop({42, 43, 44, 45, 46, 47});
  const std::vector<int>* eye_r = nearest_loop({36, 37, 38, 39, 40, 41});
  if (!eye_l || !eye_r || eye_l == eye_r) {
    error = "curve handles: the template has no eye openings near the landmarks";
    return false;
  }
  // Mouth: the line where the lips meet, through the inner lip landmarks
  // (the opening's boundary lies deeper, behind the lips, in a front view).
  if (!landmark_path({60, 61, 62, 63, 64}, false, h.curves[7].vertices) ||
      !landmark_path({60, 67, 66, 65, 64}, false, h.curves[8].vertices)) {
    error = "curve handles: no path between the inner lip landmarks";
    return false;
  }
  if (!split_loop(V, *eye_l, h.curves[3].vertices, h.curves[4].vertices) ||
      !split_loop(V, *eye_r, h.curves[5].vertices, h.curves[6].vertices)) {
    error = "curve handles: cannot split an eye or mouth opening at its corners";
    return false;
  }

  // Nose: the lower nose landmarks 31..35, extended up the outer side of
  // each nostril wing (points beside landmarks 31 and 35 found on the front
  // surface of the narrow face area).
  auto front_vertex_near = [&](double x, double y) {
    int best = -1;
    for (int v = 0; v < kNarrowFaceEnd; ++v) {
      if (N(v, 2) <= 0) continue;
      const double d = std::hypot(V(v, 0) - x, V(v, 1) - y);
      if (d > 0.25) continue;
      if (best < 0 || V(v, 2) > V(best, 2)) best = v;
    }
    return best;
  };
  {
    const int r = lm[31], l = lm[35];
    const int ra = front_vertex_near(V(r, 0) - 0.55, V(r, 1) + 1.1);
    const int rb = front_vertex_near(V(r, 0) - 0.6, V(r, 1) + 0.45);
    const int lb = front_vertex_near(V(l, 0) + 0.6, V(l, 1) + 0.45);
    const int la = front_vertex_near(V(l, 0) + 0.55, V(l, 1) + 1.1);
    if (ra < 0 || rb < 0 || lb < 0 || la < 0) {
      error = "curve handles: cannot find the nostril wings";
      return false;
    }
    std::vector<int> w = {ra, rb, lm[31], lm[32], lm[33], lm[34], lm[35], lb, la};
    if (!chain_paths(adj, V, narrow, w, false, h.curves[11].vertices)) {
      error = "curve handles: no path along the nose";
      return false;
    }
    remove_repeats(h.curves[11].vertices, false);
  }

  // Ears: per 0.25 cm band of height, the ear vertex farthest out in the
  // front view, from the top of the ear down, joined within the ear.
  auto ear_outline = [&](const std::vector<char>& ear, double side, std::vector<int>& out) {
    double y0 = INFINITY, y1 = -INFINITY;
    for (int v = 0; v < n; ++v)
      if (ear[v]) {
        y0 = std::min(y0, V(v, 1));
        y1 = std::max(y1, V(v, 1));
      }
    std::vector<int> w;
    const double band = 0.25;
    for (double y = y1; y > y0; y -= band) {
      int best = -1;
      for (int v = 0; v < n; ++v)
        if (ear[v] && V(v, 1) <= y && V(v, 1) > y - band &&
            (best < 0 || side * V(v, 0) > side * V(best, 0)))
          best = v;
      if (best >= 0 && (w.empty() || w.back() != best)) w.push_back(best);
    }
    if (w.size() < 2 || !chain_paths(adj, V, ear, w, false, out)) return false;
    remove_repeats(out, false);
    return out.size() >= 2;
  };
  if (!ear_outline(ear_left, +1, h.curves[9].vertices) ||
      !ear_outline(ear_right, -1, h.curves[10].vertices)) {
    error = "curve handles: cannot trace the ear outlines";
    return false;
  }

  // Silhouette: around a centre between the eyes and the mouth, per 2 degree
  // sector the front-facing vertex (beyond 6 cm, ears excluded) turned
  // farthest from the viewer (smallest n_z): the head's outline at the top
  // and sides; below the centre only the narrow face area counts, so the
  // outline follows the jaw and chin where they meet the neck.
  {
    const double cx = 0, cy = 1.0, r0 = 6.0;
    const int K = 180;
    std::vector<int> best(K, -1);
    std::vector<double> best_r(K, INFINITY), best_s(K, INFINITY);
    for (int v = 0; v < n; ++v) {
      if (is_ear(v) || N(v, 2) <= 0) continue;
      const double dx = V(v, 0) - cx, dy = V(v, 1) - cy;
      if (dy < 0 && !narrow[v]) continue;
      const double r = std::hypot(dx, dy);
      if (r < r0) continue;
      // Sector 0 at the top of the head, increasing towards -X (the face's right).
      double a = std::atan2(-dx, dy);
      if (a < 0) a += 2 * M_PI;
      const int k = std::min(K - 1, int(a / (2 * M_PI) * K));
      const double score = N(v, 2) - 0.01 * r;  // ties go outwards
      if (score < best_s[k]) {
        best_s[k] = score;
        best_r[k] = r;
        best[k] = v;
      }
    }
    // Drop sectors that jump away from their neighbours (median of 7).
    std::vector<int> w;
    for (int k = 0; k < K; ++k) {
      if (best[k] < 0) continue;
      std::vector<double> rs;
      for (int d = -3; d <= 3; ++d)
        if (best[(k + d + K) % K] >= 0) rs.push_back(best_r[(k + d + K) % K]);
      std::nth_element(rs.begin(), rs.begin() + long(rs.size() / 2), rs.end());
      if (std::abs(best_r[k] - rs[rs.size() / 2]) > 0.6) continue;
      if (w.empty() || w.back() != best[k]) w.push_back(best[k]);
    }
    if (w.size() < 3 || !chain_paths(adj, V, no_ears, w, true, h.curves[0].vertices)) {
      error = "curve handles: cannot trace the silhouette";
      return false;
    }
    remove_repeats(h.curves[0].vertices, true);
  }

  if (!curve_handles_validate(h, F, error)) return false;
  handles = std::move(h);
  return true;
}

}  // namespace s2f::geom
