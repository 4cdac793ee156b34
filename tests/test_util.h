// Shared helpers for the tests: the ICT data, temporary folders.
#pragma once
#include <string>

#include "geom/ict_model.h"

namespace s2f {

// The ICT folder (via ict_locate), failing the test with the reason when missing.
std::string test_ict_dir();
// The ICT model, loaded once per test process.
const IctModel& test_ict_model();
// A fresh, empty temporary folder whose name starts with `tag`.
std::string test_temp_dir(const std::string& tag);

}  // namespace s2f
