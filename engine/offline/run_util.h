// Small helpers the long-running engine jobs (training, data, evaluation) share.
#pragma once
#include <string>

#include "base/file.h"
#include "base/thread_pool.h"

namespace s2f::engine {

// Seconds as h:mm:ss for progress lines ("?" when unknown or absurd).
std::string format_hms(double seconds);

}  // namespace s2f::engine
