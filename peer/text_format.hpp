#pragma once
// printf-style text for the benchmarks' reports.
#include <cstdarg>
#include <cstdio>
#include <string>

namespace sphereguard::peer {

/// Appends `format` filled with the arguments (printf rules, checked by the compiler; at most 1023
/// characters) to `out`.
[[gnu::format(printf, 2, 3)]] inline void append_format(std::string& out, const char* format, ...) {
  char text[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof text, format, args);
  va_end(args);
  out += text;
}

}  // namespace sphereguard::peer
