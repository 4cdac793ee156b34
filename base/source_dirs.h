// Where the checkout and its build live (weights/, the model folder, test
// outputs; the ICT data is looked up beside the checkout). Compiled into one
// file only, so every other object is the same in any checkout and a
// compiler cache can share it.
#pragma once
#include <string>

namespace s2f {

const std::string& source_dir();  // the checkout (CMAKE_SOURCE_DIR)
const std::string& binary_dir();  // its build folder (CMAKE_BINARY_DIR)

}  // namespace s2f
