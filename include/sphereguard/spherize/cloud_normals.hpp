#pragma once
// Surface normals of a scanned cloud from its neighbours (principal component analysis), for the
// nozzle orientation on scanned surfaces.
#include <span>
#include <vector>

#include <Eigen/Core>

#include "sphereguard/geometry/point_cloud_solid.hpp"

namespace sphereguard {

/// A normal estimated at one query point.
struct NormalEstimate {
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  ///< unit, in W; zero when not estimable
  float flatness = 0.0f;  ///< 1 - 3 lambda_min / trace of the neighbours' covariance (1 = flat)
  float radius = 0.0f;    ///< distance to the farthest neighbour used (m); 0: fewer than 3 points
};

/// Normals at the points `at_W` (m, W) from the `neighbours` nearest points of the cloud: the
/// least-variance axis of their covariance. Oriented to agree with the cloud's own normals near
/// the point when it has them, else to face the cloud's viewpoint_W (the sensor). Zero where fewer
/// than 3 points or a degenerate (collinear) neighbourhood. Exact k nearest (grid search).
std::vector<NormalEstimate> estimate_normals(const PointCloudSolid& cloud,
                                             std::span<const Vec3> at_W, int neighbours = 16);

}  // namespace sphereguard
