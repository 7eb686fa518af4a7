// Places a point-cloud file in the world frame as part of a structure.
#include <cmath>

#include "io/point_cloud_parse.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/io/point_cloud_file.hpp"

namespace sphereguard {

PointCloudSolid load_cloud_solid(const CloudPlacement& placement) {
  const PointCloud cloud = load_point_cloud(placement.file);
  PointCloudSolid solid;
  solid.name = placement.name;
  solid.source = placement.file.string();
  solid.noise = placement.noise;
  solid.sampling_gap = placement.sampling_gap;
  solid.cad_tolerance = placement.cad_tolerance;
  const Mat3 R = placement.X_WC.linear();
  const Vec3 t = placement.X_WC.translation();
  solid.points.reserve(cloud.points.size());
  for (const Eigen::Vector3f& p : cloud.points) {
    const Vec3 p_W = R * p.cast<double>() + t;
    for (int k = 0; k < 3; ++k) {
      if (!(std::abs(p_W[k]) <= internal::kMaxCoordinate)) {
        throw InputError(solid.source + ": a point placed in the world lies beyond +-10 km (" +
                         std::to_string(p_W[k]) + " m): check the cloud's position");
      }
    }
    solid.points.push_back(p_W.cast<float>());
  }
  solid.normals.reserve(cloud.normals.size());
  for (const Eigen::Vector3f& n : cloud.normals) {
    solid.normals.push_back((R * n.cast<double>()).cast<float>());
  }
  const Vec3 view_C = placement.viewpoint_C ? *placement.viewpoint_C
                      : cloud.viewpoint     ? *cloud.viewpoint
                                            : Vec3::Zero();
  solid.viewpoint_W = placement.X_WC * view_C;
  return solid;
}

}  // namespace sphereguard
