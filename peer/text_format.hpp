#pragma once
// printf-style text for the benchmarks' reports.
#include <cstdio>
#include <string>

namespace sphereguard::peer {

/// Appends `format` filled with `args` (std::snprintf rules; at most 1023 characters) to `out`.
template <typename... Args>
void append_format(std::string& out, const char* format, Args... args) {
  char text[1024];
  std::snprintf(text, sizeof text, format, args...);
  out += text;
}

}  // namespace sphereguard::peer
