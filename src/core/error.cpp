#include "sphereguard/core/error.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <system_error>

namespace sphereguard {

namespace {
// The errno's symbolic name (ENOSPC, ...), or its number when it has none here.
std::string errno_name(int error_number) {
  const char* name = ::strerrorname_np(error_number);
  return name != nullptr ? name : std::to_string(error_number);
}
}  // namespace

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char text[32];
  const std::to_chars_result end = std::to_chars(text, text + sizeof text, value);
  return std::string(text, end.ptr);
}

IoError::IoError(const std::string& path, const std::string& action, int error_number)
    : std::runtime_error(path + ": " + action + ": " +
                         std::generic_category().message(error_number) + " (errno " +
                         errno_name(error_number) + ")"),
      error_number_(error_number) {}

void require_finite(double value, const std::string& what) {
  if (!std::isfinite(value)) {
    throw InputError(what + ": expected a finite number, got " + format_number(value));
  }
}

void require_positive(double value, const std::string& what) {
  require_finite(value, what);
  if (!(value > 0.0)) {
    throw InputError(what + ": expected a positive number, got " + format_number(value));
  }
}

}  // namespace sphereguard
