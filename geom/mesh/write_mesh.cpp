#include "geom/mesh/write_mesh.h"

#include "base/file.h"

#include <cctype>
#include <cstdio>
#include <cstdint>
#include <vector>

#include "geom/mesh/per_vertex_normals.h"

namespace s2f::geom {

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  for (size_t i = 0; i < suffix.size(); ++i)
    if (std::tolower(s[s.size() - suffix.size() + i]) != suffix[i]) return false;
  return true;
}

bool check_mesh(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                std::string& error) {
  if (V.cols() != 3 || (F.size() && F.cols() != 3)) {
    error = path + ": mesh must be #V by 3 positions and #F by 3 triangles";
    return false;
  }
  if (!V.allFinite()) {
    error = path + ": refusing to write non-finite vertex positions";
    return false;
  }
  if (F.size() && (F.minCoeff() < 0 || F.maxCoeff() >= V.rows())) {
    error = path + ": face index out of range";
    return false;
  }
  return true;
}

}  // namespace

bool write_obj(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
               std::string& error) {
  if (!check_mesh(path, V, F, error)) return false;
  const Eigen::MatrixXd N = per_vertex_normals(V, F);
  return write_file_atomically(
      path,
      [&](FILE* f) {
    std::fprintf(f, "# sketch2face mesh: %ld vertices (template order), %ld triangles\n",
                 long(V.rows()), long(F.rows()));
    for (long i = 0; i < V.rows(); ++i)
      std::fprintf(f, "v %.6f %.6f %.6f\n", V(i, 0), V(i, 1), V(i, 2));
    for (long i = 0; i < N.rows(); ++i)
      std::fprintf(f, "vn %.5f %.5f %.5f\n", N(i, 0), N(i, 1), N(i, 2));
    for (long t = 0; t < F.rows(); ++t) {
      const int a = F(t, 0) + 1, b = F(t, 1) + 1, c = F(t, 2) + 1;
      std::fprintf(f, "f %d//%d %d//%d %d//%d\n", a, a, b, b, c, c);
    }
    return true;
  }, error, false);
}

bool write_ply(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
               std::string& error) {
  if (!check_mesh(path, V, F, error)) return false;
  const Eigen::MatrixXd N = per_vertex_normals(V, F);
  return write_file_atomically(
      path,
      [&](FILE* f) {
    std::fprintf(f,
                 "ply\nformat binary_little_endian 1.0\ncomment sketch2face, template vertex "
                 "order\nelement vertex %ld\nproperty float x\nproperty float y\nproperty float "
                 "z\nproperty float nx\nproperty float ny\nproperty float nz\nelement face "
                 "%ld\nproperty list uchar int vertex_indices\nend_header\n",
                 long(V.rows()), long(F.rows()));
    std::vector<float> row(6);
    for (long i = 0; i < V.rows(); ++i) {
      for (int k = 0; k < 3; ++k) row[size_t(k)] = float(V(i, k)), row[size_t(3 + k)] = float(N(i, k));
      std::fwrite(row.data(), sizeof(float), 6, f);
    }
    for (long t = 0; t < F.rows(); ++t) {
      const uint8_t three = 3;
      const int32_t idx[3] = {F(t, 0), F(t, 1), F(t, 2)};
      std::fwrite(&three, 1, 1, f);
      std::fwrite(idx, sizeof(int32_t), 3, f);
    }
    return true;
  }, error);
}

bool write_mesh(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                std::string& error) {
  if (ends_with(path, ".obj")) return write_obj(path, V, F, error);
  if (ends_with(path, ".ply")) return write_ply(path, V, F, error);
  error = path + ": unknown mesh format (use .obj or .ply)";
  return false;
}

}  // namespace s2f::geom
