// The run-time choice of the kernels' instruction set (simd/kernels.hpp).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "simd/kernels.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/simd/kernel_isa.hpp"

namespace sphereguard {

namespace internal {

namespace {

#define SPHEREGUARD_KERNEL_TABLE(isa, ns)                                                     \
  Kernels {                                                                                   \
    isa, &ns::collide_bodies, &ns::distance_bodies, &ns::nearest_points, &ns::tree_nearest,   \
        &ns::collide_lanes, &ns::point_collides_at, &ns::block_points, &ns::grid_cell_blocks, \
        &ns::grid_octant_nearest2, &ns::block_angles, &ns::axis_distances                     \
  }

constexpr Kernels kScalar = SPHEREGUARD_KERNEL_TABLE(Isa::scalar, kernels_scalar);
#if SPHEREGUARD_X86_KERNELS
constexpr Kernels kAvx2 = SPHEREGUARD_KERNEL_TABLE(Isa::avx2, kernels_avx2);
#endif
#if SPHEREGUARD_AVX512_KERNELS
constexpr Kernels kAvx512 = SPHEREGUARD_KERNEL_TABLE(Isa::avx512, kernels_avx512);
#endif

// Whether the CPU (and the OS, which must save the wider registers) runs the instructions the
// kernels of `isa` were compiled with (src/CMakeLists.txt).
bool cpu_runs(Isa isa) noexcept {
#if SPHEREGUARD_X86_KERNELS
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  switch (isa) {
    case Isa::scalar:
      return true;
    case Isa::avx2:
      return avx2;
    case Isa::avx512:
      return avx2 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq");
  }
  return false;
#else
  return isa == Isa::scalar;
#endif
}

}  // namespace

std::string_view isa_name(Isa isa) noexcept {
  switch (isa) {
    case Isa::avx2:
      return "avx2";
    case Isa::avx512:
      return "avx512";
    case Isa::scalar:
      break;
  }
  return "scalar";
}

const Kernels* kernels_for(Isa isa) noexcept {
  if (!cpu_runs(isa)) return nullptr;
#if SPHEREGUARD_AVX512_KERNELS
  if (isa == Isa::avx512) return &kAvx512;
#endif
#if SPHEREGUARD_X86_KERNELS
  if (isa == Isa::avx2) return &kAvx2;
#endif
  return isa == Isa::scalar ? &kScalar : nullptr;
}

Isa chosen_isa() {
  const char* forced = std::getenv("SPHEREGUARD_ISA");
  if (forced == nullptr || *forced == '\0') {
    Isa best = Isa::scalar;
    for (Isa isa : kAllIsas) {
      if (kernels_for(isa) != nullptr) best = isa;
    }
    return best;
  }
  for (Isa isa : kAllIsas) {
    if (isa_name(isa) != forced) continue;
    if (kernels_for(isa) == nullptr) {
      std::string message = "SPHEREGUARD_ISA=";
      message.append(forced).append(": this CPU or build cannot run it (available:");
      for (std::string_view name : available_isas()) message.append(" ").append(name);
      throw InputError(message.append(")"));
    }
    return isa;
  }
  std::string message = "SPHEREGUARD_ISA=";
  message.append(forced).append(
      ": expected scalar, avx2 or avx512 (or unset: the fastest the CPU runs)");
  throw InputError(message);
}

const Kernels& resolve_kernels() noexcept {
  try {
    return *kernels_for(chosen_isa());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sphereguard: %s\n", e.what());
    std::abort();
  }
}

}  // namespace internal

std::string_view kernel_isa() {
  internal::chosen_isa();  // throws for a bad SPHEREGUARD_ISA
  return internal::isa_name(internal::kernels().isa);
}

std::vector<std::string_view> available_isas() {
  std::vector<std::string_view> out;
  for (internal::Isa isa : internal::kAllIsas) {
    if (internal::kernels_for(isa) != nullptr) out.push_back(internal::isa_name(isa));
  }
  return out;
}

}  // namespace sphereguard
