#pragma once
// What the sphereguard and sphereguard-bench programs share around their work: parsing the command
// line and turning what the work throws into the exit codes of docs/formats.md ("Exit codes").
#include <functional>

#include <CLI/CLI.hpp>

namespace sphereguard::app {

/// Parses argv into `app`, then returns `run()`'s exit code. What is thrown ends in one line on
/// stderr starting with `program` and an exit code: --help / --version 0; a bad command line or an
/// InputError 2; std::bad_alloc 2 ("out of memory: input too large", then `memory_hint`, e.g. the
/// options that bound the input); an IoError 4 (an output that could not be written); any other
/// exception 3 (an internal error, a bug).
/// The exit codes above as one paragraph for a --help epilog, the same for every (sub)command:
/// "Exit codes: 0 success; 1 ...; 2 ...; 3 internal error (a bug: ...); 4 ...".
extern const char* const kExitCodesHelp;

/// A CLI11 check for an unsigned 64-bit option (a seed): decimal digits only and at most
/// 2^64 - 1, where CLI11's own conversion would take "-1" or 2^64 as 2^64 - 1.
CLI::Validator whole_number_64();

int run_main(CLI::App& app, int argc, char** argv, const char* program,
             const std::function<int()>& run, const char* memory_hint = "check units and scale");

}  // namespace sphereguard::app
