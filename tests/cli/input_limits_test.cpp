// Positive and negative controls of the input limits: UTM coordinates are accepted, a mesh in
// millimetres is refused with a hint and accepted with its scale, implausible R, r, Ds are refused
// unless the override is given.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sphereguard/io/mesh_file.hpp"
#include "support/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using sphereguard::testing::run_cli;
using sphereguard::testing::TempDir;

constexpr int kSeconds = 300;
const fs::path kBeam = fs::path(SPHEREGUARD_SOURCE_DIR) / "scenes" / "example_mesh_beam.stl";

// The example beam as an OBJ, every vertex p written as scale * p + offset.
void write_beam_obj(const fs::path& file, double scale, const Eigen::Vector3d& offset) {
  const sphereguard::TriangleMesh mesh = sphereguard::read_mesh_file(kBeam);
  std::ofstream out(file);
  out.precision(17);
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d p = scale * v + offset;
    out << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
  }
  for (const auto& t : mesh.triangles)
    out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
}

TEST(InputLimits, MeshInMillimetresIsRefusedWithAHintAndAcceptedWithItsScale) {
  TempDir dir("limits_mm");
  fs::create_directories(dir.path());
  const fs::path mm = dir.path() / "beam_mm.obj";
  write_beam_obj(mm, 1000.0, Eigen::Vector3d::Zero());
  const auto refused =
      run_cli("spherize --mesh '" + mm.string() + "' --out " + dir.quoted() + "/a", kSeconds);
  EXPECT_EQ(refused.code, 2) << refused.out;
  EXPECT_NE(refused.out.find("beam_mm.obj"), std::string::npos) << refused.out;
  EXPECT_NE(refused.out.find("millimetres?"), std::string::npos) << refused.out;
  const auto scaled = run_cli(
      "spherize --mesh '" + mm.string() + "' --mesh-scale 0.001 --out " + dir.quoted() + "/b",
      kSeconds);
  EXPECT_EQ(scaled.code, 0) << scaled.out;
  EXPECT_TRUE(fs::exists(dir.path() / "b" / "certificate.json"));
}

TEST(InputLimits, UtmCoordinatesAreAccepted) {
  TempDir dir("limits_utm");
  fs::create_directories(dir.path());
  // A 10 m x 10 m x 2 m block at UTM easting 512345 m, northing 6012345 m (integers: exact in
  // float), as an OBJ, and a scan of its top face as XYZ.
  const fs::path obj = dir.path() / "block_utm.obj";
  {
    std::ofstream out(obj);
    for (int k = 0; k < 8; ++k) {
      // A 1 m cube (a few thousand spheres: quick under the sanitizers too).
      out << "v " << 512345 + (k & 1) << " " << 6012345 + ((k >> 1) & 1) << " " << (k >> 2) << "\n";
    }
    // Outward, counter-clockwise quads of the cube with vertex k = x + 2 y + 4 z (1-based).
    out << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  }
  const fs::path xyz = dir.path() / "top_utm.xyz";
  {
    std::ofstream out(xyz);
    out.precision(12);
    for (int i = 0; i <= 40; ++i)
      for (int j = 0; j <= 40; ++j) out << 512345 + 0.25 * i << " " << 6012345 + 0.25 * j << " 2\n";
  }
  for (const std::string& input :
       {"--mesh '" + obj.string() + "'", "--cloud '" + xyz.string() + "'"}) {
    SCOPED_TRACE(input);
    const auto run =
        run_cli("spherize " + input + " --allow-unsafe --out " + dir.quoted() + "/out", kSeconds);
    // Accepted: a result (float storage far from the origin may leave it unsafe, exit 1).
    EXPECT_TRUE(run.code == 0 || run.code == 1) << run.out;
    EXPECT_EQ(run.out.find("outside the accepted range"), std::string::npos) << run.out;
    EXPECT_TRUE(fs::exists(dir.path() / "out" / "certificate.json")) << run.out;
    fs::remove_all(dir.path() / "out");
  }
  // The negative control: one more step north of the range.
  const fs::path far = dir.path() / "far.xyz";
  std::ofstream(far) << "512345 16012345 2\n512346 16012345 2\n512345 16012346 2\n";
  const auto run =
      run_cli("spherize --cloud '" + far.string() + "' --out " + dir.quoted() + "/x", kSeconds);
  EXPECT_EQ(run.code, 2) << run.out;
  EXPECT_NE(run.out.find("far.xyz:1: column 2 (y)"), std::string::npos) << run.out;
}

TEST(InputLimits, ImplausibleRadiiAreRefusedUnlessAllowed) {
  TempDir dir("limits_units");
  for (const std::string& command : {std::string("spacing"), "spherize --out " + dir.quoted()}) {
    SCOPED_TRACE(command);
    const auto refused = run_cli(command + " --env-radius 20", kSeconds);
    EXPECT_EQ(refused.code, 2) << refused.out;
    EXPECT_NE(refused.out.find("--env-radius: 20 m is implausible"), std::string::npos)
        << refused.out;
    EXPECT_NE(refused.out.find("did you mean 0.020 m"), std::string::npos) << refused.out;
    const auto safety = run_cli(command + " --safety 6", kSeconds);
    EXPECT_EQ(safety.code, 2) << safety.out;
    EXPECT_NE(safety.out.find("--safety"), std::string::npos) << safety.out;
  }
  // The override: R = 2 m (with r and Ds in proportion) is then taken as given.
  const auto allowed = run_cli(
      "spacing --env-radius 2 --robot-radius 4.4 --safety 0.6 --no-unit-check --json", kSeconds);
  EXPECT_EQ(allowed.code, 0) << allowed.out;
  EXPECT_NE(allowed.out.find("\"hex_spacing\""), std::string::npos) << allowed.out;
}

TEST(InputLimits, AnUnsafeCloudSetIsRefusedNamingTheCloudAndWhy) {
  TempDir dir("limits_unsafe_cloud");
  const fs::path scan = fs::path(SPHEREGUARD_SOURCE_DIR) / "scenes" / "scans" / "bridge_scan_a.ply";
  const auto run = run_cli(
      "spherize --cloud '" + scan.string() + "' --scan-gap 0.5 --out " + dir.quoted(), kSeconds);
  EXPECT_EQ(run.code, 2) << run.out;
  EXPECT_NE(run.out.find("refusing to write an unsafe sphere set: cloud bridge_scan_a ("),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("bridge_scan_a.ply): clearance"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("sampling gap 500.00 mm"), std::string::npos) << run.out;
  EXPECT_FALSE(fs::exists(dir.path()));
  // The negative control: the scan's own estimated gap gives a certified set.
  const auto ok =
      run_cli("spherize --cloud '" + scan.string() + "' --out " + dir.quoted(), kSeconds);
  EXPECT_EQ(ok.code, 0) << ok.out;
}

}  // namespace
