#include "sphereguard/io/trajectory_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "io/point_cloud_parse.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/core/file_bytes.hpp"

namespace sphereguard {

namespace {

using internal::fail_at_line;
using internal::split_cells;

// Joint k (1-based) of a header cell "q<k>" or "q<k>_deg", or a joint's name (`names`, one a
// joint or empty) with or without "_deg"; 0 for another column.
int joint_column(std::string_view cell, const std::vector<std::string>& names, bool& degrees) {
  for (int pass = 0; pass < 2; ++pass) {  // the name as it is first, then without "_deg"
    degrees = pass == 1;
    if (degrees && !(cell.size() > 4 && cell.substr(cell.size() - 4) == "_deg")) break;
    const std::string_view name = degrees ? cell.substr(0, cell.size() - 4) : cell;
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (!names[k].empty() && name == names[k]) return static_cast<int>(k) + 1;
    }
  }
  degrees = cell.size() > 4 && cell.substr(cell.size() - 4) == "_deg";
  if (degrees) cell.remove_suffix(4);
  if (cell.size() < 2 || cell[0] != 'q' || cell[1] == '0') return 0;
  int k = 0;
  for (const char c : cell.substr(1)) {
    if (c < '0' || c > '9' || k > 1000) return 0;
    k = 10 * k + (c - '0');
  }
  return k;
}

// The separator a line that is not comma-separated seems to use: "';'-separated fields",
// "tab-separated fields", "'|'-separated fields" or "space-separated fields"; "" for none.
std::string separator_found(std::string_view line) {
  if (line.find(';') != std::string_view::npos) return "';'-separated fields";
  if (line.find('|') != std::string_view::npos) return "'|'-separated fields";
  if (line.find(',') != std::string_view::npos) return "";
  const std::size_t first = line.find_first_not_of(" \t");
  const std::size_t last = line.find_last_not_of(" \t");
  const std::string_view inner = line.substr(first, last - first + 1);
  if (inner.find('\t') != std::string_view::npos) return "tab-separated fields";
  if (inner.find(' ') != std::string_view::npos) return "space-separated fields";
  return "";
}

// "q3", or "q3 ('elbow_joint')" when the robot names its joints.
std::string joint_label(int k, const std::vector<std::string>& names) {
  const std::string q = "q" + std::to_string(k);
  const std::size_t i = static_cast<std::size_t>(k - 1);
  return i < names.size() && !names[i].empty() ? q + " ('" + names[i] + "')" : q;
}

}  // namespace

JointTrajectory parse_trajectory_csv(const std::string& text, const std::string& source, int dof,
                                     const std::vector<double>& max_abs_rad,
                                     const std::vector<std::string>& joint_names) {
  if (dof <= 0) throw InputError(source + ": the robot has no joints");
  internal::LineCursor lines(text);
  internal::TextLine line;
  std::vector<std::string_view> cells;
  // Header: the first line that is not blank.
  std::vector<int> column_joint;         // per column: joint index 0..dof-1, or -1 (ignored)
  std::vector<std::string> column_name;  // per column: its header cell without "_deg"
  std::size_t header_line = 0;
  JointTrajectory out;
  while (lines.next(line)) {
    if (line.text.find_first_not_of(" \t") == std::string_view::npos) continue;
    header_line = line.number;
    split_cells(line.text, cells);
    std::vector<int> seen(static_cast<std::size_t>(dof), 0);
    int unit = -1;  // 0 rad, 1 deg
    for (const std::string_view cell : cells) {
      bool degrees = false;
      const int k = joint_column(cell, joint_names, degrees);
      column_name.emplace_back(degrees ? cell.substr(0, cell.size() - 4) : cell);
      if (k == 0) {
        column_joint.push_back(-1);
        continue;
      }
      if (k > dof) {
        fail_at_line(source, line.number,
                     "column '" + std::string(cell) + "': the robot has " + std::to_string(dof) +
                         " joints (expected q1..q" + std::to_string(dof) + ")");
      }
      if (seen[static_cast<std::size_t>(k - 1)]++) {
        fail_at_line(source, line.number,
                     "joint column " + joint_label(k, joint_names) + " given twice");
      }
      if (unit >= 0 && unit != (degrees ? 1 : 0)) {
        fail_at_line(source, line.number,
                     "joint columns mix q<k> (rad) and q<k>_deg (deg): expected one unit");
      }
      unit = degrees ? 1 : 0;
      column_joint.push_back(k - 1);
    }
    for (int k = 0; k < dof; ++k) {
      if (!seen[static_cast<std::size_t>(k)]) {
        const std::string separator = separator_found(line.text);
        fail_at_line(source, line.number,
                     "header: expected " +
                         std::string(separator.empty() ? "" : "comma-separated ") +
                         "joint columns q1..q" + std::to_string(dof) + " (rad) or q1_deg..q" +
                         std::to_string(dof) + "_deg" +
                         (joint_names.empty() ? "" : " or the robot's joint names (+ _deg)") +
                         (separator.empty() ? ", missing " + joint_label(k + 1, joint_names)
                                            : ", found " + separator));
      }
    }
    out.degrees = unit == 1;
    break;
  }
  if (header_line == 0)
    throw InputError(source + ": empty file, expected a CSV header q1..q" + std::to_string(dof));
  const double scale = out.degrees ? M_PI / 180.0 : 1.0;
  while (lines.next(line)) {
    if (line.text.find_first_not_of(" \t") == std::string_view::npos) continue;
    split_cells(line.text, cells);
    if (cells.size() != column_joint.size()) {
      const std::string separator = separator_found(line.text);
      const std::string expected = std::to_string(column_joint.size());
      if (separator.empty()) {
        fail_at_line(source, line.number,
                     "expected " + expected + " cells as in the header, got " +
                         std::to_string(cells.size()));
      }
      fail_at_line(
          source, line.number,
          "expected " + expected + " comma-separated " +
              (column_joint.size() == static_cast<std::size_t>(dof) ? "joint values"
                                                                    : "cells as in the header") +
              ", found " + separator);
    }
    Eigen::VectorXd q(dof);
    int empty = 0;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const int j = column_joint[c];
      if (j < 0) continue;
      if (cells[c].empty()) {
        ++empty;
        continue;
      }
      double value = 0.0;
      if (!internal::parse_double(cells[c], value) || !std::isfinite(value)) {
        fail_at_line(
            source, line.number,
            column_name[c] + ": expected a finite number, got '" + std::string(cells[c]) + "'");
      }
      const std::size_t joint = static_cast<std::size_t>(j);
      if (!out.degrees && joint < max_abs_rad.size() && std::abs(value) > max_abs_rad[joint]) {
        char text[240];
        std::snprintf(text, sizeof text,
                      " holds %g, more than the %.3g rad a joint of this robot can reach plus one "
                      "turn: degrees? use ",
                      value, max_abs_rad[joint]);
        fail_at_line(source, line.number,
                     "column " + column_name[c] + text + column_name[c] + "_deg");
      }
      q[j] = value * scale;
    }
    if (empty != 0 && empty != dof) {
      fail_at_line(source, line.number,
                   "some joint cells are empty: expected all " + std::to_string(dof) +
                       " (a configuration) or none (a missing one)");
    }
    out.configurations.push_back(empty == 0 ? std::optional<Eigen::VectorXd>(q) : std::nullopt);
    out.lines.push_back(static_cast<int>(line.number));
  }
  if (out.configurations.empty()) {
    fail_at_line(source, header_line, "no configurations after the header");
  }
  return out;
}

JointTrajectory load_trajectory_csv(const std::filesystem::path& path, int dof,
                                    const std::vector<double>& max_abs_rad,
                                    const std::vector<std::string>& joint_names) {
  return parse_trajectory_csv(read_text_file(path, "trajectory CSV"), path.string(), dof,
                              max_abs_rad, joint_names);
}

std::vector<std::string> joint_name_list(const RobotModel& model) {
  std::vector<std::string> out;
  for (const Joint& joint : model.joints) out.push_back(joint.name);
  return out;
}

std::vector<double> plausible_radians(const RobotModel& model) {
  std::vector<double> out;
  for (const Joint& joint : model.joints) {
    out.push_back(2.0 * M_PI + std::max(std::abs(joint.min), std::abs(joint.max)));
  }
  return out;
}

}  // namespace sphereguard
