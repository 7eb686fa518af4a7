// The spellings of a robot's model kind and sphere model (docs/formats.md, robot section).
#include "sphereguard/robot/robot_config.hpp"

#include <array>
#include <utility>

#include "sphereguard/core/error.hpp"

namespace sphereguard {

namespace {

constexpr std::array<std::pair<RobotModelKind, const char*>, 3> kModelKinds{{
    {RobotModelKind::kDensoVm6083, "denso_vm6083"},
    {RobotModelKind::kDh, "dh"},
    {RobotModelKind::kUrdf, "urdf"},
}};

constexpr std::array<std::pair<SphereModel, const char*>, 6> kSphereModels{{
    {SphereModel::kPaper, "paper"},
    {SphereModel::kCovering, "covering"},
    {SphereModel::kUrdf, "urdf"},
    {SphereModel::kGenerate, "generate"},
    {SphereModel::kList, "list"},
    {SphereModel::kCurobo, "curobo"},
}};

template <typename Enum, std::size_t N>
const char* name_of(const std::array<std::pair<Enum, const char*>, N>& table, Enum value) {
  for (const auto& [v, name] : table) {
    if (v == value) return name;
  }
  return "?";
}

// The value spelt `text`; InputError "<field>: expected 'a', 'b' or 'c', got 'text'" (no
// "<field>: " when field is empty).
template <typename Enum, std::size_t N>
Enum parse_name(const std::array<std::pair<Enum, const char*>, N>& table, const std::string& text,
                const std::string& field) {
  std::string expected;
  for (std::size_t k = 0; k < N; ++k) {
    if (table[k].second == text) return table[k].first;
    expected += k == 0 ? "" : k + 1 == N ? " or " : ", ";
    expected += std::string("'") + table[k].second + "'";
  }
  throw InputError((field.empty() ? "" : field + ": ") + "expected " + expected + ", got '" + text +
                   "'");
}

}  // namespace

const char* to_string(RobotModelKind kind) {
  return name_of(kModelKinds, kind);
}

const char* to_string(SphereModel model) {
  return name_of(kSphereModels, model);
}

RobotModelKind parse_robot_model_kind(const std::string& text, const std::string& field) {
  return parse_name(kModelKinds, text, field);
}

SphereModel parse_sphere_model(const std::string& text, const std::string& field) {
  return parse_name(kSphereModels, text, field);
}

}  // namespace sphereguard
