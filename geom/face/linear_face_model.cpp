#include "geom/face/linear_face_model.h"

#include <cstring>

#include "base/file.h"

namespace s2f::geom {

namespace {

constexpr char kMagic[8] = {'S', '2', 'F', 'L', 'I', 'N', 'F', '1'};

struct Header {
  char magic[8];
  uint32_t version, k, n_identity, reserved;
  uint64_t n;
};

}  // namespace

LinearFaceModel linear_face_from_ict(const IctModel& ict) {
  LinearFaceModel m;
  const long T = kTemplateVertices;
  m.n_identity = ict.n_identity;
  m.mean.resize(3 * T);
  for (long i = 0; i < T; ++i)
    for (int c = 0; c < 3; ++c) m.mean(3 * i + c) = ict.neutral(i, c);
  m.basis = ict.modes.topRows(3 * T).leftCols(ict.n_identity + ict.n_expression);
  return m;
}

Eigen::MatrixXd linear_face_vertices(const LinearFaceModel& m, const Eigen::VectorXd& w) {
  const Eigen::VectorXf x = m.mean + m.basis * w.cast<float>();
  Eigen::MatrixXd V(m.n() / 3, 3);
  for (long i = 0; i < V.rows(); ++i)
    for (int c = 0; c < 3; ++c) V(i, c) = double(x(3 * i + c));
  return V;
}

BilinearFactorHalf linear_face_half(const LinearFaceModel& m) {
  BilinearFactor f;
  f.basis.resize(m.n(), m.k() + 1);
  f.basis.col(0) = m.mean;
  f.basis.rightCols(m.k()) = m.basis;
  f.r_id = 1;  // the half copy reads the basis alone
  BilinearFactorHalf h;
  bilinear_factor_half(f, h);
  return h;
}

namespace {

// [mean weight, w] through the half copy: #T by 3.
Eigen::MatrixXd half_eval(const BilinearFactorHalf& h, float mean_weight, const Eigen::VectorXd& w) {
  Eigen::VectorXf z(w.size() + 1);
  z(0) = mean_weight;
  z.tail(w.size()) = w.cast<float>();
  const Eigen::VectorXf x = bilinear_factor_half_eval(h, z);
  Eigen::MatrixXd V(h.n / 3, 3);
  for (long i = 0; i < V.rows(); ++i)
    for (int c = 0; c < 3; ++c) V(i, c) = double(x(3 * i + c));
  return V;
}

}  // namespace

Eigen::MatrixXd linear_face_half_vertices(const BilinearFactorHalf& h, const Eigen::VectorXd& w) {
  return half_eval(h, 1, w);
}

Eigen::MatrixXd linear_face_half_offsets(const BilinearFactorHalf& h, const Eigen::VectorXd& dw) {
  return half_eval(h, 0, dw);
}

bool write_linear_face(const std::string& path, const LinearFaceModel& m, std::string& error) {
  Header h{};
  std::memcpy(h.magic, kMagic, 8);
  h.version = 1;
  h.k = uint32_t(m.k());
  h.n_identity = uint32_t(m.n_identity);
  h.n = uint64_t(m.n());
  std::string bytes(reinterpret_cast<const char*>(&h), sizeof h);
  bytes.append(reinterpret_cast<const char*>(m.mean.data()), sizeof(float) * size_t(m.mean.size()));
  bytes.append(reinterpret_cast<const char*>(m.basis.data()), sizeof(float) * size_t(m.basis.size()));
  return write_framed_file(path, std::move(bytes), sizeof h, error);
}

bool read_linear_face(const std::string& path, LinearFaceModel& m, std::string& error) {
  std::string bytes;
  if (!read_whole_file(path, bytes, error)) return false;
  Header h;
  if (bytes.size() < sizeof h) return error = path + ": truncated header", false;
  std::memcpy(&h, bytes.data(), sizeof h);
  if (std::memcmp(h.magic, kMagic, 8) != 0 || h.version != 1)
    return error = path + ": not a sketch2face linear face model (bad magic or version)", false;
  if (h.k == 0 || h.k > 4096 || h.n_identity > h.k || h.n == 0 || h.n % 3 != 0 || h.n > (1u << 26))
    return error = path + ": implausible dimensions in header", false;
  const size_t need = sizeof h + sizeof(float) * (size_t(h.n) * (1 + h.k)) + sizeof(uint64_t);
  if (!check_framed_file(path, bytes, sizeof h, need, error)) return false;
  LinearFaceModel g;
  g.n_identity = int(h.n_identity);
  g.mean.resize(long(h.n));
  g.basis.resize(long(h.n), long(h.k));
  const char* p = bytes.data() + sizeof h;
  auto take = [&p](float* dst, long count) {
    std::memcpy(dst, p, sizeof(float) * size_t(count));
    p += sizeof(float) * size_t(count);
  };
  take(g.mean.data(), g.mean.size());
  take(g.basis.data(), g.basis.size());
  if (!g.mean.allFinite() || !g.basis.allFinite())
    return error = path + ": a value is not a finite number", false;
  m = std::move(g);
  return true;
}

}  // namespace s2f::geom
