// PCD v0.7 reader (DATA ascii and binary): x, y, z (and normal_x, normal_y, normal_z when present);
// other fields are skipped by SIZE * COUNT. Points with a NaN coordinate are PCD's "invalid
// points": they are skipped and counted. binary_compressed is refused with a clear message.
#include <array>
#include <cstdlib>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "io/point_cloud_parse.hpp"

namespace sphereguard::internal {

namespace {

struct Field {
  std::string name;
  char kind = 'F';  // I, U or F
  std::uint64_t size = 4;
  std::uint64_t count = 1;
  Scalar type = Scalar::kF32;
  std::size_t offset = 0;  // byte offset in a binary record
  std::size_t value = 0;   // index of its first value on an ascii line
};

struct PcdHeader {
  std::vector<Field> fields;
  std::uint64_t width = 0, height = 1, points = 0;
  std::optional<Vec3> viewpoint;
  bool binary = false;
  std::size_t record_size = 0, values_per_point = 0;
  std::size_t data_offset = 0, data_line = 0;
  std::size_t fields_line = 0;
};

constexpr std::array<const char*, 6> kNames = {"x", "y", "z", "normal_x", "normal_y", "normal_z"};

bool scalar_of(char kind, std::uint64_t size, Scalar& out) {
  if (kind == 'F' && size == 4)
    out = Scalar::kF32;
  else if (kind == 'F' && size == 8)
    out = Scalar::kF64;
  else if (kind == 'I' && size == 1)
    out = Scalar::kI8;
  else if (kind == 'I' && size == 2)
    out = Scalar::kI16;
  else if (kind == 'I' && size == 4)
    out = Scalar::kI32;
  else if (kind == 'I' && size == 8)
    out = Scalar::kI64;
  else if (kind == 'U' && size == 1)
    out = Scalar::kU8;
  else if (kind == 'U' && size == 2)
    out = Scalar::kU16;
  else if (kind == 'U' && size == 4)
    out = Scalar::kU32;
  else if (kind == 'U' && size == 8)
    out = Scalar::kU64;
  else
    return false;
  return true;
}

class HeaderReader {
 public:
  HeaderReader(std::string_view bytes, const std::string& source)
      : cursor_(bytes), source_(source) {}

  PcdHeader read() {
    TextLine line;
    std::vector<std::string_view> f;
    std::vector<std::size_t> size_line(3, 0);  // lines of SIZE, TYPE, COUNT (0 = absent)
    std::vector<std::string_view> sizes, types, counts;
    bool points_seen = false, width_seen = false, data_seen = false;
    std::uint64_t declared_points = 0;
    while (!data_seen) {
      if (!cursor_.next(line)) {
        fail_at_line(source_, cursor_.line(),
                     "the header has no 'DATA' line (truncated file or not a PCD file)");
      }
      split_fields(line.text, f);
      if (f.empty() || f[0].front() == '#') continue;
      const std::string key(f[0]);
      if (!seen_.insert_unique(key)) {
        fail_at_line(source_, line.number, "'" + key + "' appears twice in the header");
      }
      if (key == "VERSION") {
        if (f.size() != 2 || (f[1] != "0.7" && f[1] != ".7")) {
          fail_at_line(source_, line.number, "VERSION: expected 0.7");
        }
      } else if (key == "FIELDS") {
        if (f.size() < 2) fail_at_line(source_, line.number, "FIELDS: expected field names");
        header_.fields_line = line.number;
        for (std::size_t i = 1; i < f.size(); ++i) {
          Field field;
          field.name = std::string(f[i]);
          header_.fields.push_back(field);
        }
      } else if (key == "SIZE" || key == "TYPE" || key == "COUNT") {
        auto& list = key == "SIZE" ? sizes : key == "TYPE" ? types : counts;
        list.assign(f.begin() + 1, f.end());
        size_line[key == "SIZE" ? 0 : key == "TYPE" ? 1 : 2] = line.number;
      } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
        std::uint64_t value = 0;
        if (f.size() != 2 || !parse_count(f[1], value)) {
          fail_at_line(source_, line.number,
                       key + ": expected one non-negative integer below 2^64");
        }
        if (key == "WIDTH") {
          header_.width = value;
          width_seen = true;
        } else if (key == "HEIGHT") {
          header_.height = value;
        } else {
          declared_points = value;
          points_seen = true;
        }
      } else if (key == "VIEWPOINT") {
        std::array<double, 7> v{};
        bool ok = f.size() == 8;
        for (std::size_t i = 0; ok && i < 7; ++i)
          ok = parse_double(f[i + 1], v[i]) && std::isfinite(v[i]);
        if (!ok) {
          fail_at_line(source_, line.number,
                       "VIEWPOINT: expected 7 finite numbers (tx ty tz qw qx qy qz)");
        }
        header_.viewpoint = Vec3(v[0], v[1], v[2]);
      } else if (key == "DATA") {
        if (f.size() != 2) fail_at_line(source_, line.number, "DATA: expected ascii or binary");
        if (f[1] == "binary_compressed") {
          fail_at_line(source_, line.number,
                       "DATA binary_compressed is not supported; save the cloud as binary or "
                       "ascii");
        }
        if (f[1] != "ascii" && f[1] != "binary") {
          fail_at_line(source_, line.number,
                       "DATA: expected ascii or binary, got '" + std::string(f[1]) + "'");
        }
        header_.binary = f[1] == "binary";
        data_seen = true;
      } else {
        fail_at_line(source_, line.number,
                     "unknown header line '" + key +
                         "'; expected VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, "
                         "VIEWPOINT, POINTS or DATA");
      }
    }
    header_.data_offset = cursor_.offset();
    header_.data_line = cursor_.line();
    const std::size_t data_line = line.number;
    if (header_.fields.empty()) fail_at_line(source_, data_line, "missing FIELDS line");
    if (sizes.empty()) fail_at_line(source_, data_line, "missing SIZE line");
    if (types.empty()) fail_at_line(source_, data_line, "missing TYPE line");
    if (!width_seen) fail_at_line(source_, data_line, "missing WIDTH line");
    const std::size_t n = header_.fields.size();
    auto same_length = [&](const std::vector<std::string_view>& list, const char* name,
                           std::size_t at) {
      if (list.size() != n) {
        fail_at_line(source_, at,
                     std::string(name) + ": expected " + std::to_string(n) +
                         " entries (one per field in FIELDS), got " + std::to_string(list.size()));
      }
    };
    same_length(sizes, "SIZE", size_line[0]);
    same_length(types, "TYPE", size_line[1]);
    if (!counts.empty()) same_length(counts, "COUNT", size_line[2]);
    std::size_t offset = 0, values = 0;
    for (std::size_t i = 0; i < n; ++i) {
      Field& field = header_.fields[i];
      if (!parse_count(sizes[i], field.size)) {
        fail_at_line(source_, size_line[0],
                     "SIZE of field '" + field.name + "': expected 1, 2, 4 or 8");
      }
      if (types[i].size() != 1) {
        fail_at_line(source_, size_line[1],
                     "TYPE of field '" + field.name + "': expected I, U or F");
      }
      field.kind = types[i][0];
      if (!scalar_of(field.kind, field.size, field.type)) {
        fail_at_line(source_, size_line[1],
                     "field '" + field.name + "': TYPE " + std::string(types[i]) + " with SIZE " +
                         std::string(sizes[i]) +
                         " is not a PCD type (expected I or U with SIZE 1, 2, 4, 8, or F with "
                         "SIZE 4 or 8)");
      }
      if (!counts.empty() &&
          (!parse_count(counts[i], field.count) || field.count == 0 || field.count > (1u << 20))) {
        fail_at_line(source_, size_line[2],
                     "COUNT of field '" + field.name + "': expected an integer in [1, 2^20]");
      }
      field.offset = offset;
      field.value = values;
      offset += static_cast<std::size_t>(field.size * field.count);
      values += static_cast<std::size_t>(field.count);
    }
    header_.record_size = offset;
    header_.values_per_point = values;
    if (header_.height != 0 && header_.width > UINT64_MAX / header_.height) {
      fail_at_line(source_, data_line, "WIDTH * HEIGHT overflows");
    }
    const std::uint64_t product = header_.width * header_.height;
    header_.points = points_seen ? declared_points : product;
    if (header_.points != product) {
      fail_at_line(source_, data_line,
                   "POINTS " + std::to_string(header_.points) +
                       " != WIDTH * HEIGHT = " + std::to_string(product));
    }
    return header_;
  }

 private:
  struct SeenKeys {
    std::vector<std::string> keys;
    bool insert_unique(const std::string& key) {
      for (const std::string& k : keys)
        if (k == key) return false;
      keys.push_back(key);
      return true;
    }
  };
  LineCursor cursor_;
  const std::string& source_;
  PcdHeader header_;
  SeenKeys seen_;
};

// Index into header.fields of x y z normal_x normal_y normal_z (-1 = absent), checked.
std::array<int, 6> locate_fields(const PcdHeader& header, const std::string& source,
                                 bool& normals) {
  std::array<int, 6> index{-1, -1, -1, -1, -1, -1};
  for (std::size_t i = 0; i < header.fields.size(); ++i) {
    for (int k = 0; k < 6; ++k) {
      if (header.fields[i].name == kNames[k]) {
        if (index[k] >= 0) {
          fail_at_line(source, header.fields_line,
                       std::string("FIELDS: '") + kNames[k] + "' appears twice");
        }
        index[k] = static_cast<int>(i);
      }
    }
  }
  for (int k = 0; k < 6; ++k) {
    if (index[k] < 0) {
      if (k < 3) {
        fail_at_line(source, header.fields_line,
                     std::string("FIELDS: missing '") + kNames[k] + "'");
      }
      continue;
    }
    const Field& field = header.fields[static_cast<std::size_t>(index[k])];
    if (field.kind != 'F' || field.count != 1) {
      fail_at_line(source, header.fields_line,
                   "field '" + field.name + "': expected TYPE F (SIZE 4 or 8) and COUNT 1");
    }
  }
  const int n = (index[3] >= 0) + (index[4] >= 0) + (index[5] >= 0);
  if (n != 0 && n != 3) {
    fail_at_line(source, header.fields_line,
                 "FIELDS: expected all of normal_x, normal_y, normal_z or none");
  }
  normals = n == 3;
  return index;
}

std::string point_name(std::uint64_t i, std::uint64_t n) {
  return "point #" + std::to_string(i) + " of " + std::to_string(n);
}

[[noreturn]] void report(const std::array<double, 3>& v, int first,
                         const std::function<void(int, const std::string&)>& fail) {
  for (int k = 0; k < 3; ++k) {
    // Coordinates: NaN marks an invalid point (skipped); only inf and out-of-range fail here.
    const bool bad =
        first == 0 ? (!std::isnan(v[k]) && !CloudBuilder::in_range(v[k])) : std::isinf(v[k]);
    if (bad) fail(first + k, bad_coordinate(v[k], kNames[first + k]));
  }
  fail(first, "bad value");
  std::abort();  // fail always throws
}

PointCloud read_binary(std::string_view bytes, const PcdHeader& header,
                       const std::array<int, 6>& index, bool normals, const std::string& source) {
  const std::size_t left = bytes.size() - header.data_offset;
  const std::size_t size = header.record_size;
  if (size == 0 || header.points > left / size) {
    fail_at_byte(source, header.data_offset, "DATA binary",
                 "the header declares " + std::to_string(header.points) + " points of " +
                     std::to_string(size) + " bytes but only " + std::to_string(left) +
                     " bytes follow (truncated file or wrong POINTS)");
  }
  const std::size_t used = static_cast<std::size_t>(header.points) * size;
  if (used != left) {
    fail_at_byte(source, header.data_offset + used, "after the last point",
                 std::to_string(left - used) + " bytes left over: POINTS does not match the data");
  }
  CloudBuilder cloud(normals, true);
  cloud.reserve(static_cast<std::size_t>(header.points));
  std::array<std::size_t, 6> offset{};
  std::array<Scalar, 6> type{};
  for (int k = 0; k < 6; ++k) {
    if (index[k] < 0) continue;
    offset[k] = header.fields[static_cast<std::size_t>(index[k])].offset;
    type[k] = header.fields[static_cast<std::size_t>(index[k])].type;
  }
  const char* base = bytes.data() + header.data_offset;
  for (std::uint64_t i = 0; i < header.points; ++i) {
    const char* r = base + i * size;
    auto fail = [&](int k, const std::string& message) {
      fail_at_byte(source, header.data_offset + i * size + offset[k],
                   point_name(i, header.points) + ", field '" + kNames[k] + "'", message);
    };
    const std::array<double, 3> p = {read_scalar(r + offset[0], type[0], false),
                                     read_scalar(r + offset[1], type[1], false),
                                     read_scalar(r + offset[2], type[2], false)};
    if (!cloud.add(p[0], p[1], p[2])) report(p, 0, fail);
    if (normals) {
      const std::array<double, 3> n = {read_scalar(r + offset[3], type[3], false),
                                       read_scalar(r + offset[4], type[4], false),
                                       read_scalar(r + offset[5], type[5], false)};
      if (!cloud.add_normal(n[0], n[1], n[2])) report(n, 3, fail);
    }
  }
  return cloud.finish(source);
}

PointCloud read_ascii(std::string_view bytes, const PcdHeader& header,
                      const std::array<int, 6>& index, bool normals, const std::string& source) {
  CloudBuilder cloud(normals, true);
  cloud.reserve(static_cast<std::size_t>(
      std::min<std::uint64_t>(header.points, (bytes.size() - header.data_offset) / 2 + 1)));
  LineCursor cursor(bytes, header.data_offset, header.data_line);
  TextLine line;
  std::vector<std::string_view> f;
  for (std::uint64_t i = 0; i < header.points; ++i) {
    do {
      if (!cursor.next(line)) {
        fail_at_line(source, cursor.line(),
                     "the file ends after " + std::to_string(i) + " of " +
                         std::to_string(header.points) +
                         " points (truncated file or wrong POINTS)");
      }
      split_fields(line.text, f);
    } while (f.empty());
    if (f.size() != header.values_per_point) {
      fail_at_line(source, line.number,
                   point_name(i, header.points) + ": expected " +
                       std::to_string(header.values_per_point) +
                       " values (the fields' COUNTs), got " + std::to_string(f.size()));
    }
    std::array<double, 6> v{};
    for (std::size_t t = 0; t < f.size(); ++t) {
      double value = 0.0;
      if (!parse_double(f[t], value)) {
        fail_at_line(source, line.number,
                     point_name(i, header.points) + ": value " + std::to_string(t + 1) +
                         ": expected a number, got '" + std::string(f[t]) + "'");
      }
      for (int k = 0; k < 6; ++k) {
        if (index[k] >= 0 && header.fields[static_cast<std::size_t>(index[k])].value == t)
          v[k] = value;
      }
    }
    auto fail = [&](int k, const std::string& message) {
      fail_at_line(source, line.number,
                   point_name(i, header.points) + ", field '" + kNames[k] + "': " + message);
    };
    if (!cloud.add(v[0], v[1], v[2])) report({v[0], v[1], v[2]}, 0, fail);
    if (normals && !cloud.add_normal(v[3], v[4], v[5])) report({v[3], v[4], v[5]}, 3, fail);
  }
  while (cursor.next(line)) {
    split_fields(line.text, f);
    if (!f.empty()) {
      fail_at_line(source, line.number,
                   "data after the last point: POINTS does not match the data");
    }
  }
  return cloud.finish(source);
}

}  // namespace

PointCloud parse_pcd(std::string_view bytes, const std::string& source) {
  const PcdHeader header = HeaderReader(bytes, source).read();
  bool normals = false;
  const std::array<int, 6> index = locate_fields(header, source, normals);
  PointCloud cloud = header.binary ? read_binary(bytes, header, index, normals, source)
                                   : read_ascii(bytes, header, index, normals, source);
  cloud.viewpoint = header.viewpoint;
  return cloud;
}

}  // namespace sphereguard::internal
