// Fuzzes the cuRobo-style sphere file reader on the built-in Denso's link names: any input either
// gives spheres or throws InputError, nothing else.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sphereguard/core/error.hpp"
#include "sphereguard/io/robot_sources.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const sphereguard::LinkFrames frames = sphereguard::numbered_link_frames(6);
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)sphereguard::parse_curobo_spheres(text, "fuzz.yml", frames);
  } catch (const sphereguard::InputError&) {
  }
  return 0;
}
