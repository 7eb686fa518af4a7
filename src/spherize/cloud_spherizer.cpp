// Greedy de-duplication of scan points into sphere centres on a hash grid of cell size T.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "sphereguard/core/error.hpp"
#include "sphereguard/spherize/cloud_spherize.hpp"
#include "sphereguard/spherize/spacing.hpp"
#include "spherize/point_grid.hpp"

namespace sphereguard {

using internal::Cell;
using internal::CellTable;
using internal::GridFrame;

double float_rounding_bound(double max_abs) {
  // Each coordinate rounds by at most half an ulp, 2^-24 |x| for floats; three axes.
  return std::sqrt(3.0) * std::ldexp(max_abs, -24);
}

double cloud_merge_radius(const CloudSpherizeOptions& o, double sampling_gap, double rounding) {
  const double room = o.env_radius - o.safety - sampling_gap - rounding;
  if (room > 0.0) return room * (1.0 - o.margin);
  return (o.env_radius - o.safety) / 4.0;
}

struct CloudSpherizer::State {
  CloudSpherizeOptions options;
  double noise_bound = 0.0;
  double gap = 0.0;  // eps in use
  bool estimated = false;
  double merge = 0.0;  // T
  bool started = false;
  double max_abs = 0.0;
  GridFrame frame;
  CellTable table;                  // cell key -> most recent centre made in the cell
  std::vector<std::uint32_t> next;  // the centre made before it in the same cell
  std::vector<Eigen::Vector3f> centres;
  double max_d2 = 0.0;  // largest squared point-to-its-centre distance
  std::size_t points = 0;
  std::uint32_t last = CellTable::kNone;  // the centre that covered the previous point

  static double d2(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    return (a.cast<double>() - b.cast<double>()).squaredNorm();
  }

  // A centre within T of p in cell c, or kNone.
  std::uint32_t find_in(const Cell& c, const Eigen::Vector3f& p, double t2, double& best) const {
    for (std::uint32_t j = table.find(GridFrame::key(c)); j != CellTable::kNone; j = next[j]) {
      const double d = d2(p, centres[j]);
      if (d <= t2) {
        best = d;
        return j;
      }
    }
    return CellTable::kNone;
  }

  std::uint32_t search(const Cell& c, const Eigen::Vector3f& p, double& best) const {
    const double t2 = merge * merge;
    std::uint32_t j = find_in(c, p, t2, best);
    if (j != CellTable::kNone) return j;
    // Neighbour cells whose box comes within T of p (gap per axis from p's place in its cell),
    // the 6 face neighbours first, then the 12 edge and the 8 corner ones: a covering centre is
    // most often in a near one.
    const Eigen::Vector3d f = frame.fraction(p, c);
    for (int order = 1; order <= 3; ++order) {
      for (int dx = -1; dx <= 1; ++dx) {
        const double gx = dx < 0 ? f.x() : dx > 0 ? 1.0 - f.x() : 0.0;
        for (int dy = -1; dy <= 1; ++dy) {
          const double gy = dy < 0 ? f.y() : dy > 0 ? 1.0 - f.y() : 0.0;
          for (int dz = -1; dz <= 1; ++dz) {
            if ((dx != 0) + (dy != 0) + (dz != 0) != order) continue;
            const double gz = dz < 0 ? f.z() : dz > 0 ? 1.0 - f.z() : 0.0;
            if (gx * gx + gy * gy + gz * gz > 1.0) continue;
            j = find_in({c.x + dx, c.y + dy, c.z + dz}, p, t2, best);
            if (j != CellTable::kNone) return j;
          }
        }
      }
    }
    return CellTable::kNone;
  }

  void add_point(const Eigen::Vector3f& p) {
    const double t2 = merge * merge;
    if (last != CellTable::kNone) {
      const double d = d2(p, centres[last]);
      if (d <= t2) {
        max_d2 = std::max(max_d2, d);
        return;
      }
    }
    const Cell c = frame.cell_of(p, "cloud spheres");
    double best = 0.0;
    std::uint32_t j = search(c, p, best);
    if (j == CellTable::kNone) {
      if (centres.size() >= CellTable::kNone - 1) {
        throw InputError("cloud spheres: more than 2^32 - 2 centres");
      }
      j = static_cast<std::uint32_t>(centres.size());
      centres.push_back(p);
      bool inserted = false;
      std::uint32_t& head = table.find_or_insert(GridFrame::key(c), j, inserted);
      next.push_back(inserted ? CellTable::kNone : head);
      head = j;
      best = 0.0;
    }
    max_d2 = std::max(max_d2, best);
    last = j;
  }
};

CloudSpherizer::CloudSpherizer(const CloudSpherizeOptions& options)
    : state_(std::make_unique<State>()) {
  (void)spacing_rule(options.env_radius, options.robot_radius, options.safety);  // R > Ds etc.
  require_finite(options.noise, "cloud noise");
  require_finite(options.sampling_gap, "cloud sampling_gap");
  require_finite(options.merge_radius, "cloud merge radius");
  if (options.noise < 0.0 || options.sampling_gap < 0.0 || options.merge_radius < 0.0) {
    throw InputError("cloud noise, sampling_gap and merge radius: expected values >= 0");
  }
  if (!(options.margin >= 0.0 && options.margin < 0.5)) {
    throw InputError("cloud margin: expected a number in [0, 0.5)");
  }
  state_->options = options;
  state_->noise_bound = kNoiseSigmas * options.noise;
  state_->gap = options.sampling_gap;
}

CloudSpherizer::~CloudSpherizer() = default;
CloudSpherizer::CloudSpherizer(CloudSpherizer&&) noexcept = default;
CloudSpherizer& CloudSpherizer::operator=(CloudSpherizer&&) noexcept = default;

void CloudSpherizer::add(std::span<const Eigen::Vector3f> points_W) {
  if (points_W.empty()) return;
  State& s = *state_;
  for (const Eigen::Vector3f& p : points_W) {
    if (!(std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()))) {
      throw InputError("cloud spheres: point #" + std::to_string(&p - points_W.data()) +
                       " of the chunk is not finite");
    }
    s.max_abs = std::max<double>(s.max_abs, p.cwiseAbs().maxCoeff());
  }
  if (s.options.sampling_gap == 0.0) {
    s.gap = std::max(s.gap, estimate_sampling_gap(points_W));
    s.estimated = true;
  }
  if (!s.started) {
    // The rounding allowance covers every cloud within 1 km of the origin, so that T does not
    // depend on how the cloud is cut into chunks (farther clouds: the first chunk decides).
    s.merge = s.options.merge_radius > 0.0
                  ? s.options.merge_radius
                  : cloud_merge_radius(s.options, std::isfinite(s.gap) ? s.gap : 0.0,
                                       float_rounding_bound(std::max(s.max_abs, 1000.0)));
    s.frame = GridFrame(points_W[0], s.merge);
    s.table = CellTable(points_W.size() / 8 + 16);
    s.started = true;
  }
  for (const Eigen::Vector3f& p : points_W) s.add_point(p);
  s.points += points_W.size();
}

const std::vector<Eigen::Vector3f>& CloudSpherizer::centres() const noexcept {
  return state_->centres;
}

double CloudSpherizer::sphere_radius() const noexcept {
  return state_->options.env_radius + state_->noise_bound;
}

std::size_t CloudSpherizer::points() const noexcept {
  return state_->points;
}

CloudCoverage CloudSpherizer::coverage(const std::string& label) const {
  const State& s = *state_;
  CloudCoverage c;
  c.label = label;
  c.points = s.points;
  c.centres = s.centres.size();
  c.noise_sigma = s.options.noise;
  c.noise_bound = s.noise_bound;
  c.rounding = float_rounding_bound(s.max_abs);
  c.sampling_gap = s.gap;
  c.sampling_gap_estimated = s.estimated;
  c.merge_radius = s.merge;
  c.covering_radius = std::sqrt(s.max_d2);
  // A robot sphere touching no sphere of radius R + delta centred on a measured point is at least
  // R + r from the surface point behind that centre; the chain to any surface point is
  // eps + delta + rounding + rho_c (docs/safety.md section 8).
  const double chain = c.sampling_gap + c.noise_bound + c.rounding + c.covering_radius;
  c.clearance = std::isfinite(chain) ? std::max(-s.options.robot_radius, sphere_radius() - chain)
                                     : -s.options.robot_radius;
  return c;
}

std::string scan_additions_csv(const std::vector<ScanAdditions>& additions) {
  std::string out = "cloud,x,y,z,distance_to_cad\n";
  char line[160];
  for (const ScanAdditions& a : additions) {
    for (std::size_t i = 0; i < a.points_C.size(); ++i) {
      const Vec3 p = a.origin_W + a.points_C[i].cast<double>();
      std::snprintf(line, sizeof line, ",%.6f,%.6f,%.6f,%.6f\n", p.x(), p.y(), p.z(),
                    a.distance_to_cad[i]);
      out += a.cloud;
      out += line;
    }
  }
  return out;
}

std::string scan_additions_summary(const std::vector<ScanAdditions>& additions) {
  std::string out;
  char line[320];
  for (const ScanAdditions& a : additions) {
    if (a.points_C.empty()) {
      std::snprintf(line, sizeof line,
                    "scan additions: cloud '%s': none (every point lies on the CAD)\n",
                    a.cloud.c_str());
      out += line;
      continue;
    }
    Eigen::Vector3f lo_C = a.points_C[0], hi_C = lo_C;
    for (const Eigen::Vector3f& p : a.points_C) {
      lo_C = lo_C.cwiseMin(p);
      hi_C = hi_C.cwiseMax(p);
    }
    const Vec3 lo = a.origin_W + lo_C.cast<double>(), hi = a.origin_W + hi_C.cast<double>();
    const float far = *std::max_element(a.distance_to_cad.begin(), a.distance_to_cad.end());
    std::snprintf(line, sizeof line,
                  "scan additions: cloud '%s': %zu points off the CAD (up to %.1f mm) in x "
                  "[%.3f, %.3f] y [%.3f, %.3f] z [%.3f, %.3f] m\n",
                  a.cloud.c_str(), a.points_C.size(), 1e3 * far, lo.x(), hi.x(), lo.y(), hi.y(),
                  lo.z(), hi.z());
    out += line;
  }
  return out;
}

}  // namespace sphereguard
