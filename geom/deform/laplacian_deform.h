// Laplacian handle deformation (Sorkine et al. 2004) with a fixed, prefactored
// system, for follow-up sketching (paper 5.1) and local refinement (5.2).
//
//   min_x  sum_{i in rows} | (L x)_i - delta_i |^2
//   s.t.   x_h = target_h       for handle vertices h        (hard constraints)
//          x_o = base_o         for vertices o outside the region (fixed)
//
// L is the cotangent Laplacian of a reference mesh (the template), so the
// system A^T A = L_{rows,U}^T L_{rows,U} over the free vertices U depends only
// on the reference, the handle set and the region: it is factorised once in
// laplacian_deform_precompute, and every edit is a new right-hand side with
// x, y and z solved together (one factor, 3 columns in one pass).
// delta = L base are the Laplacian coordinates of the mesh being edited
// (`base`, e.g. the network's face), so its details survive. Plain Laplacian
// editing does not rotate them; `rotation_iterations` = k > 0 adds k
// as-rigid-as-possible local/global rounds that reuse the same factor: fit
// per-vertex rotations R_i of base -> current result (arap_rotations), replace
// delta_i by sum_j w_ij (R_i + R_j)/2 (p_j - p_i), solve again. So details
// turn with the surface instead of shearing (k + 1 solves per edit).
#pragma once
#include <Eigen/Core>
#include <Eigen/Sparse>
#include <string>
#include <vector>

namespace s2f::geom {

// Free vertices per block of LaplacianDeformData::handle_basis.
constexpr int kHandleBasisBlock = 8;

struct LaplacianDeformData {
  int n_vertices = 0;               // #V of the meshes this data applies to
  std::vector<int> handles;         // #H handle vertex ids, in the order of the targets
  std::vector<int> region;          // #R region vertex ids, ascending (handles included)
  std::vector<int> free_vertices;   // #U region vertices that are not handles, ascending
  std::vector<int> rows;            // #Q vertices whose Laplacian rows enter the energy
  std::vector<int> rot_vertices;    // vertices whose rotation is fitted (region + ring)
  std::vector<int> rot_fixed;       // the rows' other neighbours, ascending: R = I there
  Eigen::VectorXi slot;             // #V: index into free_vertices, or -1 if fixed
  Eigen::SparseMatrix<double> L;    // #V by #V cotangent Laplacian of the reference
  Eigen::SparseMatrix<double> A;    // #Q by #U: L restricted to rows and free columns
  Eigen::SparseMatrix<double> A_h;  // #Q by #H: L restricted to rows and handle columns
  // A^T A = P^T Lf D Lf^T P (Eigen's SimplicialLDLT, AMD ordering), regrouped
  // into supernodes (runs of columns sharing one row pattern) stored densely,
  // so the 3-column solves stream contiguous blocks instead of scattering
  // every entry: supernode s covers factor columns sn_col[s]..sn_col[s+1]-1.
  std::vector<int> perm;            // #U: row i of P b is b[perm[i]]
  std::vector<double> d;            // #U diagonal D
  std::vector<int> sn_col;          // #S+1 first column of each supernode
  std::vector<int> sn_row_ptr;      // #S+1 offsets into sn_rows
  std::vector<int> sn_rows;         // rows below each supernode's diagonal block
  std::vector<size_t> sn_val_ptr;   // #S+1 offsets into sn_val
  // Per supernode of width w with k rows below: the strictly lower w by w
  // triangle packed by columns (w(w-1)/2), then the k by w block row-major.
  std::vector<double> sn_val;
  // Threads of the rotation rounds' local step and rotated rows (each vertex
  // and row computed whole by one thread in fixed shares, so any count gives
  // the same bits); the solves stay on the caller.
  int threads = 1;
  // Runs the rounds as they were before the lane-wise rotation fit (one
  // vertex at a time, closest_rotation_fast, Eigen products per neighbour,
  // copies per round): kept so the bench times old and new in one run.
  bool arap_previous = false;
  size_t factor_nonzeros = 0;       // strictly lower entries of Lf
  // A plain edit (no rotation rounds) moves the free vertices by H dh, dh the
  // #H by 3 handle displacements and H = -(A^T A)^{-1} A^T A_h (#U by #H) the
  // handles' influence, so where few handles make H smaller than the factor,
  // precompute keeps H and an edit streams it once instead of running two
  // triangular solves. Empty when the solves are cheaper (many handles).
  // Layout: ceil(#U / kHandleBasisBlock) blocks of kHandleBasisBlock free
  // vertices (the last padded with zeros); inside a block, handle k's
  // kHandleBasisBlock values are contiguous, handles in order.
  std::vector<double> handle_basis;
  double factor_ms = 0;             // time spent factorising (for the bench)
};

// Builds and factorises the system for `handles` inside `region` on the
// reference mesh V_ref (#V by 3), F (#F by 3). An empty `region` means the
// whole mesh. Refuses (false + `error`) out-of-range or NaN input, no handles,
// handles outside the region, duplicate handles, and an unsolvable system
// (a part of the region touching no handle and no fixed vertex); `data` is
// left untouched then.
bool laplacian_deform_precompute(const Eigen::MatrixXd& V_ref, const Eigen::MatrixXi& F,
                                 const std::vector<int>& handles, const std::vector<int>& region,
                                 LaplacianDeformData& data, std::string& error);

// The same with the reference Laplacian L (#V by #V, cotmatrix(V_ref, F))
// computed once by the caller: the path for repeated region selections, which
// then cost only the region's factorisation.
bool laplacian_deform_precompute(const Eigen::SparseMatrix<double>& L,
                                 const std::vector<int>& handles, const std::vector<int>& region,
                                 LaplacianDeformData& data, std::string& error);

// Deforms `base` (#V by 3, the mesh whose details and outside vertices are
// kept) so handle k lands on targets.row(k) (#H by 3). Writes U (#V by 3) only
// on success; refuses NaN/inf targets or wrong sizes. Targets equal to the
// base handle positions give U == base exactly.
bool laplacian_deform_solve(const LaplacianDeformData& data, const Eigen::MatrixXd& base,
                            const Eigen::MatrixXd& targets, int rotation_iterations,
                            Eigen::MatrixXd& U, std::string& error);

// In-place x <- (A^T A)^{-1} x for a #U by 3 row-major right-hand side, all
// three columns in one pass over the factor. `baseline` forces the scalar
// build (tests compare both). Exposed for the bench and tests.
void laplacian_deform_factor_solve(const LaplacianDeformData& data, double* xyz,
                                   bool baseline = false);

// xyz (#U by 3 row-major) <- H dh for dh the #H by 3 row-major handle
// displacements, through data.handle_basis (which must not be empty); one
// pass over H. `baseline` forces the scalar build. Exposed for tests.
void laplacian_deform_basis_apply(const LaplacianDeformData& data, const double* dh, double* xyz,
                                  bool baseline = false);

// Which build of the solve runs here: "avx2+fma" (x86-64), "neon" (aarch64)
// or "baseline" (the latter also when S2F_ISA=scalar, to test the scalar path).
const char* laplacian_deform_kernel();

}  // namespace s2f::geom
