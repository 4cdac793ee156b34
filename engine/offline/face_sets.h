// Sets of new faces for testing on drawings made outside the project
// (docs/independent_faces.md): faces drawn afresh from the ICT model
// (geom::face_sample, a stream seed of their own), stored with their ICT
// weights and what a drawer may know of them, the 68 Multi-PIE landmarks and
// the frontal outline (the projected silhouette curve handle) in canvas pixels.
// A drawer reads the JSON and nothing else; `eval --drawings` rebuilds each
// face's mesh from the stored weights.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "geom/face/face_sample.h"
#include "geom/face/ict_model.h"
#include "geom/sketch/curve_handles.h"

namespace s2f::engine {

constexpr int kFaceSetVersion = 1;
// The stream of the committed independent set (tests/data/faces_independent):
// no other set uses it (the database identities: FaceDatabaseSpec's seed).
constexpr uint64_t kIndependentFacesSeed = 7001;

struct FaceSetFace {
  std::string id;               // "face_000": the drawings' file names
  long index = 0;               // in the stream
  geom::FaceSample sample;
  Eigen::MatrixX2d landmarks;   // 68 canvas points (column, row)
  Eigen::MatrixX2d outline;     // the silhouette handle projected, in handle order
  bool outline_closed = true;
};

struct FaceSet {
  geom::FaceSampleSpec spec;
  int n_identity = 0, n_expression = 0;
  std::vector<FaceSetFace> faces;
};

// Faces `first` .. first + count - 1 of the stream `spec.seed`, with their
// landmarks and outline (`handles`: the committed curve handles).
bool face_set_make(const geom::IctModel& ict, const geom::CurveHandles& handles, const geom::FaceSampleSpec& spec,
                   long first, int count, int threads, FaceSet& out, std::string& error);

// face_set_make on the ICT data that geom::ict_locate finds from `ict_dir` and
// the committed curve handles; `meshes_dir` non-empty: each face's mesh is
// also written there as <id>.obj (what `sketch2face render` reads).
bool face_set_sample(const std::string& ict_dir, const geom::FaceSampleSpec& spec, long first, int count, int threads,
                     const std::string& meshes_dir, FaceSet& out, std::string& error);

// The meshes (#T by 3, cm) of the set's faces, from their weights.
bool face_set_meshes(const geom::IctModel& ict, const FaceSet& set, int threads, std::vector<Eigen::MatrixXd>& meshes,
                     std::string& error);

// The canvas points of template vertices `ids` of V (front view).
Eigen::MatrixX2d face_set_project(const Eigen::MatrixXd& V, const std::vector<int>& ids);

// JSON (nlohmann-json): a header saying the canvas convention and the
// landmark numbering, so a drawer needs nothing else, then the faces.
bool face_set_write(const std::string& path, const FaceSet& set, std::string& error);
// False with `error` naming the file and the face for malformed JSON, a wrong
// version, missing fields, wrong counts or non-finite numbers.
bool face_set_read(const std::string& path, FaceSet& out, std::string& error);

// <checkout>/tests/data/faces_independent (faces.json and one folder per style).
std::string face_set_independent_dir();

}  // namespace s2f::engine
