// Where the built face model lives (the output of `sketch2face db build`).
#pragma once
#include <string>

namespace s2f::engine {

// `cli_dir` (--model) if given, else $SKETCH2FACE_MODEL, else <build dir>/model.
std::string model_folder(const std::string& cli_dir);

}  // namespace s2f::engine
