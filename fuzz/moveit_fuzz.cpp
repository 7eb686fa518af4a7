// Fuzzes the MoveIt .scene reader: any input either parses or throws InputError, nothing else.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "sphereguard/core/error.hpp"
#include "sphereguard/io/moveit_scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)sphereguard::parse_moveit_scene(
        std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.scene");
  } catch (const sphereguard::InputError&) {
  }
  return 0;
}
