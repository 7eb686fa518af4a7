// XYZ text reader: "x y z" per line (spaces, tabs or commas between), extra columns ignored,
// '#' starts a comment, blank lines skipped. Every coordinate must be a finite number.
#include <string>
#include <vector>

#include "io/point_cloud_parse.hpp"

namespace sphereguard::internal {

PointCloud parse_xyz(std::string_view bytes, const std::string& source) {
  CloudBuilder cloud(false, false);
  cloud.reserve(bytes.size() / 24 + 1);  // a guess; the vector grows as needed
  LineCursor cursor(bytes);
  TextLine line;
  std::vector<std::string_view> f;
  static constexpr const char* kAxis[3] = {"x", "y", "z"};
  while (cursor.next(line)) {
    std::string_view text = line.text;
    const std::size_t hash = text.find('#');
    if (hash != std::string_view::npos) text = text.substr(0, hash);
    split_fields(text, f, true);
    if (f.empty()) continue;
    if (f.size() < 3) {
      fail_at_line(source, line.number,
                   "expected x y z (3 numbers), got " + std::to_string(f.size()) + " value" +
                       (f.size() == 1 ? "" : "s"));
    }
    double v[3];
    for (int k = 0; k < 3; ++k) {
      if (!parse_double(f[k], v[k])) {
        fail_at_line(source, line.number,
                     std::string("column ") + std::to_string(k + 1) + " (" + kAxis[k] +
                         "): expected a number, got '" + std::string(f[k]) + "'");
      }
    }
    if (!cloud.add(v[0], v[1], v[2])) {
      for (int k = 0; k < 3; ++k) {
        if (!CloudBuilder::in_range(v[k])) {
          fail_at_line(source, line.number,
                       std::string("column ") + std::to_string(k + 1) + " (" + kAxis[k] +
                           "): " + bad_coordinate(v[k], kAxis[k]));
        }
      }
    }
  }
  return cloud.finish(source);
}

}  // namespace sphereguard::internal
