#include "bench/deform_cases.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>

#include "geom/mesh/cotmatrix.h"
#include "geom/face/ict_model.h"
#include "geom/deform/arap_polar.h"
#include "geom/deform/arap_rotations.h"
#include "geom/deform/laplacian_deform.h"
#include "geom/deform/region.h"

namespace s2f::bench {

namespace {

double now_ms() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double cpu_ms() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

std::vector<Eigen::MatrixXd> make_edits(const Eigen::MatrixXd& V, const std::vector<int>& h, int n,
                                        unsigned seed) {
  std::vector<Eigen::MatrixXd> edits;
  // A cheap LCG keeps the edits reproducible without depending on geom/rng's API.
  unsigned state = seed;
  auto uniform = [&]() {
    state = state * 1664525u + 1013904223u;
    return double(state >> 8) / double(1u << 24) * 2 - 1;
  };
  for (int e = 0; e < n; ++e) {
    Eigen::MatrixXd T(Eigen::Index(h.size()), 3);
    for (size_t k = 0; k < h.size(); ++k) {
      T.row(Eigen::Index(k)) = V.row(h[k]);
      T(Eigen::Index(k), 0) += 0.3 * uniform();
      T(Eigen::Index(k), 1) += 0.3 * uniform();
    }
    edits.push_back(std::move(T));
  }
  return edits;
}

}  // namespace

bool deform_bench_case(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                       const std::vector<int>& landmarks, int n_edits, DeformBenchCase& c,
                       std::string& error) {
  if (landmarks.size() < 31) {
    error = "deform_bench_case: need the 68 landmarks";
    return false;
  }
  c.V = V;
  c.F = F;
  c.handles = landmarks;
  if (!geom::region_around(V, F, {landmarks[30]}, 4.0, c.region, error)) return false;
  if (!geom::region_around(V, F, {landmarks[30]}, 0.6, c.region_handles, error)) return false;
  c.edits = make_edits(V, c.handles, n_edits, 1);
  c.region_edits = make_edits(V, c.region_handles, n_edits, 2);
  return true;
}

bool deform_bench_run(const DeformBenchCase& c, int repeats, DeformBenchResult& r, std::string& error) {
  if (c.edits.empty() || c.region_edits.empty() || repeats < 1) {
    error = "deform_bench_run: no edits to time";
    return false;
  }
  const Eigen::SparseMatrix<double> L = geom::cotmatrix(c.V, c.F);
  geom::LaplacianDeformData full, region;
  std::vector<double> t;
  for (int k = 0; k < std::max(1, repeats / 4); ++k) {
    if (!geom::laplacian_deform_precompute(L, c.handles, {}, full, error)) return false;
    t.push_back(full.factor_ms);
  }
  r = DeformBenchResult{};
  r.factor_ms = median(t);
  r.n_vertices = int(c.V.rows());
  r.n_handles = int(c.handles.size());
  r.n_free = int(full.free_vertices.size());
  r.factor_nonzeros = full.factor_nonzeros;

  Eigen::MatrixXd U;
  auto time_edits = [&](const geom::LaplacianDeformData& d, const std::vector<Eigen::MatrixXd>& edits,
                        int iters, double& out, double* cpu_out = nullptr) {
    std::vector<double> ts, cs;
    for (int k = 0; k < repeats; ++k) {
      const Eigen::MatrixXd& T = edits[size_t(k) % edits.size()];
      const double t0 = now_ms(), c0 = cpu_ms();
      if (!geom::laplacian_deform_solve(d, c.V, T, iters, U, error)) return false;
      ts.push_back(now_ms() - t0);
      cs.push_back(cpu_ms() - c0);
      for (size_t h = 0; h < d.handles.size(); ++h)
        r.max_handle_error = std::max(r.max_handle_error, (U.row(d.handles[h]) - T.row(Eigen::Index(h))).norm());
    }
    out = median(ts);
    if (cpu_out) *cpu_out = median(cs);
    return true;
  };
  if (!time_edits(full, c.edits, 0, r.edit_ms, &r.edit_cpu_ms)) return false;
  r.handle_basis = !full.handle_basis.empty();
  {
    geom::LaplacianDeformData solves = full;  // many handles' path: the factor solves
    solves.handle_basis.clear();
    if (!time_edits(solves, c.edits, 0, r.edit_solves_ms)) return false;
  }
  {
    // Current and previous rounds alternated edit by edit (the same load).
    geom::LaplacianDeformData prev = full;
    prev.arap_previous = true;
    for (int iters : {1, 3}) {
      std::vector<double> now, before, now_cpu, before_cpu;
      for (int k = 0; k < repeats; ++k) {
        const Eigen::MatrixXd& T = c.edits[size_t(k) % c.edits.size()];
        for (const geom::LaplacianDeformData* d : {&full, &prev}) {
          const double t0 = now_ms(), c0 = cpu_ms();
          if (!geom::laplacian_deform_solve(*d, c.V, T, iters, U, error)) return false;
          (d == &full ? now : before).push_back(now_ms() - t0);
          (d == &full ? now_cpu : before_cpu).push_back(cpu_ms() - c0);
        }
      }
      (iters == 1 ? r.edit_rot1_ms : r.edit_rot3_ms) = median(now);
      (iters == 1 ? r.edit_rot1_prev_ms : r.edit_rot3_prev_ms) = median(before);
      if (iters == 1) r.edit_rot1_cpu_ms = median(now_cpu), r.edit_rot1_prev_cpu_ms = median(before_cpu);
    }
    const Eigen::MatrixXd& T = c.edits.front();
    double* energy[] = {&r.energy_rot0, &r.energy_rot1, &r.energy_rot3};
    int slot = 0;
    for (int iters : {0, 1, 3}) {
      if (!geom::laplacian_deform_solve(full, c.V, T, iters, U, error)) return false;
      *energy[slot++] = geom::arap_energy(L, c.V, U);
      if (iters == 0) continue;
      if (!geom::laplacian_deform_solve(prev, c.V, T, iters, U, error)) return false;
      (iters == 1 ? r.energy_rot1_prev : r.energy_rot3_prev) = geom::arap_energy(L, c.V, U);
    }
    // The rotation fit alone, on the plain edit's result, both builds in turn.
    if (!geom::laplacian_deform_solve(full, c.V, T, 0, U, error)) return false;
    using RowMat3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
    const RowMat3 P3 = c.V, X3 = U;
    const std::vector<int>& vs = full.rot_vertices;
    std::vector<double> R9(9 * size_t(c.V.rows()));
    std::vector<Eigen::Matrix3d> R(size_t(c.V.rows()));
    std::vector<double> now, before;
    for (int k = 0; k < repeats; ++k) {
      double t0 = now_ms();
      geom::arap_rotations(L, P3.data(), X3.data(), vs.data(), int(vs.size()), R9.data());
      now.push_back(now_ms() - t0);
      t0 = now_ms();
      geom::arap_rotations_per_vertex(L, P3.data(), X3.data(), vs.data(), int(vs.size()), R);
      before.push_back(now_ms() - t0);
    }
    r.rotation_fit_ms = median(now);
    r.rotation_fit_prev_ms = median(before);
  }
  if (!time_edits(full, c.edits, 1, r.edit_rot1_row_ms)) return false;
  {
    geom::LaplacianDeformData two = full;
    two.threads = 2;
    if (!time_edits(two, c.edits, 1, r.edit_rot1_2t_ms)) return false;
  }
  {
    const double t0 = now_ms(), c0 = cpu_ms();
    for (const Eigen::MatrixXd& T : c.edits)
      if (!geom::laplacian_deform_solve(full, c.V, T, 0, U, error)) return false;
    r.edits_total_ms = now_ms() - t0;
    r.edits_total_cpu_ms = cpu_ms() - c0;
    r.n_edits = int(c.edits.size());
  }
  {
    // The triangular solves alone, ours against Eigen's on the same factor.
    const int nu = r.n_free;
    Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> b =
        Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>::Random(nu, 3);
    std::vector<double> ts;
    for (int k = 0; k < repeats; ++k) {
      auto x = b;
      const double t0 = now_ms();
      geom::laplacian_deform_factor_solve(full, x.data());
      ts.push_back(now_ms() - t0);
    }
    r.factor_solve_ms = median(ts);
    const Eigen::SparseMatrix<double> AtA = full.A.transpose() * full.A;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(AtA);
    const Eigen::MatrixXd B = b;
    Eigen::MatrixXd X;
    ts.clear();
    for (int k = 0; k < repeats; ++k) {
      const double t0 = now_ms();
      X = ldlt.solve(B);
      ts.push_back(now_ms() - t0);
    }
    r.eigen_solve_ms = median(ts);
  }
  t.clear();
  for (int k = 0; k < 5; ++k) {
    if (!geom::laplacian_deform_precompute(L, c.region_handles, c.region, region, error)) return false;
    t.push_back(region.factor_ms);
  }
  r.region_factor_ms = median(t);
  r.region_vertices = int(c.region.size());
  r.region_handles = int(c.region_handles.size());
  if (!time_edits(region, c.region_edits, 0, r.region_edit_ms)) return false;
  if (!time_edits(region, c.region_edits, 1, r.region_edit_rot1_ms)) return false;
  return true;
}

Json bench_deform_json(const DeformBenchResult& r) {
  const double round = r.edit_rot1_ms - r.edit_ms;
  return {{"kernel", geom::laplacian_deform_kernel()}, {"vertices", r.n_vertices}, {"handles", r.n_handles},
          {"free", r.n_free}, {"factor_nonzeros", r.factor_nonzeros}, {"factor_ms", fixed(r.factor_ms, 3)},
          {"edit_ms", fixed(r.edit_ms, 4)}, {"edit_solves_ms", fixed(r.edit_solves_ms, 4)},
          {"handle_basis", r.handle_basis}, {"edit_rot1_ms", fixed(r.edit_rot1_ms, 4)},
          {"edit_rot3_ms", fixed(r.edit_rot3_ms, 4)}, {"edit_rot1_2threads_ms", fixed(r.edit_rot1_2t_ms, 4)},
          {"edit_rot1_in_a_row_ms", fixed(r.edit_rot1_row_ms, 4)}, {"round_in_a_row_ms", fixed(r.edit_rot1_row_ms - r.edit_ms, 4)},
          {"factor_solve_ms", fixed(r.factor_solve_ms, 4)}, {"eigen_solve_ms", fixed(r.eigen_solve_ms, 4)},
          {"edits", r.n_edits}, {"edits_total_ms", fixed(r.edits_total_ms, 3)},
          {"edits_total_cpu_ms", fixed(r.edits_total_cpu_ms, 3)}, {"region_vertices", r.region_vertices},
          {"region_handles", r.region_handles}, {"region_factor_ms", fixed(r.region_factor_ms, 3)},
          {"region_edit_ms", fixed(r.region_edit_ms, 4)}, {"region_edit_rot1_ms", fixed(r.region_edit_rot1_ms, 4)},
          {"max_handle_error_cm", sig(r.max_handle_error, 3)}, {"polar_kernel", geom::arap_polar_kernel()},
          {"edit_rot1_previous_ms", fixed(r.edit_rot1_prev_ms, 4)},
          {"edit_rot3_previous_ms", fixed(r.edit_rot3_prev_ms, 4)}, {"rotation_fit_ms", fixed(r.rotation_fit_ms, 4)},
          {"rotation_fit_previous_ms", fixed(r.rotation_fit_prev_ms, 4)}, {"arap_energy_rot0", sig(r.energy_rot0, 9)},
          {"arap_energy_rot1", sig(r.energy_rot1, 9)}, {"arap_energy_rot3", sig(r.energy_rot3, 9)},
          {"arap_energy_rot1_previous", sig(r.energy_rot1_prev, 9)},
          {"arap_energy_rot3_previous", sig(r.energy_rot3_prev, 9)}, {"round_ms", fixed(round, 4)},
          {"target_round_ms", 2}, {"round_ok", round < 2}, {"edit_cpu_ms", fixed(r.edit_cpu_ms, 4)},
          {"edit_rot1_cpu_ms", fixed(r.edit_rot1_cpu_ms, 4)},
          {"edit_rot1_previous_cpu_ms", fixed(r.edit_rot1_prev_cpu_ms, 4)}, {"target_edit_ms", 1},
          {"target_region_factor_ms", 30}, {"edit_ok", r.edit_ms < 1}, {"region_factor_ok", r.region_factor_ms < 30}};
}

std::string bench_deform_text(const DeformBenchResult& r) {
  std::string out;
  char line[256];
  auto add = [&](const char* fmt, auto... v) {
    std::snprintf(line, sizeof line, fmt, v...);
    out += line;
  };
  add("deform (solve kernel %s): full mesh %d vertices, %d handles, factor %zu nonzeros\n",
      geom::laplacian_deform_kernel(), r.n_vertices, r.n_handles, r.factor_nonzeros);
  add("  factorisation              %8.2f ms\n", r.factor_ms);
  add("  edit                       %8.3f ms   target < 1 ms (%s)\n", r.edit_ms,
      r.handle_basis ? "handle basis" : "factor solves");
  add("  edit through the solves    %8.3f ms   (the path of many handles)\n", r.edit_solves_ms);
  add("  edit + 1 ARAP iteration    %8.3f ms   (the round %.3f ms, target < 2 ms)\n", r.edit_rot1_ms,
      r.edit_rot1_ms - r.edit_ms);
  add("  edit + 1, edits in a row   %8.3f ms   (the round %.3f ms; above: alternating with the previous rounds)\n",
      r.edit_rot1_row_ms, r.edit_rot1_row_ms - r.edit_ms);
  add("  edit + 1, on 2 threads     %8.3f ms   (the round %.3f ms, edits in a row)\n", r.edit_rot1_2t_ms,
      r.edit_rot1_2t_ms - r.edit_ms);
  add("  edit + 3 ARAP iterations   %8.3f ms\n", r.edit_rot3_ms);
  add("  previous rounds: + 1       %8.3f ms   (the round %.3f ms), + 3 %.3f ms\n", r.edit_rot1_prev_ms,
      r.edit_rot1_prev_ms - r.edit_ms, r.edit_rot3_prev_ms);
  add("  thread CPU time: edit %.3f, + 1 round %.3f (the round %.3f), previous %.3f (the round %.3f) ms\n",
      r.edit_cpu_ms, r.edit_rot1_cpu_ms, r.edit_rot1_cpu_ms - r.edit_cpu_ms, r.edit_rot1_prev_cpu_ms,
      r.edit_rot1_prev_cpu_ms - r.edit_cpu_ms);
  add("  rotation fit (%s)      %8.3f ms   (previous, per vertex: %.3f ms)\n", geom::arap_polar_kernel(),
      r.rotation_fit_ms, r.rotation_fit_prev_ms);
  add("  ARAP energy, 1st edit: plain %.6g, 1 round %.9g (previous %.9g), 3 rounds %.9g (previous %.9g)\n",
      r.energy_rot0, r.energy_rot1, r.energy_rot1_prev, r.energy_rot3, r.energy_rot3_prev);
  add("  3-column solve, ours       %8.3f ms\n", r.factor_solve_ms);
  add("  3-column solve, Eigen      %8.3f ms   (same factor, SimplicialLDLT::solve)\n",
      r.eigen_solve_ms);
  add("  %d edits in a row         %8.2f ms   (%.2f ms CPU time)\n", r.n_edits, r.edits_total_ms,
      r.edits_total_cpu_ms);
  add("  region %d vertices, %d handles:\n", r.region_vertices, r.region_handles);
  add("  factorisation              %8.2f ms   target < 30 ms\n", r.region_factor_ms);
  add("  edit                       %8.3f ms\n", r.region_edit_ms);
  add("  edit + 1 ARAP iteration    %8.3f ms\n", r.region_edit_rot1_ms);
  add("  max handle error %.2g cm; peers: bench/deform_peers\n", r.max_handle_error);
  return out;
}

bool bench_deform(const std::string& ict_dir, int repeats, DeformBenchResult& r, std::string& error) {
  std::string dir;
  if (!geom::ict_locate(ict_dir, dir, error)) return false;
  geom::IctModel m;
  if (!geom::ict_load(dir, m, error)) return false;
  const Eigen::MatrixXd V =
      geom::ict_synthesize(m, Eigen::VectorXd::Zero(m.n_identity), Eigen::VectorXd::Zero(m.n_expression));
  DeformBenchCase c;
  if (!deform_bench_case(V, geom::ict_template_faces(m), m.landmarks68, 100, c, error)) return false;
  return deform_bench_run(c, repeats, r, error);
}

}  // namespace s2f::bench
