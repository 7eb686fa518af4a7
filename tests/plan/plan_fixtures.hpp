#pragma once
// Shared by the plan tests: planning problems on the default bridge and on the 7-joint test arm,
// and an independent dense re-check of planned paths (forward kinematics, then brute-force
// sphere-sphere clearances against every nearby environment sphere).
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "sphereguard/io/scene_file.hpp"
#include "sphereguard/job/bridge_job.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/plan/motion_planner.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/robot/sphere_models.hpp"
#include "support/brute_force.hpp"
#include "support/random_configuration.hpp"

namespace sphereguard::testing {

constexpr double kDeg = M_PI / 180.0;

/// A scene's robot, its spheres, the certified environment and the planning problem on them.
struct PlanScene {
  explicit PlanScene(Scene s)
      : scene(std::move(s)),
        spheres(robot_spheres_for(scene.robot)),
        spherized(certified_environment(scene, spheres)),
        environment(spherized.spheres),
        problem{scene.robot.model, spheres, environment, {}, {}, 1.0} {
    problem.certified_robot_radius = spherized.certificate.robot_radius;
    problem.structure = &scene.structure;
  }
  Scene scene;
  RobotSpheres spheres;
  SpherizeResult spherized;
  SphereIndex environment;
  PoseProblem problem;
};

/// The default bridge with the paper's five spheres on the Denso (built once).
inline const PlanScene& bridge() {
  static const auto scene = std::make_unique<PlanScene>(default_scene());
  return *scene;
}

/// tests/data/arms/iiwa_like.yaml: a 7-joint URDF arm beside a block (built once).
inline const PlanScene& iiwa() {
  static const auto scene = std::make_unique<PlanScene>(
      load_scene_file(std::string(SPHEREGUARD_TEST_DATA) + "/arms/iiwa_like.yaml"));
  return *scene;
}

/// Degrees to a joint vector in radians.
inline Eigen::VectorXd from_deg(std::initializer_list<double> deg) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(deg.size()));
  Eigen::Index j = 0;
  for (double d : deg) q[j++] = d * kDeg;
  return q;
}

/// What a dense re-check of a path found.
struct DenseCheck {
  double min_clearance = std::numeric_limits<double>::infinity();  ///< m, over every sample
  long samples = 0;
  bool in_limits = true;  ///< every sample within the joint limits
};

/// Samples every segment of `waypoints` so that no joint moves more than `step` (rad) between
/// samples (ends included): at each sample, forward kinematics and, for every robot sphere, the
/// brute-force clearance to every environment sphere that could come within reach of it on the
/// segment (those inside the box of its sampled centres grown by both radii and `reach_margin`;
/// the others are farther from every sample). Nothing of the planner or the queries is used.
inline DenseCheck dense_check(const RobotModel& model, const RobotSpheres& spheres,
                              const SphereSet& env, const std::vector<Eigen::VectorXd>& waypoints,
                              double step = 0.05 * kDeg, double reach_margin = 0.05) {
  DenseCheck out;
  KinematicsData data = make_kinematics_data(model);
  std::vector<Vec3> centres;
  const std::size_t n = spheres.spheres.size();
  for (std::size_t k = 0; k + 1 < waypoints.size(); ++k) {
    const Eigen::VectorXd& a = waypoints[k];
    const Eigen::VectorXd d = waypoints[k + 1] - a;
    const long count = std::max(1L, static_cast<long>(std::ceil(d.cwiseAbs().maxCoeff() / step)));
    std::vector<std::vector<Vec3>> path(n);  // sampled centres per robot sphere
    for (long s = 0; s <= count; ++s) {
      const Eigen::VectorXd q = a + (static_cast<double>(s) / count) * d;
      out.in_limits = out.in_limits && joints_in_limits(model, q);
      forward_kinematics(model, q, data);
      sphere_centres(spheres, data, centres);
      for (std::size_t i = 0; i < n; ++i) path[i].push_back(centres[i]);
    }
    out.samples += count + 1;
    for (std::size_t i = 0; i < n; ++i) {
      Vec3 lo = path[i][0], hi = path[i][0];
      for (const Vec3& c : path[i]) {
        lo = lo.cwiseMin(c);
        hi = hi.cwiseMax(c);
      }
      const double grow = spheres.spheres[i].radius + env.radius() + reach_margin;
      SphereSet near(env.radius());
      for (std::size_t e = 0; e < env.size(); ++e) {
        const Vec3 p = env.center(e);
        if ((p.array() >= lo.array() - grow).all() && (p.array() <= hi.array() + grow).all())
          near.add(p);
      }
      if (near.size() == 0) continue;  // every environment sphere is beyond reach_margin
      for (const Vec3& c : path[i]) {
        out.min_clearance =
            std::min(out.min_clearance, brute_clearance(near, {c, spheres.spheres[i].radius}));
      }
    }
  }
  return out;
}

using testing::random_q;

/// A random configuration whose brute-force clearance exceeds `clear` (m); empty when 2000 draws
/// find none.
inline Eigen::VectorXd random_free_q(std::mt19937& rng, const PoseProblem& problem,
                                     double clear = 0.01) {
  for (int tries = 0; tries < 2000; ++tries) {
    const Eigen::VectorXd q = random_q(rng, problem.model);
    if (dense_check(problem.model, problem.spheres, problem.environment.spheres(), {q, q})
            .min_clearance > clear) {
      return q;
    }
  }
  return {};
}

}  // namespace sphereguard::testing
