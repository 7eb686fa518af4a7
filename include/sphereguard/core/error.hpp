#pragma once
// Errors raised at API boundaries: bad input (InputError) and failed file I/O (IoError). Messages
// name the source and what was expected, or the path and the operating system's error.
#include <stdexcept>
#include <string>

namespace sphereguard {

/// Bad input from a user or a file: the message names the file/line or field and the expected
/// value.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file could not be written (disk full, read-only or forbidden directory, short write): not the
/// input's fault. The message is "<path>: <action>: <OS error text> (errno <name>)".
class IoError : public std::runtime_error {
 public:
  /// `action` says what failed ("cannot write"); `error_number` is the errno value.
  IoError(const std::string& path, const std::string& action, int error_number);
  /// The errno value of the failure (ENOSPC, EROFS, EACCES, EIO, ...).
  int error_number() const noexcept { return error_number_; }

 private:
  int error_number_;
};

/// A number for messages: the shortest text that reads back as the same double ("-0.2", "1e+300",
/// "nan"), not 17 digits of its binary expansion.
std::string format_number(double value);

/// Throws InputError "<what>: expected a finite number, got <value>" unless value is finite.
void require_finite(double value, const std::string& what);

/// Throws InputError unless value is finite and > 0.
void require_positive(double value, const std::string& what);

}  // namespace sphereguard
