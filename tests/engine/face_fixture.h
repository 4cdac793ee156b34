// Shared set-up for the face-network tests: the face data of the model folder
// (meshes, split, metric; interpolated faces evaluated per use), loaded once
// per test process, and the committed weights' paths.
#pragma once
#include <catch2/catch.hpp>
#include <string>

#include "engine/offline/face_data.h"
#include "engine/model_folder.h"
#include "base/source_dirs.h"

namespace s2f::face_test {
using namespace s2f::geom;

inline const engine::FaceData& face_data() {
  static engine::FaceData* d = nullptr;
  if (!d) {
    auto* p = new engine::FaceData;
    engine::FaceDataOptions o;
    o.model_dir = engine::model_folder("");
    o.cache_interpolated = false;
    std::string error;
    if (!engine::face_data_load(o, *p, error)) FAIL(error + " -- run scripts/model.sh first");
    d = p;
  }
  return *d;
}

inline std::string committed(const char* name) { return s2f::source_dir() + "/weights/" + name; }

}  // namespace s2f::face_test
