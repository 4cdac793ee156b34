// bench/deform_peers: our prefactored Laplacian deformation beside CHOLMOD's
// supernodal Cholesky (same system A^T A, same right-hand sides) and CGAL's
// Surface_mesh_deformation (its default: spokes-and-rims ARAP, cotangent
// weights, Eigen SparseLU) on the same mesh, handles, region and edits, all
// in one run. Bench only: the peers are never linked into the product.
//   deform_peers [--ict DIR] [--repeats N] [--json]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "geom/mesh/cotmatrix.h"
#include "bench/deform_cases.h"
#include "geom/deform/arap_polar.h"
#include "geom/face/ict_model.h"
#include "geom/deform/laplacian_deform.h"

#ifdef S2F_HAVE_CHOLMOD
#include <cholmod.h>
#endif
#ifdef S2F_HAVE_CGAL
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_deformation.h>
#endif

namespace {

double now_ms() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

struct Peer {
  bool ran = false;
  std::string note;
  double factor_ms = 0, edit_ms = 0, solve_ms = 0, edits_total_ms = 0;
  double region_factor_ms = 0, region_edit_ms = 0;
  double edit_rot1_ms = 0;  // CGAL: 2 iterations (one more local/global step)
  double max_diff = 0;      // CHOLMOD: |U - ours| (same system, should be ~0)
};

#ifdef S2F_HAVE_CHOLMOD
struct Cholmod {
  cholmod_common c;
  cholmod_factor* L = nullptr;
  Cholmod() {
    cholmod_start(&c);
    c.supernodal = CHOLMOD_SUPERNODAL;
  }
  ~Cholmod() {
    if (L) cholmod_free_factor(&L, &c);
    cholmod_finish(&c);
  }
};

// Factorises the data's A^T A with CHOLMOD, times edits like laplacian_deform_solve
// (plain, no rotations): rhs = -A^T A_h (t - base_h), x = base + solve(rhs).
bool run_cholmod(const s2f::geom::LaplacianDeformData& d, const s2f::bench::DeformBenchCase& c,
                 const std::vector<Eigen::MatrixXd>& edits, int repeats, double& factor_ms,
                 double& edit_ms, double& solve_ms, double& total_ms, double& max_diff,
                 std::string& note) {
  Eigen::SparseMatrix<double> AtA = d.A.transpose() * d.A;
  Eigen::SparseMatrix<double> lower = AtA.triangularView<Eigen::Lower>();
  lower.makeCompressed();
  const int n = int(lower.rows());
  cholmod_sparse As;
  std::memset(&As, 0, sizeof As);
  As.nrow = As.ncol = size_t(n);
  As.nzmax = size_t(lower.nonZeros());
  As.p = lower.outerIndexPtr();
  As.i = lower.innerIndexPtr();
  As.x = lower.valuePtr();
  As.stype = -1;
  As.itype = CHOLMOD_INT;
  As.xtype = CHOLMOD_REAL;
  As.dtype = CHOLMOD_DOUBLE;
  As.sorted = 1;
  As.packed = 1;
  Cholmod cm;
  const double t0 = now_ms();
  cm.L = cholmod_analyze(&As, &cm.c);
  if (!cm.L || !cholmod_factorize(&As, cm.L, &cm.c) || cm.c.status != CHOLMOD_OK) {
    note = "CHOLMOD factorisation failed";
    return false;
  }
  factor_ms = now_ms() - t0;
  const char* ord[] = {"natural", "given", "AMD", "METIS", "NESDIS", "COLAMD", "?"};
  const int sel = cm.c.selected >= 0 && cm.c.selected < 9 ? cm.c.method[cm.c.selected].ordering : 6;
  note = std::string("ordering ") + ord[std::min(sel, 6)] + ", " + std::to_string(long(cm.c.lnz)) +
         " factor nonzeros, " + (cm.L->is_super ? "supernodal" : "simplicial");
  Eigen::MatrixXd rhs(n, 3);
  cholmod_dense B;
  std::memset(&B, 0, sizeof B);
  B.nrow = size_t(n);
  B.ncol = 3;
  B.nzmax = size_t(n) * 3;
  B.d = size_t(n);
  B.x = rhs.data();
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  cholmod_dense *X = nullptr, *Y = nullptr, *E = nullptr;
  Eigen::MatrixXd U;
  auto edit = [&](const Eigen::MatrixXd& T) {
    Eigen::MatrixXd D(T.rows(), 3);
    for (Eigen::Index k = 0; k < T.rows(); ++k) D.row(k) = T.row(k) - c.V.row(d.handles[size_t(k)]);
    rhs.noalias() = -(d.A.transpose() * (d.A_h * D));
    cholmod_solve2(CHOLMOD_A, cm.L, &B, nullptr, &X, nullptr, &Y, &E, &cm.c);
    U = c.V;
    const double* x = static_cast<const double*>(X->x);
    for (int u = 0; u < n; ++u)
      for (int k = 0; k < 3; ++k) U(d.free_vertices[size_t(u)], k) += x[size_t(k) * size_t(n) + size_t(u)];
    for (Eigen::Index k = 0; k < T.rows(); ++k) U.row(d.handles[size_t(k)]) = T.row(k);
  };
  std::vector<double> ts;
  std::string error;
  Eigen::MatrixXd ours;
  for (int k = 0; k < repeats; ++k) {
    const Eigen::MatrixXd& T = edits[size_t(k) % edits.size()];
    const double t1 = now_ms();
    edit(T);
    ts.push_back(now_ms() - t1);
    if (k < 3 && s2f::geom::laplacian_deform_solve(d, c.V, T, 0, ours, error))
      max_diff = std::max(max_diff, (U - ours).cwiseAbs().maxCoeff());
  }
  edit_ms = median(ts);
  ts.clear();
  rhs.setRandom();
  for (int k = 0; k < repeats; ++k) {
    const double t1 = now_ms();
    cholmod_solve2(CHOLMOD_A, cm.L, &B, nullptr, &X, nullptr, &Y, &E, &cm.c);
    ts.push_back(now_ms() - t1);
  }
  solve_ms = median(ts);
  const double t2 = now_ms();
  for (const Eigen::MatrixXd& T : edits) edit(T);
  total_ms = now_ms() - t2;
  cholmod_free_dense(&X, &cm.c);
  cholmod_free_dense(&Y, &cm.c);
  cholmod_free_dense(&E, &cm.c);
  return true;
}
#endif

#ifdef S2F_HAVE_CGAL
using Kernel = CGAL::Simple_cartesian<double>;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Deformation = CGAL::Surface_mesh_deformation<Mesh>;

// CGAL on a copy of the mesh: preprocess() is its factorisation, deform(k, 0)
// k local/global iterations of its ARAP.
bool run_cgal(const s2f::bench::DeformBenchCase& c, const std::vector<int>& handles,
              const std::vector<int>& roi, const std::vector<Eigen::MatrixXd>& edits, int repeats,
              double& factor_ms, double& edit1_ms, double& edit2_ms, double* total_ms,
              std::string& note) {
  Mesh mesh;
  std::vector<Mesh::Vertex_index> vi;
  for (Eigen::Index v = 0; v < c.V.rows(); ++v)
    vi.push_back(mesh.add_vertex(Kernel::Point_3(c.V(v, 0), c.V(v, 1), c.V(v, 2))));
  int dropped = 0;
  for (Eigen::Index f = 0; f < c.F.rows(); ++f)
    if (mesh.add_face(vi[size_t(c.F(f, 0))], vi[size_t(c.F(f, 1))], vi[size_t(c.F(f, 2))]) ==
        Mesh::null_face())
      ++dropped;
  note = "SPOKES_AND_RIMS, cotangent weights, Eigen SparseLU";
  if (dropped) note += ", " + std::to_string(dropped) + " non-manifold faces dropped";
  Deformation def(mesh);
  if (roi.empty()) {
    def.insert_roi_vertices(mesh.vertices().begin(), mesh.vertices().end());
  } else {
    for (int v : roi) def.insert_roi_vertex(vi[size_t(v)]);
  }
  for (int h : handles) def.insert_control_vertex(vi[size_t(h)]);
  const double t0 = now_ms();
  if (!def.preprocess()) {
    note = "CGAL preprocess failed";
    return false;
  }
  factor_ms = now_ms() - t0;
  auto edit = [&](const Eigen::MatrixXd& T, unsigned iterations) {
    for (size_t k = 0; k < handles.size(); ++k)
      def.set_target_position(vi[size_t(handles[k])],
                              Kernel::Point_3(T(Eigen::Index(k), 0), T(Eigen::Index(k), 1), T(Eigen::Index(k), 2)));
    def.deform(iterations, 0.0);
  };
  for (unsigned it : {1u, 2u}) {
    std::vector<double> ts;
    for (int k = 0; k < repeats; ++k) {
      const double t1 = now_ms();
      edit(edits[size_t(k) % edits.size()], it);
      ts.push_back(now_ms() - t1);
    }
    (it == 1 ? edit1_ms : edit2_ms) = median(ts);
  }
  if (total_ms) {
    const double t2 = now_ms();
    for (const Eigen::MatrixXd& T : edits) edit(T, 1);
    *total_ms = now_ms() - t2;
  }
  return true;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  std::string ict;
  int repeats = 30;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json")) json = true;
    else if (!std::strcmp(argv[i], "--ict") && i + 1 < argc) ict = argv[++i];
    else if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "usage: deform_peers [--ict DIR] [--repeats N] [--json]\n");
      return 2;
    }
  }
  if (repeats < 1) {
    std::fprintf(stderr, "deform_peers: --repeats must be at least 1\n");
    return 2;
  }
  std::string dir, error;
  s2f::geom::IctModel m;
  if (!s2f::geom::ict_locate(ict, dir, error) || !s2f::geom::ict_load(dir, m, error)) {
    std::fprintf(stderr, "deform_peers: %s\n", error.c_str());
    return 1;
  }
  const Eigen::MatrixXd V = s2f::geom::ict_synthesize(m, Eigen::VectorXd::Zero(m.n_identity),
                                                Eigen::VectorXd::Zero(m.n_expression));
  s2f::bench::DeformBenchCase c;
  s2f::bench::DeformBenchResult ours;
  if (!s2f::bench::deform_bench_case(V, s2f::geom::ict_template_faces(m), m.landmarks68, 100, c, error) ||
      !s2f::bench::deform_bench_run(c, repeats, ours, error)) {
    std::fprintf(stderr, "deform_peers: %s\n", error.c_str());
    return 1;
  }
  Peer chol, cgal;
#ifdef S2F_HAVE_CHOLMOD
  {
    const Eigen::SparseMatrix<double> L = s2f::geom::cotmatrix(c.V, c.F);
    s2f::geom::LaplacianDeformData full, region;
    double dummy_solve = 0, dummy_total = 0, dummy_diff = 0;
    std::string note2;
    if (s2f::geom::laplacian_deform_precompute(L, c.handles, {}, full, error) &&
        s2f::geom::laplacian_deform_precompute(L, c.region_handles, c.region, region, error)) {
      chol.ran = run_cholmod(full, c, c.edits, repeats, chol.factor_ms, chol.edit_ms, chol.solve_ms,
                             chol.edits_total_ms, chol.max_diff, chol.note) &&
                 run_cholmod(region, c, c.region_edits, repeats, chol.region_factor_ms,
                             chol.region_edit_ms, dummy_solve, dummy_total, dummy_diff, note2);
    } else {
      chol.note = error;
    }
  }
#else
  chol.note = "not built (bench/setup_deform.sh installs libsuitesparse-dev)";
#endif
#ifdef S2F_HAVE_CGAL
  {
    double dummy = 0;
    std::string note2;
    cgal.ran = run_cgal(c, c.handles, {}, c.edits, repeats, cgal.factor_ms, cgal.edit_ms,
                        cgal.edit_rot1_ms, &cgal.edits_total_ms, cgal.note) &&
               run_cgal(c, c.region_handles, c.region, c.region_edits, repeats,
                        cgal.region_factor_ms, cgal.region_edit_ms, dummy, nullptr, note2);
  }
#else
  cgal.note = "not built (bench/setup_deform.sh installs libcgal-dev)";
#endif
  if (json) {
    using s2f::bench::fixed;
    const s2f::bench::Json j = {
        {"ours", s2f::bench::bench_deform_json(ours)},
        {"cholmod",
         {{"ran", chol.ran}, {"factor_ms", fixed(chol.factor_ms, 3)}, {"edit_ms", fixed(chol.edit_ms, 4)},
          {"solve_ms", fixed(chol.solve_ms, 4)}, {"edits_total_ms", fixed(chol.edits_total_ms, 3)},
          {"region_factor_ms", fixed(chol.region_factor_ms, 3)}, {"region_edit_ms", fixed(chol.region_edit_ms, 4)},
          {"max_diff_cm", s2f::bench::sig(chol.max_diff, 3)}, {"note", chol.note}}},
        {"cgal",
         {{"ran", cgal.ran}, {"factor_ms", fixed(cgal.factor_ms, 3)}, {"edit_1iter_ms", fixed(cgal.edit_ms, 4)},
          {"edit_2iter_ms", fixed(cgal.edit_rot1_ms, 4)}, {"edits_total_ms", fixed(cgal.edits_total_ms, 3)},
          {"region_factor_ms", fixed(cgal.region_factor_ms, 3)},
          {"region_edit_1iter_ms", fixed(cgal.region_edit_ms, 4)}, {"note", cgal.note}}}};
    std::printf("%s\n", s2f::bench::json_line(j).c_str());
    return 0;
  }
  auto ratio = [](double peer, double us) { return us > 0 && peer > 0 ? peer / us : 0.0; };
  std::printf("ICT template: %d vertices, %d landmark handles; region %d vertices, %d handles; "
              "median of %d\n\n", ours.n_vertices, ours.n_handles, ours.region_vertices,
              ours.region_handles, repeats);
  std::printf("%-34s %10s %10s %10s %8s %8s\n", "figure (ms)", "ours", "CHOLMOD", "CGAL",
              "CHOL/us", "CGAL/us");
  auto row = [&](const char* name, double us, double ch, double cg) {
    std::printf("%-34s %10.3f %10.3f %10.3f %7.2fx %7.2fx\n", name, us, ch, cg, ratio(ch, us),
                ratio(cg, us));
  };
  row("full: factorisation", ours.factor_ms, chol.factor_ms, cgal.factor_ms);
  row("full: per edit (1 solve)", ours.edit_ms, chol.edit_ms, cgal.edit_ms);
  row("full: per edit through the solves", ours.edit_solves_ms, chol.edit_ms, cgal.edit_ms);
  row("full: per edit, 1 rotation step", ours.edit_rot1_ms, 0, cgal.edit_rot1_ms);
  row("full: 1 rotation step, in a row", ours.edit_rot1_row_ms, 0, cgal.edit_rot1_ms);
  row("full: 1 rotation step, 2 threads", ours.edit_rot1_2t_ms, 0, cgal.edit_rot1_ms);
  row("full: edit + 1 ARAP round vs deform(1)", ours.edit_rot1_ms, 0, cgal.edit_ms);
  row("full: the same, previous rounds", ours.edit_rot1_prev_ms, 0, cgal.edit_ms);
  row("full: 3-column solve alone", ours.factor_solve_ms, chol.solve_ms, 0);
  row("full: 100 edits in a row", ours.edits_total_ms, chol.edits_total_ms, cgal.edits_total_ms);
  row("region: factorisation", ours.region_factor_ms, chol.region_factor_ms, cgal.region_factor_ms);
  row("region: per edit (1 solve)", ours.region_edit_ms, chol.region_edit_ms, cgal.region_edit_ms);
  std::printf("\nours: solve kernel %s, factor %zu nonzeros (AMD, relaxed supernodes); per edit %s; "
              "an ARAP round %.3f ms (rotation step minus per edit; %.3f ms in a row; previous rounds %.3f ms, rotation "
              "fit %.3f against %.3f ms, polar kernel %s); Eigen's own 3-column solve on "
              "the factor %.3f ms; 100 edits %.2f ms CPU time\n",
              s2f::geom::laplacian_deform_kernel(), ours.factor_nonzeros,
              ours.handle_basis ? "through the handle basis" : "through the factor solves",
              ours.edit_rot1_ms - ours.edit_ms, ours.edit_rot1_row_ms - ours.edit_ms, ours.edit_rot1_prev_ms - ours.edit_ms,
              ours.rotation_fit_ms, ours.rotation_fit_prev_ms, s2f::geom::arap_polar_kernel(),
              ours.eigen_solve_ms, ours.edits_total_cpu_ms);
  std::printf("CHOLMOD: %s; |U - ours| %.2g cm\n", chol.note.c_str(), chol.max_diff);
  std::printf("CGAL: %s; its per edit is deform(1 iteration) = 1 solve + rotation fit, "
              "the rotation row deform(2)\n", cgal.note.c_str());
  return 0;
}
