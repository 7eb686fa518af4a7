// Fuzzes the point-cloud readers: the first byte picks PLY, PCD, XYZ or format sniffing, the rest
// is the file. Any input either parses or throws InputError, nothing else.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "sphereguard/core/error.hpp"
#include "sphereguard/io/point_cloud_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using sphereguard::CloudFormat;
  if (size == 0) return 0;
  static constexpr CloudFormat kFormats[4] = {CloudFormat::kPly, CloudFormat::kPcd,
                                              CloudFormat::kXyz, CloudFormat::kAuto};
  const CloudFormat format = kFormats[data[0] % 4];
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    (void)sphereguard::parse_point_cloud(bytes, format, "fuzz.cloud");
  } catch (const sphereguard::InputError&) {
  }
  return 0;
}
