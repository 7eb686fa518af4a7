// The safety certificate as a property: for every structure spherize accepts, at any coordinates
// and with any plausible R, r and Ds, a robot sphere of radius >= r that touches no environment
// sphere stays >= Ds (and >= the certificate's guaranteed clearance) from the real surface.
// Seeded random trials: oriented boxes, triangle meshes (box, thin wedge, tessellated sphere, and
// several meshes together) and a scanned box (alone and merged with a CAD box), placed at random
// offsets up to 1e6 m (UTM-like among them) with random rotations; each set is attacked by the
// adversarial probe of safety_probe.hpp against the exact surface. A trial may also be refused
// (InputError, or an unsafe certificate); each outcome is counted. Negative controls: the same
// probe demanding 1 mm more than the certificate finds a violation, and a set spaced 1.5x the safe
// spacing is certified unsafe and probed below Ds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/mesh_shapes.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/spherize/spherize.hpp"
#include "spherize/mesh_test_shapes.hpp"
#include "spherize/safety_probe.hpp"

namespace {

using namespace sphereguard;
using namespace sphereguard::testing;
using namespace sphereguard::testing::probe;

// Sanitizer builds run a quarter of the trials and half the controls (the same scenes, fewer).
#ifdef SPHEREGUARD_SANITIZED
constexpr int kTrials = 8, kControls = 2;
#else
constexpr int kTrials = 32, kControls = 4;
#endif

enum class SceneKind { kBoxes = 0, kMeshes = 1, kCloud = 2, kCloudAndCad = 3 };
const char* kind_name(SceneKind k) {
  static const char* names[] = {"boxes", "meshes", "cloud", "cloud+cad"};
  return names[int(k)];
}

// A scene: what spherize gets, and the exact solid the probe attacks.
struct Scene {
  Structure input;
  Structure exact;
  std::string description;
};

Mat3 random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
}

// Offsets: the origin, a UTM-like point, or anywhere within 1e6 m.
Vec3 random_offset(std::mt19937& rng, int trial) {
  std::uniform_real_distribution<double> far(-1e6, 1e6);
  switch (trial % 3) {
    case 0:
      return Vec3(512345.6, 6012345.7, 45.2);
    case 1:
      return Vec3(far(rng), far(rng), far(rng));
    default:
      return Vec3::Zero();
  }
}

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

// 1-3 oriented boxes of sides 0.01-0.5 m; each after the first touches or overlaps an earlier one
// (its centre on that box's surface, or inside it), or shares its orientation and sits flush.
Structure random_boxes(std::mt19937& rng, const Vec3& offset) {
  Structure s;
  const int count = std::uniform_int_distribution<int>(1, 3)(rng);
  for (int i = 0; i < count; ++i) {
    Box b;
    b.name = "box" + std::to_string(i);
    for (int k = 0; k < 3; ++k) b.half_extents[k] = 0.5 * uniform(rng, 0.01, 0.5);
    if (i == 0) {
      b.center = offset;
      b.rotation = random_rotation(rng);
    } else {
      const Box& other = s.boxes[std::uniform_int_distribution<std::size_t>(0, i - 1)(rng)];
      Vec3 local(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
      local = local.cwiseProduct(other.half_extents);
      const int axis = std::uniform_int_distribution<int>(0, 2)(rng);
      if (rng() % 2 == 0) {
        // Same orientation, flush against a face of the other box.
        b.rotation = other.rotation;
        local[axis] = (rng() % 2 ? 1 : -1) * (other.half_extents[axis] + b.half_extents[axis]);
      } else {
        // Any orientation, centred on the other box's surface (so the two overlap).
        b.rotation = random_rotation(rng);
        local[axis] = (rng() % 2 ? 1 : -1) * other.half_extents[axis];
      }
      b.center = other.center + other.rotation * local;
    }
    s.boxes.push_back(b);
  }
  return s;
}

TriangleMesh random_mesh(std::mt19937& rng, std::string& what) {
  switch (std::uniform_int_distribution<int>(0, 2)(rng)) {
    case 0: {
      const Vec3 h(0.5 * uniform(rng, 0.02, 0.4), 0.5 * uniform(rng, 0.02, 0.4),
                   0.5 * uniform(rng, 0.02, 0.4));
      what = "box mesh";
      return box_mesh(Vec3::Zero(), h);
    }
    case 1: {
      const double apex = uniform(rng, 10.0, 60.0) * M_PI / 180.0;
      what = "wedge " + std::to_string(apex * 180.0 / M_PI) + " deg";
      return wedge_mesh(apex, uniform(rng, 0.05, 0.3), uniform(rng, 0.05, 0.3));
    }
    default: {
      const int rings = std::uniform_int_distribution<int>(4, 12)(rng);
      what = "uv sphere " + std::to_string(rings) + " rings";
      return uv_sphere(Vec3::Zero(), uniform(rng, 0.05, 0.2), rings);
    }
  }
}

// 1-2 meshes; a second one overlaps the first (placed at one of its vertices).
Structure random_meshes(std::mt19937& rng, const Vec3& offset, std::string& what) {
  Structure s;
  const int count = std::uniform_int_distribution<int>(1, 2)(rng);
  Vec3 at = offset;
  for (int i = 0; i < count; ++i) {
    std::string name;
    TriangleMesh mesh = random_mesh(rng, name);
    transform_mesh(mesh, random_rotation(rng), at, 1.0);
    what += (i ? " + " : "") + name;
    at =
        mesh.vertices[std::uniform_int_distribution<std::size_t>(0, mesh.vertices.size() - 1)(rng)];
    s.meshes.push_back({"mesh" + std::to_string(i), std::move(mesh)});
  }
  return s;
}

// A scan of the closed box `b`: each face sampled corner to corner on a grid of step <= h (so
// every surface point is within h / sqrt(2) of a sample), each sample moved by noise of length
// <= 3 sigma; points are float offsets from the box centre.
PointCloudSolid scan_of_box(std::mt19937& rng, const Box& b, double h, double sigma) {
  PointCloudSolid cloud;
  cloud.name = "scan";
  cloud.origin_W = b.center;
  cloud.noise = sigma;
  cloud.sampling_gap = h / std::sqrt(2.0);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int axis = 0; axis < 3; ++axis) {
    const int iu = (axis + 1) % 3, iv = (axis + 2) % 3;
    const int nu = int(std::ceil(2 * b.half_extents[iu] / h)),
              nv = int(std::ceil(2 * b.half_extents[iv] / h));
    for (const int sign : {1, -1}) {
      for (int i = 0; i <= nu; ++i) {
        for (int j = 0; j <= nv; ++j) {
          Vec3 l;
          l[axis] = sign * b.half_extents[axis];
          l[iu] = b.half_extents[iu] * (2.0 * i / nu - 1.0);
          l[iv] = b.half_extents[iv] * (2.0 * j / nv - 1.0);
          Vec3 noise(g(rng), g(rng), g(rng));
          noise *= 3 * sigma * std::cbrt(uniform(rng, 0.0, 1.0)) / noise.norm();
          cloud.points.push_back((b.rotation * l + noise).cast<float>());
        }
      }
    }
  }
  return cloud;
}

Scene random_scene(SceneKind kind, std::mt19937& rng, int trial) {
  const Vec3 offset = random_offset(rng, trial);
  Scene scene;
  std::string what;
  if (kind == SceneKind::kBoxes) {
    scene.input = random_boxes(rng, offset);
    what = std::to_string(scene.input.boxes.size()) + " boxes";
    scene.exact = scene.input;
  } else if (kind == SceneKind::kMeshes) {
    scene.input = random_meshes(rng, offset, what);
    scene.exact = scene.input;
  } else {
    Box scanned;
    scanned.name = "scanned";
    scanned.center = offset;
    scanned.rotation = random_rotation(rng);
    for (int k = 0; k < 3; ++k) scanned.half_extents[k] = 0.5 * uniform(rng, 0.04, 0.2);
    const double sigma = rng() % 2 ? 0.0 : uniform(rng, 1e-4, 4e-4);
    scene.input.clouds.push_back(scan_of_box(rng, scanned, 0.002, sigma));
    scene.exact.boxes.push_back(scanned);
    what = "scan sigma " + std::to_string(1e3 * sigma) + " mm";
    if (kind == SceneKind::kCloudAndCad) {
      // The CAD: the scanned box itself, or another box overlapping it.
      Structure cad = rng() % 2 ? Structure{{scanned}, {}, {}} : random_boxes(rng, offset);
      cad.boxes.resize(1);
      cad.boxes[0].name = "cad";
      scene.input.boxes = cad.boxes;
      scene.exact.boxes.push_back(cad.boxes[0]);
      what +=
          cad.boxes[0].center == scanned.center && cad.boxes[0].half_extents == scanned.half_extents
              ? " + its CAD"
              : " + a CAD box";
    }
  }
  std::ostringstream os;
  os.precision(10);
  os << kind_name(kind) << " (" << what << ") at (" << offset.x() << ", " << offset.y() << ", "
     << offset.z() << ")";
  scene.description = os.str();
  return scene;
}

SpherizeOptions random_options(std::mt19937& rng) {
  SpherizeOptions o;
  o.env_radius = uniform(rng, 0.01, 0.04);
  o.robot_radius = uniform(rng, 0.02, 0.08);
  o.safety = uniform(rng, 0.003, 0.01);
  o.layout = rng() % 2 ? Layout::kHex : Layout::kSquare;
  return o;
}

std::string describe(const SpherizeOptions& o) {
  std::ostringstream os;
  os << "R " << 1e3 * o.env_radius << " mm, r " << 1e3 * o.robot_radius << " mm, Ds "
     << 1e3 * o.safety << " mm, " << layout_name(o.layout);
  if (o.spacing > 0.0) os << ", spacing " << 1e3 * o.spacing << " mm";
  return os.str();
}

// A world point to 0.1 um at any coordinates.
std::string at(V p) {
  std::ostringstream os;
  os.precision(13);
  os << p;
  return os.str();
}

// The label of the feature or cloud that sets the certificate's clearance.
std::string weakest(const SafetyCertificate& c) {
  std::string label;
  double worst = kNone;
  for (const auto* list : {&c.faces, &c.edges, &c.vertices}) {
    for (const FeatureCoverage& f : *list) {
      if (f.clearance < worst) worst = f.clearance, label = f.label;
    }
  }
  for (const CloudCoverage& cloud : c.clouds) {
    if (cloud.clearance < worst) worst = cloud.clearance, label = cloud.label;
  }
  return label;
}

// The probe's worst clearance on a set and how many probes broke min_allowed or got through.
struct Attack {
  Stats sweep, climb;
  double worst() const { return std::min(sweep.worst, climb.worst); }
  std::size_t too_close() const { return sweep.too_close + climb.too_close; }
  std::size_t untouched() const { return sweep.no_contact + climb.no_contact; }
  Probe worst_probe() const {
    return sweep.worst < climb.worst ? sweep.worst_probe : climb.worst_probe;
  }
};

// Sized so that a scene gets a few thousand probes: face grid ~1/15 of the largest box side.
Attack attack(const Scene& scene, const SpherizeResult& set, double min_allowed,
              std::uint32_t seed) {
  const Solid solid(scene.exact);
  double largest = 0.0;
  for (const Box& b : scene.exact.boxes) largest = std::max(largest, 2 * b.half_extents.maxCoeff());
  const Reach reach = reach_of(set.spheres, set.certificate.robot_radius);
  const CentreGrid grid(set.spheres, std::max(0.02, reach.rho));
  const ProbeSet probes =
      make_probes(solid, seed, std::max(0.005, largest / 15), 2000.0, 2, 16, 0.01);
  Attack a;
  a.sweep = run_all(solid, grid, probes.probes, min_allowed, reach);
  a.climb = refine(solid, grid, probes.probes, a.sweep.outcomes, 8, 60, min_allowed, reach);
  return a;
}

TEST(SafetyProperty, RandomScenesKeepTheirCertificate) {
  struct Tally {
    int certified = 0, unsafe = 0, refused = 0, tight = 0;
    double worst_margin = kNone;  // worst clearance - certificate
  } tally[4];
  std::size_t probes_run = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const SceneKind kind = SceneKind(trial % 4);
    std::mt19937 rng(1000 + trial);
    const Scene scene = random_scene(kind, rng, trial / 4);
    const SpherizeOptions options = random_options(rng);
    SCOPED_TRACE("trial " + std::to_string(trial) + ": " + scene.description + "; " +
                 describe(options));
    Tally& t = tally[int(kind)];
    SpherizeResult set;
    try {
      set = spherize(scene.input, options);
    } catch (const InputError& e) {
      ++t.refused;
      std::cout << "[property] trial " << trial << " " << scene.description << "; "
                << describe(options) << ": refused: " << e.what() << "\n";
      continue;
    }
    const SafetyCertificate& c = set.certificate;
    if (!c.safe) {
      // A refusal; the clearance it does claim must still hold.
      ++t.unsafe;
      const Attack a = attack(scene, set, c.guaranteed_clearance - 1e-9, 7 + trial);
      std::cout << "[property] trial " << trial << " " << scene.description << "; "
                << describe(options) << ": unsafe: " << unsafe_reason(c) << "; worst probe "
                << 1e3 * a.worst() << " mm\n";
      EXPECT_EQ(a.too_close(), 0u) << "worst probe " << 1e3 * a.worst() << " mm";
      if (c.guaranteed_clearance > 0.0) {
        EXPECT_EQ(a.untouched(), 0u);
      }
      continue;
    }
    ++t.certified;
    ASSERT_GE(c.guaranteed_clearance, options.safety);
    const Attack a = attack(scene, set, c.guaranteed_clearance - 1e-9, 7 + trial);
    probes_run += a.sweep.run + a.climb.run;
    const Probe worst = a.worst_probe();
    EXPECT_GT(a.sweep.valid, 100u);
    EXPECT_EQ(a.untouched(), 0u) << "a probe reached the surface untouched";
    EXPECT_EQ(a.too_close(), 0u) << "worst clearance " << 1e3 * a.worst() << " mm < certificate "
                                 << 1e3 * c.guaranteed_clearance << " mm; probe target "
                                 << at(worst.target) << " dir " << worst.dir << " length "
                                 << worst.length;
    EXPECT_GE(a.worst(), options.safety - 1e-9);
    // Negative control: demanding 1 mm more than the certificate, the same probes find a path.
    const bool tight = a.worst() < c.guaranteed_clearance + 1e-3;
    t.tight += tight;
    t.worst_margin = std::min(t.worst_margin, a.worst() - c.guaranteed_clearance);
    std::cout << "[property] trial " << trial << " " << scene.description << "; "
              << describe(options) << ": " << c.sphere_count << " spheres, certificate "
              << 1e3 * c.guaranteed_clearance << " mm (" << weakest(c) << "), worst probe "
              << 1e3 * a.worst() << " mm at " << at(worst.target) << " (" << a.sweep.valid
              << " valid probes)\n";
  }
  int certified = 0;
  for (int k = 0; k < 4; ++k) {
    const Tally& t = tally[k];
    certified += t.certified;
    std::cout << "[property] " << kind_name(SceneKind(k)) << ": " << t.certified << " certified, "
              << t.unsafe << " unsafe, " << t.refused << " refused; " << t.tight
              << " within 1 mm of the certificate; worst probe - certificate "
              << 1e3 * t.worst_margin << " mm\n";
  }
  std::cout << "[property] " << probes_run << " probes\n";
  EXPECT_GE(certified, kTrials * 3 / 4);
  // Box certificates are tight, so the probe must get within 1 mm of them in most box trials (a
  // probe that never came near would prove nothing). Mesh and scan certificates may be looser
  // (per-face bounds ignore the neighbours' spheres; the scan bound is a chain of worst cases).
  EXPECT_GE(tally[int(SceneKind::kBoxes)].tight, (tally[int(SceneKind::kBoxes)].certified + 1) / 2);
}

TEST(SafetyProperty, ProbeFindsClearanceAboveTheCertificate) {
  // Negative control of the property: the same probe with Ds demanded 1 mm above the certificate
  // finds a violation, on boxes at far coordinates. Box certificates are tight (the property test
  // checks it); mesh certificates may be several mm conservative (per-face bounds ignore the
  // neighbours' spheres), so a 1 mm over-demand need not be violated there: meshes get the
  // too-wide-spacing control below.
  for (int trial = 0; trial < kControls; ++trial) {
    const SceneKind kind = SceneKind::kBoxes;
    std::mt19937 rng(500 + trial);
    const Scene scene = random_scene(kind, rng, trial);
    SpherizeOptions options;  // the paper's R, r, Ds
    options.layout = trial < 2 ? Layout::kHex : Layout::kSquare;
    SCOPED_TRACE(scene.description + "; " + describe(options));
    const SpherizeResult set = spherize(scene.input, options);
    ASSERT_TRUE(set.certificate.safe);
    const double demanded = set.certificate.guaranteed_clearance + 1e-3;
    const Attack a = attack(scene, set, demanded, 3 + trial);
    std::cout << "[property] over-demand " << scene.description << ": worst probe "
              << 1e3 * a.worst() << " mm, certificate "
              << 1e3 * set.certificate.guaranteed_clearance << " mm\n";
    EXPECT_GT(a.too_close(), 0u) << "worst probe " << 1e3 * a.worst() << " mm";
  }
}

TEST(SafetyProperty, TooWideSpacingIsUnsafeAndProbedBelowDs) {
  // Negative control: spacing 1.5x the largest safe one. The certificate says unsafe and the
  // probe finds a path closer than Ds (or through to the surface).
  for (int trial = 0; trial < kControls; ++trial) {
    const SceneKind kind = trial % 2 ? SceneKind::kMeshes : SceneKind::kBoxes;
    std::mt19937 rng(700 + trial);
    const Scene scene = random_scene(kind, rng, trial);
    SpherizeOptions options = random_options(rng);
    options.env_radius = std::max(options.env_radius, options.safety + 0.005);
    options.spacing =
        1.5 * layout_spacing(spacing_rule(options.env_radius, options.robot_radius, options.safety),
                             options.layout);
    SCOPED_TRACE(scene.description + "; " + describe(options));
    const SpherizeResult set = spherize(scene.input, options);
    EXPECT_FALSE(set.certificate.safe);
    EXPECT_LT(set.certificate.guaranteed_clearance, options.safety);
    const Attack a = attack(scene, set, options.safety, 11 + trial);
    std::cout << "[property] spacing x1.5 " << scene.description << "; " << describe(options)
              << ": certificate " << 1e3 * set.certificate.guaranteed_clearance
              << " mm, worst probe " << 1e3 * a.worst() << " mm, " << a.untouched()
              << " untouched\n";
    EXPECT_LT(a.worst(), options.safety);
    EXPECT_GT(a.too_close(), 0u);
    // And the certificate is still honest about the clearance it does claim.
    EXPECT_GE(a.worst(), set.certificate.guaranteed_clearance - 1e-9);
  }
}

}  // namespace
