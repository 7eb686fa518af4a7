// Fuzzes the mesh reader (assimp behind parse_mesh): the first byte picks the format (STL, OBJ,
// PLY), the rest is the file. Any input either parses or throws InputError, nothing else.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "sphereguard/core/error.hpp"
#include "sphereguard/io/mesh_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const sphereguard::MeshFileFormat formats[3] = {sphereguard::MeshFileFormat::kStl,
                                                  sphereguard::MeshFileFormat::kObj,
                                                  sphereguard::MeshFileFormat::kPly};
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    (void)sphereguard::parse_mesh(bytes, formats[data[0] % 3], "fuzz.mesh");
  } catch (const sphereguard::InputError&) {
  }
  return 0;
}
