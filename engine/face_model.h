// The built face model: what `sketch2face db build` writes to the model folder
// and every other command loads.
//   <model>/face_model.bin   bilinear model (modes + core C, 33,744 x 50 x 16)
//   <model>/meshes.pack      the 15,000 database meshes (float32, checksummed)
//   <model>/template.obj     template topology (ICT neutral, triangulated)
//   <model>/interpolated.bin u, v of the 10,000 interpolated faces (C x2 u x3 v)
//   <model>/shape_model.bin  the 2D shape-code model (geom/shape_code.h)
//   <model>/db.json          what was built, with which settings, and its figures
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "geom/bilinear_model.h"
#include "geom/face_database.h"
#include "geom/shape_code.h"

namespace s2f::engine {

struct FaceModel {
  BilinearModel bilinear;
  Eigen::MatrixXd V_template;  // #V by 3 neutral template (cm)
  Eigen::MatrixXi F;           // #F by 3 template triangles
};

struct BuildOptions {
  std::string ict_dir;     // --ict (empty: ICT_FACEKIT_DIR, then ../shared/ict-facekit)
  std::string model_dir;   // output folder
  std::string modes_path;  // committed mode matrices (weights/face_modes.txt)
  std::string check_path;  // committed core fingerprint (weights/face_core_check.txt)
  std::string handles_path;      // committed curve handles (weights/curve_handles.txt)
  std::string shape_modes_path;  // committed shape-code modes (weights/shape_modes.txt)
  bool recompute_modes = false;  // run the N-mode SVD and (re)write modes_path
  int r_id = 50, r_ex = 16;
  int threads = 2;
  FaceDatabaseSpec spec;
};

struct BuildReport {
  long n_meshes = 0, n_interpolated = 0;
  int n_rows = 0, n_expressions = 0, r_id = 0, r_ex = 0;
  double seconds_total = 0, seconds_meshes = 0, seconds_svd = 0, seconds_core = 0, seconds_shape = 0;
  double mean_error_mm = 0, p95_error_mm = 0, max_error_mm = 0;
  bool modes_recomputed = false;
  double core_check_error = -1;  // largest relative difference to the committed fingerprint
};

// The committed mode matrices in the checkout: <source>/weights/face_modes.txt,
// and the fingerprint of the core they were made with: weights/face_core_check.txt.
std::string default_modes_path();
std::string default_core_check_path();
std::string default_handles_path();
std::string default_shape_modes_path();

// A fingerprint of a core (its norm and 64 entries at fixed places), written
// when the modes are recomputed so a rebuild can be checked against it.
bool write_core_check(const std::string& path, const Eigen::MatrixXf& core, std::string& error);
// Largest relative difference (to the core's largest entry) between `core` and
// the fingerprint at `path`; false when the file is missing or malformed.
bool compare_core_check(const std::string& path, const Eigen::MatrixXf& core, double& rel_error,
                        std::string& error);

// Builds the database, the bilinear model and its error figures into
// options.model_dir. Progress lines go to `progress` (may be empty).
bool face_model_build(const BuildOptions& options, BuildReport& report, std::string& error,
                      const Progress& progress = {});

// Per-vertex error (mm, ICT cm x 10) of the truncated model over the database:
// mean, 95th percentile and max over all vertices of all meshes.
void bilinear_model_error(const BilinearModel& model, const FaceDatabase& db, double& mean_mm,
                          double& p95_mm, double& max_mm);

bool face_model_load(const std::string& model_dir, FaceModel& model, std::string& error);

// The 2D shape-code model over `db` (paper 4.3), its modes committed like the
// face model's: options.recompute_modes runs the N-mode SVD and rewrites
// options.shape_modes_path, else the modes are read from it and only the core
// is rebuilt. Writes options.model_dir/shape_model.bin; `shape`, when given,
// receives the model. F: #F by 3 template triangles.
bool build_shape_model(const BuildOptions& options, const FaceDatabase& db, const Eigen::MatrixXi& F,
                       std::string& error, ShapeModel* shape = nullptr);

// #V by 3 positions of xyz-interleaved coordinates (a bilinear_eval result or a
// database mesh).
Eigen::MatrixXd vertices_from_coords(const float* xyz, long n_vertices);

// The interpolated faces' codes: U (#faces by r_id) and W (#faces by r_ex), each
// blended between two database meshes' mode rows (face_database_interpolations).
void interpolated_codes(const BilinearModel& model, const std::vector<InterpolatedFace>& faces,
                        Eigen::MatrixXf& U, Eigen::MatrixXf& W);
bool write_interpolated(const std::string& path, const Eigen::MatrixXf& U, const Eigen::MatrixXf& W,
                        std::string& error);
bool read_interpolated(const std::string& path, Eigen::MatrixXf& U, Eigen::MatrixXf& W,
                       std::string& error);

// One database mesh (#V by 3) straight from <model>/meshes.pack, without
// reading the rest. row = identity * levels + level.
bool read_pack_mesh(const std::string& model_dir, int identity, int expression, int level,
                    Eigen::MatrixXd& V, std::string& error);

}  // namespace s2f::engine
