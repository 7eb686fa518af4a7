// URDF robots: the Denso URDF example against the built-in DH model (flange poses, limits), its
// sphere sources against the DH sphere models in W, the chain rules (fixed joints, attached
// links, continuous joints), and bad URDF text with the messages it must give.
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "sphereguard/core/error.hpp"
#include "sphereguard/io/robot_sources.hpp"
#include "sphereguard/io/scene_file.hpp"
#include "sphereguard/io/urdf_robot.hpp"
#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/robot/geometry_spheres.hpp"
#include "sphereguard/robot/sphere_models.hpp"
#include "support/random_configuration.hpp"

namespace sphereguard {
namespace {

const std::string kScenes = std::string(SPHEREGUARD_SOURCE_DIR) + "/scenes/";

using testing::random_q;

// World centres of `spheres` on `model` at q.
std::vector<Vec3> centres(const RobotModel& model, const RobotSpheres& spheres,
                          const Eigen::VectorXd& q) {
  KinematicsData data = make_kinematics_data(model);
  forward_kinematics(model, q, data);
  std::vector<Vec3> p;
  sphere_centres(spheres, data, p);
  return p;
}

TEST(UrdfDenso, SameFlangePosesAndLimitsAsTheDhModel) {
  for (const char* file : {"denso_vm6083.urdf", "denso_vm6083_spheres.urdf"}) {
    SCOPED_TRACE(file);
    const UrdfRobot urdf = load_urdf_robot(kScenes + file, "base_link", "flange");
    RobotModel a = urdf.model;
    const RobotModel dh = denso_vm6083(Vec3::Zero());
    a.tool = dh.tool;
    ASSERT_EQ(a.num_joints(), 6);
    EXPECT_EQ(urdf.frames.chain.back(), "flange");
    for (int j = 0; j < 6; ++j) {
      EXPECT_EQ(a.joints[j].name, "j" + std::to_string(j + 1));
      EXPECT_NEAR(a.joints[j].min, dh.joints[j].min, 1e-15);
      EXPECT_NEAR(a.joints[j].max, dh.joints[j].max, 1e-15);
    }
    KinematicsData da = make_kinematics_data(a), dd = make_kinematics_data(dh);
    std::mt19937 rng(42);
    double worst = 0.0;
    for (int trial = 0; trial < 1000; ++trial) {
      const Eigen::VectorXd q = random_q(rng, dh);
      forward_kinematics(a, q, da);
      forward_kinematics(dh, q, dd);
      worst = std::max(worst, (da.X_WL[6].matrix() - dd.X_WL[6].matrix()).cwiseAbs().maxCoeff());
      worst = std::max(worst, (da.X_WT.matrix() - dd.X_WT.matrix()).cwiseAbs().maxCoeff());
    }
    EXPECT_LE(worst, 1e-9);
    RecordProperty(std::string("worst_flange_difference_") + file, std::to_string(worst));
  }
}

TEST(UrdfDenso, SphereElementsAreThePaperSpheres) {
  const Scene scene = load_scene_file(kScenes + "urdf_example.yaml");
  const RobotSpheres dh_spheres = paper_spheres(denso_vm6083());
  const RobotSpheres urdf_spheres = robot_spheres_for(scene.robot, SphereModel::kUrdf);
  ASSERT_EQ(urdf_spheres.spheres.size(), 5u);
  std::mt19937 rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd q = random_q(rng, scene.robot.model);
    const std::vector<Vec3> a = centres(scene.robot.model, urdf_spheres, q);
    const std::vector<Vec3> b = centres(denso_vm6083(), dh_spheres, q);
    for (std::size_t i = 0; i < 5; ++i) {
      EXPECT_EQ(urdf_spheres.spheres[i].name, dh_spheres.spheres[i].name);
      EXPECT_EQ(urdf_spheres.spheres[i].radius, dh_spheres.spheres[i].radius);
      ASSERT_LE((a[i] - b[i]).norm(), 1e-9) << dh_spheres.spheres[i].name;
    }
  }
  // paper/covering are refused on a URDF model: its link frames are not the DH ones.
  EXPECT_THROW(robot_spheres_for(scene.robot, SphereModel::kPaper), InputError);
}

TEST(UrdfDenso, ExampleSceneRunsTheDefaultJob) {
  // The URDF example (same flange poses, the paper's spheres as URDF elements in the paper's
  // order) must plan the same path as the built-in DH scene.
  const BridgeRun urdf = run_bridge_job(load_scene_file(kScenes + "urdf_example.yaml"), {});
  const BridgeRun dh = run_bridge_job(default_scene(), {});
  ASSERT_TRUE(urdf.track.collision_free);
  ASSERT_EQ(urdf.track.waypoints.size(), dh.track.waypoints.size());
  for (std::size_t w = 0; w < dh.track.waypoints.size(); ++w) {
    ASSERT_TRUE(urdf.track.waypoints[w].solved) << w;
    EXPECT_LE((urdf.track.waypoints[w].q - dh.track.waypoints[w].q).cwiseAbs().maxCoeff(), 1e-9)
        << "waypoint " << w;
  }
}

TEST(UrdfDenso, CuroboFileIsTheCapsuleCovering) {
  const UrdfRobot urdf = load_urdf_robot(kScenes + "denso_vm6083.urdf", "base_link", "flange");
  const RobotSpheres curobo = load_curobo_spheres(kScenes + "denso_vm6083_curobo.yml", urdf.frames);
  const RobotModel dh = denso_vm6083();
  const RobotSpheres covering = covering_spheres(dh, denso_link_capsules());
  ASSERT_EQ(curobo.spheres.size(), covering.spheres.size());
  RobotModel model = urdf.model;
  model.X_WB = dh.X_WB;
  std::mt19937 rng(2);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = random_q(rng, dh);
    const std::vector<Vec3> a = centres(model, curobo, q), b = centres(dh, covering, q);
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_NEAR(curobo.spheres[i].radius, covering.spheres[i].radius, 1e-15);
      ASSERT_LE((a[i] - b[i]).norm(), 1e-9) << i;
    }
  }
}

TEST(UrdfDenso, GeneratedSpheresCoverTheCollisionSolids) {
  const UrdfRobot urdf = load_urdf_robot(kScenes + "denso_vm6083.urdf", "base_link", "flange");
  ASSERT_EQ(urdf.collisions.size(), 7u);
  std::vector<std::string> warnings;
  for (double margin : {0.02, 0.05}) {
    GenerateOptions options;
    options.margin = margin;
    const RobotSpheres spheres = generate_geometry_spheres(urdf.collisions, options, warnings);
    const CoverageReport report = check_geometry_coverage(spheres, urdf.collisions, 4000, 7);
    EXPECT_EQ(report.fraction, 1.0) << "margin " << margin;
    EXPECT_EQ(report.worst_uncovered, 0.0);
    EXPECT_GT(report.max_reach, 0.0);
  }
  EXPECT_TRUE(warnings.empty());
}

TEST(UrdfDenso, MeshLinksGetSpheresThatCoverThePrimitiveSolids) {
  // scenes/denso_vm6083_meshes.urdf: the same solids as STL meshes (cylinders as prisms around
  // them), relative paths. Spheres generated on the meshes must cover the primitives' samples.
  RobotConfig meshes, primitives;
  use_urdf_robot(meshes,
                 load_urdf_robot(kScenes + "denso_vm6083_meshes.urdf", "base_link", "flange"));
  use_urdf_robot(primitives, load_urdf_robot(kScenes + "denso_vm6083.urdf", "base_link", "flange"));
  ASSERT_EQ(meshes.geometry.size(), primitives.geometry.size());
  load_robot_spheres(meshes, SphereModel::kGenerate);
  for (const LinkGeometry& g : meshes.geometry) {
    EXPECT_EQ(g.shape, LinkGeometry::Shape::kMesh);
    ASSERT_TRUE(g.mesh) << g.name;
    EXPECT_GT(mesh_volume(g.mesh->mesh()), 0.0) << g.name;  // closed, outward
  }
  const CoverageReport report =
      check_geometry_coverage(meshes.spheres, primitives.geometry, 4000, 11);
  EXPECT_EQ(report.covered, report.samples);
  EXPECT_EQ(report.samples, 7 * 4000);
}

const char* kHeader = "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n";

std::string revolute(const std::string& name, const std::string& parent, const std::string& child,
                     const std::string& extra = "") {
  return "  <joint name=\"" + name + "\" type=\"revolute\"><parent link=\"" + parent +
         "\"/><child link=\"" + child + "\"/>" + extra +
         "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n";
}

std::string message_of(const std::string& text, const std::string& base = "a",
                       const std::string& tip = "c") {
  try {
    parse_urdf_robot(text, "t.urdf", base, tip);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(UrdfChain, FixedJointsFoldAndAttachedLinksRide) {
  // a -j1-> b -fixed-> c -j2-> d -fixed-> e (tip); s hangs off b through a fixed joint; m hangs
  // off b through a revolute joint (not rigidly attached).
  const std::string text =
      std::string(kHeader) +
      "<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/><link name=\"d\"/>\n"
      "<link name=\"e\"><collision><origin xyz=\"0 0 0.05\"/><geometry><sphere "
      "radius=\"0.03\"/></geometry></collision></link>\n"
      "<link name=\"s\"><collision name=\"cam\"><origin xyz=\"0.1 0 0\"/><geometry><sphere "
      "radius=\"0.02\"/></geometry></collision></link>\n"
      "<link name=\"m\"><collision><geometry><sphere "
      "radius=\"0.02\"/></geometry></collision></link>\n" +
      revolute("j1", "a", "b", "<origin xyz=\"0 0 0.3\"/><axis xyz=\"0 1 0\"/>") +
      "<joint name=\"f1\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/><origin xyz=\"0.4 "
      "0 "
      "0\" rpy=\"0 0 0.5\"/></joint>\n" +
      "<joint name=\"j2\" type=\"continuous\"><parent link=\"c\"/><child link=\"d\"/><axis xyz=\"1 "
      "0 "
      "0\"/></joint>\n"
      "<joint name=\"f2\" type=\"fixed\"><parent link=\"d\"/><child link=\"e\"/><origin xyz=\"0 0 "
      "0.2\"/></joint>\n"
      "<joint name=\"fs\" type=\"fixed\"><parent link=\"b\"/><child link=\"s\"/><origin xyz=\"0 "
      "0.1 "
      "0\"/></joint>\n" +
      revolute("jm", "b", "m") + "</robot>\n";
  const UrdfRobot robot = parse_urdf_robot(text, "t.urdf", "a", "e");
  ASSERT_EQ(robot.model.num_joints(), 2);
  EXPECT_EQ(robot.frames.chain, (std::vector<std::string>{"a", "b", "e"}));
  EXPECT_EQ(robot.model.joints[1].min, -2 * std::numbers::pi);  // continuous
  ASSERT_NE(robot.frames.find("s"), nullptr);
  EXPECT_EQ(robot.frames.find("s")->link, 1);
  EXPECT_EQ(robot.frames.find("c")->link, 1);
  EXPECT_EQ(robot.frames.find("d")->link, 2);
  EXPECT_EQ(robot.frames.find("m"), nullptr);
  // Independent reference for link frames: compose origins and rotations by hand.
  const double q1 = 0.7, q2 = -1.3;
  KinematicsData data = make_kinematics_data(robot.model);
  forward_kinematics(robot.model, Eigen::Vector2d(q1, q2), data);
  const Eigen::Isometry3d X_b =
      Eigen::Translation3d(0, 0, 0.3) * Eigen::AngleAxisd(q1, Vec3::UnitY());
  const Eigen::Isometry3d X_d = X_b * Eigen::Translation3d(0.4, 0, 0) *
                                Eigen::AngleAxisd(0.5, Vec3::UnitZ()) *
                                Eigen::AngleAxisd(q2, Vec3::UnitX());
  const Eigen::Isometry3d X_e = X_d * Eigen::Translation3d(0, 0, 0.2);
  EXPECT_LE((data.X_WL[1].matrix() - X_b.matrix()).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LE((data.X_WL[2].matrix() - X_e.matrix()).cwiseAbs().maxCoeff(), 1e-14);
  // Spheres: e's on link 2 (the tip) as given, s's moved into b's frame, m's skipped.
  std::vector<std::string> warnings;
  const RobotSpheres spheres = collision_sphere_elements(robot.collisions, warnings);
  ASSERT_EQ(spheres.spheres.size(), 2u);
  const std::vector<Vec3> p = [&] {
    std::vector<Vec3> out;
    sphere_centres(spheres, data, out);
    return out;
  }();
  const Vec3 e_W = X_e * Vec3(0, 0, 0.05), s_W = X_b * Vec3(0.1, 0.1, 0);
  for (std::size_t i = 0; i < 2; ++i) {
    const Vec3 expected = spheres.spheres[i].name == "cam" ? s_W : e_W;
    EXPECT_LE((p[i] - expected).norm(), 1e-14) << spheres.spheres[i].name;
  }
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("'m'"), std::string::npos) << warnings[0];
}

// An axis of any non-zero length is a direction, even one whose square overflows double
// (0 1e300 0 was normalised to zero and refused as "expected a unit vector, got norm 0").
TEST(UrdfChain, AxisOfAnyLengthIsItsDirection) {
  const std::string links = "<link name=\"a\"/><link name=\"b\"/>\n";
  auto arm = [&](const char* axis) {
    return parse_urdf_robot(
        std::string(kHeader) + links +
            revolute("j1", "a", "b",
                     "<origin xyz=\"0.1 0 0.3\"/><axis xyz=\"" + std::string(axis) + "\"/>") +
            "</robot>\n",
        "t.urdf", "a", "b");
  };
  const UrdfRobot unit = arm("0 1 0"), huge = arm("0 1e300 0");
  KinematicsData a = make_kinematics_data(unit.model), b = make_kinematics_data(huge.model);
  forward_kinematics(unit.model, Eigen::VectorXd::Constant(1, 0.7), a);
  forward_kinematics(huge.model, Eigen::VectorXd::Constant(1, 0.7), b);
  EXPECT_LT((a.X_WL.back().matrix() - b.X_WL.back().matrix()).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(UrdfChain, BadInputNamesTheFileLineAndElement) {
  const std::string links = "<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>\n";
  struct Case {
    std::string text, base, tip, expect;
  };
  const Case cases[] = {
      {"garbage <<<", "a", "c", "invalid XML"},
      {std::string(kHeader) + links + revolute("j1", "a", "b"), "a", "c", "t.urdf:"},
      {std::string(kHeader) + links + revolute("j1", "a", "b") + revolute("j2", "b", "x") +
           "</robot>",
       "a", "c", "child link [x] of joint [j2] not found"},
      {std::string(kHeader) + links + revolute("j1", "a", "b") + revolute("j2", "b", "c") +
           "</robot>",
       "a", "nope", "tip_link 'nope' is not a link"},
      {std::string(kHeader) + links + revolute("j1", "a", "b") + revolute("j2", "b", "c") +
           "</robot>",
       "c", "b", "tip_link is not below base_link 'c'"},
      {std::string(kHeader) + links + revolute("j1", "a", "b") + revolute("j2", "a", "c") +
           revolute("j3", "b", "c") + "</robot>",
       "a", "c", "link 'c': the child of 2 joints (j2, j3)"},
      {std::string(kHeader) + links + revolute("j1", "a", "b") +
           "<joint name=\"p\" type=\"prismatic\"><parent link=\"b\"/><child link=\"c\"/><limit "
           "lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint></robot>",
       "a", "c", "joint 'p': the joint is prismatic"},
      {std::string(kHeader) + links + revolute("j1", "a", "b", "<origin xyz=\"nan 0 0\"/>") +
           revolute("j2", "b", "c") + "</robot>",
       "a", "c", "Malformed parent origin element for joint [j1]"},
      {std::string(kHeader) + links + revolute("j1", "a", "b", "<axis xyz=\"0 0 0\"/>") +
           revolute("j2", "b", "c") + "</robot>",
       "a", "c", "joint 'j1': axis"},
      {std::string(kHeader) + links +
           "<joint name=\"j1\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><limit "
           "lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/></joint>" +
           revolute("j2", "b", "c") + "</robot>",
       "a", "c", "limits: expected finite lower <= upper"},
      {std::string(kHeader) + links +
           "<joint name=\"f\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>"
           "<joint name=\"g\" type=\"fixed\"><parent link=\"b\"/><child "
           "link=\"c\"/></joint></robot>",
       "a", "c", "no revolute or continuous joint"},
      // A '%' anywhere urdfdom would quote it in a printf format (a fuzzer finding: a SEGV).
      {std::string(kHeader) + links + revolute("j1", "a", "b", "<origin xyz=\"%s%s%s 0\"/>") +
           revolute("j2", "b", "c") + "</robot>",
       "a", "c", "t.urdf:4:71: <origin> attribute 'xyz' holds a '%'"},
      {std::string(kHeader) +
           "<link name=\"a\"><collision><geometry><cylinder radius=\"%n\" length=\"1\"/>"
           "</geometry></collision></link><link name=\"b\"/><link name=\"c\"/>\n" +
           revolute("j1", "a", "b") + revolute("j2", "b", "c") + "</robot>",
       "a", "c", "t.urdf:3:"},
  };
  for (const Case& c : cases) {
    const std::string message = message_of(c.text, c.base, c.tip);
    EXPECT_NE(message.find("t.urdf"), std::string::npos) << message;
    EXPECT_NE(message.find(c.expect), std::string::npos)
        << "expected '" << c.expect << "' in " << message;
  }
  // The line of the offending joint element is named.
  const std::string prismatic = std::string(kHeader) + links + revolute("j1", "a", "b") +
                                "<joint name=\"p\" type=\"prismatic\"><parent link=\"b\"/><child "
                                "link=\"c\"/><limit lower=\"0\" upper=\"1\" effort=\"1\" "
                                "velocity=\"1\"/></joint></robot>";
  EXPECT_NE(message_of(prismatic).find("t.urdf:5:"), std::string::npos) << message_of(prismatic);
}

TEST(CuroboSpheres, BadFilesNameTheKeyAndLine) {
  const LinkFrames frames = numbered_link_frames(6);
  auto message = [&](const std::string& text) {
    try {
      parse_curobo_spheres(text, "s.yml", frames);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(message("collision_spheres:\n  panda_link0:\n    - {center: [0, 0, 0], radius: 0.1}\n")
                .find("s.yml:2:3: collision_spheres.panda_link0: link 'panda_link0'"),
            std::string::npos);
  EXPECT_NE(message("collision_spheres:\n  link2:\n    - {center: [0, 0], radius: 0.1}\n")
                .find("collision_spheres.link2[0].center: expected a list of 3 numbers"),
            std::string::npos);
  EXPECT_NE(message("collision_spheres:\n  link2:\n    - {center: [0, 0, 0], radius: -1}\n")
                .find("expected a positive number"),
            std::string::npos);
  EXPECT_NE(message("spheres: {}\n").find("unknown key 'spheres'"), std::string::npos);
  const RobotSpheres ok = parse_curobo_spheres(
      "collision_spheres:\n  link2:\n    - {center: [1, 2, 3], radius: 0.1}\n", "s.yml", frames);
  ASSERT_EQ(ok.spheres.size(), 1u);
  EXPECT_EQ(ok.spheres[0].link, 2);
  EXPECT_EQ(ok.spheres[0].name, "link2_0");
}

TEST(SceneRobot, SphereListByIndexAndName) {
  const std::string scene =
      "structure: {boxes: [{name: b, center: [0, 0, 5], half_extents: [0.1, 0.1, 0.1]}]}\n"
      "robot:\n"
      "  spheres:\n"
      "    list:\n"
      "      - {name: s1, link: 2, center: [0, 0, 0.1], radius: 0.05}\n"
      "      - {name: s2, link: link3, center: [0.1, 0, 0], radius: 0.06}\n";
  const Scene s = parse_scene(scene, "x.yaml");
  EXPECT_EQ(s.robot.sphere_model, SphereModel::kList);
  const RobotSpheres spheres = robot_spheres_for(s.robot, SphereModel::kList);
  ASSERT_EQ(spheres.spheres.size(), 2u);
  EXPECT_EQ(spheres.spheres[0].link, 2);
  EXPECT_EQ(spheres.spheres[1].link, 3);
  auto message = [&](const std::string& robot) {
    try {
      parse_scene(
          "structure: {boxes: [{name: b, center: [0, 0, 0], half_extents: [1, 1, 1]}]}\nrobot:\n" +
              robot,
          "x.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(message("  spheres: {list: [{name: s, link: 9, center: [0, 0, 0], radius: 1}]}\n")
                .find("expected a link index 0..6"),
            std::string::npos);
  EXPECT_NE(message("  spheres: {list: [{name: s, link: elbow, center: [0, 0, 0], radius: 1}]}\n")
                .find("link 'elbow' is not a link fixed"),
            std::string::npos);
  EXPECT_NE(message("  urdf: x.urdf\n").find("x.yaml:3:9: robot.urdf: 'urdf' needs model: urdf"),
            std::string::npos);
  EXPECT_NE(message("  model: urdf\n  urdf: missing.urdf\n  tip_link: t\n").find("missing.urdf"),
            std::string::npos);
  EXPECT_NE(message("  spheres: {generate: {margin: big}}\n").find("expected a number"),
            std::string::npos);
  EXPECT_NE(message("  spheres: generate\n").find("need model: urdf"), std::string::npos);
}

}  // namespace
}  // namespace sphereguard
