#include "geom/face/exaggerate.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "geom/mesh/gaussian_curvature.h"
#include "geom/mesh/grad.h"

namespace s2f::geom {

bool exaggerate_precompute(const Eigen::MatrixXd& V_ref, const Eigen::MatrixXi& F,
                           const std::vector<int>& fixed, ExaggerateData& data,
                           std::string& error) {
  if (fixed.empty()) {
    error = "exaggerate_precompute: no fixed vertices (the solve would be singular)";
    return false;
  }
  const long n = V_ref.rows();
  std::vector<int> slot(size_t(n), -1);
  data.fixed.clear();
  for (int i : fixed) {
    if (i < 0 || i >= n) {
      error = "exaggerate_precompute: fixed vertex " + std::to_string(i) + " out of range";
      return false;
    }
    if (slot[size_t(i)] == -1) {
      slot[size_t(i)] = -2;
      data.fixed.push_back(i);
    }
  }
  data.F = F;
  data.boundary = boundary_vertices(F, n);
  // The scale fades in away from the held eyes and mouth, so the rebuilt surface
  // meets them without a crease.
  data.taper.resize(n);
  for (long i = 0; i < n; ++i) {
    double d2 = std::numeric_limits<double>::infinity();
    for (int c : data.fixed) d2 = std::min(d2, (V_ref.row(i) - V_ref.row(c)).squaredNorm());
    const double t = std::min(1.0, std::sqrt(d2) / data.taper_cm);
    data.taper(i) = t * t * (3 - 2 * t);
  }
  data.G = grad(V_ref, F);
  const Eigen::VectorXd area = triangle_areas(V_ref, F);
  Eigen::VectorXd a3(3 * F.rows());
  for (long f = 0; f < F.rows(); ++f) a3.segment<3>(3 * f).setConstant(area(f));
  data.GtA = data.G.transpose() * a3.asDiagonal();
  const Eigen::SparseMatrix<double> L = data.GtA * data.G;

  data.free_vertices.clear();
  for (long i = 0; i < n; ++i)
    if (slot[size_t(i)] == -1) {
      slot[size_t(i)] = int(data.free_vertices.size());
      data.free_vertices.push_back(int(i));
    }
  std::vector<int> fixed_slot(size_t(n), -1);
  for (size_t k = 0; k < data.fixed.size(); ++k) fixed_slot[size_t(data.fixed[k])] = int(k);

  std::vector<Eigen::Triplet<double>> tff, tfc;
  for (int c = 0; c < L.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, c); it; ++it) {
      const int r = int(it.row());
      if (slot[size_t(r)] < 0) continue;
      if (slot[size_t(c)] >= 0)
        tff.emplace_back(slot[size_t(r)], slot[size_t(c)], it.value());
      else
        tfc.emplace_back(slot[size_t(r)], fixed_slot[size_t(c)], it.value());
    }
  const long nf = long(data.free_vertices.size());
  Eigen::SparseMatrix<double> L_ff(nf, nf);
  L_ff.setFromTriplets(tff.begin(), tff.end());
  data.L_fc.resize(nf, long(data.fixed.size()));
  data.L_fc.setFromTriplets(tfc.begin(), tfc.end());
  data.solver.compute(L_ff);
  if (data.solver.info() != Eigen::Success) {
    error = "exaggerate_precompute: factorisation failed (is every part of the mesh anchored?)";
    return false;
  }
  return true;
}

Eigen::VectorXd exaggeration_scales(const ExaggerateData& data, const Eigen::MatrixXd& V,
                                    double factor) {
  const Eigen::MatrixXi& F = data.F;
  if (factor == 1.0) return Eigen::VectorXd::Ones(F.rows());
  // Relative |K|^gamma, clamped and smoothed so neighbouring triangles scale
  // alike (sharp changes of scale would fold the rebuilt surface).
  Eigen::VectorXd K = gaussian_curvature(V, F, data.boundary).cwiseAbs();
  std::vector<double> nz;
  for (long i = 0; i < K.size(); ++i)
    if (K(i) > 0) nz.push_back(K(i));
  double median = 1;
  if (!nz.empty()) {
    std::nth_element(nz.begin(), nz.begin() + long(nz.size() / 2), nz.end());
    median = nz[nz.size() / 2];
  }
  Eigen::VectorXd w(V.rows());
  for (long i = 0; i < V.rows(); ++i)
    w(i) = std::clamp(std::pow(K(i) / median + 1e-12, data.gamma), 0.2, 3.0) * data.taper(i);
  Eigen::VectorXd sum(V.rows()), cnt(V.rows());
  for (int round = 0; round < data.smoothing; ++round) {
    sum.setZero();
    cnt.setZero();
    for (long f = 0; f < F.rows(); ++f) {
      const double m = (w(F(f, 0)) + w(F(f, 1)) + w(F(f, 2))) / 3;
      for (int k = 0; k < 3; ++k) sum(F(f, k)) += m, cnt(F(f, k)) += 1;
    }
    for (long i = 0; i < V.rows(); ++i)
      if (cnt(i) > 0) w(i) = sum(i) / cnt(i);
  }
  Eigen::VectorXd s(F.rows());
  for (long f = 0; f < F.rows(); ++f)
    s(f) = std::pow(factor, (w(F(f, 0)) + w(F(f, 1)) + w(F(f, 2))) / 3);
  return s;
}

void exaggerate(const ExaggerateData& data, const Eigen::MatrixXd& V, double factor,
                Eigen::MatrixXd& V_out) {
  const Eigen::VectorXd s = exaggeration_scales(data, V, factor);
  Eigen::MatrixXd g = data.G * V;  // 3#F by 3: per-triangle Jacobians
  for (long f = 0; f < s.size(); ++f) g.middleRows<3>(3 * f) *= s(f);
  const Eigen::MatrixXd b = data.GtA * g;  // #V by 3
  Eigen::MatrixXd Xc(long(data.fixed.size()), 3);
  for (size_t k = 0; k < data.fixed.size(); ++k) Xc.row(long(k)) = V.row(data.fixed[k]);
  Eigen::MatrixXd bf(long(data.free_vertices.size()), 3);
  for (size_t k = 0; k < data.free_vertices.size(); ++k) bf.row(long(k)) = b.row(data.free_vertices[k]);
  bf -= data.L_fc * Xc;
  const Eigen::MatrixXd xf = data.solver.solve(bf);
  V_out = V;
  for (size_t k = 0; k < data.free_vertices.size(); ++k) V_out.row(data.free_vertices[k]) = xf.row(long(k));
}

std::vector<int> eye_mouth_region(const Eigen::MatrixXd& V, const std::vector<int>& landmarks68,
                                  double eye_radius, double mouth_radius) {
  std::vector<int> out;
  for (long i = 0; i < V.rows(); ++i) {
    bool keep = false;
    for (int l = 36; l < 68 && !keep; ++l) {
      const double r = l < 48 ? eye_radius : mouth_radius;
      keep = (V.row(i) - V.row(landmarks68[size_t(l)])).squaredNorm() < r * r;
    }
    if (keep) out.push_back(int(i));
  }
  return out;
}

}  // namespace s2f::geom
