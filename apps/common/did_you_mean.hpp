#pragma once
// "Did you mean": the nearest known command or option name for a mistyped one, so that a bad
// command line says what was probably meant (docs/formats.md, "Exit codes").
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

namespace sphereguard::app {

/// Edit distance between `a` and `b`: insertions, deletions, substitutions and swaps of two
/// neighbouring characters count 1 each (optimal string alignment).
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate nearest to `word`: the one a unique prefix of which `word` is (3 characters or
/// more), else the first one at the smallest edit distance when that distance is at most a third
/// of the candidate's length (1 to 3); "" when none is that close.
std::string nearest_name(std::string_view word, const std::vector<std::string>& candidates);

/// For a command line that did not parse: "unknown command `brigde`; did you mean `bridge`?" or
/// "unknown option `--scen`; did you mean `--scene`?" (the names of the app or subcommand the word
/// was given to; without "; did you mean" when none is close), for the first unknown name in argv;
/// "" when every command and option name in argv is known.
std::string unknown_name_message(const CLI::App& app, int argc, const char* const* argv);

}  // namespace sphereguard::app
