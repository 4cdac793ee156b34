#include "geom/mesh/principal_curvature.h"

#include <Eigen/Geometry>
#include <cmath>

#include "geom/mesh/per_vertex_normals.h"

namespace s2f::geom {

void principal_curvature_precompute(const Eigen::MatrixXi& F, int n_vertices,
                                    PrincipalCurvatureData& data) {
  principal_curvature_precompute(F, n_vertices,
                                 Eigen::VectorXi::LinSpaced(F.rows(), 0, int(F.rows()) - 1), data);
}

void principal_curvature_precompute(const Eigen::MatrixXi& F, int n_vertices,
                                    const Eigen::VectorXi& faces, PrincipalCurvatureData& data) {
  data.F = F;
  data.faces = faces;
  data.n_vertices = n_vertices;
}

namespace {

// Any unit vector perpendicular to unit n.
Eigen::Vector3d perpendicular(const Eigen::Vector3d& n) {
  const Eigen::Vector3d a =
      std::abs(n.x()) < 0.6 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return (a - a.dot(n) * n).normalized();
}

// Rotates the frame (u, v) with normal n_old so that its normal becomes n_new
// (the smallest rotation), as Rusinkiewicz's rot_coord_sys.
void rotate_frame(const Eigen::Vector3d& n_old, const Eigen::Vector3d& n_new, Eigen::Vector3d& u,
                  Eigen::Vector3d& v) {
  const double c = n_old.dot(n_new);
  if (c <= -1 + 1e-12) {
    u = -u;
    v = -v;
    return;
  }
  const Eigen::Vector3d perp_old = n_new - c * n_old;
  const Eigen::Vector3d dperp = (n_old + n_new) / (1 + c);
  u -= dperp * u.dot(perp_old);
  v -= dperp * v.dot(perp_old);
}

}  // namespace

void principal_curvature(const PrincipalCurvatureData& data, const Eigen::MatrixXd& V,
                         const Eigen::MatrixXd& N, Eigen::MatrixXd& PD1, Eigen::MatrixXd& PD2,
                         Eigen::VectorXd& PV1, Eigen::VectorXd& PV2) {
  const Eigen::MatrixXi& F = data.F;
  const long n = V.rows();
  // Vertex tangent frames.
  Eigen::MatrixXd U(n, 3), W(n, 3);
  for (long i = 0; i < n; ++i) {
    const Eigen::Vector3d ni = N.row(i);
    const Eigen::Vector3d u = ni.squaredNorm() > 0 ? perpendicular(ni) : Eigen::Vector3d::UnitX();
    U.row(i) = u;
    W.row(i) = ni.cross(u);
  }
  // Accumulated (a, b, c) of II = [a b; b c] in each vertex frame, and weights.
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n, 3);
  Eigen::VectorXd wsum = Eigen::VectorXd::Zero(n);
  for (long fi = 0; fi < data.faces.size(); ++fi) {
    const int f = data.faces(fi);
    const int idx[3] = {F(f, 0), F(f, 1), F(f, 2)};
    const Eigen::Vector3d p[3] = {V.row(idx[0]), V.row(idx[1]), V.row(idx[2])};
    const Eigen::Vector3d e[3] = {p[2] - p[1], p[0] - p[2], p[1] - p[0]};
    const Eigen::Vector3d cr = e[0].cross(e[1]);
    const double dbl_area = cr.norm();
    if (!(dbl_area > 0)) continue;
    const Eigen::Vector3d nf = cr / dbl_area;
    const Eigen::Vector3d t = e[0].normalized();
    const Eigen::Vector3d b = nf.cross(t);
    // Least squares for (a, b, c): for each edge e_k from vertex k+1 to k+2,
    // II (e.t, e.b) = ((n_{k+2} - n_{k+1}).t, (n_{k+2} - n_{k+1}).b).
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const double eu = e[k].dot(t), ev = e[k].dot(b);
      const Eigen::Vector3d dn = N.row(idx[(k + 2) % 3]) - N.row(idx[(k + 1) % 3]);
      const double du = dn.dot(t), dv = dn.dot(b);
      // rows [eu ev 0] -> du, [0 eu ev] -> dv
      M(0, 0) += eu * eu;
      M(0, 1) += eu * ev;
      M(1, 1) += ev * ev + eu * eu;
      M(1, 2) += eu * ev;
      M(2, 2) += ev * ev;
      r(0) += du * eu;
      r(1) += du * ev + dv * eu;
      r(2) += dv * ev;
    }
    M(1, 0) = M(0, 1);
    M(2, 1) = M(1, 2);
    const Eigen::Vector3d abc = M.ldlt().solve(r);
    if (!abc.allFinite()) continue;
    const double w = dbl_area / 6.0;  // a third of the triangle's area per corner
    for (int k = 0; k < 3; ++k) {
      const int vi = idx[k];
      Eigen::Vector3d up = U.row(vi), vp = W.row(vi);
      rotate_frame(N.row(vi).transpose(), nf, up, vp);
      // Express II_f in the rotated vertex frame.
      const double u1 = up.dot(t), u2 = up.dot(b), v1 = vp.dot(t), v2 = vp.dot(b);
      const double a = abc(0), bb = abc(1), c = abc(2);
      const double ku = a * u1 * u1 + 2 * bb * u1 * u2 + c * u2 * u2;
      const double kuv = a * u1 * v1 + bb * (u1 * v2 + u2 * v1) + c * u2 * v2;
      const double kv = a * v1 * v1 + 2 * bb * v1 * v2 + c * v2 * v2;
      T(vi, 0) += w * ku;
      T(vi, 1) += w * kuv;
      T(vi, 2) += w * kv;
      wsum(vi) += w;
    }
  }
  PD1.resize(n, 3);
  PD2.resize(n, 3);
  PV1.resize(n);
  PV2.resize(n);
  for (long i = 0; i < n; ++i) {
    if (!(wsum(i) > 0)) {
      PD1.row(i).setZero();
      PD2.row(i).setZero();
      PV1(i) = PV2(i) = 0;
      continue;
    }
    const double a = T(i, 0) / wsum(i), b = T(i, 1) / wsum(i), c = T(i, 2) / wsum(i);
    // Eigen-decomposition of the symmetric 2x2 [a b; b c].
    const double mean = 0.5 * (a + c), diff = 0.5 * (a - c);
    const double rad = std::sqrt(diff * diff + b * b);
    PV1(i) = mean + rad;
    PV2(i) = mean - rad;
    const double angle = 0.5 * std::atan2(2 * b, a - c);  // direction of the larger eigenvalue
    const Eigen::Vector3d u = U.row(i), v = W.row(i);
    const Eigen::Vector3d d1 = std::cos(angle) * u + std::sin(angle) * v;
    PD1.row(i) = d1;
    PD2.row(i) = Eigen::Vector3d(N.row(i)).cross(d1).transpose();
  }
}

void principal_curvature(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Eigen::MatrixXd& PD1,
                         Eigen::MatrixXd& PD2, Eigen::VectorXd& PV1, Eigen::VectorXd& PV2) {
  PrincipalCurvatureData data;
  principal_curvature_precompute(F, int(V.rows()), data);
  principal_curvature(data, V, per_vertex_normals(V, F), PD1, PD2, PV1, PV2);
}

}  // namespace s2f::geom
