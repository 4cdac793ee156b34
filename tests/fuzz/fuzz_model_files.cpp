// libFuzzer target: every file of the model folder and the committed text
// files db build reads. The first byte picks the reader, the rest is the file:
//   0 face_model.bin / shape_model.bin (geom::read_bilinear)
//   1 meshes.pack (geom::read_mesh_pack_header, then read_mesh_pack_entry)
//   2 interpolated.bin (engine::read_interpolated)
//   3 face_modes.txt / shape_modes.txt (geom::read_modes)
//   4 curve_handles.txt (geom::read_curve_handles, on a strip of 11,248 vertices)
//   5 face_core_check.txt (engine::compare_core_check against a small core)
//   6 face_factor.bin (geom::read_bilinear_factor)
// template.obj is fuzz_obj's.
#include <string>

#include "engine/offline/db_build.h"
#include "fuzz_util.h"
#include "geom/face/bilinear_factor.h"
#include "geom/face/bilinear_model.h"
#include "geom/face/face_database.h"
#include "geom/sketch/curve_handles.h"
#include "base/source_dirs.h"

using namespace s2f;

namespace {

// A seed: selector byte + the file a writer made.
void seed(const std::string& dir, const std::string& name, uint8_t selector, const std::string& file) {
  FILE* in = std::fopen(file.c_str(), "rb");
  if (!in) return;
  std::string bytes(1, char(selector));
  for (int c; (c = std::fgetc(in)) != EOF;) bytes += char(c);
  std::fclose(in);
  fuzz::write_scratch(dir + "/" + name, reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
}

}  // namespace

// S2F_FUZZ_SEED_DIR=<dir>: write small valid files of every kind there first
// (the committed corpus, tests/fuzz/corpus/fuzz_model_files, started so).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* env = std::getenv("S2F_FUZZ_SEED_DIR");
  if (!env) return 0;
  const std::string dir = env, tmp = fuzz::scratch_path(".seed");
  std::string error;
  geom::BilinearModel m;
  m.mode_id = Eigen::MatrixXd::Random(4, 2);
  m.mode_ex = Eigen::MatrixXd::Random(3, 2);
  m.core = Eigen::MatrixXf::Random(6, 4);
  if (geom::write_bilinear(tmp, m, error)) seed(dir, "bilinear", 0, tmp);
  geom::FaceDatabase db;
  db.spec.exaggeration = {1.0};
  db.spec.n_identities = 2;
  db.n_rows = 2, db.n_expressions = 2, db.n_coords = 9;
  db.vertices.assign(36, 0.5f);
  db.identity_weights = Eigen::MatrixXd::Zero(2, 3);
  if (geom::write_mesh_pack(tmp, db, error)) seed(dir, "pack", 1, tmp);
  if (engine::write_interpolated(tmp, Eigen::MatrixXf::Random(3, 2), Eigen::MatrixXf::Random(3, 2), error))
    seed(dir, "interpolated", 2, tmp);
  if (geom::write_modes(tmp, m.mode_id, m.mode_ex, "seed", error)) seed(dir, "modes", 3, tmp);
  seed(dir, "handles", 4, s2f::source_dir() + "/weights/curve_handles.txt");
  if (engine::write_core_check(tmp, Eigen::MatrixXf::Random(16, 4), error)) seed(dir, "core_check", 5, tmp);
  geom::BilinearFactor f;
  geom::bilinear_factor(m.core, 2, 3, f, 1);
  if (geom::write_bilinear_factor(tmp, f, error)) seed(dir, "factor", 6, tmp);
  std::remove(tmp.c_str());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const std::string path = fuzz::scratch_path(".bin");
  fuzz::write_scratch(path, data + 1, size - 1);
  std::string error;
  bool ok = false;
  switch (data[0] % 7) {
    case 0: {
      geom::BilinearModel m;
      ok = geom::read_bilinear(path, m, error);
      break;
    }
    case 1: {
      geom::FaceDatabase db;
      ok = geom::read_mesh_pack_header(path, db, error);
      if (ok && db.n_rows > 0 && db.n_expressions > 0) {
        Eigen::MatrixXd V;
        const bool entry = geom::read_mesh_pack_entry(path, 0, 0, V, error);
        fuzz::check_refusal(entry, error);
      }
      break;
    }
    case 2: {
      Eigen::MatrixXf U, W;
      ok = engine::read_interpolated(path, U, W, error);
      break;
    }
    case 3: {
      Eigen::MatrixXd a, b;
      ok = geom::read_modes(path, a, b, error);
      break;
    }
    case 4: {
      static const Eigen::MatrixXi F = [] {
        Eigen::MatrixXi f(11246, 3);
        for (int i = 0; i < 11246; ++i) f.row(i) << i, i + 1, i + 2;
        return f;
      }();
      geom::CurveHandles h;
      ok = geom::read_curve_handles(path, F, h, error);
      break;
    }
    case 5: {
      static const Eigen::MatrixXf core = Eigen::MatrixXf::Random(16, 4);
      double rel = 0;
      ok = engine::compare_core_check(path, core, rel, error);
      break;
    }
    case 6: {
      geom::BilinearFactor f;
      ok = geom::read_bilinear_factor(path, f, error);
      break;
    }
  }
  fuzz::check_refusal(ok, error);
  return 0;
}
