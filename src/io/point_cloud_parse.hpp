#pragma once
// Shared pieces of the point-cloud readers: scalar types, text lines, numbers, and the cloud
// being filled (which refuses non-finite coordinates).
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "sphereguard/core/error.hpp"
#include "sphereguard/core/world_range.hpp"
#include "sphereguard/io/point_cloud_file.hpp"

namespace sphereguard::internal {

/// Binary scalar types of PLY and PCD properties.
enum class Scalar : std::uint8_t { kI8, kU8, kI16, kU16, kI32, kU32, kI64, kU64, kF32, kF64 };

/// Bytes of one scalar.
std::size_t scalar_size(Scalar type);

/// Reads one scalar at p (no alignment needed) and widens it to double.
double read_scalar(const char* p, Scalar type, bool big_endian) noexcept;

/// One text line: its content (no newline, no trailing '\r') and its 1-based number.
struct TextLine {
  std::string_view text;
  std::size_t number = 0;
};

/// Walks `data` line by line from `offset`; tracks line numbers and the byte offset reached. A
/// UTF-8 byte-order mark at the very start (spreadsheet CSV exports write one) is skipped.
class LineCursor {
 public:
  LineCursor(std::string_view data, std::size_t offset = 0, std::size_t line = 0)
      : data_(data), pos_(offset), line_(line) {
    if (pos_ == 0 && data_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
  }
  /// The next line, or false at the end of the data.
  bool next(TextLine& out);
  std::size_t offset() const noexcept { return pos_; }
  std::size_t line() const noexcept { return line_; }
  bool at_end() const noexcept { return pos_ >= data_.size(); }

 private:
  std::string_view data_;
  std::size_t pos_ = 0, line_ = 0;
};

/// Splits on spaces, tabs (and commas when `commas`) into `out` (reused; views into `line`).
void split_fields(std::string_view line, std::vector<std::string_view>& out, bool commas = false);

/// Comma-separated cells into `out` (reused; views into `line`), empty ones kept, spaces and tabs
/// around each trimmed: the CSV rows of trajectories and targets.
void split_cells(std::string_view line, std::vector<std::string_view>& out);

/// Parses a whole token as a double (std::from_chars; a leading '+' is accepted). NaN and
/// infinities parse; callers decide about them.
bool parse_double(std::string_view token, double& out) noexcept;

/// Parses a whole token as an unsigned decimal count.
bool parse_count(std::string_view token, std::uint64_t& out) noexcept;

/// "<source>:<line>: <message>".
[[noreturn]] void fail_at_line(const std::string& source, std::size_t line,
                               const std::string& message);

/// "<source>: byte offset <offset> (<where>): <message>".
[[noreturn]] void fail_at_byte(const std::string& source, std::size_t offset,
                               const std::string& where, const std::string& message);

/// Largest accepted |coordinate| in a file (m): the one rule of core/world_range.hpp (points are
/// stored as float; the certificate counts their rounding).
inline constexpr double kMaxCoordinate = kMaxWorldCoordinate;

/// The cloud being read: appends points, skipping or refusing non-finite values by the format's
/// rule. `where` strings are only built on the error path.
class CloudBuilder {
 public:
  CloudBuilder(bool has_normals, bool skip_nan_points)
      : has_normals_(has_normals), skip_nan_(skip_nan_points) {}
  void reserve(std::size_t n);
  /// Adds a point; returns false when a coordinate is not finite or beyond +-kMaxCoordinate (the
  /// caller reports it). A point with a NaN coordinate is skipped and counted instead when the
  /// format's rule says so (PCD), and true is returned.
  bool add(double x, double y, double z) {
    skipped_last_ = false;
    if (in_range(x) && in_range(y) && in_range(z)) {
      cloud_.points.emplace_back(static_cast<float>(x), static_cast<float>(y),
                                 static_cast<float>(z));
      return true;
    }
    if (skip_nan_ && (std::isnan(x) || std::isnan(y) || std::isnan(z)) && !std::isinf(x) &&
        !std::isinf(y) && !std::isinf(z)) {
      ++cloud_.skipped_invalid;
      skipped_last_ = true;
      return true;
    }
    return false;
  }
  static bool in_range(double v) noexcept { return std::fabs(v) <= kMaxCoordinate; }
  /// Adds the normal of the point just added (ignored when that point was skipped); NaN gives the
  /// zero normal (unknown); returns false for an infinite component.
  bool add_normal(double x, double y, double z);
  PointCloud finish(const std::string& source);

 private:
  PointCloud cloud_;
  bool has_normals_ = false, skip_nan_ = false, skipped_last_ = false;
};

/// The message for a coordinate that is not finite or out of range, for field `name`.
std::string bad_coordinate(double value, const char* name);

PointCloud parse_ply(std::string_view bytes, const std::string& source);
PointCloud parse_pcd(std::string_view bytes, const std::string& source);
PointCloud parse_xyz(std::string_view bytes, const std::string& source);

}  // namespace sphereguard::internal
