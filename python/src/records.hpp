#pragma once
// Read-only result records of the Python module whose fields come from a JSON document.
#include <nlohmann/json.hpp>

namespace sphereguard::python {

/// PoseSolver.check_trajectory(): the check.json document of `sphereguard check` (docs/formats.md),
/// read through typed properties named as its keys.
struct TrajectoryCheckRecord {
  nlohmann::json document;
};

}  // namespace sphereguard::python
