#include "geom/face/bilinear_model.h"

#include "base/thread_pool.h"

#include <Eigen/Dense>
#include <cmath>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "base/file.h"

namespace s2f::geom {

namespace {

constexpr long kBlock = 2048;  // coordinates per block: float sums stay short

void fix_signs(Eigen::MatrixXd& U) {
  for (long c = 0; c < U.cols(); ++c) {
    Eigen::Index r;
    U.col(c).cwiseAbs().maxCoeff(&r);
    if (U(r, c) < 0) U.col(c) *= -1;
  }
}

// Leading `r` eigenvectors of the symmetric `gram`, descending.
Eigen::MatrixXd leading_eigenvectors(const Eigen::MatrixXd& gram, int r) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(gram);
  const long n = gram.rows();
  Eigen::MatrixXd U(n, r);
  for (int c = 0; c < r; ++c) U.col(c) = es.eigenvectors().col(n - 1 - c);
  fix_signs(U);
  return U;
}

using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace

void hosvd_modes(const TensorView& T, int r_id, int r_ex, Eigen::MatrixXd& mode_id,
                 Eigen::MatrixXd& mode_ex, int threads) {
  threads = std::max(1, threads);
  const long n_blocks = (T.n + kBlock - 1) / kBlock;
  std::vector<Eigen::MatrixXd> g_id(size_t(threads), Eigen::MatrixXd::Zero(T.I, T.I));
  std::vector<Eigen::MatrixXd> g_ex(size_t(threads), Eigen::MatrixXd::Zero(T.E, T.E));
  run_threads(threads, [&](int t) {
    RowMatrixXf A(T.I, kBlock), B(T.E, kBlock);
    for (long blk = t; blk < n_blocks; blk += threads) {
      const long k0 = blk * kBlock, w = std::min(kBlock, T.n - k0);
      for (int e = 0; e < T.E; ++e) {
        for (int i = 0; i < T.I; ++i)
          std::memcpy(A.row(i).data(), T.slice(i, e) + k0, size_t(w) * sizeof(float));
        const auto Ab = A.leftCols(w);
        g_id[size_t(t)] += (Ab * Ab.transpose()).cast<double>();
      }
      for (int i = 0; i < T.I; ++i) {
        for (int e = 0; e < T.E; ++e)
          std::memcpy(B.row(e).data(), T.slice(i, e) + k0, size_t(w) * sizeof(float));
        const auto Bb = B.leftCols(w);
        g_ex[size_t(t)] += (Bb * Bb.transpose()).cast<double>();
      }
    }
  });
  for (int t = 1; t < threads; ++t) g_id[0] += g_id[size_t(t)], g_ex[0] += g_ex[size_t(t)];
  mode_id = leading_eigenvectors(g_id[0], r_id);
  mode_ex = leading_eigenvectors(g_ex[0], r_ex);
}

Eigen::MatrixXf bilinear_core(const TensorView& T, const Eigen::MatrixXd& mode_id,
                              const Eigen::MatrixXd& mode_ex, int threads) {
  threads = std::max(1, threads);
  const long r1 = mode_id.cols(), r2 = mode_ex.cols();
  Eigen::MatrixXf core(T.n, r1 * r2);
  const long n_blocks = (T.n + kBlock - 1) / kBlock;
  run_threads(threads, [&](int t) {
    Eigen::MatrixXd S(kBlock, T.E), Q(kBlock, T.I * r2);
    for (long blk = t; blk < n_blocks; blk += threads) {
      const long k0 = blk * kBlock, w = std::min(kBlock, T.n - k0);
      // Q(k, i + I b) = sum_e T(k, i, e) mode_ex(e, b)
      for (int i = 0; i < T.I; ++i) {
        for (int e = 0; e < T.E; ++e)
          for (long k = 0; k < w; ++k) S(k, e) = double(T.slice(i, e)[k0 + k]);
        const Eigen::MatrixXd P = S.topRows(w) * mode_ex;  // w by r2
        for (long b = 0; b < r2; ++b) Q.block(0, i + T.I * b, w, 1) = P.col(b);
      }
      // core(k, a + r1 b) = sum_i Q(k, i + I b) mode_id(i, a)
      for (long b = 0; b < r2; ++b)
        core.block(k0, r1 * b, w, r1) =
            (Q.block(0, T.I * b, w, T.I) * mode_id).cast<float>();
    }
  });
  return core;
}

Eigen::VectorXf bilinear_eval(const BilinearModel& model, const Eigen::VectorXf& u,
                              const Eigen::VectorXf& v) {
  const int r1 = model.r_id(), r2 = model.r_ex();
  Eigen::VectorXf uv(r1 * r2);
  for (int b = 0; b < r2; ++b) uv.segment(r1 * b, r1) = u * v(b);
  return model.core * uv;
}

void bilinear_fit(const BilinearModel& model, const Eigen::VectorXf& target,
                  const Eigen::VectorXi& rows, int iterations, double lambda, Eigen::VectorXf& u,
                  Eigen::VectorXf& v) {
  const int r1 = model.r_id(), r2 = model.r_ex();
  const long m = rows.size() ? rows.size() : model.n();
  Eigen::MatrixXd C(m, long(r1) * r2);
  Eigen::VectorXd t(m);
  for (long k = 0; k < m; ++k) {
    const long row = rows.size() ? rows(k) : k;
    C.row(k) = model.core.row(row).cast<double>();
    t(k) = target(row);
  }
  Eigen::VectorXd ud = u.cast<double>(), vd = v.cast<double>();
  for (int it = 0; it < iterations; ++it) {
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(m, r1);  // C x3 v
    for (int b = 0; b < r2; ++b) M += vd(b) * C.middleCols(long(r1) * b, r1);
    Eigen::MatrixXd N = M.transpose() * M;
    N.diagonal().array() += lambda;
    ud = N.ldlt().solve(M.transpose() * t);
    Eigen::MatrixXd K(m, r2);  // C x2 u
    for (int b = 0; b < r2; ++b) K.col(b) = C.middleCols(long(r1) * b, r1) * ud;
    N = K.transpose() * K;
    N.diagonal().array() += lambda;
    vd = N.ldlt().solve(K.transpose() * t);
  }
  u = ud.cast<float>();
  v = vd.cast<float>();
}

bool write_modes(const std::string& path, const Eigen::MatrixXd& mode_id,
                 const Eigen::MatrixXd& mode_ex, const std::string& comment, std::string& error) {
  std::ostringstream out;
  out << "# sketch2face bilinear mode matrices\n";
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) out << "# " << line << "\n";
  char buf[64];
  for (const auto* M : {&mode_id, &mode_ex}) {
    out << (M == &mode_id ? "mode_id " : "mode_ex ") << M->rows() << " " << M->cols() << "\n";
    for (long r = 0; r < M->rows(); ++r) {
      for (long c = 0; c < M->cols(); ++c) {
        std::snprintf(buf, sizeof buf, "%.17g", (*M)(r, c));
        out << (c ? " " : "") << buf;
      }
      out << "\n";
    }
  }
  return write_file_atomically(path, out.str(), error);
}

namespace {

// At most 40 characters of `s` for a message, non-printable bytes as '?'.
std::string excerpt(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size() && i < 40; ++i) out += (s[i] >= 32 && s[i] < 127) ? s[i] : '?';
  return s.size() > 40 ? out + "..." : out;
}

}  // namespace

bool read_modes(const std::string& path, Eigen::MatrixXd& mode_id, Eigen::MatrixXd& mode_ex,
                std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot open";
    return false;
  }
  std::string line;
  for (const char* want : {"mode_id", "mode_ex"}) {
    while (std::getline(in, line) && (line.empty() || line[0] == '#')) {
    }
    std::istringstream head(line);
    std::string name;
    long rows = 0, cols = 0;
    if (!(head >> name >> rows >> cols) || name != want || rows <= 0 || cols <= 0 ||
        rows > 100000 || cols > rows) {
      error = path + ": expected '" + std::string(want) + " ROWS COLS', got '" + excerpt(line) + "'";
      return false;
    }
    Eigen::MatrixXd& M = std::string(want) == "mode_id" ? mode_id : mode_ex;
    M.resize(rows, cols);
    for (long r = 0; r < rows; ++r)
      for (long c = 0; c < cols; ++c)
        if (!(in >> M(r, c)) || !std::isfinite(M(r, c))) {
          error = path + ": " + want + " truncated or not a number at row " + std::to_string(r);
          return false;
        }
    std::getline(in, line);
  }
  return true;
}

namespace {

constexpr char kMagic[8] = {'S', '2', 'F', 'B', 'I', 'L', 'N', '1'};

struct Header {
  char magic[8];
  uint32_t version, I, E, r_id, r_ex, reserved;
  uint64_t n;
};

}  // namespace

bool write_bilinear(const std::string& path, const BilinearModel& model, std::string& error) {
  Header h{};
  std::memcpy(h.magic, kMagic, 8);
  h.version = 1;
  h.I = uint32_t(model.mode_id.rows());
  h.E = uint32_t(model.mode_ex.rows());
  h.r_id = uint32_t(model.r_id());
  h.r_ex = uint32_t(model.r_ex());
  h.n = uint64_t(model.n());
  std::string bytes(reinterpret_cast<const char*>(&h), sizeof h);
  auto append = [&](const void* p, size_t n) { bytes.append(static_cast<const char*>(p), n); };
  append(model.mode_id.data(), sizeof(double) * size_t(model.mode_id.size()));
  append(model.mode_ex.data(), sizeof(double) * size_t(model.mode_ex.size()));
  append(model.core.data(), sizeof(float) * size_t(model.core.size()));
  return write_framed_file(path, std::move(bytes), sizeof h, error);
}

bool read_bilinear(const std::string& path, BilinearModel& model, std::string& error) {
  std::string bytes;
  if (!read_whole_file(path, bytes, error)) return false;
  Header h;
  if (bytes.size() < sizeof h) {
    error = path + ": truncated header";
    return false;
  }
  std::memcpy(&h, bytes.data(), sizeof h);
  if (std::memcmp(h.magic, kMagic, 8) != 0 || h.version != 1) {
    error = path + ": not a sketch2face bilinear model (bad magic or version)";
    return false;
  }
  if (h.I == 0 || h.E == 0 || h.r_id == 0 || h.r_ex == 0 || h.r_id > h.I || h.r_ex > h.E ||
      h.I > 100000 || h.E > 100000 || h.n == 0 || h.n > (1u << 26)) {
    error = path + ": implausible dimensions in header";
    return false;
  }
  const size_t need = sizeof h + sizeof(double) * (size_t(h.I) * h.r_id + size_t(h.E) * h.r_ex) +
                      sizeof(float) * size_t(h.n) * h.r_id * h.r_ex + sizeof(uint64_t);
  if (!check_framed_file(path, bytes, sizeof h, need, error)) return false;
  const char* p = bytes.data() + sizeof h;
  model.mode_id.resize(h.I, h.r_id);
  model.mode_ex.resize(h.E, h.r_ex);
  model.core.resize(long(h.n), long(h.r_id) * h.r_ex);
  for (auto [dst, n] : {std::pair<void*, size_t>{model.mode_id.data(), sizeof(double) * size_t(model.mode_id.size())},
                        {model.mode_ex.data(), sizeof(double) * size_t(model.mode_ex.size())},
                        {model.core.data(), sizeof(float) * size_t(model.core.size())}}) {
    std::memcpy(dst, p, n);
    p += n;
  }
  return true;
}

void bilinear_fit_gram(const Eigen::MatrixXf& M, const Eigen::VectorXf& b, int iterations, Eigen::VectorXf& u,
                       Eigen::VectorXf& v) {
  const int ru = int(u.size()), rv = int(v.size()), k = ru * rv;
  Eigen::MatrixXd MJ(k, std::max(ru, rv));
  for (int it = 0; it < iterations; ++it) {
    // u given v: MJ(:, a) = sum_b v_b M(:, a + ru b).
    MJ.setZero();
    for (int bb = 0; bb < rv; ++bb)
      MJ.leftCols(ru) += double(v[bb]) * M.middleCols(ru * bb, ru).cast<double>();
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(ru, ru);
    Eigen::VectorXd r = Eigen::VectorXd::Zero(ru);
    for (int bb = 0; bb < rv; ++bb) {
      A += double(v[bb]) * MJ.block(ru * bb, 0, ru, ru);
      r += double(v[bb]) * b.segment(ru * bb, ru).cast<double>();
    }
    A.diagonal().array() += 1e-9 * A.diagonal().mean();
    u = A.ldlt().solve(r).cast<float>();
    // v given u: MJ(:, b) = sum_a u_a M(:, a + ru b).
    for (int bb = 0; bb < rv; ++bb) MJ.col(bb) = M.middleCols(ru * bb, ru).cast<double>() * u.cast<double>();
    Eigen::MatrixXd Av(rv, rv);
    Eigen::VectorXd rvv(rv);
    for (int b2 = 0; b2 < rv; ++b2) {
      for (int bb = 0; bb < rv; ++bb) Av(b2, bb) = u.cast<double>().dot(MJ.block(ru * b2, bb, ru, 1).col(0));
      rvv[b2] = u.cast<double>().dot(b.segment(ru * b2, ru).cast<double>());
    }
    Av.diagonal().array() += 1e-9 * Av.diagonal().mean();
    v = Av.ldlt().solve(rvv).cast<float>();
  }
}

}  // namespace s2f::geom
