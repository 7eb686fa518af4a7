#pragma once
// Output paths checked before the work, so that a mistyped --out fails at once and not after a
// whole job (the files are still written later as docs/formats.md says).
#include <string>

namespace sphereguard::cli {

/// Refuses an output directory `dir` given as `option` that cannot be one: InputError "--out DIR:
/// a file is there, expected a directory", "--out DIR: P is not a directory" (P the nearest
/// existing folder above a missing one) or "... the directory P is not writable". "" passes (no
/// output asked for).
void check_out_dir(const std::string& dir, const char* option = "--out");

/// The same for an output file: not a directory there, and its folder a writable directory (or
/// one that can be made in one).
void check_out_file(const std::string& file, const char* option);

}  // namespace sphereguard::cli
