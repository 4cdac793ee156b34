// Building the face model folder (`sketch2face db build`): the database,
// the bilinear model with its committed modes and fingerprint, the
// interpolated faces and the shape-code model (paper 4.1, 4.3).
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/face_model.h"
#include "geom/face/face_database.h"
#include "geom/sketch/shape_code.h"

namespace s2f::engine {

struct BuildOptions {
  std::string ict_dir;     // --ict (empty: ICT_FACEKIT_DIR, then ../shared/ict-facekit)
  std::string model_dir;   // output folder
  std::string modes_path;  // committed mode matrices (weights/face_modes.txt)
  std::string check_path;  // committed core fingerprint (weights/face_core_check.txt)
  std::string handles_path;      // committed curve handles (weights/curve_handles.txt)
  std::string shape_modes_path;  // committed shape-code modes (weights/shape_modes.txt)
  bool recompute_modes = false;  // run the N-mode SVD and (re)write modes_path
  int r_id = 50, r_ex = 16;
  // Rank of the factored core the run time makes faces with (face_factor.bin):
  // 128 of the 800 keeps it within 0.01 mm on average of the exact core, at a
  // sixth of its bytes (db.json reports the measured error).
  int factor_rank = 128;
  int threads = 2;
  geom::FaceDatabaseSpec spec;
};

constexpr int kFactorErrorSamples = 300;

struct BuildReport {
  long n_meshes = 0, n_interpolated = 0;
  int n_rows = 0, n_expressions = 0, r_id = 0, r_ex = 0;
  double seconds_total = 0, seconds_meshes = 0, seconds_svd = 0, seconds_core = 0, seconds_shape = 0;
  double mean_error_mm = 0, p95_error_mm = 0, max_error_mm = 0;
  bool modes_recomputed = false;
  double core_check_error = -1;  // largest relative difference to the committed fingerprint
  int factor_rank = 0;           // factored core: rank, mean and largest vertex error (mm) over
  double factor_mean_error_mm = 0, factor_max_error_mm = 0;  // kFactorErrorSamples database faces
};

// A fingerprint of a core (its norm and 64 entries at fixed places), written
// when the modes are recomputed so a rebuild can be checked against it.
bool write_core_check(const std::string& path, const Eigen::MatrixXf& core, std::string& error);
// Largest relative difference (to the core's largest entry) between `core` and
// the fingerprint at `path`; false when the file is missing or malformed.
bool compare_core_check(const std::string& path, const Eigen::MatrixXf& core, double& rel_error,
                        std::string& error);

// Builds the database, the bilinear model and its error figures into
// options.model_dir. Progress lines go to `progress` (may be empty).
bool db_build(const BuildOptions& options, BuildReport& report, std::string& error,
                      const geom::Progress& progress = {});

// Only <model_dir>/linear_model.bin (ICT's linear face space on the template),
// from the ICT data in ict_dir (empty: ict_locate): what a model folder built
// before it existed lacks, in seconds instead of a rebuild.
bool db_build_linear(const std::string& ict_dir, const std::string& model_dir, std::string& error);

// Per-vertex error (mm, ICT cm x 10) of the truncated model over the database:
// mean, 95th percentile and max over all vertices of all meshes.
void bilinear_model_error(const geom::BilinearModel& model, const geom::FaceDatabase& db, double& mean_mm,
                          double& p95_mm, double& max_mm);

// The 2D shape-code model over `db` (paper 4.3), its modes committed like the
// face model's: options.recompute_modes runs the N-mode SVD and rewrites
// options.shape_modes_path, else the modes are read from it and only the core
// is rebuilt. Writes options.model_dir/shape_model.bin; `shape`, when given,
// receives the model. F: #F by 3 template triangles.
bool db_build_shape_model(const BuildOptions& options, const geom::FaceDatabase& db, const Eigen::MatrixXi& F,
                       std::string& error, geom::ShapeModel* shape = nullptr);

// The interpolated faces' codes: U (#faces by r_id) and W (#faces by r_ex), each
// blended between two database meshes' mode rows (face_database_interpolations).
void interpolated_codes(const geom::BilinearModel& model, const std::vector<geom::InterpolatedFace>& faces,
                        Eigen::MatrixXf& U, Eigen::MatrixXf& W);
bool write_interpolated(const std::string& path, const Eigen::MatrixXf& U, const Eigen::MatrixXf& W,
                        std::string& error);
bool read_interpolated(const std::string& path, Eigen::MatrixXf& U, Eigen::MatrixXf& W,
                       std::string& error);

// <model>/meshes.pack's checksum, streamed: run once before db_read_mesh
// (which reads one mesh in place and cannot tell a damaged pack).
bool db_check_pack(const std::string& model_dir, std::string& error);
// One database mesh (#V by 3) straight from <model>/meshes.pack, without
// reading the rest. row = identity * levels + level.
bool db_read_mesh(const std::string& model_dir, int identity, int expression, int level,
                    Eigen::MatrixXd& V, std::string& error);

// `sketch2face render --shape-model`: the shape-code model rebuilt from the
// model folder's meshes.pack with its modes recomputed (options.model_dir is
// the output folder, `model_dir` the folder read).
struct ShapeModelReport {
  long coordinates = 0;
  int r_id = 0, r_ex = 0;
  double seconds = 0;
};
bool db_rebuild_shape_model(const std::string& model_dir, const BuildOptions& options, ShapeModelReport& report,
                            std::string& error);

}  // namespace s2f::engine
