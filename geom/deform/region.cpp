#include "geom/deform/region.h"

#include <cmath>
#include <functional>
#include <limits>
#include <queue>

#include "geom/mesh/per_vertex_normals.h"

namespace s2f::geom {

bool point_in_polygon(const Eigen::MatrixXd& P, double x, double y) {
  bool inside = false;
  const Eigen::Index n = P.rows();
  for (Eigen::Index i = 0, j = n - 1; i < n; j = i++) {
    const double xi = P(i, 0), yi = P(i, 1), xj = P(j, 0), yj = P(j, 1);
    if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

bool region_lasso(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::Matrix3d& view,
                  const Eigen::MatrixXd& lasso, std::vector<int>& region, std::string& error) {
  if (lasso.cols() != 2 || lasso.rows() < 3) {
    error = "region_lasso: a lasso needs at least 3 points";
    return false;
  }
  if (!lasso.allFinite()) {
    error = "region_lasso: a lasso point is NaN or infinite";
    return false;
  }
  double area2 = 0;
  for (Eigen::Index i = 0, j = lasso.rows() - 1; i < lasso.rows(); j = i++)
    area2 += lasso(j, 0) * lasso(i, 1) - lasso(i, 0) * lasso(j, 1);
  if (std::abs(area2) < 1e-8) {
    error = "region_lasso: the lasso encloses no area";
    return false;
  }
  if (F.rows() == 0 || F.cols() != 3 || F.minCoeff() < 0 || F.maxCoeff() >= V.rows()) {
    error = "region_lasso: triangles refer to vertices outside the mesh";
    return false;
  }
  const Eigen::MatrixXd N = per_vertex_normals(V, F);
  std::vector<int> r;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const Eigen::Vector3d s = view * V.row(v).transpose();
    // Only the side turned to the viewer: the back of the head is not selected.
    if (N.row(v).dot(view.row(2)) <= 0) continue;
    if (point_in_polygon(lasso, s.x(), s.y())) r.push_back(int(v));
  }
  if (r.empty()) {
    error = "region_lasso: the lasso encloses no vertex of the face";
    return false;
  }
  region = std::move(r);
  return true;
}

bool region_around(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const std::vector<int>& seeds,
                   double radius, std::vector<int>& region, std::string& error) {
  const int n = int(V.rows());
  if (seeds.empty()) {
    error = "region_around: no seed vertices";
    return false;
  }
  for (int s : seeds)
    if (s < 0 || s >= n) {
      error = "region_around: seed vertex " + std::to_string(s) + " is outside the mesh";
      return false;
    }
  if (!(radius > 0) || !std::isfinite(radius)) {
    error = "region_around: radius must be a positive distance";
    return false;
  }
  if (F.rows() == 0 || F.cols() != 3 || F.minCoeff() < 0 || F.maxCoeff() >= n) {
    error = "region_around: triangles refer to vertices outside the mesh";
    return false;
  }
  std::vector<std::vector<int>> adj(static_cast<size_t>(n));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      adj[size_t(F(f, k))].push_back(F(f, (k + 1) % 3));
      adj[size_t(F(f, (k + 1) % 3))].push_back(F(f, k));
    }
  std::vector<double> dist(size_t(n), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  for (int s : seeds) {
    dist[size_t(s)] = 0;
    q.emplace(0.0, s);
  }
  while (!q.empty()) {
    const auto [dv, v] = q.top();
    q.pop();
    if (dv > dist[size_t(v)]) continue;
    for (int w : adj[size_t(v)]) {
      const double dw = dv + (V.row(v) - V.row(w)).norm();
      if (dw <= radius && dw < dist[size_t(w)]) {
        dist[size_t(w)] = dw;
        q.emplace(dw, w);
      }
    }
  }
  std::vector<int> r;
  for (int v = 0; v < n; ++v)
    if (dist[size_t(v)] <= radius) r.push_back(v);
  region = std::move(r);
  return true;
}

}  // namespace s2f::geom
