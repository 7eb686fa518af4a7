// Fuzzes the targets CSV reader: any input either parses or throws InputError, nothing else.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sphereguard/core/error.hpp"
#include "sphereguard/io/targets_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)sphereguard::parse_targets_csv(text, "fuzz.csv");
  } catch (const sphereguard::InputError&) {
  }
  return 0;
}
