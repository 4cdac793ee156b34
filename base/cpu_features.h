// Which SIMD level this process may use: the best the CPU has, capped by the
// S2F_ISA environment variable (scalar|avx2|avx512 on x86-64, scalar|neon on
// aarch64). Every run-time SIMD choice in the project (nn's kernel table,
// geom's solve, the trainer's GEMM) asks here, so one variable governs them all.
#pragma once

namespace s2f {

// The x86 levels are ordered (avx512 implies avx2); neon is the aarch64
// level and is never supported on x86 (nor avx2/avx512 on aarch64).
enum class SimdLevel : int { scalar = 0, avx2 = 1, avx512 = 2, neon = 3 };

const char* simd_level_name(SimdLevel l);
// The CPU and the OS support the level (scalar always).
bool cpu_supports(SimdLevel l);
// The level S2F_ISA asks for (the architecture's best when unset); read once.
// An unknown value, or one of another architecture, is reported on stderr
// once and ignored.
SimdLevel simd_level_requested();
// The best supported level not above the requested one.
SimdLevel simd_level();

}  // namespace s2f
