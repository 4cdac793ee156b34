#include "geom/sketch/suggestive_contours.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

namespace s2f::geom {

Eigen::VectorXd radial_curvature(const Eigen::MatrixXd& N, const Eigen::MatrixXd& PD1,
                                 const Eigen::MatrixXd& PD2, const Eigen::VectorXd& PV1,
                                 const Eigen::VectorXd& PV2, const Eigen::Vector3d& view) {
  const long n = N.rows();
  Eigen::VectorXd kr(n);
  for (long i = 0; i < n; ++i) {
    const Eigen::Vector3d nn = N.row(i);
    const Eigen::Vector3d w = view - view.dot(nn) * nn;
    const double u = w.dot(PD1.row(i).transpose()), v = w.dot(PD2.row(i).transpose());
    const double ww = u * u + v * v;
    kr(i) = ww > 1e-20 ? (PV1(i) * u * u + PV2(i) * v * v) / ww : 0.0;
  }
  return kr;
}

void suggestive_contours(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                         const Eigen::MatrixXd& N, const Eigen::VectorXd& kr,
                         const Eigen::VectorXi& faces, const SuggestiveContourParams& params,
                         ContourSegments& out) {
  const Eigen::Vector3d view = params.view.normalized();
  const double min_w = std::sin(params.min_angle_radians);
  struct Seg {
    Eigen::Vector3d a, b;
    int ea0, ea1, eb0, eb1;
    double s;
    int f;
  };
  std::vector<Seg> segs;
  for (long k = 0; k < faces.size(); ++k) {
    const int f = faces(k);
    const int i[3] = {F(f, 0), F(f, 1), F(f, 2)};
    const double s[3] = {kr(i[0]), kr(i[1]), kr(i[2])};
    const bool pos[3] = {s[0] > 0, s[1] > 0, s[2] > 0};
    if (pos[0] == pos[1] && pos[1] == pos[2]) continue;
    const Eigen::Vector3d p[3] = {V.row(i[0]), V.row(i[1]), V.row(i[2])};
    const Eigen::Vector3d cr = (p[1] - p[0]).cross(p[2] - p[0]);
    const double dbl_area = cr.norm();
    if (!(dbl_area > 0)) continue;
    const Eigen::Vector3d nf = cr / dbl_area;
    const double ndotv = nf.dot(view);
    if (ndotv <= 0) continue;  // back-facing: hidden in a front view
    const Eigen::Vector3d w = view - ndotv * nf;
    const double wn = w.norm();
    if (wn < min_w) continue;
    // Gradient of the linear interpolant of kr: sum s_j (nf x e_j) / (2A),
    // e_j the edge opposite vertex j, counter-clockwise.
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int j = 0; j < 3; ++j) g += s[j] * nf.cross(p[(j + 2) % 3] - p[(j + 1) % 3]);
    g /= dbl_area;
    const double strength = g.dot(w) / wn;
    if (strength <= 0 || strength < params.min_strength) continue;
    // The two edges where kr changes sign.
    Seg seg;
    int found = 0;
    for (int j = 0; j < 3; ++j) {
      const int a = j, b = (j + 1) % 3;
      if (pos[a] == pos[b]) continue;
      const double t = s[a] / (s[a] - s[b]);
      const Eigen::Vector3d q = p[a] + t * (p[b] - p[a]);
      const int lo = std::min(i[a], i[b]), hi = std::max(i[a], i[b]);
      if (found == 0) {
        seg.a = q;
        seg.ea0 = lo;
        seg.ea1 = hi;
      } else {
        seg.b = q;
        seg.eb0 = lo;
        seg.eb1 = hi;
      }
      ++found;
    }
    if (found != 2) continue;
    seg.s = strength;
    seg.f = f;
    segs.push_back(seg);
  }
  const long m = long(segs.size());
  out.A.resize(m, 3);
  out.B.resize(m, 3);
  out.edge_a.resize(m, 2);
  out.edge_b.resize(m, 2);
  out.strength.resize(m);
  out.face.resize(m);
  for (long k = 0; k < m; ++k) {
    out.A.row(k) = segs[k].a;
    out.B.row(k) = segs[k].b;
    out.edge_a.row(k) << segs[k].ea0, segs[k].ea1;
    out.edge_b.row(k) << segs[k].eb0, segs[k].eb1;
    out.strength(k) = segs[k].s;
    out.face(k) = segs[k].f;
  }
}

}  // namespace s2f::geom
