#pragma once
// The instruction set of the library's SIMD kernels (the queries and the block kinematics): each
// is compiled for AVX-512, AVX2 + FMA and plain scalar code, and one is chosen per process at run
// time. Nothing in the public headers depends on it.
#include <string_view>
#include <vector>

namespace sphereguard {

/// The kernels' instruction set in this process: "avx512", "avx2" or "scalar". The fastest the
/// CPU supports, unless the environment variable SPHEREGUARD_ISA (scalar, avx2 or avx512) forces
/// one. Throws InputError when SPHEREGUARD_ISA names no instruction set or one this CPU (or this
/// build) lacks; a query that meets such a setting first ends the process with the same message.
std::string_view kernel_isa();

/// The instruction sets this build and CPU can run, slowest first ("scalar" always).
std::vector<std::string_view> available_isas();

}  // namespace sphereguard
