#include "sphereguard/io/targets_file.hpp"

#include <array>
#include <cmath>
#include <string_view>

#include "io/point_cloud_parse.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/core/file_bytes.hpp"

namespace sphereguard {

namespace {

using internal::fail_at_line;

// Accepted columns: the six numbers, then the optional texts.
constexpr std::array<std::string_view, 8> kColumns = {"x",  "y",  "z",    "nx",
                                                      "ny", "nz", "name", "segment"};
constexpr std::size_t kNumbers = 6;
constexpr const char* kExpected = "expected the columns x,y,z,nx,ny,nz and optionally name,segment";

// Per header cell, its index in kColumns; InputError for an unknown, repeated or missing column.
std::vector<std::size_t> header_columns(const std::vector<std::string_view>& cells,
                                        const std::string& source, std::size_t line) {
  std::vector<std::size_t> out;
  std::array<bool, kColumns.size()> seen{};
  for (const std::string_view cell : cells) {
    std::size_t k = 0;
    while (k < kColumns.size() && kColumns[k] != cell) ++k;
    if (k == kColumns.size()) {
      fail_at_line(
          source, line,
          "header: unknown column '" + std::string(cell) + "': " + kExpected +
              (cell.find_first_of(";\t |") != std::string_view::npos ? " (separated by commas)"
                                                                     : ""));
    }
    if (seen[k]) fail_at_line(source, line, "header: column '" + std::string(cell) + "' twice");
    seen[k] = true;
    out.push_back(k);
  }
  for (std::size_t k = 0; k < kNumbers; ++k) {
    if (!seen[k]) {
      fail_at_line(source, line,
                   "header: missing column '" + std::string(kColumns[k]) + "': " + kExpected);
    }
  }
  return out;
}

// One data row as a target (cells in header order, columns from header_columns).
PathTarget row_target(const std::vector<std::string_view>& cells,
                      const std::vector<std::size_t>& columns, const std::string& source,
                      std::size_t line) {
  double v[kNumbers] = {};
  std::string texts[2];
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const std::size_t k = columns[c];
    if (k >= kNumbers) {
      texts[k - kNumbers] = std::string(cells[c]);
      continue;
    }
    if (!internal::parse_double(cells[c], v[k]) || !std::isfinite(v[k])) {
      fail_at_line(source, line,
                   "column " + std::string(kColumns[k]) + ": expected a finite number (m), got '" +
                       std::string(cells[c]) + "'");
    }
  }
  const std::string where = source + ":" + std::to_string(line);
  PathTarget target = make_path_target(Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5]), where);
  target.name = std::move(texts[0]);
  target.segment = std::move(texts[1]);
  return target;
}

}  // namespace

std::vector<PathTarget> parse_targets_csv(const std::string& text, const std::string& source) {
  internal::LineCursor lines(text);
  internal::TextLine line;
  std::vector<std::string_view> cells;
  std::vector<std::size_t> columns;
  std::size_t header_line = 0;
  std::vector<PathTarget> out;
  while (lines.next(line)) {
    if (line.text.find_first_not_of(" \t") == std::string_view::npos) continue;
    internal::split_cells(line.text, cells);
    if (header_line == 0) {
      header_line = line.number;
      columns = header_columns(cells, source, line.number);
      continue;
    }
    if (cells.size() != columns.size()) {
      fail_at_line(source, line.number,
                   "expected " + std::to_string(columns.size()) +
                       " comma-separated cells as in the header, got " +
                       std::to_string(cells.size()));
    }
    out.push_back(row_target(cells, columns, source, line.number));
  }
  if (header_line == 0) {
    throw InputError(source + ": empty file: " + kExpected +
                     " in a header row, then one target a row");
  }
  if (out.size() < 2) {
    fail_at_line(source, header_line,
                 "expected at least 2 targets after the header, got " + std::to_string(out.size()));
  }
  return out;
}

std::vector<PathTarget> load_targets_csv(const std::filesystem::path& path) {
  return parse_targets_csv(read_text_file(path, "targets CSV"), path.string());
}

}  // namespace sphereguard
