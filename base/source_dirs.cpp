#include "base/source_dirs.h"

namespace s2f {

const std::string& source_dir() {
  static const std::string dir = S2F_SOURCE_DIR;
  return dir;
}

const std::string& binary_dir() {
  static const std::string dir = S2F_BINARY_DIR;
  return dir;
}

}  // namespace s2f
