// Intruder files: every key read, placed as written; errors name the line and the key.
#include <gtest/gtest.h>

#include "sphereguard/core/error.hpp"
#include "sphereguard/io/intruder_file.hpp"

namespace sphereguard {
namespace {

TEST(IntruderFile, ReadsSpheresAndBoxes) {
  const std::vector<Intruder> in = parse_intruders(
      "intruders:\n"
      "  - name: hose\n    sphere: {radius: 0.04}\n"
      "    path: [{t_s: 1, position: [0.5, 0.2, 0.8]}, {t_s: 3, position: [-0.5, 0.2, 0.8]}]\n"
      "  - name: bracket\n    box: {half_extents: [0.1, 0.02, 0.03], rotation_rpy_deg: [0, 0, "
      "90]}\n"
      "    appears_s: 8\n    path: [{t_s: 0, position: [0, 0.5, 0.7]}]\n",
      "i.yaml");
  ASSERT_EQ(in.size(), 2u);
  EXPECT_FALSE(in[0].is_box);
  EXPECT_EQ(in[0].radius, 0.04);
  EXPECT_EQ(in[0].t_s, (std::vector<double>{1, 3}));
  EXPECT_EQ(in[0].path[1], Vec3(-0.5, 0.2, 0.8));
  const auto [mid, v] = intruder_state(in[0], 2.0);
  EXPECT_LT((mid - Vec3(0, 0.2, 0.8)).norm(), 1e-15);
  EXPECT_LT((v - Vec3(-0.5, 0, 0)).norm(), 1e-15);
  EXPECT_EQ(intruder_state(in[0], 9.0).second, Vec3::Zero());  // held after its path
  EXPECT_TRUE(in[1].is_box);
  EXPECT_EQ(in[1].appears_s, 8.0);
  EXPECT_LT((in[1].rotation * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-12);
}

std::string error_of_file(const std::string& text) {
  try {
    parse_intruders(text, "i.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(IntruderFile, ErrorsNameTheLineAndTheKey) {
  const std::string ok =
      "intruders:\n  - name: a\n    sphere: {radius: 0.1}\n"
      "    path: [{t_s: 0, position: [0, 0, 0]}]\n";
  EXPECT_EQ(error_of_file(ok), "");
  EXPECT_NE(error_of_file("intruders:\n  - name: a\n    path: [{t_s: 0, position: [0, 0, 0]}]\n")
                .find("exactly one of 'sphere'"),
            std::string::npos);
  EXPECT_NE(error_of_file("intruders:\n  - name: a\n    sphere: {radius: -1}\n"
                          "    path: [{t_s: 0, position: [0, 0, 0]}]\n")
                .find("i.yaml:3"),
            std::string::npos);
  EXPECT_NE(
      error_of_file("intruders:\n  - name: a\n    sphere: {radius: 0.1}\n"
                    "    path: [{t_s: 1, position: [0, 0, 0]}, {t_s: 1, position: [1, 0, 0]}]\n")
          .find("increasing"),
      std::string::npos);
  EXPECT_NE(error_of_file(ok + "    speed: 3\n").find("speed"), std::string::npos);
  EXPECT_NE(error_of_file("intruders: []\n").find("at least one"), std::string::npos);
  // Sizes and places as for a structure item, refused on reading, not after the run is planned.
  EXPECT_NE(error_of_file("intruders:\n  - name: a\n    sphere: {radius: 1e9}\n"
                          "    path: [{t_s: 0, position: [0, 0, 0]}]\n")
                .find("intruder 'a': diameter (2 radius)"),
            std::string::npos);
  EXPECT_NE(error_of_file("intruders:\n  - name: a\n    box: {half_extents: [1, 1, 6e3]}\n"
                          "    path: [{t_s: 0, position: [0, 0, 0]}]\n")
                .find("expected at most 1e4 m"),
            std::string::npos);
  EXPECT_NE(error_of_file("intruders:\n  - name: a\n    sphere: {radius: 0.1}\n"
                          "    path: [{t_s: 0, position: [0, 0, 2e7]}]\n")
                .find("i.yaml:4"),
            std::string::npos);
}

}  // namespace
}  // namespace sphereguard
