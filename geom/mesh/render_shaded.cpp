#include "geom/mesh/render_shaded.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "geom/mesh/per_vertex_normals.h"

namespace s2f::geom {

Image render_shaded(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int width, int height,
                    const ShadedView& view, const Eigen::MatrixXd* vertex_colors) {
  const bool colored = vertex_colors && vertex_colors->rows() == V.rows() && vertex_colors->cols() == 3;
  Image img(width, height, 3, 255);
  const double a = view.yaw_degrees * M_PI / 180.0;
  Eigen::Matrix3d R;
  R << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  const Eigen::MatrixXd P = V * R.transpose();
  const Eigen::MatrixXd N = per_vertex_normals(P, F);
  const double s = view.pixels_per_cm * width / 256.0;
  Eigen::MatrixXd S(P.rows(), 3);  // screen x, y, depth (larger = nearer)
  for (long i = 0; i < P.rows(); ++i)
    S.row(i) << width / 2.0 + s * (P(i, 0) - view.center_x),
        height / 2.0 - s * (P(i, 1) - view.center_y), P(i, 2);
  std::vector<double> zbuf(size_t(width) * height, -std::numeric_limits<double>::infinity());
  for (long f = 0; f < F.rows(); ++f) {
    const int i0 = F(f, 0), i1 = F(f, 1), i2 = F(f, 2);
    const Eigen::Vector2d p0 = S.row(i0).head<2>(), p1 = S.row(i1).head<2>(), p2 = S.row(i2).head<2>();
    const double area = (p1 - p0).x() * (p2 - p0).y() - (p1 - p0).y() * (p2 - p0).x();
    if (std::abs(area) < 1e-12) continue;
    const int x0 = std::max(0, int(std::floor(std::min({p0.x(), p1.x(), p2.x()}))));
    const int x1 = std::min(width - 1, int(std::ceil(std::max({p0.x(), p1.x(), p2.x()}))));
    const int y0 = std::max(0, int(std::floor(std::min({p0.y(), p1.y(), p2.y()}))));
    const int y1 = std::min(height - 1, int(std::ceil(std::max({p0.y(), p1.y(), p2.y()}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2d q(x, y);  // pixel centres on integers, as the sketch canvas
        const double w0 = ((p1 - q).x() * (p2 - q).y() - (p1 - q).y() * (p2 - q).x()) / area;
        const double w1 = ((p2 - q).x() * (p0 - q).y() - (p2 - q).y() * (p0 - q).x()) / area;
        const double w2 = 1 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double z = w0 * S(i0, 2) + w1 * S(i1, 2) + w2 * S(i2, 2);
        double& zb = zbuf[size_t(y) * width + x];
        if (z <= zb) continue;
        zb = z;
        const Eigen::Vector3d n = (w0 * N.row(i0) + w1 * N.row(i1) + w2 * N.row(i2)).normalized();
        const double light = 0.15 + 0.85 * std::abs(n.z());
        uint8_t* px = img.at(x, y);
        const Eigen::Vector3d base =
            colored ? Eigen::Vector3d(w0 * vertex_colors->row(i0) + w1 * vertex_colors->row(i1) + w2 * vertex_colors->row(i2))
                    : view.color;
        for (int c = 0; c < 3; ++c) px[c] = uint8_t(std::clamp(255.0 * base(c) * light, 0.0, 255.0));
      }
  }
  return img;
}

}  // namespace s2f::geom
