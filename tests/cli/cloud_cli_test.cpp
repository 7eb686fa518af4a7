// The command line with scanned clouds: `spherize --cloud` alone, a sparse cloud refused, the
// example scene's additions (exactly the stiffener) and `bridge` on it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sphereguard/io/point_cloud_file.hpp"
#include "support/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using sphereguard::testing::read_file;
using sphereguard::testing::run_cli;
using sphereguard::testing::TempDir;

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::vector<std::string> cells;
    std::istringstream fields(line);
    std::string cell;
    while (std::getline(fields, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

// A plane patch z = 1 over [0, size]^2 on a grid of spacing h, written as binary PLY.
fs::path write_plane(const fs::path& dir, double size, double h) {
  sphereguard::PointCloud cloud;
  for (double x = 0; x <= size + 1e-9; x += h)
    for (double y = 0; y <= size + 1e-9; y += h)
      cloud.points.emplace_back(static_cast<float>(x), static_cast<float>(y), 1.0f);
  fs::create_directories(dir);
  const fs::path path = dir / "plane.ply";
  std::ofstream(path, std::ios::binary)
      << sphereguard::write_ply(cloud, sphereguard::PlyEncoding::kBinaryLittleEndian);
  return path;
}

TEST(CloudCli, SpherizeCloudAloneWritesSpheresCertificateAndNormals) {
  TempDir in("cloud_in"), out("cloud_out");
  const fs::path plane = write_plane(in.path(), 0.4, 0.004);
  const auto run =
      run_cli("spherize --cloud '" + plane.string() + "' --noise 0.0005 --out " + out.quoted());
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_NE(run.out.find("alone (no CAD)"), std::string::npos) << run.out;
  const nlohmann::json cert = nlohmann::json::parse(read_file(out.path() / "certificate.json"));
  EXPECT_TRUE(cert["safe"].get<bool>());
  ASSERT_EQ(cert["clouds"].size(), 1u);
  EXPECT_EQ(cert["clouds"][0]["cloud"], "cloud plane");
  EXPECT_EQ(cert["clouds"][0]["points"], 101 * 101);
  EXPECT_NEAR(cert["env_radius"].get<double>(), 0.0215, 1e-12);
  EXPECT_FALSE(cert["assumptions"].empty());
  const auto spheres = csv_rows(read_file(out.path() / "env_spheres.csv"));
  const auto normals = csv_rows(read_file(out.path() / "cloud_normals.csv"));
  ASSERT_EQ(spheres.size(), cert["sphere_count"].get<std::size_t>() + 1);
  ASSERT_EQ(normals.size(), spheres.size());  // one normal per (cloud) sphere
  for (std::size_t i = 1; i < normals.size(); ++i) {
    // The plane's normal, facing the default viewpoint (the origin, below the plane).
    EXPECT_NEAR(std::stod(normals[i][6]), -1.0, 1e-4) << i;
  }
  EXPECT_FALSE(fs::exists(out.path() / "scan_additions.csv"));  // nothing to compare with
}

TEST(CloudCli, SparseCloudIsRefusedAsUnsafe) {
  TempDir in("cloud_sparse_in"), out("cloud_sparse_out");
  const fs::path plane = write_plane(in.path(), 1.0, 0.1);
  const auto run = run_cli("spherize --cloud '" + plane.string() + "' --out " + out.quoted());
  EXPECT_EQ(run.code, 2) << run.out;
  EXPECT_NE(run.out.find("refusing to write an unsafe sphere set"), std::string::npos) << run.out;
  EXPECT_FALSE(fs::exists(out.path()));
  const auto allowed =
      run_cli("spherize --cloud '" + plane.string() + "' --allow-unsafe --out " + out.quoted());
  EXPECT_EQ(allowed.code, 1) << allowed.out;
  const nlohmann::json cert = nlohmann::json::parse(read_file(out.path() / "certificate.json"));
  EXPECT_FALSE(cert["safe"].get<bool>());
  EXPECT_NEAR(cert["clouds"][0]["sampling_gap"].get<double>(), 0.1, 1e-6);
}

TEST(CloudCli, ExampleSceneAdditionsAreTheStiffener) {
  TempDir out("cloud_example");
  const std::string scene = std::string(SPHEREGUARD_SOURCE_DIR) + "/scenes/scan_example.yaml";
  const auto run = run_cli("spherize --scene '" + scene + "' --out " + out.quoted());
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_NE(run.out.find("scan additions: cloud 'station_a'"), std::string::npos) << run.out;
  const auto rows = csv_rows(read_file(out.path() / "scan_additions.csv"));
  ASSERT_GT(rows.size(), 1000u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"cloud", "x", "y", "z", "distance_to_cad"}));
  for (std::size_t i = 1; i < rows.size(); ++i) {
    // The stiffener is x in [0.494, 0.506], y in [0.55, 0.694], z in [0.52, 1.08] (+ noise).
    const double x = std::stod(rows[i][1]), y = std::stod(rows[i][2]), z = std::stod(rows[i][3]);
    ASSERT_TRUE(x > 0.4925 && x < 0.5075 && y > 0.548 && y < 0.694 && z > 0.52 && z < 1.08)
        << "row " << i << ": " << x << " " << y << " " << z;
    EXPECT_GT(std::stod(rows[i][4]), 0.0025);  // beyond the automatic tolerance 3 sigma + 1 mm
  }
  const nlohmann::json cert = nlohmann::json::parse(read_file(out.path() / "certificate.json"));
  EXPECT_TRUE(cert["safe"].get<bool>());
  ASSERT_EQ(cert["clouds"].size(), 2u);
}

TEST(CloudCli, BridgeRunsTheExampleScene) {
  TempDir out("cloud_bridge");
  const std::string scene = std::string(SPHEREGUARD_SOURCE_DIR) + "/scenes/scan_example.yaml";
  const auto run = run_cli("bridge --quiet --scene '" + scene + "' --out " + out.quoted());
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_NE(run.out.find("scan additions: cloud 'station_b'"), std::string::npos) << run.out;
  const nlohmann::json summary = nlohmann::json::parse(read_file(out.path() / "summary.json"));
  ASSERT_EQ(summary["scan_additions"].size(), 2u);
  EXPECT_GT(summary["scan_additions"][0]["points"].get<int>(), 1000);
  EXPECT_TRUE(fs::exists(out.path() / "scan_additions.csv"));
  EXPECT_EQ(summary["verdict"].get<std::string>().rfind("SAFE", 0), 0u);
}

TEST(CloudCli, BadCloudOptionsExit2) {
  TempDir in("cloud_opts_in"), out("cloud_opts_out");
  const fs::path plane = write_plane(in.path(), 0.1, 0.01);
  for (const char* option :
       {"--noise -1", "--noise nan", "--cad-tolerance -0.1", "--scan-gap inf", "--noise 1e9",
        "--scan-gap 1e5"}) {  // the scene's keys take 0 to 1e4 m: so do the options
    const auto run =
        run_cli("spherize --cloud '" + plane.string() + "' " + option + " --out " + out.quoted());
    EXPECT_EQ(run.code, 2) << option << ": " << run.out;
    EXPECT_FALSE(fs::exists(out.path())) << option;
  }
  const auto missing = run_cli("spherize --cloud /no/such/cloud.ply --out " + out.quoted());
  EXPECT_EQ(missing.code, 2) << missing.out;
  EXPECT_NE(missing.out.find("/no/such/cloud.ply: cannot open"), std::string::npos) << missing.out;
  const auto folder =
      run_cli("spherize --cloud '" + in.path().string() + "' --out " + out.quoted());
  EXPECT_EQ(folder.code, 2) << folder.out;
  EXPECT_NE(folder.out.find("not a regular file"), std::string::npos) << folder.out;
}

}  // namespace
