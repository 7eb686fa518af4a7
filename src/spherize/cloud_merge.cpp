// A structure with scanned clouds: split each cloud into the points the CAD (boxes and meshes)
// already stands for and the points off the CAD (the additions), spherize the CAD for the scan's
// offset from it, and de-duplicate the additions into spheres of the same, noise-inflated radius.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "sphereguard/core/error.hpp"
#include "sphereguard/geometry/mesh_distance.hpp"
#include "sphereguard/spherize/spacing.hpp"
#include "spherize/cloud_merge.hpp"

namespace sphereguard::internal {

namespace {

// Automatic CAD tolerance: the noise bound plus 1 mm of modelling slack.
constexpr double kAutoToleranceSlack = 1e-3;  // m

// One box prepared for many point distances.
struct BoxFrame {
  Mat3 R_BW;
  Vec3 center, half;
};

// The CAD model the scans are merged with: the structure's boxes and meshes.
struct CadModel {
  std::vector<BoxFrame> boxes;
  std::vector<MeshDistance> meshes;

  bool empty() const { return boxes.empty() && meshes.empty(); }

  // Distance from p to the CAD, or `upper` when it is at least `upper`: 0 inside a box, the
  // distance to a mesh's surface (inside a closed mesh too: a point there counts as off the CAD
  // once deeper than the tolerance, which only adds spheres).
  double distance(const Vec3& p, double upper) const {
    double best2 = upper * upper;
    for (const BoxFrame& b : boxes) {  // the same formula as signed_distance outside
      const Vec3 q = ((b.R_BW * (p - b.center)).cwiseAbs() - b.half).cwiseMax(0.0);
      best2 = std::min(best2, q.squaredNorm());
      if (best2 == 0.0) return 0.0;
    }
    double best = std::min(upper, std::sqrt(best2));
    for (const MeshDistance& m : meshes) best = m.distance(p, best);
    return best;
  }
};

struct CloudPlan {
  double noise_bound = 0.0, gap = 0.0, rounding = 0.0, tolerance = 0.0;
  bool estimated = false;
  std::vector<Eigen::Vector3f> kept;  // off the CAD (empty without a CAD: then all are kept)
  std::vector<float> kept_distance;
  std::size_t near_cad = 0;
  double cad_offset = 0.0;
};

// Rounding of the cloud's centres when they move from the cloud frame C into the set's index frame
// I (float(origin_C + p_C - origin_I)): half an ulp per axis of the binade of the largest |p_I|,
// at least that of 1 m (piecewise constant, so a translated scene gets the same bound); zero when
// the frames coincide.
double restore_rounding(const PointCloudSolid& cloud, const Vec3& origin_I) {
  if (cloud.origin_W == origin_I) return 0.0;
  double max_abs = 0.0;
  for (const Eigen::Vector3f& p : cloud.points) {
    max_abs =
        std::max(max_abs, (cloud.origin_W + p.cast<double>() - origin_I).cwiseAbs().maxCoeff());
  }
  const int binade = max_abs >= 1.0 ? std::ilogb(max_abs) : 0;
  return std::sqrt(3.0) * std::ldexp(1.0, binade - 24);
}

CloudPlan plan_cloud(const PointCloudSolid& cloud, const CadModel& cad, const Vec3& origin_I) {
  const std::string where = "cloud '" + cloud.name + "'";
  for (int k = 0; k < 3; ++k) require_finite(cloud.origin_W[k], where + " origin");
  require_finite(cloud.noise, where + " noise");
  require_finite(cloud.sampling_gap, where + " sampling_gap");
  require_finite(cloud.cad_tolerance, where + " cad_tolerance");
  require_finite(cloud.prior_rounding, where + " prior_rounding");
  if (cloud.noise < 0.0 || cloud.sampling_gap < 0.0 || cloud.cad_tolerance < 0.0) {
    throw InputError(where + ": noise, sampling_gap and cad_tolerance must be >= 0");
  }
  if (cloud.points.empty()) throw InputError(where + ": no points");
  CloudPlan plan;
  plan.noise_bound = kNoiseSigmas * cloud.noise;
  plan.estimated = cloud.sampling_gap == 0.0;
  plan.gap = plan.estimated ? estimate_sampling_gap(cloud.points) : cloud.sampling_gap;
  double max_abs = 0.0;
  for (const Eigen::Vector3f& p : cloud.points) {
    max_abs = std::max<double>(max_abs, p.cwiseAbs().maxCoeff());
  }
  plan.rounding =
      float_rounding_bound(max_abs) + cloud.prior_rounding + restore_rounding(cloud, origin_I);
  plan.tolerance =
      cloud.cad_tolerance > 0.0 ? cloud.cad_tolerance : plan.noise_bound + kAutoToleranceSlack;
  if (cad.empty()) return plan;  // every point is kept: the caller uses cloud.points
  const double infinity = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3f& p : cloud.points) {
    // Bounded just past the tolerance (a quick search); the exact distance only for kept points.
    const Vec3 p_W = cloud.origin_W + p.cast<double>();
    const double d = cad.distance(p_W, 2.0 * plan.tolerance + 1e-9);
    if (d > plan.tolerance) {
      plan.kept.push_back(p);
      plan.kept_distance.push_back(static_cast<float>(cad.distance(p_W, infinity)));
    } else {
      ++plan.near_cad;
      plan.cad_offset = std::max(plan.cad_offset, d);
    }
  }
  return plan;
}

std::string millimetres(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f mm", 1e3 * metres);
  return text;
}

void state_assumptions(const PointCloudSolid& cloud, const CloudPlan& plan, bool cad,
                       std::vector<std::string>& out) {
  const std::string name = "cloud '" + cloud.name + "': ";
  out.push_back(name +
                "sampling: every point of the real surface that the robot can approach in the "
                "scanned region lies within sampling_gap = " +
                millimetres(plan.gap) + " of a point the scanner sampled" +
                (plan.estimated ? " (estimated from the data: the 99th-percentile nearest-"
                                  "neighbour distance)"
                                : " (stated)"));
  out.push_back(name + "noise: every measured point lies within 3 sigma = " +
                millimetres(plan.noise_bound) + " of the surface point it samples");
  if (cad) {
    out.push_back(name +
                  "CAD: where the scan did not look, the boxes and meshes are the real surface; "
                  "points inside the boxes or within cad_tolerance = " +
                  millimetres(plan.tolerance) + " of the CAD are left to it");
  } else {
    out.push_back(name +
                  "completeness: there is no CAD, so the scan must show every surface the robot "
                  "can approach");
  }
}

}  // namespace

SpherizeResult spherize_with_clouds(const Structure& structure, const SpherizeOptions& options) {
  (void)spacing_rule(options.env_radius, options.robot_radius, options.safety);  // checks R, r, Ds
  CadModel cad;
  for (const Box& box : structure.boxes) {
    validate_box(box);
    cad.boxes.push_back({box.rotation.transpose(), box.center, box.half_extents});
  }
  for (const MeshSolid& mesh : structure.meshes)
    cad.meshes.emplace_back(mesh.mesh, "mesh '" + mesh.name + "'");
  const Vec3 origin_W = index_origin(structure);  // of the whole structure, clouds included
  std::vector<CloudPlan> plans;
  double inflation = 0.0, cad_margin = 0.0;
  for (const PointCloudSolid& cloud : structure.clouds) {
    plans.push_back(plan_cloud(cloud, cad, origin_W));
    const CloudPlan& p = plans.back();
    inflation = std::max(inflation, p.noise_bound);
    if (p.near_cad > 0) {
      cad_margin = std::max(cad_margin, p.gap + p.noise_bound + p.rounding + p.cad_offset);
    }
  }
  const double set_radius = options.env_radius + inflation;

  // The CAD part: spheres of the inflated radius, spaced to prove Ds plus the scan's offset from
  // the CAD (when that is provable at all; otherwise for Ds, and the certificate says unsafe).
  SpherizeResult result{SphereSet(set_radius, origin_W), {}, {}};
  if (!cad.empty()) {
    SpherizeOptions cad_options = options;
    cad_options.env_radius = set_radius;
    const double wanted = options.safety + cad_margin;
    if (std::isfinite(wanted) && wanted < 0.95 * set_radius) cad_options.safety = wanted;
    result = spherize_cad(structure, cad_options, origin_W);
  } else {
    result.certificate.layout = options.layout;
    result.certificate.bound_s = spacing_rule(set_radius, options.robot_radius, options.safety).s;
  }
  SafetyCertificate& cert = result.certificate;
  cert.env_radius = set_radius;
  cert.robot_radius = options.robot_radius;
  cert.safety = options.safety;

  for (std::size_t c = 0; c < structure.clouds.size(); ++c) {
    const PointCloudSolid& cloud = structure.clouds[c];
    CloudPlan& plan = plans[c];
    CloudSpherizeOptions cloud_options;
    cloud_options.env_radius = options.env_radius;
    cloud_options.robot_radius = options.robot_radius;
    cloud_options.safety = options.safety;
    cloud_options.noise = cloud.noise;
    cloud_options.sampling_gap = std::isfinite(plan.gap) ? plan.gap : 0.0;
    cloud_options.margin = options.margin;
    // The merge radius must leave room for the rounding of every point, not only the kept ones.
    cloud_options.merge_radius =
        cloud_merge_radius(cloud_options, cloud_options.sampling_gap, plan.rounding);
    CloudSpherizer spherizer(cloud_options);
    spherizer.add(cad.empty() ? std::span<const Eigen::Vector3f>(cloud.points)
                              : std::span<const Eigen::Vector3f>(plan.kept));
    CloudCoverage coverage = spherizer.coverage("cloud " + cloud.name);
    coverage.points = cloud.points.size();
    coverage.source = cloud.source;
    coverage.sampling_gap = plan.gap;
    coverage.sampling_gap_estimated = plan.estimated;
    coverage.rounding = plan.rounding;
    coverage.near_cad = plan.near_cad;
    coverage.cad_tolerance = cad.empty() ? 0.0 : plan.tolerance;
    coverage.cad_offset = plan.cad_offset;
    const double chain = plan.gap + plan.noise_bound + plan.rounding + coverage.covering_radius;
    coverage.clearance = std::isfinite(chain) ? std::max(-options.robot_radius, set_radius - chain)
                                              : -options.robot_radius;
    cert.clouds.push_back(coverage);
    state_assumptions(cloud, plan, !cad.empty(), cert.assumptions);
    // The spherizer works in the cloud frame C; its centres move into the set's frame I exactly
    // when the frames coincide, else within the plan's restore rounding.
    for (const Eigen::Vector3f& p : spherizer.centres()) {
      if (cloud.origin_W == origin_W)
        result.spheres.add_offset(p);
      else
        result.spheres.add(cloud.origin_W + p.cast<double>());
    }
    if (!cad.empty()) {
      result.scan_additions.push_back(
          {cloud.name, cloud.origin_W, std::move(plan.kept), std::move(plan.kept_distance)});
    }
  }
  cert.sphere_count = result.spheres.size();
  finalize_certificate(cert);
  return result;
}

}  // namespace sphereguard::internal
