// Point-cloud readers: round trips through every encoding, skipped properties and fields by type,
// PCD invalid points, XYZ comments, and the error messages (file, line or byte offset, field).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include "sphereguard/core/error.hpp"
#include "sphereguard/io/point_cloud_file.hpp"
#include "sphereguard/io/scene_file.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace {

using namespace sphereguard;

PointCloud random_cloud(std::size_t n, bool normals, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-5.0f, 5.0f);
  PointCloud cloud;
  for (std::size_t i = 0; i < n; ++i) {
    cloud.points.emplace_back(u(rng), u(rng), u(rng));
    if (normals) cloud.normals.push_back(Eigen::Vector3f(u(rng), u(rng), u(rng)).normalized());
  }
  return cloud;
}

void expect_same(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  ASSERT_EQ(a.normals.size(), b.normals.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i], b.points[i]) << i;  // %.9g and raw floats are both exact
    // Normals are re-normalised on reading: equal to a float rounding.
    if (!a.normals.empty()) {
      EXPECT_LT((a.normals[i] - b.normals[i]).norm(), 1e-6f) << i;
    }
  }
}

// Bytes of a binary file under construction.
struct Bytes {
  std::string data;
  bool big = false;
  template <typename T>
  Bytes& put(T value) {
    char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    if (big != (std::endian::native == std::endian::big)) std::reverse(raw, raw + sizeof(T));
    data.append(raw, sizeof(T));
    return *this;
  }
};

std::string error_of(std::string_view bytes, CloudFormat format, const std::string& name) {
  try {
    (void)parse_point_cloud(bytes, format, name);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

#define EXPECT_ERROR(bytes, format, name, fragment)              \
  do {                                                           \
    const std::string message = error_of(bytes, format, name);   \
    EXPECT_NE(message.find(name), std::string::npos) << message; \
    EXPECT_NE(message.find(fragment), std::string::npos)         \
        << "want '" << fragment << "' in: " << message;          \
  } while (0)

TEST(PointCloudFile, RoundTripEveryEncoding) {
  for (const bool normals : {false, true}) {
    const PointCloud cloud = random_cloud(500, normals);
    for (const PlyEncoding e :
         {PlyEncoding::kAscii, PlyEncoding::kBinaryLittleEndian, PlyEncoding::kBinaryBigEndian}) {
      SCOPED_TRACE(static_cast<int>(e));
      expect_same(cloud, parse_point_cloud(write_ply(cloud, e), CloudFormat::kPly, "t.ply"));
      expect_same(cloud, parse_point_cloud(write_ply(cloud, e), CloudFormat::kAuto, "t.ply"));
    }
    for (const bool binary : {false, true}) {
      expect_same(cloud, parse_point_cloud(write_pcd(cloud, binary), CloudFormat::kPcd, "t.pcd"));
      expect_same(cloud, parse_point_cloud(write_pcd(cloud, binary), CloudFormat::kAuto, "t.pcd"));
    }
  }
}

TEST(PointCloudFile, BigEndianPlySkipsOtherPropertiesAndElementsByType) {
  // A face element with lists before the vertices, doubles for x and z, a float y, and properties
  // of every other type around them; a trailing edge element after them.
  std::string header =
      "ply\r\nformat binary_big_endian 1.0\r\ncomment made by hand\r\nobj_info test\r\n"
      "element face 2\r\nproperty list uchar int vertex_indices\r\nproperty ushort flags\r\n"
      "element vertex 3\r\nproperty uchar red\r\nproperty double x\r\nproperty short s\r\n"
      "property float y\r\nproperty int i\r\nproperty double z\r\nproperty uint u\r\n"
      "property list ushort float extra\r\nproperty char c\r\n"
      "element edge 1\r\nproperty int a\r\nproperty int b\r\nend_header\r\n";
  Bytes b;
  b.big = true;
  b.data = header;
  b.put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2);
  b.put<std::uint16_t>(7);
  b.put<std::uint8_t>(0).put<std::uint16_t>(9);  // an empty list
  const double xs[3] = {1.5, -2.25, 1e-3};
  const float ys[3] = {0.5f, 3.0f, -7.125f};
  const double zs[3] = {100.0, -0.0, 42.0};
  for (int i = 0; i < 3; ++i) {
    b.put<std::uint8_t>(200).put<double>(xs[i]).put<std::int16_t>(-5).put<float>(ys[i]);
    b.put<std::int32_t>(-1).put<double>(zs[i]).put<std::uint32_t>(4000000000u);
    b.put<std::uint16_t>(static_cast<std::uint16_t>(i));
    for (int k = 0; k < i; ++k) b.put<float>(9.0f);
    b.put<std::int8_t>(-3);
  }
  b.put<std::int32_t>(0).put<std::int32_t>(1);
  const PointCloud cloud = parse_point_cloud(b.data, CloudFormat::kPly, "big.ply");
  ASSERT_EQ(cloud.points.size(), 3u);
  EXPECT_TRUE(cloud.normals.empty());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(cloud.points[i],
              Eigen::Vector3f(static_cast<float>(xs[i]), ys[i], static_cast<float>(zs[i])));
  }
  // The same layout in ascii, with a list property in the vertex element.
  const std::string ascii =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty uchar red\nproperty float x\n"
      "property list uchar int idx\nproperty float y\nproperty float z\nproperty float nx\n"
      "property float ny\nproperty float nz\nelement face 1\nproperty list uchar int v\n"
      "end_header\n255 1 2 7 8 2 3 0 0 2\n0 -1 0 -2 -3 3 0 0\n3 0 1 2\n";
  const PointCloud a = parse_point_cloud(ascii, CloudFormat::kPly, "a.ply");
  ASSERT_EQ(a.points.size(), 2u);
  EXPECT_EQ(a.points[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(a.points[1], Eigen::Vector3f(-1, -2, -3));
  EXPECT_EQ(a.normals[0], Eigen::Vector3f(0, 0, 1));
  EXPECT_EQ(a.normals[1], Eigen::Vector3f(1, 0, 0));
}

TEST(PointCloudFile, PcdSkipsFieldsBySizeAndCountAndInvalidPoints) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  Bytes b;
  b.data =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS rgb x y z intensity desc normal_x normal_y normal_z\n"
      "SIZE 4 8 4 4 2 1 4 4 4\nTYPE U F F F U I F F F\nCOUNT 1 1 1 1 1 3 1 1 1\nWIDTH 2\n"
      "HEIGHT 2\nVIEWPOINT 1 2 3 1 0 0 0\nPOINTS 4\nDATA binary\n";
  const float ys[4] = {1.0f, nan, 3.0f, 4.0f};
  for (int i = 0; i < 4; ++i) {
    b.put<std::uint32_t>(0xffffff).put<double>(i + 0.5).put<float>(ys[i]).put<float>(-i);
    b.put<std::uint16_t>(65535).put<std::int8_t>(1).put<std::int8_t>(2).put<std::int8_t>(3);
    b.put<float>(0).put<float>(i == 2 ? nan : 0.0f).put<float>(2);
  }
  const PointCloud cloud = parse_point_cloud(b.data, CloudFormat::kPcd, "organized.pcd");
  ASSERT_EQ(cloud.points.size(), 3u);  // point #1 has a NaN y: PCD's invalid point
  EXPECT_EQ(cloud.skipped_invalid, 1u);
  EXPECT_EQ(cloud.points[0], Eigen::Vector3f(0.5f, 1.0f, 0.0f));
  EXPECT_EQ(cloud.points[1], Eigen::Vector3f(2.5f, 3.0f, -2.0f));
  EXPECT_EQ(cloud.points[2], Eigen::Vector3f(3.5f, 4.0f, -3.0f));
  ASSERT_EQ(cloud.normals.size(), 3u);
  EXPECT_EQ(cloud.normals[0], Eigen::Vector3f(0, 0, 1));
  EXPECT_EQ(cloud.normals[1], Eigen::Vector3f::Zero());  // a NaN normal: unknown
  ASSERT_TRUE(cloud.viewpoint.has_value());
  EXPECT_EQ(*cloud.viewpoint, Vec3(1, 2, 3));

  const std::string ascii =
      "VERSION .7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 3\nPOINTS 3\nDATA ascii\n"
      "1 2 3 0\nnan nan nan 0\n\n4 5 6 1e9\n";
  const PointCloud a = parse_point_cloud(ascii, CloudFormat::kPcd, "a.pcd");
  ASSERT_EQ(a.points.size(), 2u);
  EXPECT_EQ(a.skipped_invalid, 1u);
  EXPECT_EQ(a.points[1], Eigen::Vector3f(4, 5, 6));
}

TEST(PointCloudFile, XyzCommentsCommasAndExtraColumns) {
  const std::string text =
      "# scan export\n1 2 3\n  4,5,6 255 255 255\n\n7\t8\t9 # trailing comment\n+1e-3 -2E2 .5\n";
  const PointCloud cloud = parse_point_cloud(text, CloudFormat::kXyz, "s.xyz");
  ASSERT_EQ(cloud.points.size(), 4u);
  EXPECT_EQ(cloud.points[1], Eigen::Vector3f(4, 5, 6));
  EXPECT_EQ(cloud.points[3], Eigen::Vector3f(1e-3f, -200.0f, 0.5f));
}

TEST(PointCloudFile, XyzByteOrderMarkAndTheCoordinateRule) {
  const PointCloud bom = parse_point_cloud(
      "\xEF\xBB\xBF"
      "1 2 3\n4 5 6\n",
      CloudFormat::kXyz, "s.xyz");
  ASSERT_EQ(bom.points.size(), 2u);
  EXPECT_EQ(bom.points[0], Eigen::Vector3f(1, 2, 3));
  // UTM-sized coordinates are read; beyond 1e7 m they are refused with the line and column.
  const PointCloud utm = parse_point_cloud("512345 6012345 10\n", CloudFormat::kXyz, "utm.xyz");
  EXPECT_EQ(utm.points[0], Eigen::Vector3f(512345.0f, 6012345.0f, 10.0f));
  try {
    parse_point_cloud("0 0 0\n1 1.5e7 0\n", CloudFormat::kXyz, "far.xyz");
    ADD_FAILURE() << "a point at 1.5e7 m was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("far.xyz:2: column 2 (y): y: 1.5e+07 m is outside the "
                                         "accepted range |x| <= 1e7 m"),
              std::string::npos)
        << e.what();
  }
}

TEST(PointCloudFile, FormatFromExtensionThenHeader) {
  EXPECT_EQ(detect_cloud_format("a/B.PLY", ""), CloudFormat::kPly);
  EXPECT_EQ(detect_cloud_format("b.pcd", ""), CloudFormat::kPcd);
  EXPECT_EQ(detect_cloud_format("c.xyz", ""), CloudFormat::kXyz);
  EXPECT_EQ(detect_cloud_format("c.txt", ""), CloudFormat::kXyz);
  EXPECT_EQ(detect_cloud_format("scan.bin", "ply\nformat"), CloudFormat::kPly);
  EXPECT_EQ(detect_cloud_format("scan.bin", "# .PCD v0.7"), CloudFormat::kPcd);
  EXPECT_THROW(detect_cloud_format("scan.bin", "1 2 3"), InputError);
}

TEST(PointCloudFile, PlyErrorsNameTheLineOrByteAndField) {
  const PointCloud cloud = random_cloud(10, false);
  const std::string binary = write_ply(cloud, PlyEncoding::kBinaryLittleEndian);
  EXPECT_ERROR(binary.substr(0, binary.size() - 5), CloudFormat::kPly, "cut.ply",
               "only 115 bytes follow");
  EXPECT_ERROR(binary + "xy", CloudFormat::kPly, "long.ply", "2 bytes left over");
  EXPECT_ERROR(std::string(""), CloudFormat::kPly, "empty.ply", "empty file");
  EXPECT_ERROR(std::string("plx\n"), CloudFormat::kPly, "magic.ply", "expected 'ply'");
  EXPECT_ERROR(std::string("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"),
               CloudFormat::kPly, "noend.ply", "no 'end_header'");
  const std::string head3 =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  EXPECT_ERROR(head3 + "1 2 3\nnan 0 0\n", CloudFormat::kPly, "nan.ply",
               "nan.ply:9: vertex #1 of 2, property 'x': x: expected a finite number, got nan");
  EXPECT_ERROR(head3 + "1 2 3\n0 -inf 0\n", CloudFormat::kPly, "inf.ply", "property 'y'");
  EXPECT_ERROR(head3 + "1 2 3\n0 2e7 0\n", CloudFormat::kPly, "far.ply",
               "y: 2e+07 m is outside the accepted range |x| <= 1e7 m");
  EXPECT_ERROR(head3 + "1 2 3\n", CloudFormat::kPly, "short.ply", "after 1 of 2 'vertex'");
  EXPECT_ERROR(head3 + "1 2 3\n1 2 3\n4 5 6\n", CloudFormat::kPly, "more.ply",
               "more.ply:10: data after the last element");
  EXPECT_ERROR(head3 + "1 2 3\n1 2 x\n", CloudFormat::kPly, "word.ply",
               "expected a number, got 'x'");
  EXPECT_ERROR(head3 + "1 2 3\n1 2\n", CloudFormat::kPly, "few.ply", "missing value for 'z'");
  EXPECT_ERROR(head3 + "1 2 3\n1 2 3 4\n", CloudFormat::kPly, "many.ply", "1 extra values");
  EXPECT_ERROR(std::string("ply\nformat ascii 1.0\nelement vertex 1\nproperty int x\nproperty "
                           "float y\nproperty float z\nend_header\n1 2 3\n"),
               CloudFormat::kPly, "int.ply", "property 'x': expected type float or double");
  EXPECT_ERROR(std::string("ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\n"),
               CloudFormat::kPly, "type.ply", "type.ply:4: property 'x': unknown type 'float128'");
  EXPECT_ERROR(std::string("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                           "property float y\nend_header\n1 2\n"),
               CloudFormat::kPly, "noz.ply", "missing property 'z'");
  EXPECT_ERROR(std::string("ply\nformat binary_little_endian 1.0\nelement vertex "
                           "4000000000\nproperty float x\nproperty float y\nproperty float "
                           "z\nend_header\n123456789012"),
               CloudFormat::kPly, "huge.ply", "declares 4000000000 records of 12 bytes");
  EXPECT_ERROR(std::string("ply\nformat ascii 1.0\nelement vertex 99999999999999999999999\n"),
               CloudFormat::kPly, "overflow.ply", "expected a non-negative integer count");
  EXPECT_ERROR(std::string("ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n"
                           "property float y\nproperty float z\nend_header\n"),
               CloudFormat::kPly, "zero.ply", "has no points");
  // A NaN in a binary file: the byte offset of the value and its field.
  PointCloud bad = cloud;
  bad.points[3].y() = std::numeric_limits<float>::quiet_NaN();
  const std::string nan_binary = write_ply(bad, PlyEncoding::kBinaryBigEndian);
  const std::size_t data = nan_binary.find("end_header\n") + 11;
  EXPECT_ERROR(
      nan_binary, CloudFormat::kPly, "nanbin.ply",
      "byte offset " + std::to_string(data + 3 * 12 + 4) + " (vertex #3 of 10, property 'y')");
}

TEST(PointCloudFile, PcdAndXyzErrors) {
  const PointCloud cloud = random_cloud(4, false);
  const std::string binary = write_pcd(cloud, true);
  EXPECT_ERROR(binary.substr(0, binary.size() - 1), CloudFormat::kPcd, "cut.pcd",
               "declares 4 points of 12 bytes but only 47 bytes follow");
  EXPECT_ERROR(binary + "z", CloudFormat::kPcd, "long.pcd", "1 bytes left over");
  std::string compressed = binary;
  compressed.replace(compressed.find("DATA binary"), 11, "DATA binary_compressed");
  EXPECT_ERROR(compressed, CloudFormat::kPcd, "comp.pcd", "binary_compressed is not supported");
  const std::string head =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA "
      "ascii\n";
  EXPECT_ERROR(head + "1 2 3\n1 inf 3\n", CloudFormat::kPcd, "inf.pcd",
               "inf.pcd:10: point #1 of 2, field 'y': y: expected a finite number, got inf");
  EXPECT_ERROR(head + "1 2 3\n", CloudFormat::kPcd, "short.pcd", "after 1 of 2 points");
  EXPECT_ERROR(head + "1 2 3\n1 2 3\n1 2 3\n", CloudFormat::kPcd, "more.pcd",
               "data after the last point");
  EXPECT_ERROR(head + "1 2 3\n1 2\n", CloudFormat::kPcd, "few.pcd", "expected 3 values");
  EXPECT_ERROR(head + "nan nan nan\nnan 0 0\n", CloudFormat::kPcd, "allnan.pcd",
               "all 2 points are invalid");
  EXPECT_ERROR(std::string("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\n"
                           "POINTS 3\nDATA ascii\n"),
               CloudFormat::kPcd, "count.pcd", "POINTS 3 != WIDTH * HEIGHT = 2");
  EXPECT_ERROR(std::string("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\n"
                           "DATA ascii\n1 2 3\n"),
               CloudFormat::kPcd, "size.pcd", "size.pcd:4: field 'z': TYPE F with SIZE 3");
  EXPECT_ERROR(std::string("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F I\nWIDTH 1\n"
                           "DATA ascii\n1 2 3\n"),
               CloudFormat::kPcd, "int.pcd", "field 'z': expected TYPE F");
  EXPECT_ERROR(std::string("VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\n"
                           "DATA ascii\n1 2\n"),
               CloudFormat::kPcd, "noz.pcd", "FIELDS: missing 'z'");
  EXPECT_ERROR(std::string("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH "
                           "99999999999\nDATA binary\n"),
               CloudFormat::kPcd, "huge.pcd", "declares 99999999999 points");
  EXPECT_ERROR(std::string("VERSION 0.7\nFIELDS x y z\nGARBAGE\n"), CloudFormat::kPcd, "junk.pcd",
               "junk.pcd:3: unknown header line 'GARBAGE'");
  EXPECT_ERROR(std::string("1 2 3\n4 5\n"), CloudFormat::kXyz, "two.xyz",
               "two.xyz:2: expected x y z");
  EXPECT_ERROR(std::string("1 2 3\n4 nan 6\n"), CloudFormat::kXyz, "nan.xyz",
               "nan.xyz:2: column 2 (y): y: expected a finite number, got nan");
  EXPECT_ERROR(std::string("1 2 3\n4 5 six\n"), CloudFormat::kXyz, "word.xyz", "got 'six'");
  EXPECT_ERROR(std::string("# nothing\n\n"), CloudFormat::kXyz, "blank.xyz", "has no points");
}

TEST(PointCloudFile, SceneCloudsArePlacedByTheirPose) {
  const auto dir = std::filesystem::temp_directory_path() / "sphereguard_cloud_scene_test";
  std::filesystem::create_directories(dir / "scans");
  PointCloud cloud;
  cloud.points = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  cloud.normals = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  std::ofstream(dir / "scans" / "c.ply", std::ios::binary)
      << write_ply(cloud, PlyEncoding::kBinaryLittleEndian);
  const std::string yaml =
      "structure:\n  clouds:\n    - name: part\n      file: scans/c.ply\n"
      "      position: [10, 20, 30]\n      rotation_rpy_deg: [0, 0, 90]\n      noise: 0.001\n"
      "      viewpoint: [0, 0, 5]\n";
  std::ofstream(dir / "s.yaml") << yaml;
  const Scene scene = load_scene_file(dir / "s.yaml");
  ASSERT_EQ(scene.structure.clouds.size(), 1u);
  const PointCloudSolid& c = scene.structure.clouds[0];
  EXPECT_EQ(c.name, "part");
  EXPECT_DOUBLE_EQ(c.noise, 0.001);
  ASSERT_EQ(c.points.size(), 3u);
  // Yaw 90 deg maps x to y and y to -x.
  EXPECT_LT((c.origin_W + c.points[0].cast<double>() - Vec3(10, 21, 30)).norm(), 1e-5);
  EXPECT_LT((c.origin_W + c.points[1].cast<double>() - Vec3(9, 20, 30)).norm(), 1e-5);
  EXPECT_LT((c.normals[0] - Eigen::Vector3f(0, 1, 0)).norm(), 1e-6f);
  EXPECT_LT((c.viewpoint_W - Vec3(10, 20, 35)).norm(), 1e-12);
  // Errors name the scene's line and the cloud file.
  std::ofstream(dir / "bad.yaml") << "structure:\n  clouds:\n    - name: x\n      file: none.ply\n";
  try {
    (void)load_scene_file(dir / "bad.yaml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("none.ply: cannot open"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "neg.yaml")
      << "structure:\n  clouds:\n    - name: x\n      file: scans/c.ply\n      noise: -1\n";
  EXPECT_THROW((void)load_scene_file(dir / "neg.yaml"), InputError);
  std::filesystem::remove_all(dir);
}

// A scan placed at georeferenced coordinates keeps its precision: its points are stored as float
// offsets from the cloud frame's origin, so the spheres, the certificate and the additions are
// those of the same scan near the origin, moved by the placement.
TEST(PointCloudFile, ACloudPlacedAtUtmCoordinatesGivesTheSameSpheres) {
  const auto dir = std::filesystem::temp_directory_path() / "sphereguard_cloud_utm_test";
  std::filesystem::create_directories(dir);
  PointCloud plate;  // a 0.3 m x 0.3 m patch at 5 mm, with a bump
  for (int i = 0; i <= 60; ++i) {
    for (int j = 0; j <= 60; ++j) {
      const float bump = (i - 30) * (i - 30) + (j - 30) * (j - 30) < 50 ? 0.02f : 0.0f;
      plate.points.emplace_back(0.005f * i, 0.005f * j, bump);
    }
  }
  std::ofstream(dir / "plate.ply", std::ios::binary)
      << write_ply(plate, PlyEncoding::kBinaryLittleEndian);
  const Vec3 utm(512345.6, 6012345.7, 45.2);
  SpherizeResult results[2];
  Vec3 origins[2];
  for (int k = 0; k < 2; ++k) {
    CloudPlacement placement;
    placement.name = "plate";
    placement.file = dir / "plate.ply";
    placement.noise = 0.0003;
    placement.X_WC.translation() = k == 0 ? Vec3::Zero() : utm;
    Structure structure;
    structure.clouds.push_back(load_cloud_solid(placement));
    const PointCloudSolid& c = structure.clouds[0];
    origins[k] = c.origin_W;
    float largest = 0.0f;
    for (const Eigen::Vector3f& p : c.points) largest = std::max(largest, p.cwiseAbs().maxCoeff());
    EXPECT_LT(largest, 1.0f) << "points are stored as small offsets";
    results[k] = spherize(structure, {});
  }
  const SpherizeResult &near = results[0], &far = results[1];
  ASSERT_EQ(near.spheres.size(), far.spheres.size());
  EXPECT_TRUE(far.certificate.safe) << certificate_summary(far.certificate);
  EXPECT_NEAR(far.certificate.guaranteed_clearance, near.certificate.guaranteed_clearance, 1e-6);
  for (std::size_t i = 0; i < near.spheres.size(); ++i) {
    ASSERT_LT((far.spheres.center(i) - utm - near.spheres.center(i)).norm(), 1e-6) << i;
  }
  // Negative control: the same points held as float world coordinates are 0.5 m apart at UTM.
  const float y = static_cast<float>(utm.y());
  EXPECT_GT(std::nextafter(y, 1e8f) - y, 0.4f);
  std::filesystem::remove_all(dir);
}

}  // namespace
