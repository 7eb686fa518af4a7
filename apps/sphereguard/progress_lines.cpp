#include "progress_lines.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

namespace sphereguard::cli {

std::function<void(const std::string&)> delayed_progress() {
  struct State {
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    std::vector<std::string> held;
    bool shown = false;
  };
  return [state = std::make_shared<State>()](const std::string& line) {
    if (!state->shown) {
      state->held.push_back(line);
      if (std::chrono::steady_clock::now() - state->start < std::chrono::seconds(1)) return;
      state->shown = true;
      for (const std::string& held : state->held) std::fprintf(stderr, "%s\n", held.c_str());
      state->held.clear();
      return;
    }
    std::fprintf(stderr, "%s\n", line.c_str());
  };
}

}  // namespace sphereguard::cli
