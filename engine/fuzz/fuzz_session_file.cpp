// libFuzzer target of the session-file reader (engine/session_file_json.cpp):
// any bytes either are refused with a reason or parse; what parses is written
// again and must read back to the same operations and checksum.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "engine/session_file.h"

using namespace s2f::engine;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<SessionOp> ops;
  uint64_t hash = 0;
  std::string error;
  if (!session_file_parse(text, ops, hash, error)) {
    if (error.empty()) std::abort();  // a refusal always says why
    return 0;
  }
  const std::string again = session_file_dump(ops, hash);
  std::vector<SessionOp> ops2;
  uint64_t hash2 = 0;
  if (!session_file_parse(again, ops2, hash2, error) || hash2 != hash || ops2.size() != ops.size()) std::abort();
  for (size_t k = 0; k < ops.size(); ++k)
    if (ops2[k].kind != ops[k].kind || ops2[k].stroke.points != ops[k].stroke.points ||
        ops2[k].stroke.times != ops[k].stroke.times || ops2[k].radius != ops[k].radius ||
        ops2[k].yaw != ops[k].yaw || ops2[k].gesture != ops[k].gesture || ops2[k].strength != ops[k].strength)
      std::abort();
  return 0;
}
