// URDF mesh references: package://, file:// and relative paths resolved to files (and the places
// tried when missing), and a URDF whose link is a mesh getting generated spheres that cover it.
#include <cstdlib>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "geometry/mesh_shapes.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/io/link_meshes.hpp"
#include "sphereguard/io/robot_sources.hpp"
#include "sphereguard/io/urdf_robot.hpp"

namespace sphereguard {
namespace {

namespace fs = std::filesystem;

// An ASCII STL of the closed box [0, 1] x [0, 2] x [0, 3] (m before scaling), outward facets.
const std::string kBoxStl =
    testing::ascii_stl(testing::box_mesh(Vec3(0.5, 1, 1.5), Vec3(0.5, 1, 1.5)));

// A two-link arm whose second link's collision is `filename`, scaled by 0.1.
std::string arm_urdf(const std::string& filename) {
  return R"(<robot name="arm">
  <link name="base_link"/>
  <link name="tip">
    <collision name="shell">
      <origin xyz="0 0 0.1" rpy="0 0 0.3"/>
      <geometry><mesh filename=")" +
         filename + R"(" scale="0.1 0.1 0.1"/></geometry>
    </collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base_link"/><child link="tip"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
)";
}

class LinkMeshes : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("sphereguard_link_meshes_" +
             std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "arm_description" / "meshes");
    fs::create_directories(root_ / "arm_description" / "urdf");
    std::ofstream(root_ / "arm_description" / "meshes" / "shell.stl") << kBoxStl;
    unsetenv("ROS_PACKAGE_PATH");
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path urdf() const { return root_ / "arm_description" / "urdf" / "arm.urdf"; }
  fs::path stl() const { return root_ / "arm_description" / "meshes" / "shell.stl"; }
  fs::path root_;
};

TEST_F(LinkMeshes, ResolvesPackageFileAndRelativeReferences) {
  EXPECT_EQ(resolve_mesh_uri("package://arm_description/meshes/shell.stl", urdf(), "w"), stl());
  EXPECT_EQ(resolve_mesh_uri("../meshes/shell.stl", urdf(), "w"),
            urdf().parent_path() / "../meshes/shell.stl");
  EXPECT_EQ(resolve_mesh_uri("file://" + stl().string(), urdf(), "w"), stl());
  // ROS_PACKAGE_PATH wins over the ancestors.
  fs::create_directories(root_ / "ws" / "arm_description" / "meshes");
  std::ofstream(root_ / "ws" / "arm_description" / "meshes" / "shell.stl") << kBoxStl;
  setenv("ROS_PACKAGE_PATH", ("/nonexistent:" + (root_ / "ws").string()).c_str(), 1);
  EXPECT_EQ(resolve_mesh_uri("package://arm_description/meshes/shell.stl", urdf(), "w"),
            root_ / "ws" / "arm_description" / "meshes" / "shell.stl");
  unsetenv("ROS_PACKAGE_PATH");
}

TEST_F(LinkMeshes, MissingMeshesNameWhatWasTried) {
  auto message = [&](const std::string& uri) {
    try {
      resolve_mesh_uri(uri, urdf(), "arm.urdf:4: collision 'shell'");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string missing = message("package://other_pkg/meshes/shell.stl");
  EXPECT_NE(missing.find("collision 'shell'"), std::string::npos) << missing;
  EXPECT_NE(missing.find("ROS_PACKAGE_PATH"), std::string::npos) << missing;
  EXPECT_NE(missing.find((root_ / "other_pkg" / "meshes" / "shell.stl").string()),
            std::string::npos)
      << missing;
  EXPECT_NE(message("package://arm_description").find("expected package://PACKAGE/PATH"),
            std::string::npos);
  EXPECT_NE(message("http://example.invalid/a.stl").find("expected package://"), std::string::npos);
  EXPECT_NE(message("nothing.stl").find("not found"), std::string::npos);
}

TEST_F(LinkMeshes, GeneratedSpheresCoverAMeshLink) {
  std::ofstream(urdf()) << arm_urdf("package://arm_description/meshes/shell.stl");
  RobotConfig robot;
  use_urdf_robot(robot, load_urdf_robot(urdf(), "base_link", "tip"));
  GenerateOptions options;
  options.margin = 0.02;
  load_robot_spheres(robot, SphereModel::kGenerate, options);
  ASSERT_EQ(robot.geometry.size(), 1u);
  const LinkGeometry& g = robot.geometry[0];
  ASSERT_TRUE(g.mesh);
  // Scaled by 0.1: the box is 0.1 x 0.2 x 0.3 m.
  EXPECT_NEAR((g.mesh->upper() - g.mesh->lower()).norm(), 0.1 * std::sqrt(14.0), 1e-12);
  EXPECT_FALSE(robot.spheres.spheres.empty());
  const CoverageReport report = check_geometry_coverage(robot.spheres, robot.geometry, 3000, 9);
  EXPECT_EQ(report.covered, report.samples);
  EXPECT_EQ(report.samples, 3000);
  bool noted = false;
  for (const std::string& n : robot.notes) noted = noted || n.find("100.00 %") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST_F(LinkMeshes, ABadMeshFileNamesTheCollisionAndTheFile) {
  std::ofstream(stl(), std::ios::trunc) << "solid broken\nfacet normal 0 0 0\nouter loop\n";
  std::ofstream(urdf()) << arm_urdf("../meshes/shell.stl");
  RobotConfig robot;
  use_urdf_robot(robot, load_urdf_robot(urdf(), "base_link", "tip"));
  try {
    load_robot_spheres(robot, SphereModel::kGenerate);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("collision 'shell' of link 'tip'"), std::string::npos) << m;
    EXPECT_NE(m.find("shell.stl"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace sphereguard
