#pragma once
// Point-cloud files: PLY (ascii, binary little/big endian), PCD v0.7 (ascii, binary) and XYZ text.
// See docs/formats.md ("Point-cloud files") for what each reader accepts and refuses.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "sphereguard/core/types.hpp"
#include "sphereguard/geometry/point_cloud_solid.hpp"

namespace sphereguard {

/// The point-cloud file formats; kAuto picks one from the extension, then from the first bytes.
enum class CloudFormat { kAuto, kPly, kPcd, kXyz };

/// Points read from a file, in the file's own frame (m).
struct PointCloud {
  std::vector<Eigen::Vector3f> points;   ///< finite coordinates (m)
  std::vector<Eigen::Vector3f> normals;  ///< empty, or one per point (unit; zero = unknown)
  std::size_t skipped_invalid = 0;  ///< PCD points with a NaN coordinate (PCD's "invalid point")
  std::optional<Vec3> viewpoint;    ///< sensor origin from a PCD VIEWPOINT line (file frame, m)
};

/// "ply", "pcd" or "xyz".
const char* cloud_format_name(CloudFormat format);

/// The format of a file from its extension (.ply, .pcd, .xyz, .txt), else from its first bytes;
/// InputError naming the file when neither tells.
CloudFormat detect_cloud_format(const std::filesystem::path& path, std::string_view head);

/// Parses a whole file held in memory. `source` names it in errors, which give the line (text) or
/// the byte offset and element index (binary) and the field. At least one point is required.
/// kAuto sniffs the first bytes. InputError on any bad input; nothing else is thrown.
PointCloud parse_point_cloud(std::string_view bytes, CloudFormat format, const std::string& source);

/// Reads and parses a point-cloud file; InputError naming the file on bad input.
PointCloud load_point_cloud(const std::filesystem::path& path,
                            CloudFormat format = CloudFormat::kAuto);

/// Where a cloud file sits in W and what its scanner promises (a scene's structure.clouds[] item).
struct CloudPlacement {
  std::string name;                ///< label in outputs
  std::filesystem::path file;      ///< the point-cloud file
  Pose3 X_WC = Pose3::Identity();  ///< pose of the file's frame C in W: p_W = X_WC p_C (m)
  double noise = 0.0;              ///< sensor sigma (m)
  double sampling_gap = 0.0;       ///< eps (m); 0 = estimate from the data
  double cad_tolerance = 0.0;      ///< (m); 0 = 3 sigma + 1 mm
  std::optional<Vec3>
      viewpoint_C;  ///< sensor origin in C (m); default: PCD VIEWPOINT, else C's origin
};

/// Reads the file and places its points (and normals) in W; InputError naming the file.
PointCloudSolid load_cloud_solid(const CloudPlacement& placement);

/// Writers for tests, examples and benchmarks (x, y, z as float; normals when present).
enum class PlyEncoding { kAscii, kBinaryLittleEndian, kBinaryBigEndian };
/// PLY text of a cloud with one vertex element (x y z [nx ny nz] as float).
std::string write_ply(const PointCloud& cloud, PlyEncoding encoding);
/// PCD v0.7 text of a cloud (FIELDS x y z [normal_x normal_y normal_z], F 4), ascii or binary.
std::string write_pcd(const PointCloud& cloud, bool binary);

}  // namespace sphereguard
