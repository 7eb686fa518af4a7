#include "sphereguard/io/point_cloud_file.hpp"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstdlib>

#include "io/point_cloud_parse.hpp"
#include "sphereguard/core/file_bytes.hpp"

namespace sphereguard {

namespace internal {

std::size_t scalar_size(Scalar type) {
  switch (type) {
    case Scalar::kI8:
    case Scalar::kU8:
      return 1;
    case Scalar::kI16:
    case Scalar::kU16:
      return 2;
    case Scalar::kI32:
    case Scalar::kU32:
    case Scalar::kF32:
      return 4;
    case Scalar::kI64:
    case Scalar::kU64:
    case Scalar::kF64:
      return 8;
  }
  return 1;
}

namespace {
template <typename T>
T load(const char* p, bool big_endian) noexcept {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, p, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big))
    std::reverse(bytes, bytes + sizeof(T));
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}
}  // namespace

double read_scalar(const char* p, Scalar type, bool big_endian) noexcept {
  switch (type) {
    case Scalar::kI8:
      return load<std::int8_t>(p, big_endian);
    case Scalar::kU8:
      return load<std::uint8_t>(p, big_endian);
    case Scalar::kI16:
      return load<std::int16_t>(p, big_endian);
    case Scalar::kU16:
      return load<std::uint16_t>(p, big_endian);
    case Scalar::kI32:
      return load<std::int32_t>(p, big_endian);
    case Scalar::kU32:
      return load<std::uint32_t>(p, big_endian);
    case Scalar::kI64:
      return static_cast<double>(load<std::int64_t>(p, big_endian));
    case Scalar::kU64:
      return static_cast<double>(load<std::uint64_t>(p, big_endian));
    case Scalar::kF32:
      return load<float>(p, big_endian);
    case Scalar::kF64:
      return load<double>(p, big_endian);
  }
  return 0.0;
}

bool LineCursor::next(TextLine& out) {
  if (pos_ >= data_.size()) return false;
  const std::size_t end = data_.find('\n', pos_);
  const std::size_t stop = end == std::string_view::npos ? data_.size() : end;
  std::string_view text = data_.substr(pos_, stop - pos_);
  if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
  pos_ = end == std::string_view::npos ? data_.size() : end + 1;
  out = {text, ++line_};
  return true;
}

void split_fields(std::string_view line, std::vector<std::string_view>& out, bool commas) {
  out.clear();
  std::size_t i = 0;
  auto separator = [&](char c) { return c == ' ' || c == '\t' || (commas && c == ','); };
  while (i < line.size()) {
    while (i < line.size() && separator(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !separator(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
}

void split_cells(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  auto trim = [](std::string_view cell) {
    while (!cell.empty() && (cell.front() == ' ' || cell.front() == '\t')) cell.remove_prefix(1);
    while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\t')) cell.remove_suffix(1);
    return cell;
  };
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == ',') {
      out.push_back(trim(line.substr(start, i - start)));
      start = i + 1;
    }
  }
}

bool parse_double(std::string_view token, double& out) noexcept {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  if (ec == std::errc::result_out_of_range && end == token.data() + token.size()) {
    // Overflow (+-HUGE_VAL, refused later as out of range) or underflow (0): strtod says which.
    out = std::strtod(std::string(token).c_str(), nullptr);
    return true;
  }
  return ec == std::errc() && end == token.data() + token.size();
}

bool parse_count(std::string_view token, std::uint64_t& out) noexcept {
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && end == token.data() + token.size();
}

namespace {
// Messages quote the file's own text, which may be binary garbage: escape what is not printable
// ASCII and cut very long messages.
std::string printable(const std::string& text) {
  constexpr std::size_t kMax = 600;
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) {
      out += c;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", u);
      out += hex;
    }
    if (out.size() > kMax) return out + "...";
  }
  return out;
}
}  // namespace

void fail_at_line(const std::string& source, std::size_t line, const std::string& message) {
  throw InputError(source + ":" + std::to_string(line) + ": " + printable(message));
}

void fail_at_byte(const std::string& source, std::size_t offset, const std::string& where,
                  const std::string& message) {
  throw InputError(source + ": byte offset " + std::to_string(offset) + " (" + printable(where) +
                   "): " + printable(message));
}

std::string bad_coordinate(double value, const char* name) {
  char buffer[160];
  if (std::isnan(value) || std::isinf(value)) {
    std::snprintf(buffer, sizeof buffer, "%s: expected a finite number, got %s", name,
                  std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf"));
    return buffer;
  }
  try {
    require_world_coordinate(value, name);  // the one coordinate rule, and its message
  } catch (const InputError& e) {
    return e.what();
  }
  return std::string(name) + ": expected a coordinate within the accepted range";
}

void CloudBuilder::reserve(std::size_t n) {
  cloud_.points.reserve(n);
  if (has_normals_) cloud_.normals.reserve(n);
}

bool CloudBuilder::add_normal(double x, double y, double z) {
  if (skipped_last_) return true;
  if (std::isinf(x) || std::isinf(y) || std::isinf(z)) return false;
  Eigen::Vector3f n = Eigen::Vector3f::Zero();
  const double norm = std::sqrt(x * x + y * y + z * z);
  if (std::isfinite(norm) && norm > 0.0) {
    n = Eigen::Vector3f(static_cast<float>(x / norm), static_cast<float>(y / norm),
                        static_cast<float>(z / norm));
  }
  cloud_.normals.push_back(n);
  return true;
}

PointCloud CloudBuilder::finish(const std::string& source) {
  if (cloud_.points.empty()) {
    throw InputError(source + ": the cloud has no points" +
                     (cloud_.skipped_invalid > 0
                          ? " (all " + std::to_string(cloud_.skipped_invalid) +
                                " points are invalid: NaN coordinates)"
                          : std::string()));
  }
  return std::move(cloud_);
}

}  // namespace internal

namespace {

bool starts_with(std::string_view text, std::string_view prefix) {
  return text.substr(0, prefix.size()) == prefix;
}

// The format from the first bytes: "ply" opens a PLY file; a PCD header has VERSION or FIELDS
// lines (PCL writes "# .PCD" first).
CloudFormat sniff(std::string_view head) {
  if (starts_with(head, "ply")) return CloudFormat::kPly;
  if (starts_with(head, "# .PCD") || starts_with(head, "VERSION") || starts_with(head, "FIELDS"))
    return CloudFormat::kPcd;
  return CloudFormat::kAuto;
}

}  // namespace

const char* cloud_format_name(CloudFormat format) {
  switch (format) {
    case CloudFormat::kPly:
      return "ply";
    case CloudFormat::kPcd:
      return "pcd";
    case CloudFormat::kXyz:
      return "xyz";
    case CloudFormat::kAuto:
      break;
  }
  return "auto";
}

CloudFormat detect_cloud_format(const std::filesystem::path& path, std::string_view head) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".ply") return CloudFormat::kPly;
  if (ext == ".pcd") return CloudFormat::kPcd;
  if (ext == ".xyz" || ext == ".txt") return CloudFormat::kXyz;
  const CloudFormat sniffed = sniff(head);
  if (sniffed != CloudFormat::kAuto) return sniffed;
  throw InputError(path.string() +
                   ": unknown point-cloud format: expected a .ply, .pcd, .xyz or .txt file (or a "
                   "PLY/PCD header)");
}

PointCloud parse_point_cloud(std::string_view bytes, CloudFormat format,
                             const std::string& source) {
  if (bytes.empty()) throw InputError(source + ": empty file, expected a point cloud");
  if (format == CloudFormat::kAuto) format = sniff(bytes.substr(0, 64));
  switch (format) {
    case CloudFormat::kPly:
      return internal::parse_ply(bytes, source);
    case CloudFormat::kPcd:
      return internal::parse_pcd(bytes, source);
    case CloudFormat::kXyz:
    case CloudFormat::kAuto:  // no header: plain x y z lines
      return internal::parse_xyz(bytes, source);
  }
  return internal::parse_xyz(bytes, source);
}

PointCloud load_point_cloud(const std::filesystem::path& path, CloudFormat format) {
  const FileBytes file = read_file_bytes(path, "point-cloud file");
  const std::string_view bytes = file.view();
  if (format == CloudFormat::kAuto) {
    format = detect_cloud_format(path, bytes.substr(0, 64));
  }
  return parse_point_cloud(bytes, format, path.string());
}

namespace {

template <typename T>
void append_raw(std::string& out, T value, bool big_endian) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big))
    std::reverse(bytes, bytes + sizeof(T));
  out.append(bytes, sizeof(T));
}

void append_text_point(std::string& out, const PointCloud& cloud, std::size_t i) {
  char line[160];
  const Eigen::Vector3f& p = cloud.points[i];
  int n = std::snprintf(line, sizeof line, "%.9g %.9g %.9g", p.x(), p.y(), p.z());
  if (!cloud.normals.empty()) {
    const Eigen::Vector3f& q = cloud.normals[i];
    n += std::snprintf(line + n, sizeof line - n, " %.9g %.9g %.9g", q.x(), q.y(), q.z());
  }
  out.append(line, static_cast<std::size_t>(n));
  out += '\n';
}

void append_binary_point(std::string& out, const PointCloud& cloud, std::size_t i,
                         bool big_endian) {
  for (int k = 0; k < 3; ++k) append_raw(out, cloud.points[i][k], big_endian);
  if (!cloud.normals.empty()) {
    for (int k = 0; k < 3; ++k) append_raw(out, cloud.normals[i][k], big_endian);
  }
}

}  // namespace

std::string write_ply(const PointCloud& cloud, PlyEncoding encoding) {
  const bool normals = !cloud.normals.empty();
  std::string out = "ply\nformat ";
  out += encoding == PlyEncoding::kAscii                ? "ascii"
         : encoding == PlyEncoding::kBinaryLittleEndian ? "binary_little_endian"
                                                        : "binary_big_endian";
  out += " 1.0\ncomment sphereguard\nelement vertex " + std::to_string(cloud.points.size()) +
         "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  out += "end_header\n";
  out.reserve(out.size() + cloud.points.size() * (normals ? 24 : 12));
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    if (encoding == PlyEncoding::kAscii) {
      append_text_point(out, cloud, i);
    } else {
      append_binary_point(out, cloud, i, encoding == PlyEncoding::kBinaryBigEndian);
    }
  }
  return out;
}

std::string write_pcd(const PointCloud& cloud, bool binary) {
  const bool normals = !cloud.normals.empty();
  const std::string n = std::to_string(cloud.points.size());
  std::string out = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n";
  out += normals ? "FIELDS x y z normal_x normal_y normal_z\nSIZE 4 4 4 4 4 4\nTYPE F F F F F F\n"
                   "COUNT 1 1 1 1 1 1\n"
                 : "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  out += "WIDTH " + n + "\nHEIGHT 1\n";
  if (cloud.viewpoint) {
    char line[128];
    std::snprintf(line, sizeof line, "VIEWPOINT %.9g %.9g %.9g 1 0 0 0\n", cloud.viewpoint->x(),
                  cloud.viewpoint->y(), cloud.viewpoint->z());
    out += line;
  } else {
    out += "VIEWPOINT 0 0 0 1 0 0 0\n";
  }
  out += "POINTS " + n + "\nDATA " + (binary ? "binary" : "ascii") + "\n";
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    if (binary) {
      append_binary_point(out, cloud, i, false);
    } else {
      append_text_point(out, cloud, i);
    }
  }
  return out;
}

}  // namespace sphereguard
