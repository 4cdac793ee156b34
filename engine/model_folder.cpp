#include "engine/model_folder.h"

#include <cstdlib>
#include "base/source_dirs.h"

namespace s2f::engine {

std::string model_folder(const std::string& cli_dir) {
  if (!cli_dir.empty()) return cli_dir;
  if (const char* env = std::getenv("SKETCH2FACE_MODEL"); env && *env) return env;
  return s2f::binary_dir() + "/model";
}

std::string weights_folder() { return s2f::source_dir() + "/weights"; }

}  // namespace s2f::engine
