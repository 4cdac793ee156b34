// Element types of weights tensors (the scalar fp16/bf16 conversions are in
// base/half.h, found from here by the enclosing namespace).
#pragma once
#include <cstddef>
#include <cstdint>

#include "base/half.h"

namespace s2f::nn {

// Values are part of the weights file format (docs/weights_format.md): never renumber.
// i8: symmetric int8 (-127..127) with per-output-channel f32 scales beside
// it (file version 2, docs/weights_format.md "int8 weights").
enum class DType : uint32_t { f32 = 0, f16 = 1, bf16 = 2, i8 = 3 };

inline size_t dtype_size(DType t) { return t == DType::f32 ? 4 : t == DType::i8 ? 1 : 2; }
inline const char* dtype_name(DType t) {
  return t == DType::f32 ? "f32" : t == DType::f16 ? "f16" : t == DType::bf16 ? "bf16" : t == DType::i8 ? "i8" : "?";
}
inline bool dtype_valid(uint32_t t) { return t <= 3; }

}  // namespace s2f::nn
