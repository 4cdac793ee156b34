// The face database of the paper (4.1): 150 identities x 25 expressions x 4
// exaggeration levels = 15,000 meshes on the template (11,248 vertices), plus
// 10,000 extra faces by random u-v interpolation of random pairs.
// Tensor "identity" rows: row = identity * n_levels + level (600 rows).
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "geom/face/exaggerate.h"
#include "geom/face/ict_model.h"

namespace s2f::geom {

struct FaceDatabaseSpec {
  uint64_t seed = 20170730;                           // identity weights ~ N(0, 1)
  int n_identities = 150;
  std::vector<double> exaggeration = {1.0, 1.15, 1.3, 1.45};  // level 1 is the original
  int n_interpolated = 10000;
};

struct FaceDatabase {
  FaceDatabaseSpec spec;
  int n_rows = 0;          // identities * levels (600)
  int n_expressions = 0;   // 25
  long n_coords = 0;       // 3 * 11248
  std::vector<float> vertices;  // [row][expression][n_coords], see TensorView
  Eigen::MatrixXd identity_weights;  // n_identities by 100 ICT identity weights

  const float* mesh(int row, int expression) const {
    return vertices.data() + (long(row) * n_expressions + expression) * n_coords;
  }
  int row(int identity, int level) const { return identity * int(spec.exaggeration.size()) + level; }
  long n_meshes() const { return long(n_rows) * n_expressions; }
};

// One interpolated face: u, v blended between database meshes a and b.
struct InterpolatedFace {
  int row_a, expr_a, row_b, expr_b;
  float t_id, t_ex;  // u = (1 - t_id) u_a + t_id u_b; v likewise with t_ex
};

using Progress = std::function<void(const char* stage, double fraction)>;

// The database's meshes of one identity and expression (ICT weights), one per
// exaggeration level of `spec` (level 0 as synthesised, then Sela's
// exaggeration by each factor): level l's 3 * kTemplateVertices floats (xyz
// interleaved) go to out(l). `ex`: face_sample_exaggeration's system.
void face_database_levels(const IctModel& ict, const ExaggerateData& ex, const FaceDatabaseSpec& spec,
                          const Eigen::VectorXd& identity, const Eigen::VectorXd& expression,
                          const std::function<float*(int level)>& out);

// Builds all meshes of the database (deterministic for the spec).
bool face_database_build(const IctModel& ict, const FaceDatabaseSpec& spec, FaceDatabase& db,
                         std::string& error, const Progress& progress = {}, int threads = 2);

// Draws the interpolated faces (deterministic for the spec's seed).
std::vector<InterpolatedFace> face_database_interpolations(const FaceDatabase& db);

// Mesh pack: the database's vertices in one file (header, float32 data, checksum),
// refused with a message when truncated or inconsistent.
bool write_mesh_pack(const std::string& path, const FaceDatabase& db, std::string& error);
bool read_mesh_pack(const std::string& path, FaceDatabase& db, std::string& error);
// The pack's settings and sizes only (db.vertices left empty); checks the file size.
bool read_mesh_pack_header(const std::string& path, FaceDatabase& db, std::string& error);
// The whole pack's checksum, streamed (no 2 GB held): what a reader of single
// entries runs once before them, so a damaged pack is not read as faces.
bool check_mesh_pack(const std::string& path, std::string& error);
// One mesh (#V by 3) of the pack, read in place (no checksum over the whole file).
bool read_mesh_pack_entry(const std::string& path, int row, int expression, Eigen::MatrixXd& V,
                         std::string& error);

}  // namespace s2f::geom
