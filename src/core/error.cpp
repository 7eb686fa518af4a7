#include "sphereguard/core/error.hpp"

#include <cmath>
#include <sstream>

namespace sphereguard {

namespace {
std::string format_value(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}
}  // namespace

void require_finite(double value, const std::string& what) {
  if (!std::isfinite(value)) {
    throw InputError(what + ": expected a finite number, got " + format_value(value));
  }
}

void require_positive(double value, const std::string& what) {
  require_finite(value, what);
  if (!(value > 0.0)) {
    throw InputError(what + ": expected a positive number, got " + format_value(value));
  }
}

}  // namespace sphereguard
