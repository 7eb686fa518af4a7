// The spellings of RobotModelKind and SphereModel: every value round-trips, unknown names are
// refused naming the field and the accepted names.
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "sphereguard/core/error.hpp"
#include "sphereguard/robot/robot_config.hpp"

namespace sphereguard {
namespace {

// The message of parse(text), or "" when it does not throw.
template <typename Parse>
std::string refusal(Parse parse, const std::string& text, const std::string& field) {
  try {
    parse(text, field);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotConfig, ModelKindNamesRoundTrip) {
  const RobotModelKind all[] = {RobotModelKind::kDensoVm6083, RobotModelKind::kDh,
                                RobotModelKind::kUrdf};
  std::set<std::string> names;
  for (const RobotModelKind kind : all) {
    const std::string name = to_string(kind);
    EXPECT_TRUE(names.insert(name).second) << name << " spelt twice";
    EXPECT_EQ(parse_robot_model_kind(name, "model"), kind) << name;
  }
  EXPECT_EQ(names, (std::set<std::string>{"denso_vm6083", "dh", "urdf"}));
}

TEST(RobotConfig, SphereModelNamesRoundTrip) {
  const SphereModel all[] = {SphereModel::kPaper,    SphereModel::kCovering, SphereModel::kUrdf,
                             SphereModel::kGenerate, SphereModel::kList,     SphereModel::kCurobo};
  std::set<std::string> names;
  for (const SphereModel model : all) {
    const std::string name = to_string(model);
    EXPECT_TRUE(names.insert(name).second) << name << " spelt twice";
    EXPECT_EQ(parse_sphere_model(name, "spheres"), model) << name;
  }
  EXPECT_EQ(names,
            (std::set<std::string>{"paper", "covering", "urdf", "generate", "list", "curobo"}));
}

TEST(RobotConfig, UnknownNamesAreRefusedNamingFieldAndAcceptedNames) {
  // Near misses too: case, spacing and a prefix are not the name.
  for (const std::string bad : {"scara", "", "URDF", "dh ", "denso"}) {
    const std::string m = refusal(parse_robot_model_kind, bad, "robot.model");
    EXPECT_EQ(m, "robot.model: expected 'denso_vm6083', 'dh' or 'urdf', got '" + bad + "'");
  }
  for (const std::string bad : {"cubes", "", "Paper", "cover", "curobo.yml"}) {
    const std::string m = refusal(parse_sphere_model, bad, "--robot-spheres");
    EXPECT_EQ(m,
              "--robot-spheres: expected 'paper', 'covering', 'urdf', 'generate', 'list' or "
              "'curobo', got '" +
                  bad + "'");
  }
  // Without a field (the caller names the location) the message starts with what was expected.
  EXPECT_EQ(refusal(parse_sphere_model, "x", "").rfind("expected 'paper'", 0), 0u);
}

}  // namespace
}  // namespace sphereguard
