// Example: the Denso's five collision spheres against the default bridge at one configuration:
// spherize the structure, index the spheres, forward kinematics, then distance and collide.
// Usage: distance_collide [q1 .. q6 (deg)]; exit code 0 collision-free, 1 colliding, 2 bad input.
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "sphereguard/geometry/bridge.hpp"
#include "sphereguard/kinematics/forward_kinematics.hpp"
#include "sphereguard/query/queries.hpp"
#include "sphereguard/robot/robot_spheres.hpp"
#include "sphereguard/spherize/spherize.hpp"

namespace sg = sphereguard;

int main(int argc, char** argv) {
  Eigen::VectorXd q_deg(6);
  q_deg << 90, -10, 75, 0, 90, 0;  // a pose near the beam's web
  if (argc != 1 && argc != 7) {
    std::fprintf(stderr, "usage: %s [q1 .. q6 (deg)]\n", argv[0]);
    return 2;
  }
  for (int j = 1; j < argc; ++j) q_deg[j - 1] = std::strtod(argv[j], nullptr);
  const Eigen::VectorXd q = q_deg * (M_PI / 180.0);  // rad

  // [readme]
  // The default bridge covered with spheres for the paper's R, r and Ds, with their certificate,
  // and the index over them (tree + candidate grid, docs/queries.md; it reorders the set).
  sg::SpherizeResult env = sg::spherize(sg::default_bridge_structure(), {});
  sg::SphereIndex index(env.spheres);

  sg::RobotModel robot = sg::denso_vm6083();            // DH table, base 0.30 m below W
  sg::RobotSpheres spheres = sg::paper_spheres(robot);  // d1..d5 on the links (docs/robot.md)
  sg::KinematicsData fk = sg::make_kinematics_data(robot);
  sg::forward_kinematics(robot, q, fk);  // q: joint angles (rad)
  std::vector<sg::Vec3> centers_W;
  sg::sphere_centres(spheres, fk, centers_W);  // m, world frame

  std::vector<sg::QuerySphere> arm;
  for (std::size_t i = 0; i < centers_W.size(); ++i) {
    arm.push_back({centers_W[i], spheres.spheres[i].radius});
  }
  sg::DistanceResult d = sg::distance(index, arm);  // per-body clearance + witness, exact to 1 m
  bool hit = sg::collide(index, arm);               // conservative by 1e-6 m + float rounding
  // [readme]

  std::printf("environment: %zu spheres, guaranteed clearance %.6f m\n", index.spheres().size(),
              env.certificate.guaranteed_clearance);
  std::printf("q_deg:");
  for (int j = 0; j < q_deg.size(); ++j) std::printf(" %g", q_deg[j]);
  std::printf("\n");
  for (std::size_t i = 0; i < arm.size(); ++i) {
    std::printf("sphere %s: center %.9f %.9f %.9f radius %.3f clearance %.9f\n",
                spheres.spheres[i].name.c_str(), arm[i].center.x(), arm[i].center.y(),
                arm[i].center.z(), arm[i].radius, d.bodies[i].clearance);
  }
  std::printf("min clearance: %.9f body %d (%s)\n", d.min_clearance, d.min_body,
              spheres.spheres[d.min_body].name.c_str());
  std::printf("collide: %s\n", hit ? "yes" : "no");
  return hit ? 1 : 0;
}
