# Compiler flags shared by every sphereguard target.
add_library(sphereguard_flags INTERFACE)
target_compile_options(sphereguard_flags INTERFACE -Wall -Wextra -Wpedantic
  # GCC 12 reports -Wrestrict false positives inside std::string concatenation (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(SPHEREGUARD_SANITIZE)
  # -O1: the sanitizers' usual level; at -O0 the suite runs several times slower.
  # Line tables are all a sanitizer report needs (file:line in every frame); full debug info
  # would make the build slower and its objects several times larger.
  target_compile_options(sphereguard_flags INTERFACE -O1 -fsanitize=address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer
                         $<$<CXX_COMPILER_ID:Clang>:-gline-tables-only>)
  target_link_options(sphereguard_flags INTERFACE -fsanitize=address,undefined)
endif()
if(SPHEREGUARD_FUZZ)
  # libFuzzer builds (clang): everything is sanitized; only the parsers (the io layer, see
  # src/CMakeLists.txt) and the fuzz targets get libFuzzer's coverage instrumentation, which would
  # slow every other test of the same build (a callback per comparison).
  target_compile_options(sphereguard_flags INTERFACE -fsanitize=address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(sphereguard_flags INTERFACE -fsanitize=address,undefined)
endif()

# The SIMD kernels' instruction sets: scalar everywhere; on x86-64 with GCC or Clang also AVX2 + FMA
# and AVX-512 (F, VL, BW, DQ). The library itself is compiled for the baseline ISA;
# src/simd/dispatch.cpp picks one set of kernels at run time (src/simd/kernels.hpp); the kernel
# sources are compiled once per set by sphereguard_simd_kernels (src/CMakeLists.txt).
set(SPHEREGUARD_SIMD_ISAS scalar)
set(SPHEREGUARD_SIMD_FLAGS_scalar "")
set(SPHEREGUARD_SIMD_LEVEL_scalar 0)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  list(APPEND SPHEREGUARD_SIMD_ISAS avx2)
  # AVX-512 only in optimised builds: unoptimised ones (Debug, the sanitizer build at -O1) also emit
  # Eigen's and the standard library's inline functions out of line in a kernel object, and the
  # linker may keep that copy for the whole program, which then needs the kernel's instruction set
  # (tests/simd/kernel_symbols.sh checks the optimised builds). Every build keeps the AVX2 kernels,
  # as the whole library needed AVX2 before the dispatch.
  if(NOT SPHEREGUARD_SANITIZE AND CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo|MinSizeRel)$")
    list(APPEND SPHEREGUARD_SIMD_ISAS avx512)
  endif()
  set(SPHEREGUARD_SIMD_FLAGS_avx2 -mavx2 -mfma)
  set(SPHEREGUARD_SIMD_LEVEL_avx2 1)
  set(SPHEREGUARD_SIMD_FLAGS_avx512 -mavx2 -mfma -mavx512f -mavx512vl -mavx512bw -mavx512dq)
  set(SPHEREGUARD_SIMD_LEVEL_avx512 2)
endif()
