#include "sphereguard/core/error.hpp"

#include <cmath>
#include <cstring>
#include <sstream>
#include <system_error>

namespace sphereguard {

namespace {
std::string format_value(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}
// The errno's symbolic name (ENOSPC, ...), or its number when it has none here.
std::string errno_name(int error_number) {
  const char* name = ::strerrorname_np(error_number);
  return name != nullptr ? name : std::to_string(error_number);
}
}  // namespace

IoError::IoError(const std::string& path, const std::string& action, int error_number)
    : std::runtime_error(path + ": " + action + ": " +
                         std::generic_category().message(error_number) + " (errno " +
                         errno_name(error_number) + ")"),
      error_number_(error_number) {}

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
