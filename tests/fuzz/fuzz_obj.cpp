// libFuzzer target: the OBJ reader (`render MESH.obj`, the model folder's template.obj).
#include <string>

#include "fuzz_util.h"
#include "geom/mesh/read_obj.h"

using namespace s2f;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = fuzz::scratch_path(".obj");
  fuzz::write_scratch(path, data, size);
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  std::string error;
  const bool ok = geom::read_obj_triangles(path, V, F, error);
  fuzz::check_refusal(ok, error);
  if (ok) {
    if (!V.allFinite()) std::abort();
    if (F.size() && (F.minCoeff() < 0 || F.maxCoeff() >= V.rows())) std::abort();
  }
  return 0;
}
