#pragma once
// Progress lines on stderr for work that may last (the mesh certificate of spherize).
#include <functional>
#include <string>

namespace sphereguard::cli {

/// A progress sink that prints each line on stderr, but only for a run that lasts: lines that
/// come in the first second are held and printed with the first one after it, so a short run
/// prints nothing.
std::function<void(const std::string&)> delayed_progress();

}  // namespace sphereguard::cli
