// Places a point-cloud file in the world frame as part of a structure.
#include <algorithm>
#include <cmath>

#include "io/point_cloud_parse.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/core/world_range.hpp"
#include "sphereguard/io/point_cloud_file.hpp"
#include "sphereguard/spherize/cloud_spherize.hpp"

namespace sphereguard {

PointCloudSolid load_cloud_solid(const CloudPlacement& placement) {
  PointCloud cloud = load_point_cloud(placement.file);
  PointCloudSolid solid;
  solid.name = placement.name;
  solid.source = placement.file.string();
  solid.noise = placement.noise;
  solid.sampling_gap = placement.sampling_gap;
  solid.cad_tolerance = placement.cad_tolerance;
  const Mat3 R = placement.X_WC.linear();
  const Vec3 t = placement.X_WC.translation();
  // In place: a large cloud is not copied. The file's values were rounded to float once already
  // (when they were doubles); rotating them rounds again, which the spheres' bound adds. The cloud
  // frame's origin is the placement's translation (exact, double) and the points are stored as
  // float R p_file: a scan placed at georeferenced coordinates keeps the precision it has near the
  // origin, and gives the same offsets wherever it is placed.
  solid.points = std::move(cloud.points);
  float max_abs = 0.0f;
  for (const Eigen::Vector3f& p : solid.points)
    max_abs = std::max(max_abs, p.cwiseAbs().maxCoeff());
  solid.prior_rounding = float_rounding_bound(max_abs);
  Vec3 lo = Vec3::Constant(kMaxWorldCoordinate), hi = -lo;
  for (const Eigen::Vector3f& p : solid.points) {
    const Vec3 p_W = R * p.cast<double>() + t;
    if (!(p_W.allFinite() && p_W.cwiseAbs().maxCoeff() <= kMaxWorldCoordinate)) {
      require_world_point(p_W, solid.source + ": point " +
                                   std::to_string(&p - solid.points.data()) +
                                   " placed in the world (check the cloud's position)");
    }
    lo = lo.cwiseMin(p_W);
    hi = hi.cwiseMax(p_W);
  }
  if (!solid.points.empty()) require_world_bounds(lo, hi, solid.source + ": cloud");
  solid.origin_W = t;
  for (Eigen::Vector3f& p : solid.points) p = (R * p.cast<double>()).cast<float>();
  solid.normals = std::move(cloud.normals);
  for (Eigen::Vector3f& n : solid.normals) n = (R * n.cast<double>()).cast<float>();
  const Vec3 view_C = placement.viewpoint_C ? *placement.viewpoint_C
                      : cloud.viewpoint     ? *cloud.viewpoint
                                            : Vec3::Zero();
  solid.viewpoint_W = placement.X_WC * view_C;
  return solid;
}

}  // namespace sphereguard
