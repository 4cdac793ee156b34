#include "geom/deform/silhouette_edit.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <unordered_map>

namespace s2f::geom {

namespace {

// Marks the vertices in `test` that a front-facing triangle hides: their screen
// point lies inside it and the triangle is nearer the viewer there. S is #V
// by 3 screen x, y, depth. Triangles are bucketed on a 128 x 128 grid.
std::vector<char> hidden_vertices(const Eigen::MatrixXd& S, const Eigen::MatrixXi& F,
                                  const std::vector<int>& test) {
  const int n = int(S.rows());
  std::vector<char> hidden(static_cast<size_t>(n), 0);
  if (test.empty()) return hidden;
  const Eigen::RowVector2d lo = S.leftCols<2>().colwise().minCoeff();
  const Eigen::RowVector2d hi = S.leftCols<2>().colwise().maxCoeff();
  constexpr int G = 128;
  const Eigen::RowVector2d cell = ((hi - lo) / G).cwiseMax(1e-9);
  auto cx = [&](double x) { return std::clamp(int((x - lo.x()) / cell.x()), 0, G - 1); };
  auto cy = [&](double y) { return std::clamp(int((y - lo.y()) / cell.y()), 0, G - 1); };
  std::vector<std::vector<int>> grid(G * G);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector2d a = S.row(F(f, 0)).head<2>(), b = S.row(F(f, 1)).head<2>(),
                             c = S.row(F(f, 2)).head<2>();
    const double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    if (area <= 0) continue;  // back-facing or edge-on
    const Eigen::RowVector2d mn = a.cwiseMin(b).cwiseMin(c), mx = a.cwiseMax(b).cwiseMax(c);
    for (int y = cy(mn.y()); y <= cy(mx.y()); ++y)
      for (int x = cx(mn.x()); x <= cx(mx.x()); ++x) grid[size_t(y * G + x)].push_back(int(f));
  }
  for (int v : test) {
    const Eigen::RowVector2d p = S.row(v).head<2>();
    for (int f : grid[size_t(cy(p.y()) * G + cx(p.x()))]) {
      const int i = F(f, 0), j = F(f, 1), k = F(f, 2);
      if (i == v || j == v || k == v) continue;
      const Eigen::RowVector2d a = S.row(i).head<2>(), b = S.row(j).head<2>(), c = S.row(k).head<2>();
      const double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
      const double l1 = ((c - b).x() * (p - b).y() - (c - b).y() * (p - b).x()) / area;
      const double l2 = ((a - c).x() * (p - c).y() - (a - c).y() * (p - c).x()) / area;
      const double l3 = 1 - l1 - l2;
      if (l1 <= 1e-9 || l2 <= 1e-9 || l3 <= 1e-9) continue;
      const double depth = l1 * S(i, 2) + l2 * S(j, 2) + l3 * S(k, 2);
      if (depth > S(v, 2) + 1e-2) {
        hidden[size_t(v)] = 1;
        break;
      }
    }
  }
  return hidden;
}

}  // namespace

void silhouette_edges(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                      const Eigen::Matrix3d& view, Eigen::MatrixXi& E) {
  const Eigen::Vector3d toward = view.row(2).transpose();
  // Per undirected edge: how many triangles, and how many of them face us.
  struct Count {
    int faces = 0, front = 0;
  };
  std::unordered_map<long long, Count> edges;
  edges.reserve(size_t(F.rows()) * 2);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const bool front = (b - a).cross(c - a).dot(toward) > 0;
    for (int k = 0; k < 3; ++k) {
      const long long i = F(f, k), j = F(f, (k + 1) % 3);
      Count& e = edges[std::min(i, j) * (1LL << 32) + std::max(i, j)];
      ++e.faces;
      e.front += front;
    }
  }
  std::vector<std::pair<int, int>> cand;
  std::vector<char> on(static_cast<size_t>(V.rows()), 0);
  for (const auto& [key, e] : edges) {
    const bool sil = (e.faces == 2 && e.front == 1) || (e.faces == 1 && e.front == 1);
    if (!sil) continue;
    cand.emplace_back(int(key >> 32), int(key & 0xffffffffLL));
    on[size_t(cand.back().first)] = on[size_t(cand.back().second)] = 1;
  }
  // Only the silhouette the viewer sees: drop edges with a hidden end (in a
  // side view the far cheek's outline projects right onto the profile).
  std::vector<int> test;
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    if (on[size_t(v)]) test.push_back(int(v));
  const std::vector<char> hidden = hidden_vertices(V * view.transpose(), F, test);
  std::vector<std::pair<int, int>> out;
  for (const auto& e : cand)
    if (!hidden[size_t(e.first)] && !hidden[size_t(e.second)]) out.push_back(e);
  std::sort(out.begin(), out.end());  // deterministic order
  E.resize(Eigen::Index(out.size()), 2);
  for (size_t k = 0; k < out.size(); ++k) E.row(Eigen::Index(k)) << out[k].first, out[k].second;
}

bool silhouette_edit_targets(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                             const Eigen::Matrix3d& view, const Eigen::MatrixXd& stroke,
                             double max_distance, std::vector<int>& handles,
                             Eigen::MatrixXd& targets, std::string& error) {
  if (stroke.cols() != 2 || stroke.rows() < 2) {
    error = "silhouette_edit_targets: the line needs at least 2 points";
    return false;
  }
  if (!stroke.allFinite()) {
    error = "silhouette_edit_targets: a line point is NaN or infinite";
    return false;
  }
  // Stroke arc length.
  std::vector<double> sl(size_t(stroke.rows()), 0.0);
  for (Eigen::Index i = 1; i < stroke.rows(); ++i)
    sl[size_t(i)] = sl[size_t(i) - 1] + (stroke.row(i) - stroke.row(i - 1)).norm();
  if (sl.back() < 1e-6) {
    error = "silhouette_edit_targets: the line has no length";
    return false;
  }
  if (F.rows() == 0 || F.cols() != 3 || F.minCoeff() < 0 || F.maxCoeff() >= V.rows()) {
    error = "silhouette_edit_targets: triangles refer to vertices outside the mesh";
    return false;
  }
  Eigen::MatrixXi E;
  silhouette_edges(V, F, view, E);
  if (E.rows() == 0) {
    error = "silhouette_edit_targets: the mesh has no silhouette in this view";
    return false;
  }
  const int n = int(V.rows());
  const Eigen::MatrixXd S = V * view.transpose();  // screen x, y, depth per vertex
  std::vector<std::vector<int>> adj(static_cast<size_t>(n));
  for (Eigen::Index e = 0; e < E.rows(); ++e) {
    adj[size_t(E(e, 0))].push_back(E(e, 1));
    adj[size_t(E(e, 1))].push_back(E(e, 0));
  }
  auto nearest = [&](const Eigen::RowVector2d& p, double& dist) {
    int best = -1;
    dist = std::numeric_limits<double>::infinity();
    for (int v = 0; v < n; ++v) {
      if (adj[size_t(v)].empty()) continue;
      const double d = (S.row(v).head<2>() - p).norm();
      if (d < dist) dist = d, best = v;
    }
    return best;
  };
  double d0, d1;
  const int a = nearest(stroke.row(0), d0);
  const int b = nearest(stroke.row(stroke.rows() - 1), d1);
  if (d0 > max_distance || d1 > max_distance) {
    error = "silhouette_edit_targets: the line's ends are not near the silhouette (" +
            std::to_string(std::max(d0, d1)) + " cm away)";
    return false;
  }
  if (a == b) {
    error = "silhouette_edit_targets: both ends of the line are at the same silhouette point";
    return false;
  }
  // Shortest silhouette path a -> b with screen-space edge lengths.
  std::vector<double> dist(size_t(n), std::numeric_limits<double>::infinity());
  std::vector<int> prev(size_t(n), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  dist[size_t(a)] = 0;
  q.emplace(0.0, a);
  while (!q.empty()) {
    const auto [dv, v] = q.top();
    q.pop();
    if (v == b) break;
    if (dv > dist[size_t(v)]) continue;
    for (int w : adj[size_t(v)]) {
      const double dw = dv + (S.row(v).head<2>() - S.row(w).head<2>()).norm();
      if (dw < dist[size_t(w)]) {
        dist[size_t(w)] = dw;
        prev[size_t(w)] = v;
        q.emplace(dw, w);
      }
    }
  }
  if (prev[size_t(b)] < 0) {
    error = "silhouette_edit_targets: the line's ends lie on unconnected pieces of the silhouette";
    return false;
  }
  std::vector<int> path;
  for (int v = b; v >= 0; v = prev[size_t(v)]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  // Relative arc length along the path picks the matching point on the line.
  const double total = dist[size_t(b)];
  Eigen::MatrixXd T(Eigen::Index(path.size()), 3);
  double acc = 0;
  size_t seg = 0;
  for (size_t k = 0; k < path.size(); ++k) {
    if (k > 0) acc += (S.row(path[k]).head<2>() - S.row(path[k - 1]).head<2>()).norm();
    const double s = total > 0 ? acc / total * sl.back() : 0.0;
    while (seg + 2 < sl.size() && sl[seg + 1] < s) ++seg;
    const double len = sl[seg + 1] - sl[seg];
    const double t = len > 0 ? std::clamp((s - sl[seg]) / len, 0.0, 1.0) : 0.0;
    const Eigen::RowVector2d p =
        (1 - t) * stroke.row(Eigen::Index(seg)) + t * stroke.row(Eigen::Index(seg) + 1);
    const Eigen::Vector3d screen(p.x(), p.y(), S(path[k], 2));
    T.row(Eigen::Index(k)) = (view.transpose() * screen).transpose();
  }
  handles = std::move(path);
  targets = std::move(T);
  return true;
}

}  // namespace s2f::geom
