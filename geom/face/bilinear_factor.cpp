#include "geom/face/bilinear_factor.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cstring>
#include <vector>

#include "base/file.h"
#include "base/thread_pool.h"

namespace s2f::geom {

namespace {

constexpr long kGramBlock = 2048;  // rows per partial Gram matrix
constexpr long kEvalTile = 1024;   // rows of B z kept in L1 while the columns stream past

// y(r0..r1) = B(r0..r1, :) z, each row summed over k in order (so a row's value
// does not depend on how the rows are split).
void eval_rows(const Eigen::MatrixXf& B, const float* z, long r0, long r1, float* y) {
  const long n = B.rows(), r = B.cols();
  for (long t0 = r0; t0 < r1; t0 += kEvalTile) {
    const long w = std::min(kEvalTile, r1 - t0);
    float* yt = y + t0;
    std::fill(yt, yt + w, 0.0f);
    for (long k = 0; k < r; ++k) {
      const float* col = B.data() + k * n + t0;
      const float zk = z[k];
      for (long i = 0; i < w; ++i) yt[i] += col[i] * zk;
    }
  }
}

}  // namespace

void bilinear_factor(const Eigen::MatrixXf& core, int r_id, int rank, BilinearFactor& f, int threads) {
  const long n = core.rows(), k = core.cols();
  rank = std::clamp(rank, 1, int(k));
  const int n_blocks = int((n + kGramBlock - 1) / kGramBlock);
  std::vector<Eigen::MatrixXd> grams(static_cast<size_t>(n_blocks));
  parallel_for_each(n_blocks, std::max(1, threads), [&](int b) {
    const long r0 = b * kGramBlock, w = std::min(kGramBlock, n - r0);
    const Eigen::MatrixXd Cb = core.middleRows(r0, w).cast<double>();
    grams[size_t(b)] = Cb.transpose() * Cb;
  });
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(k, k);
  for (const Eigen::MatrixXd& g : grams) G += g;
  grams.clear();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(G);
  // Descending: the largest eigenvalues are the last columns.
  const Eigen::MatrixXd W = es.eigenvectors().rightCols(rank).rowwise().reverse();  // k by rank
  f.r_id = r_id;
  f.coeffs = W.transpose().cast<float>();
  f.basis.resize(n, rank);
  parallel_for_each(n_blocks, std::max(1, threads), [&](int b) {
    const long r0 = b * kGramBlock, w = std::min(kGramBlock, n - r0);
    f.basis.middleRows(r0, w) = (core.middleRows(r0, w).cast<double>() * W).cast<float>();
  });
}

Eigen::VectorXf bilinear_factor_code(const BilinearFactor& f, const Eigen::VectorXf& u, const Eigen::VectorXf& v) {
  const int r1 = int(u.size()), r2 = int(v.size());
  Eigen::VectorXf uv(r1 * r2);
  for (int b = 0; b < r2; ++b) uv.segment(r1 * b, r1) = u * v(b);
  return f.coeffs * uv;
}

Eigen::VectorXf bilinear_factor_eval(const BilinearFactor& f, const Eigen::VectorXf& z, int threads) {
  const long n = f.n();
  Eigen::VectorXf y(n);
  threads = std::max(1, threads);
  if (threads == 1) {
    eval_rows(f.basis, z.data(), 0, n, y.data());
    return y;
  }
  // Ranges on tile boundaries: the split changes only which thread sums a row.
  const long tiles = (n + kEvalTile - 1) / kEvalTile;
  run_threads(threads, [&](int t) {
    const long a = tiles * t / threads * kEvalTile, b = std::min(n, tiles * (t + 1) / threads * kEvalTile);
    if (a < b) eval_rows(f.basis, z.data(), a, b, y.data());
  });
  return y;
}

void bilinear_factor_error(const BilinearModel& model, const BilinearFactor& f, int samples, double& mean,
                           double& max) {
  mean = max = 0;
  const int I = int(model.mode_id.rows()), E = int(model.mode_ex.rows());
  long count = 0;
  for (int s = 0; s < samples; ++s) {
    // A fixed walk over the grid: identities spread, every expression in turn.
    const int i = int((long(s) * 7919) % I), e = s % E;
    const Eigen::VectorXf u = model.mode_id.row(i).transpose().cast<float>();
    const Eigen::VectorXf v = model.mode_ex.row(e).transpose().cast<float>();
    const Eigen::VectorXf exact = bilinear_eval(model, u, v);
    const Eigen::VectorXf fast = bilinear_factor_eval(f, bilinear_factor_code(f, u, v));
    for (long p = 0; p + 2 < exact.size(); p += 3) {
      const double d = double((exact.segment<3>(p) - fast.segment<3>(p)).norm());
      mean += d;
      max = std::max(max, d);
      ++count;
    }
  }
  if (count) mean /= double(count);
}

namespace {

constexpr char kMagic[8] = {'S', '2', 'F', 'B', 'F', 'A', 'C', '1'};

struct Header {
  char magic[8];
  uint32_t version, rank, r_id, k;
  uint64_t n;
};

}  // namespace

bool write_bilinear_factor(const std::string& path, const BilinearFactor& f, std::string& error) {
  Header h{};
  std::memcpy(h.magic, kMagic, 8);
  h.version = 1;
  h.rank = uint32_t(f.rank());
  h.r_id = uint32_t(f.r_id);
  h.k = uint32_t(f.coeffs.cols());
  h.n = uint64_t(f.n());
  std::string bytes(reinterpret_cast<const char*>(&h), sizeof h);
  bytes.append(reinterpret_cast<const char*>(f.basis.data()), sizeof(float) * size_t(f.basis.size()));
  bytes.append(reinterpret_cast<const char*>(f.coeffs.data()), sizeof(float) * size_t(f.coeffs.size()));
  return write_framed_file(path, std::move(bytes), sizeof h, error);
}

bool read_bilinear_factor(const std::string& path, BilinearFactor& f, std::string& error) {
  std::string bytes;
  if (!read_whole_file(path, bytes, error)) return false;
  Header h;
  if (bytes.size() < sizeof h) {
    error = path + ": truncated header";
    return false;
  }
  std::memcpy(&h, bytes.data(), sizeof h);
  if (std::memcmp(h.magic, kMagic, 8) != 0 || h.version != 1) {
    error = path + ": not a sketch2face factored core (bad magic or version)";
    return false;
  }
  if (h.rank == 0 || h.k == 0 || h.rank > h.k || h.r_id == 0 || h.k % h.r_id != 0 || h.k > 100000 || h.n == 0 ||
      h.n > (1u << 26)) {
    error = path + ": implausible dimensions in header";
    return false;
  }
  const size_t need = sizeof h + sizeof(float) * (size_t(h.n) * h.rank + size_t(h.rank) * h.k) + sizeof(uint64_t);
  if (!check_framed_file(path, bytes, sizeof h, need, error)) return false;
  BilinearFactor g;
  g.r_id = int(h.r_id);
  g.basis.resize(long(h.n), long(h.rank));
  g.coeffs.resize(long(h.rank), long(h.k));
  const char* p = bytes.data() + sizeof h;
  std::memcpy(g.basis.data(), p, sizeof(float) * size_t(g.basis.size()));
  p += sizeof(float) * size_t(g.basis.size());
  std::memcpy(g.coeffs.data(), p, sizeof(float) * size_t(g.coeffs.size()));
  if (!g.basis.allFinite() || !g.coeffs.allFinite()) {
    error = path + ": a value is not a finite number";
    return false;
  }
  f = std::move(g);
  return true;
}

}  // namespace s2f::geom
