# CMake toolchain: cross-build for aarch64 Linux with Debian's
# g++-aarch64-linux-gnu (scripts/test_aarch64.sh uses it; docs/porting.md).
#   cmake -S . -B build-aarch64 -G Ninja -DCMAKE_TOOLCHAIN_FILE=scripts/aarch64.cmake -DS2F_GUI=OFF
# Libraries come from the cross sysroot and from Debian multiarch arm64
# packages; the header-only ones (Eigen, nlohmann-json, stb, Catch2 2.x) from
# the host's /usr/include. Tests run through qemu-aarch64 (the emulator below),
# also when CMake lists the Catch2 test cases at build time.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

# The cross sysroot first, then the host prefix for arm64 multiarch
# libraries (/usr/lib/aarch64-linux-gnu) and arch-independent CMake packages.
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu /usr)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Host headers under /usr/include must never come before the cross
# compiler's own (a -isystem /usr/include would break libstdc++'s
# #include_next <stdlib.h>), so they are appended after the sysroot's as the
# lowest-priority system directory, and CMake drops /usr/include from targets
# that name it (nlohmann-json, tinygltf) because it counts as implicit.
set(CMAKE_C_FLAGS_INIT "-idirafter /usr/include")
# -Wno-psabi: gcc notes that passing std::pair<double, double> changed in GCC
# 10.1 on aarch64; everything here is built by one compiler.
set(CMAKE_CXX_FLAGS_INIT "-idirafter /usr/include -Wno-psabi")
list(APPEND CMAKE_C_IMPLICIT_INCLUDE_DIRECTORIES /usr/include)
list(APPEND CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES /usr/include)

# Run aarch64 programs (ctest, Catch2's test discovery) under user-mode qemu,
# with the arm64 loader and libraries of Debian multiarch (libc6:arm64,
# libstdc++6:arm64 in /lib/aarch64-linux-gnu). Not with -L
# /usr/aarch64-linux-gnu (QEMU_LD_PREFIX): with that sysroot's glibc
# (2.36-8cross1) under Debian 12's qemu-user 7.2, a program that starts a
# thread hangs before the thread runs (every test with a thread pool did).
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64)
