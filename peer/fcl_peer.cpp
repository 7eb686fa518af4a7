// FCL models of the benchmark. The only file of the project that includes FCL; compiled without
// AVX (see peer/CMakeLists.txt), and it touches no Eigen type whose alignment depends on the ISA
// outside FCL's own calls: poses go in as a rotation matrix and a translation.
#include "peer/fcl_peer.hpp"

#include <stdexcept>
#include <string>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/broadphase/default_broadphase_callbacks.h>
#include <fcl/config.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include "sphereguard/core/error.hpp"

namespace sphereguard::peer {

namespace {

using Object = fcl::CollisionObjectd;

void check_sizes(std::size_t got, std::size_t want, std::size_t out, const char* what) {
  if (got != want || out != want) {
    throw InputError(std::string(what) + ": expected " + std::to_string(want) +
                     " poses and distances, got " + std::to_string(got) + " and " +
                     std::to_string(out));
  }
}

std::vector<std::unique_ptr<Object>> sphere_objects(std::span<const double> radii) {
  std::vector<std::unique_ptr<Object>> out;
  for (const double r : radii) {
    require_positive(r, "FCL peer: robot sphere radius");
    out.push_back(std::make_unique<Object>(std::make_shared<fcl::Sphered>(r), Mat3::Identity(),
                                           Vec3::Zero()));
  }
  return out;
}

// Places each body at its pose and refreshes its world AABB (what FCL needs per configuration).
void place(std::vector<std::unique_ptr<Object>>& bodies, std::span<const Vec3> p_W) {
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    bodies[i]->setTranslation(p_W[i]);
    bodies[i]->computeAABB();
  }
}

}  // namespace

const char* fcl_version() {
  return FCL_VERSION;
}

TriangleSoup structure_triangles(const Structure& structure) {
  // Corner k of a box: signs (bit 0: x, bit 1: y, bit 2: z); two triangles per face, wound
  // counter-clockwise seen from outside (-x, +x, -y, +y, -z, +z).
  static constexpr std::uint32_t kFaces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                                 {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  TriangleSoup soup;
  soup.vertices.reserve(8 * structure.boxes.size());
  soup.triangles.reserve(12 * structure.boxes.size());
  for (const Box& box : structure.boxes) {
    validate_box(box);
    const auto first = static_cast<std::uint32_t>(soup.vertices.size());
    for (int k = 0; k < 8; ++k) {
      const Vec3 sign((k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0, (k & 4) ? 1.0 : -1.0);
      soup.vertices.push_back(box.center + box.rotation * sign.cwiseProduct(box.half_extents));
    }
    for (const auto& f : kFaces) {
      soup.triangles.push_back({first + f[0], first + f[1], first + f[2]});
      soup.triangles.push_back({first + f[0], first + f[2], first + f[3]});
    }
  }
  return soup;
}

// ---------------------------------------------------------------------------------------------
// (b) and (d): robot spheres and link capsules against the structure mesh.

struct FclMeshPeer::Impl {
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> mesh;
  std::unique_ptr<Object> structure;
  std::vector<std::unique_ptr<Object>> spheres;
  std::vector<std::unique_ptr<Object>> capsules;
  fcl::DistanceRequestd distance_request;  // defaults: exact, no nearest points, libccd GJK
  fcl::DistanceResultd distance_result;
  fcl::CollisionRequestd collision_request;  // defaults: one contact, no contact details
  fcl::CollisionResultd collision_result;
  std::size_t triangles = 0;

  double distance_to_mesh(const Object& body) {
    distance_result.clear();
    return fcl::distance(&body, structure.get(), distance_request, distance_result);
  }

  bool collides_with_mesh(const Object& body) {
    collision_result.clear();
    return fcl::collide(&body, structure.get(), collision_request, collision_result) > 0;
  }

  bool query(std::vector<std::unique_ptr<Object>>& bodies, std::span<double> distances) {
    for (std::size_t i = 0; i < bodies.size(); ++i) distances[i] = distance_to_mesh(*bodies[i]);
    for (const auto& body : bodies) {
      if (collides_with_mesh(*body)) return true;
    }
    return false;
  }
};

FclMeshPeer::FclMeshPeer(const Structure& structure, std::span<const double> sphere_radii,
                         std::span<const CapsuleShape> capsules)
    : impl_(std::make_unique<Impl>()) {
  const TriangleSoup soup = structure_triangles(structure);
  if (soup.triangles.empty()) throw InputError("FCL peer: the structure has no boxes");
  std::vector<fcl::Vector3d> points(soup.vertices.begin(), soup.vertices.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(soup.triangles.size());
  for (const auto& t : soup.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  impl_->mesh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  if (impl_->mesh->beginModel(static_cast<int>(triangles.size()),
                              static_cast<int>(points.size())) != fcl::BVH_OK ||
      impl_->mesh->addSubModel(points, triangles) != fcl::BVH_OK ||
      impl_->mesh->endModel() != fcl::BVH_OK) {
    throw std::runtime_error("FCL peer: building the BVHModel<OBBRSS> failed");
  }
  impl_->triangles = triangles.size();
  impl_->structure = std::make_unique<Object>(impl_->mesh, Mat3::Identity(), Vec3::Zero());
  impl_->spheres = sphere_objects(sphere_radii);
  for (const CapsuleShape& c : capsules) {
    require_positive(c.radius, "FCL peer: capsule radius");
    require_positive(c.length, "FCL peer: capsule length");
    impl_->capsules.push_back(std::make_unique<Object>(
        std::make_shared<fcl::Capsuled>(c.radius, c.length), Mat3::Identity(), Vec3::Zero()));
  }
}

FclMeshPeer::~FclMeshPeer() = default;

std::size_t FclMeshPeer::triangle_count() const noexcept {
  return impl_->triangles;
}

bool FclMeshPeer::query_spheres(std::span<const Vec3> p_W, std::span<double> distances) {
  check_sizes(p_W.size(), impl_->spheres.size(), distances.size(), "FCL peer spheres");
  place(impl_->spheres, p_W);
  return impl_->query(impl_->spheres, distances);
}

bool FclMeshPeer::query_capsules(std::span<const RigidPose> X_WC, std::span<double> distances) {
  check_sizes(X_WC.size(), impl_->capsules.size(), distances.size(), "FCL peer capsules");
  for (std::size_t i = 0; i < X_WC.size(); ++i) {
    impl_->capsules[i]->setTransform(X_WC[i].rotation, X_WC[i].translation);
    impl_->capsules[i]->computeAABB();
  }
  return impl_->query(impl_->capsules, distances);
}

bool FclMeshPeer::sphere_collides(std::size_t i) {
  return impl_->collides_with_mesh(*impl_->spheres.at(i));
}

bool FclMeshPeer::capsule_collides(std::size_t i) {
  return impl_->collides_with_mesh(*impl_->capsules.at(i));
}

// ---------------------------------------------------------------------------------------------
// (c): robot spheres against the environment sphere set in a broadphase manager.

struct FclSpherePeer::Impl {
  std::shared_ptr<fcl::Sphered> env_geometry;
  std::vector<std::unique_ptr<Object>> environment;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  std::vector<std::unique_ptr<Object>> spheres;
  fcl::DefaultDistanceData<double> distance_data;
  fcl::DefaultCollisionData<double> collision_data;
};

FclSpherePeer::FclSpherePeer(const SphereSet& environment, std::span<const double> sphere_radii)
    : impl_(std::make_unique<Impl>()) {
  if (environment.empty()) throw InputError("FCL peer: the environment sphere set is empty");
  impl_->env_geometry = std::make_shared<fcl::Sphered>(environment.radius());
  impl_->environment.reserve(environment.size());
  std::vector<Object*> raw;
  raw.reserve(environment.size());
  for (std::size_t i = 0; i < environment.size(); ++i) {
    impl_->environment.push_back(
        std::make_unique<Object>(impl_->env_geometry, Mat3::Identity(), environment.center(i)));
    raw.push_back(impl_->environment.back().get());
  }
  impl_->manager.registerObjects(raw);
  impl_->manager.setup();
  impl_->spheres = sphere_objects(sphere_radii);
}

FclSpherePeer::~FclSpherePeer() = default;

std::size_t FclSpherePeer::size() const noexcept {
  return impl_->environment.size();
}

bool FclSpherePeer::query_spheres(std::span<const Vec3> p_W, std::span<double> distances) {
  Impl& m = *impl_;
  check_sizes(p_W.size(), m.spheres.size(), distances.size(), "FCL peer broadphase spheres");
  place(m.spheres, p_W);
  for (std::size_t i = 0; i < m.spheres.size(); ++i) {
    m.distance_data.result.clear();
    m.distance_data.done = false;
    m.manager.distance(m.spheres[i].get(), &m.distance_data, fcl::DefaultDistanceFunction<double>);
    distances[i] = m.distance_data.result.min_distance;
  }
  for (const auto& body : m.spheres) {
    m.collision_data.result.clear();
    m.collision_data.done = false;
    m.manager.collide(body.get(), &m.collision_data, fcl::DefaultCollisionFunction<double>);
    if (m.collision_data.result.isCollision()) return true;
  }
  return false;
}

}  // namespace sphereguard::peer
