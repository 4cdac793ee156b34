#include "geom/deform/laplacian_deform.h"

#include "base/cpu_features.h"
#include "base/thread_pool.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>

#include "geom/deform/arap_rotations.h"
#include "geom/deform/arap_rows.h"
#include "geom/mesh/cotmatrix.h"
#include "base/timer.h"

namespace s2f::geom {

namespace {

using RowMat3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

bool all_finite(const Eigen::MatrixXd& M) { return M.allFinite(); }

// Groups the columns of the unit lower factor Lf (#U by #U, CSC, rows sorted)
// into relaxed supernodes: column j+1 joins j's supernode when it is j's
// parent in the elimination tree (j's first off-diagonal row is j+1), so j's
// pattern below the block is contained in j+1's; the few entries that are
// zero in j are stored as explicit zeros (at most ~1/4 of the block).
void build_supernodes(const Eigen::SparseMatrix<double>& Lf, LaplacianDeformData& d) {
  const int n = int(Lf.cols());
  const int* outer = Lf.outerIndexPtr();
  const int* inner = Lf.innerIndexPtr();
  const double* val = Lf.valuePtr();
  const int* nnz = Lf.innerNonZeroPtr();  // null when compressed
  auto end = [&](int j) { return nnz ? outer[j] + nnz[j] : outer[j + 1]; };
  auto begin = [&](int j) {
    int p = outer[j];
    while (p < end(j) && inner[p] <= j) ++p;  // skip a stored diagonal
    return p;
  };
  auto count = [&](int j) { return end(j) - begin(j); };
  d.sn_col.assign(1, 0);
  d.sn_row_ptr.assign(1, 0);
  d.sn_val_ptr.assign(1, 0);
  d.sn_rows.clear();
  d.sn_val.clear();
  d.factor_nonzeros = size_t(Lf.nonZeros());
  std::vector<int> pos(size_t(n), -1);
  constexpr int kMaxWidth = 96;
  int j0 = 0;
  while (j0 < n) {
    int w = 1;
    size_t real = size_t(count(j0));
    while (j0 + w < n && w < kMaxWidth) {
      const int j = j0 + w - 1;
      if (count(j) == 0 || inner[begin(j)] != j + 1) break;
      // Block size if j+1 joins: w+1 columns over j+1's pattern plus the triangle.
      const size_t wn = size_t(w) + 1, k = size_t(count(j + 1));
      const size_t stored = wn * (wn - 1) / 2 + k * wn;
      const size_t real_n = real + size_t(count(j + 1));
      if (stored > real_n + real_n / 2) break;
      real = real_n;
      ++w;
    }
    const int last = j0 + w - 1;
    const int k = count(last);
    for (int p = begin(last); p < end(last); ++p) {
      pos[size_t(inner[p])] = int(d.sn_rows.size()) - d.sn_row_ptr.back();
      d.sn_rows.push_back(inner[p]);
    }
    const size_t base = d.sn_val.size();
    const size_t tri = size_t(w) * size_t(w - 1) / 2;
    d.sn_val.resize(base + tri + size_t(k) * size_t(w), 0.0);
    for (int t = 0; t < w; ++t) {
      const size_t col = base + size_t(t) * size_t(w) - size_t(t) * size_t(t + 1) / 2;
      for (int p = begin(j0 + t); p < end(j0 + t); ++p) {
        const int r = inner[p];
        if (r < j0 + w) d.sn_val[col + size_t(r - (j0 + t) - 1)] = val[p];
        else d.sn_val[base + tri + size_t(pos[size_t(r)]) * size_t(w) + size_t(t)] = val[p];
      }
    }
    j0 += w;
    d.sn_col.push_back(j0);
    d.sn_row_ptr.push_back(int(d.sn_rows.size()));
    d.sn_val_ptr.push_back(d.sn_val.size());
  }
}

// H = -(A^T A)^{-1} A^T A_h into d.handle_basis, three handle columns per
// pass through the factor solve (the same kernel as the edits).
void build_handle_basis(LaplacianDeformData& d) {
  const int nu = int(d.free_vertices.size()), nh = int(d.handles.size());
  constexpr int kB = kHandleBasisBlock;
  const int nb = (nu + kB - 1) / kB;
  d.handle_basis.assign(size_t(nb) * size_t(nh) * kB, 0.0);
  const Eigen::SparseMatrix<double> B = d.A.transpose() * d.A_h;  // #U by #H, column k's pull
  RowMat3 x(nu, 3);
  for (int k0 = 0; k0 < nh; k0 += 3) {
    x.setZero();
    const int kn = std::min(3, nh - k0);
    for (int c = 0; c < kn; ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(B, k0 + c); it; ++it) x(it.row(), c) = -it.value();
    laplacian_deform_factor_solve(d, x.data());
    for (int u = 0; u < nu; ++u) {
      double* blk = d.handle_basis.data() + size_t(u / kB) * size_t(nh) * kB + size_t(u % kB);
      for (int c = 0; c < kn; ++c) blk[size_t(k0 + c) * kB] = x(u, c);
    }
  }
}

// Whether streaming H (#U x #H values per coordinate) beats the forward and
// backward solves (every stored factor value twice, with scattered rows).
bool handle_basis_pays(const LaplacianDeformData& d) {
  const double h = double(d.free_vertices.size()) * double(d.handles.size());
  return h <= 2.0 * double(d.sn_val.size());
}

}  // namespace

bool laplacian_deform_precompute(const Eigen::MatrixXd& V_ref, const Eigen::MatrixXi& F,
                                 const std::vector<int>& handles, const std::vector<int>& region_in,
                                 LaplacianDeformData& out, std::string& error) {
  const int n = int(V_ref.rows());
  if (n == 0 || V_ref.cols() != 3 || F.cols() != 3 || F.rows() == 0) {
    error = "laplacian_deform_precompute: need #V by 3 vertices and #F by 3 triangles";
    return false;
  }
  if (!all_finite(V_ref)) {
    error = "laplacian_deform_precompute: reference vertices contain NaN or inf";
    return false;
  }
  if (F.minCoeff() < 0 || F.maxCoeff() >= n) {
    error = "laplacian_deform_precompute: a triangle refers to a vertex outside the mesh";
    return false;
  }
  return laplacian_deform_precompute(cotmatrix(V_ref, F), handles, region_in, out, error);
}

bool laplacian_deform_precompute(const Eigen::SparseMatrix<double>& L,
                                 const std::vector<int>& handles, const std::vector<int>& region_in,
                                 LaplacianDeformData& out, std::string& error) {
  const Timer t0;
  const int n = int(L.rows());
  if (n == 0 || L.cols() != n) {
    error = "laplacian_deform_precompute: the Laplacian must be square and non-empty";
    return false;
  }
  if (handles.empty()) {
    error = "laplacian_deform_precompute: no handle vertices";
    return false;
  }
  std::vector<char> in_region(size_t(n), region_in.empty() ? 1 : 0);
  for (int v : region_in) {
    if (v < 0 || v >= n) {
      error = "laplacian_deform_precompute: region vertex " + std::to_string(v) +
              " is outside the mesh (" + std::to_string(n) + " vertices)";
      return false;
    }
    in_region[size_t(v)] = 1;
  }
  std::vector<int> handle_slot(size_t(n), -1);
  for (size_t k = 0; k < handles.size(); ++k) {
    const int h = handles[k];
    if (h < 0 || h >= n) {
      error = "laplacian_deform_precompute: handle vertex " + std::to_string(h) +
              " is outside the mesh (" + std::to_string(n) + " vertices)";
      return false;
    }
    if (handle_slot[size_t(h)] >= 0) {
      error = "laplacian_deform_precompute: handle vertex " + std::to_string(h) + " given twice";
      return false;
    }
    if (!in_region[size_t(h)]) {
      error = "laplacian_deform_precompute: handle vertex " + std::to_string(h) +
              " is outside the region of interest";
      return false;
    }
    handle_slot[size_t(h)] = int(k);
  }

  LaplacianDeformData d;
  d.n_vertices = n;
  d.handles = handles;
  d.L = L;
  d.slot = Eigen::VectorXi::Constant(n, -1);
  for (int v = 0; v < n; ++v) {
    if (!in_region[size_t(v)]) continue;
    d.region.push_back(v);
    if (handle_slot[size_t(v)] < 0) {
      d.slot[v] = int(d.free_vertices.size());
      d.free_vertices.push_back(v);
    }
  }
  const int nu = int(d.free_vertices.size());

  // Rows: every vertex whose Laplacian row involves a free vertex (the region
  // and its one-ring), so the transition to the fixed part stays smooth too.
  std::vector<int> row_slot(size_t(n), -1);
  for (int u : d.free_vertices)
    for (Eigen::SparseMatrix<double>::InnerIterator it(d.L, u); it; ++it) row_slot[size_t(it.row())] = 0;
  for (int v = 0; v < n; ++v)
    if (row_slot[size_t(v)] == 0) {
      row_slot[size_t(v)] = int(d.rows.size());
      d.rows.push_back(v);
    }
  // Rotations are fitted on the rows and the handles (their details rotate too).
  std::vector<char> rot(size_t(n), 0);
  for (int v : d.rows) rot[size_t(v)] = 1;
  for (int h : handles) rot[size_t(h)] = 1;
  for (int v = 0; v < n; ++v)
    if (rot[size_t(v)]) d.rot_vertices.push_back(v);
  // The rows' other neighbours keep R = I (the fixed part does not turn).
  for (int v : d.rows)
    for (Eigen::SparseMatrix<double>::InnerIterator it(d.L, v); it; ++it)
      if (!rot[size_t(it.row())]) {
        rot[size_t(it.row())] = 2;
        d.rot_fixed.push_back(int(it.row()));
      }
  std::sort(d.rot_fixed.begin(), d.rot_fixed.end());

  // Each connected part of the free vertices must touch a known vertex
  // (a handle or a fixed one), otherwise it could float anywhere.
  {
    std::vector<char> seen(size_t(n), 0);
    std::vector<int> stack;
    for (int s : d.free_vertices) {
      if (seen[size_t(s)]) continue;
      bool anchored = false;
      int count = 0;
      stack.assign(1, s);
      seen[size_t(s)] = 1;
      while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        ++count;
        for (Eigen::SparseMatrix<double>::InnerIterator it(d.L, v); it; ++it) {
          const int w = int(it.row());
          if (w == v || it.value() == 0) continue;
          if (d.slot[w] < 0) {
            anchored = true;
          } else if (!seen[size_t(w)]) {
            seen[size_t(w)] = 1;
            stack.push_back(w);
          }
        }
      }
      if (!anchored) {
        error = "laplacian_deform_precompute: a part of the region (" + std::to_string(count) +
                " vertices, e.g. vertex " + std::to_string(s) +
                ") touches no handle and no fixed vertex, so its position is undetermined";
        return false;
      }
    }
  }

  // A = L(rows, free), A_h = L(rows, handles).
  {
    std::vector<Eigen::Triplet<double>> ta, th;
    for (int c = 0; c < n; ++c) {
      const int su = d.slot[c], sh = handle_slot[size_t(c)];
      if (su < 0 && sh < 0) continue;
      for (Eigen::SparseMatrix<double>::InnerIterator it(d.L, c); it; ++it) {
        const int r = row_slot[size_t(it.row())];
        if (r < 0) continue;
        if (su >= 0) ta.emplace_back(r, su, it.value());
        else th.emplace_back(r, sh, it.value());
      }
    }
    d.A.resize(int(d.rows.size()), nu);
    d.A.setFromTriplets(ta.begin(), ta.end());
    d.A_h.resize(int(d.rows.size()), int(handles.size()));
    d.A_h.setFromTriplets(th.begin(), th.end());
  }

  if (nu > 0) {
    const Eigen::SparseMatrix<double> AtA = (d.A.transpose() * d.A).pruned();
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(AtA);
    if (ldlt.info() != Eigen::Success) {
      error = "laplacian_deform_precompute: factorisation failed (singular system)";
      return false;
    }
    const Eigen::VectorXd D = ldlt.vectorD();
    const double dmax = D.cwiseAbs().maxCoeff();
    if (!(D.minCoeff() > 1e-13 * dmax)) {
      error = "laplacian_deform_precompute: the system is singular or badly conditioned "
              "(degenerate region or triangles)";
      return false;
    }
    d.d.assign(D.data(), D.data() + nu);
    const auto& P = ldlt.permutationP().indices();
    d.perm.assign(P.data(), P.data() + nu);
    build_supernodes(ldlt.matrixL().nestedExpression(), d);
    if (handle_basis_pays(d)) build_handle_basis(d);
  }
  d.factor_ms =
      t0.ms();
  out = std::move(d);
  return true;
}

#if defined(__x86_64__) && defined(__GNUC__)
void laplacian_deform_solve4_avx2(const LaplacianDeformData& d, double* Y);  // _avx2.cpp
void laplacian_deform_basis_avx2(const LaplacianDeformData& d, const double* dh, double* xyz);
#define S2F_DEFORM_SOLVE4 laplacian_deform_solve4_avx2
#define S2F_DEFORM_BASIS laplacian_deform_basis_avx2
#elif defined(__aarch64__)
void laplacian_deform_solve4_neon(const LaplacianDeformData& d, double* Y);  // _neon.cpp
void laplacian_deform_basis_neon(const LaplacianDeformData& d, const double* dh, double* xyz);
#define S2F_DEFORM_SOLVE4 laplacian_deform_solve4_neon
#define S2F_DEFORM_BASIS laplacian_deform_basis_neon
#endif

namespace {

// Baseline build of xyz = H dh: per block, 3 x kHandleBasisBlock sums over
// the handles in order (the SIMD builds keep the same order per lane).
void basis_baseline(const LaplacianDeformData& d, const double* dh, double* xyz) {
  constexpr int kB = kHandleBasisBlock;
  const int nu = int(d.free_vertices.size()), nh = int(d.handles.size());
  const double* m = d.handle_basis.data();
  for (int u0 = 0; u0 < nu; u0 += kB) {
    double acc[3][kB] = {};
    for (int k = 0; k < nh; ++k, m += kB)
      for (int c = 0; c < 3; ++c)
        for (int t = 0; t < kB; ++t) acc[c][t] += m[t] * dh[3 * k + c];
    for (int t = 0; t < kB && u0 + t < nu; ++t)
      for (int c = 0; c < 3; ++c) xyz[3 * size_t(u0 + t) + size_t(c)] = acc[c][t];
  }
}

// Baseline (portable) build: rows of 3 doubles, scalar multiply-adds.
void solve3_baseline(const LaplacianDeformData& d, double* Y) {
  const int n = int(d.d.size());
  const int ns = int(d.sn_col.size()) - 1;
  for (int s = 0; s < ns; ++s) {
    const int j0 = d.sn_col[size_t(s)], w = d.sn_col[size_t(s) + 1] - j0;
    const int* rows = d.sn_rows.data() + d.sn_row_ptr[size_t(s)];
    const int k = d.sn_row_ptr[size_t(s) + 1] - d.sn_row_ptr[size_t(s)];
    const double* tri = d.sn_val.data() + d.sn_val_ptr[size_t(s)];
    const double* B = tri + size_t(w) * size_t(w - 1) / 2;
    double* y0 = Y + 3 * size_t(j0);
    for (int t = 0; t < w; ++t) {
      const double a = y0[3 * t], b = y0[3 * t + 1], c = y0[3 * t + 2];
      for (int t2 = t + 1; t2 < w; ++t2, ++tri) {
        y0[3 * t2] -= *tri * a;
        y0[3 * t2 + 1] -= *tri * b;
        y0[3 * t2 + 2] -= *tri * c;
      }
    }
    for (int r = 0; r < k; ++r, B += w) {
      double a = 0, b = 0, c = 0;
      for (int t = 0; t < w; ++t) {
        a += B[t] * y0[3 * t];
        b += B[t] * y0[3 * t + 1];
        c += B[t] * y0[3 * t + 2];
      }
      double* yr = Y + 3 * size_t(rows[r]);
      yr[0] -= a;
      yr[1] -= b;
      yr[2] -= c;
    }
  }
  for (int j = 0; j < n; ++j) {
    const double inv = 1.0 / d.d[size_t(j)];
    Y[3 * j] *= inv;
    Y[3 * j + 1] *= inv;
    Y[3 * j + 2] *= inv;
  }
  std::vector<double> acc;
  for (int s = ns - 1; s >= 0; --s) {
    const int j0 = d.sn_col[size_t(s)], w = d.sn_col[size_t(s) + 1] - j0;
    const int* rows = d.sn_rows.data() + d.sn_row_ptr[size_t(s)];
    const int k = d.sn_row_ptr[size_t(s) + 1] - d.sn_row_ptr[size_t(s)];
    const double* tri = d.sn_val.data() + d.sn_val_ptr[size_t(s)];
    const double* B = tri + size_t(w) * size_t(w - 1) / 2;
    double* y0 = Y + 3 * size_t(j0);
    acc.assign(size_t(w) * 3, 0.0);
    double* A = acc.data();
    for (int r = 0; r < k; ++r, B += w) {
      const double* yr = Y + 3 * size_t(rows[r]);
      const double a = yr[0], b = yr[1], c = yr[2];
      for (int t = 0; t < w; ++t) {
        A[3 * t] += B[t] * a;
        A[3 * t + 1] += B[t] * b;
        A[3 * t + 2] += B[t] * c;
      }
    }
    for (int i = 0; i < 3 * w; ++i) y0[i] -= A[i];
    // Triangle: column t's packed entries start at t*w - t(t+1)/2.
    for (int t = w - 1; t >= 0; --t) {
      const double* col = tri + size_t(t) * size_t(w) - size_t(t) * size_t(t + 1) / 2;
      double a = y0[3 * t], b = y0[3 * t + 1], c = y0[3 * t + 2];
      for (int t2 = t + 1; t2 < w; ++t2) {
        const double v = col[t2 - t - 1];
        a -= v * y0[3 * t2];
        b -= v * y0[3 * t2 + 1];
        c -= v * y0[3 * t2 + 2];
      }
      y0[3 * t] = a;
      y0[3 * t + 1] = b;
      y0[3 * t + 2] = c;
    }
  }
}

// The 4-wide build where this architecture has one: AVX2 + FMA where the CPU
// has both and S2F_ISA allows it, NEON on aarch64 unless S2F_ISA=scalar.
bool use_solve4() {
#if defined(__x86_64__) && defined(__GNUC__)
  return simd_level() == SimdLevel::avx2 || simd_level() == SimdLevel::avx512;
#elif defined(__aarch64__)
  return simd_level() == SimdLevel::neon;
#else
  return false;
#endif
}

}  // namespace

const char* laplacian_deform_kernel() {
#if defined(__aarch64__)
  return use_solve4() ? "neon" : "baseline";
#else
  return use_solve4() ? "avx2+fma" : "baseline";
#endif
}

namespace {

// y (#U rows of m = 3 or 4 doubles, already permuted) <- the solves.
void solve_permuted(const LaplacianDeformData& d, double* y, size_t m) {
#if defined(S2F_DEFORM_SOLVE4)
  if (m == 4) return S2F_DEFORM_SOLVE4(d, y);
#endif
  (void)m;
  solve3_baseline(d, y);
}

}  // namespace

void laplacian_deform_factor_solve(const LaplacianDeformData& d, double* x, bool baseline) {
  const int n = int(d.d.size());
  if (n == 0) return;
  // y = P x (rows of 3, or 4 padded for the SIMD build), the solves, then x = P^T y.
  const size_t m = use_solve4() && !baseline ? 4 : 3;
  std::vector<double> y(size_t(n) * m, 0.0);
  for (int i = 0; i < n; ++i) {
    const size_t p = size_t(d.perm[size_t(i)]);
    for (size_t c = 0; c < 3; ++c) y[p * m + c] = x[size_t(i) * 3 + c];
  }
  solve_permuted(d, y.data(), m);
  for (int i = 0; i < n; ++i) {
    const size_t p = size_t(d.perm[size_t(i)]);
    for (size_t c = 0; c < 3; ++c) x[size_t(i) * 3 + c] = y[p * m + c];
  }
}

namespace {

// y = P A^T r for free vertices u0..u1-1: column dot products written
// straight into the solve's permuted rows of m doubles.
void rhs_permuted(const LaplacianDeformData& d, const double* r, int u0, int u1, size_t m,
                  double* y) {
  const int* outer = d.A.outerIndexPtr();
  const int* inner = d.A.innerIndexPtr();
  const double* val = d.A.valuePtr();
  const int* nnz = d.A.innerNonZeroPtr();
  for (int u = u0; u < u1; ++u) {
    double a = 0, b = 0, c = 0;
    const int end = nnz ? outer[u] + nnz[u] : outer[u + 1];
    for (int p = outer[u]; p < end; ++p) {
      const double* rq = r + 3 * size_t(inner[p]);
      a += val[p] * rq[0];
      b += val[p] * rq[1];
      c += val[p] * rq[2];
    }
    double* yu = y + size_t(d.perm[size_t(u)]) * m;
    yu[0] = a, yu[1] = b, yu[2] = c;
  }
}

// The previous local step, kept for the bench's old-against-new figures
// (LaplacianDeformData::arap_previous): detail sums once, Eigen 3 by 3
// products per neighbour, per-vertex rotations.
RowMat3 detail_sums(const LaplacianDeformData& d, const RowMat3& P3) {
  const int nq = int(d.rows.size());
  RowMat3 g(nq, 3);
  for (int q = 0; q < nq; ++q) {
    const int i = d.rows[size_t(q)];
    double a = 0, b = 0, c = 0;
    for (Eigen::SparseMatrix<double>::InnerIterator it(d.L, i); it; ++it) {
      const int j = int(it.row());
      if (j == i) continue;
      a += it.value() * (P3(j, 0) - P3(i, 0));
      b += it.value() * (P3(j, 1) - P3(i, 1));
      c += it.value() * (P3(j, 2) - P3(i, 2));
    }
    g.row(q) << a, b, c;
  }
  return g;
}

void rotated_rows_previous(const LaplacianDeformData& d, const RowMat3& P3, const RowMat3& g,
                           const std::vector<Eigen::Matrix3d>& R, const RowMat3& r0, int q0, int q1,
                           RowMat3& r) {
  for (int q = q0; q < q1; ++q) {
    const int i = d.rows[size_t(q)];
    Eigen::Vector3d acc = Eigen::Vector3d::Zero();
    for (Eigen::SparseMatrix<double>::InnerIterator it(d.L, i); it; ++it) {
      const int j = int(it.row());
      if (j == i) continue;
      const Eigen::Vector3d e(it.value() * (P3(j, 0) - P3(i, 0)), it.value() * (P3(j, 1) - P3(i, 1)),
                              it.value() * (P3(j, 2) - P3(i, 2)));
      acc.noalias() += R[size_t(j)] * e;
    }
    const Eigen::Vector3d gi = g.row(q).transpose();
    r.row(q) = r0.row(q) + (0.5 * (R[size_t(i)] * gi + acc) - gi).transpose();
  }
}

// rhs = A^T r (column dot products), then rhs <- (A^T A)^{-1} rhs.
void rhs_and_solve(const LaplacianDeformData& d, const RowMat3& r, RowMat3& rhs) {
  const int nu = int(d.free_vertices.size());
  for (int u = 0; u < nu; ++u) {
    double a = 0, b = 0, c = 0;
    for (Eigen::SparseMatrix<double>::InnerIterator it(d.A, u); it; ++it) {
      const double* rq = r.data() + 3 * it.row();
      a += it.value() * rq[0];
      b += it.value() * rq[1];
      c += it.value() * rq[2];
    }
    rhs(u, 0) = a;
    rhs(u, 1) = b;
    rhs(u, 2) = c;
  }
  laplacian_deform_factor_solve(d, rhs.data());
}

}  // namespace

namespace {

int round_threads(const LaplacianDeformData& d) { return std::max(1, std::min(d.threads, 64)); }

// `rounds` ARAP rounds on X (the plain solve's result), in place: rotations
// of base -> X, the rotated rows, A^T r into the solve's permuted rows, the
// solve, X from them. Each step on fixed shares (thread t: the t-th), every
// vertex, row and column computed whole by one thread.
void arap_rounds(const LaplacianDeformData& d, const Eigen::MatrixXd& base, const RowMat3& r0,
                 int rounds, Eigen::MatrixXd& X) {
  const int nu = int(d.free_vertices.size()), nq = int(d.rows.size());
  const int nr = int(d.rot_vertices.size()), nt = round_threads(d);
  const size_t nv = size_t(d.n_vertices), m = use_solve4() ? 4 : 3;
  // Buffers kept per calling thread and only grown: fresh megabytes per edit
  // cost more in page faults than a round's arithmetic. Every entry read is
  // written first in this call, so nothing carries over between calls.
  struct Scratch {
    std::vector<double> P3, X3, R9, r, y;
  };
  thread_local Scratch sc;
  for (std::vector<double>* v : {&sc.P3, &sc.X3}) v->resize(std::max(v->size(), 3 * nv));
  sc.R9.resize(std::max(sc.R9.size(), 9 * nv));
  sc.r.resize(std::max(sc.r.size(), 3 * size_t(nq)));
  sc.y.resize(std::max(sc.y.size(), m * size_t(nu)));
  double *P3 = sc.P3.data(), *X3 = sc.X3.data(), *R9 = sc.R9.data(), *r = sc.r.data(), *y = sc.y.data();
  for (size_t v = 0; v < nv; ++v)
    for (size_t c = 0; c < 3; ++c) {
      P3[3 * v + c] = base(Eigen::Index(v), Eigen::Index(c));
      X3[3 * v + c] = X(Eigen::Index(v), Eigen::Index(c));
    }
  // Rotations, column-major, 9 per vertex: written for rot_vertices by the
  // fit and for rot_fixed (R = I) here, the only ones the rows read.
  for (int v : d.rot_fixed)
    for (int e = 0; e < 9; ++e) R9[9 * size_t(v) + size_t(e)] = e % 4 == 0 ? 1.0 : 0.0;
  if (m == 4)  // the padding lane of the solve's rows: finite, never read back
    for (int u = 0; u < nu; ++u) y[4 * size_t(u) + 3] = 0.0;
  auto share = [nt](int n, int t) { return int(int64_t(n) * t / nt); };
  for (int round = 0; round < rounds; ++round) {
    run_threads(nt, [&](int t) {
      const int a = share(nr, t), b = share(nr, t + 1);
      arap_rotations(d.L, P3, X3, d.rot_vertices.data() + a, b - a, R9);
    });
    run_threads(nt, [&](int t) {
      arap_rotated_rows(d.L, d.rows.data(), share(nq, t), share(nq, t + 1), P3, R9, r0.data(), r);
    });
    run_threads(nt, [&](int t) { rhs_permuted(d, r, share(nu, t), share(nu, t + 1), m, y); });
    solve_permuted(d, y, m);
    for (int u = 0; u < nu; ++u) {
      const size_t v = size_t(d.free_vertices[size_t(u)]);
      const double* yu = y + size_t(d.perm[size_t(u)]) * m;
      for (size_t c = 0; c < 3; ++c) X3[3 * v + c] = P3[3 * v + c] + yu[c];
    }
  }
  for (int u = 0; u < nu; ++u) {
    const Eigen::Index v = d.free_vertices[size_t(u)];
    for (int c = 0; c < 3; ++c) X(v, c) = X3[3 * size_t(v) + size_t(c)];
  }
}

// The rounds as they were before arap_rounds (LaplacianDeformData::arap_previous).
void arap_rounds_previous(const LaplacianDeformData& d, const Eigen::MatrixXd& base,
                          const RowMat3& r0, int rounds, Eigen::MatrixXd& X) {
  const int nu = int(d.free_vertices.size()), nq = int(d.rows.size());
  const int nr = int(d.rot_vertices.size()), nt = round_threads(d);
  std::vector<Eigen::Matrix3d> R(size_t(d.n_vertices), Eigen::Matrix3d::Identity());
  const RowMat3 P3 = base;
  RowMat3 X3 = X, r(nq, 3), rhs(nu, 3);
  const RowMat3 g = detail_sums(d, P3);
  for (int round = 0; round < rounds; ++round) {
    run_threads(nt, [&](int t) {
      const int a = int(int64_t(nr) * t / nt), b = int(int64_t(nr) * (t + 1) / nt);
      arap_rotations_per_vertex(d.L, P3.data(), X3.data(), d.rot_vertices.data() + a, b - a, R);
    });
    run_threads(nt, [&](int t) {
      rotated_rows_previous(d, P3, g, R, r0, int(int64_t(nq) * t / nt), int(int64_t(nq) * (t + 1) / nt), r);
    });
    rhs_and_solve(d, r, rhs);
    for (int u = 0; u < nu; ++u) {
      const int v = d.free_vertices[size_t(u)];
      X.row(v) = base.row(v) + rhs.row(u);
    }
    for (int u = 0; u < nu; ++u) X3.row(d.free_vertices[size_t(u)]) = X.row(d.free_vertices[size_t(u)]);
  }
}

}  // namespace

void laplacian_deform_basis_apply(const LaplacianDeformData& d, const double* dh, double* xyz,
                                  bool baseline) {
#if defined(S2F_DEFORM_BASIS)
  if (use_solve4() && !baseline) return S2F_DEFORM_BASIS(d, dh, xyz);
#endif
  basis_baseline(d, dh, xyz);
}

bool laplacian_deform_solve(const LaplacianDeformData& d, const Eigen::MatrixXd& base,
                            const Eigen::MatrixXd& targets, int rotation_iterations,
                            Eigen::MatrixXd& U, std::string& error) {
  const int nh = int(d.handles.size()), nu = int(d.free_vertices.size());
  const int nq = int(d.rows.size());
  if (d.n_vertices == 0) {
    error = "laplacian_deform_solve: not precomputed";
    return false;
  }
  if (base.rows() != d.n_vertices || base.cols() != 3) {
    error = "laplacian_deform_solve: mesh has " + std::to_string(base.rows()) +
            " vertices, the deformation was set up for " + std::to_string(d.n_vertices);
    return false;
  }
  if (targets.rows() != nh || targets.cols() != 3) {
    error = "laplacian_deform_solve: got " + std::to_string(targets.rows()) + " targets for " +
            std::to_string(nh) + " handles";
    return false;
  }
  if (!targets.allFinite()) {
    error = "laplacian_deform_solve: a handle target is NaN or infinite";
    return false;
  }
  if (!base.allFinite()) {
    error = "laplacian_deform_solve: the mesh contains NaN or inf";
    return false;
  }
  if (rotation_iterations < 0 || rotation_iterations > 100) {
    error = "laplacian_deform_solve: rotation_iterations must be in 0..100";
    return false;
  }

  // Handle displacements and their pull on the rows: r = -A_h (t - base_h).
  RowMat3 dh(nh, 3);
  for (int k = 0; k < nh; ++k) dh.row(k) = targets.row(k) - base.row(d.handles[size_t(k)]);
  RowMat3 r0 = RowMat3::Zero(nq, 3);
  for (int k = 0; k < nh; ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(d.A_h, k); it; ++it)
      r0.row(it.row()) -= it.value() * dh.row(k);

  Eigen::MatrixXd X = base;  // written to U only at the end
  for (int k = 0; k < nh; ++k) X.row(d.handles[size_t(k)]) = targets.row(k);
  // Unchanged targets: base itself has zero energy, return it bit for bit.
  if (nu == 0 || dh.cwiseAbs().maxCoeff() == 0) {
    U = std::move(X);
    return true;
  }

  RowMat3 rhs(nu, 3);
  if (!d.handle_basis.empty()) laplacian_deform_basis_apply(d, dh.data(), rhs.data());
  else rhs_and_solve(d, r0, rhs);
  for (int u = 0; u < nu; ++u) {
    const int v = d.free_vertices[size_t(u)];
    X.row(v) = base.row(v) + rhs.row(u);
  }
  if (rotation_iterations > 0) {
    if (d.arap_previous) arap_rounds_previous(d, base, r0, rotation_iterations, X);
    else arap_rounds(d, base, r0, rotation_iterations, X);
  }
  if (!X.allFinite()) {
    error = "laplacian_deform_solve: the solve produced NaN (degenerate system)";
    return false;
  }
  U = std::move(X);
  return true;
}

}  // namespace s2f::geom
