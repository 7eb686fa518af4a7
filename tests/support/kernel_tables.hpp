#pragma once
// The kernel tables (simd/kernels.hpp) of every instruction set this CPU runs, for the tests that
// compare them.
#include <vector>

#include "simd/kernels.hpp"

namespace sphereguard::testing {

/// The kernel tables this CPU runs, slowest first (scalar always).
inline std::vector<const internal::Kernels*> available_kernels() {
  std::vector<const internal::Kernels*> out;
  for (internal::Isa isa : internal::kAllIsas) {
    if (const internal::Kernels* k = internal::kernels_for(isa)) out.push_back(k);
  }
  return out;
}

}  // namespace sphereguard::testing
