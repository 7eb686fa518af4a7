#pragma once
// Errors raised at API boundaries for bad input. Messages name the source and what was expected.
#include <stdexcept>
#include <string>

namespace sphereguard {

/// Bad input from a user or a file: the message names the file/line or field and the expected
/// value.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws InputError "<what>: expected a finite number, got <value>" unless value is finite.
void require_finite(double value, const std::string& what);

/// Throws InputError unless value is finite and > 0.
void require_positive(double value, const std::string& what);

}  // namespace sphereguard
