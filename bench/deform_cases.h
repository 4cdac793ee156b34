// Timings of the prefactored Laplacian deformation (targets: per edit
// under 1 ms on the full template, an ARAP round under 2 ms, region
// factorisation under 30 ms), shared
// by bench/deform_bench, bench/deform_peers and `sketch2face bench`.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "bench/json_figures.h"

namespace s2f::bench {

struct DeformBenchCase {
  Eigen::MatrixXd V;                 // #V by 3 mesh (template)
  Eigen::MatrixXi F;                 // #F by 3 triangles
  std::vector<int> handles;          // full-mesh handles (e.g. the 68 landmarks)
  std::vector<int> region;           // a typical region of interest
  std::vector<int> region_handles;   // its handles
  std::vector<Eigen::MatrixXd> edits, region_edits;  // handle targets per edit
};

// The standard case on template V, F: handles = `landmarks`, region = 4 cm
// geodesic disc around landmark 30 (nose tip) with a 0.6 cm handle disc,
// `n_edits` follow-up style edits (handles moved up to 0.3 cm in x and y).
bool deform_bench_case(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                       const std::vector<int>& landmarks, int n_edits, DeformBenchCase& c,
                       std::string& error);

struct DeformBenchResult {
  int n_vertices = 0, n_handles = 0, n_free = 0;
  size_t factor_nonzeros = 0;
  double factor_ms = 0;            // full mesh: system build + factorisation (L given)
  double factor_solve_ms = 0;      // full mesh: the 3-column triangular solves alone
  double eigen_solve_ms = 0;       // same right-hand sides through Eigen's SimplicialLDLT::solve
  double edit_ms = 0;              // full mesh: one edit (rhs + solve), median
  double edit_solves_ms = 0;       // the same through the factor solves (handle basis dropped)
  bool handle_basis = false;       // whether the full-mesh edits ran through the handle basis
  double edit_rot1_ms = 0, edit_rot3_ms = 0;  // with 1 and 3 ARAP rotation iterations
  double edit_rot1_2t_ms = 0;      // 1 iteration, its local step on 2 threads
  // 1 iteration, edits in a row as a session makes them (the figures above
  // alternate edit by edit with the previous rounds, which evict the caches).
  double edit_rot1_row_ms = 0;
  // The same with the previous rounds (LaplacianDeformData::arap_previous),
  // timed in turn with the current ones so both see the same load.
  double edit_rot1_prev_ms = 0, edit_rot3_prev_ms = 0;
  // Thread CPU time (medians) of the plain edit and of the edit with one
  // round, current and previous: less swayed by a shared machine's load.
  double edit_cpu_ms = 0, edit_rot1_cpu_ms = 0, edit_rot1_prev_cpu_ms = 0;
  // Where a round goes: the rotation fit of all rotation vertices (now and
  // before: arap_rotations_per_vertex), the solve (factor_solve_ms); the rest
  // is the rotated rows, A^T r and copies.
  double rotation_fit_ms = 0, rotation_fit_prev_ms = 0;
  // ARAP energy (arap_energy) of the first edit after 1 and 3 rounds, current
  // and previous rounds, and of the plain edit.
  double energy_rot0 = 0, energy_rot1 = 0, energy_rot3 = 0, energy_rot1_prev = 0, energy_rot3_prev = 0;
  double edits_total_ms = 0;       // all edits in a row, plain (wall clock)
  double edits_total_cpu_ms = 0;   // the same in this thread's CPU time (shared-machine noise)
  int n_edits = 0;
  int region_vertices = 0, region_handles = 0;
  double region_factor_ms = 0;     // median of 5 factorisations
  double region_edit_ms = 0, region_edit_rot1_ms = 0;
  double max_handle_error = 0;     // |U_h - target| over all edits (exactness check)
};

// Runs the case: `repeats` timed runs per figure (medians).
bool deform_bench_run(const DeformBenchCase& c, int repeats, DeformBenchResult& r, std::string& error);

// One JSON object with the fields of r (ms figures and the targets).
Json bench_deform_json(const DeformBenchResult& r);

// The same figures as a few human-readable lines (the `sketch2face bench` table).
std::string bench_deform_text(const DeformBenchResult& r);

// Loads the ICT template via ict_locate(ict_dir) and runs the standard case.
bool bench_deform(const std::string& ict_dir, int repeats, DeformBenchResult& r, std::string& error);

}  // namespace s2f::bench
