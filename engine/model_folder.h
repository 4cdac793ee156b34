// Where the built face model lives (the output of `sketch2face db build`).
#pragma once
#include <string>

namespace s2f::engine {

// `cli_dir` (--model) if given, else $SKETCH2FACE_MODEL, else <build dir>/model.
std::string model_folder(const std::string& cli_dir);

// The committed weights/ folder of the checkout the program was built from.
std::string weights_folder();

}  // namespace s2f::engine
