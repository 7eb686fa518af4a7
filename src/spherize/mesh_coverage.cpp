#include "spherize/mesh_coverage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/parallel_for.h>

#include "spherize/chord_bound.hpp"
#include "spherize/piece_split.hpp"

namespace sphereguard::internal {

namespace {

// A face piece halves its longest edge per level: 48 levels reach the size 24 levels of
// four-way splits did.
constexpr int kMaxFaceDepth = 48, kMaxEdgeDepth = 40;
// Failing points one measurement reports at most, besides the first.
constexpr std::size_t kMoreFailing = 256;

// Clearance bound from D^2 (squared bound on the distance from the point to the centre along the
// surface) and Z (bound on the centre's offset along the normal): a robot sphere that touches the
// centre's sphere nowhere has h >= sqrt((R + r)^2 - D^2) - Z above the surface.
inline double bound(double d2, double z, const BoundParams& p) {
  const double outer = p.env_radius + p.robot_radius;
  const double h2 = outer * outer - d2;
  const double h = h2 > 0.0 ? std::sqrt(h2) - z : 0.0;
  return std::max(h, 0.0) - p.robot_radius;
}

// Per-centre sample values at the piece corners and the piece bound, for up to three corners.
// Without any centre in reach the bound is -r: a robot sphere can touch the surface.
struct PieceEval {
  double lower = 0.0;     // lower bound over the piece (the better of the two kinds below)
  double covering = 0.0;  // D and Z of the best centre (for the chord bound: its equivalent D)
  double off = 0.0;
  double corner[3] = {0.0, 0.0, 0.0};  // max over centres of each corner's point bound
};

// terms(kind, e, q, d2, z) gives bound kind `kind` < kinds for centre e at point q. Two lower
// bounds over the piece: per centre, the bound at the corners' maxima of D^2 and Z (both convex);
// and, as sqrt((R + r)^2 - D^2) - Z - r is concave where D < R + r, the chord bound
// (chord_bound.hpp) of the centres best at each corner.
template <int N, class Terms>
PieceEval evaluate(const Vec3 (&corners)[N], const std::vector<Vec3>& centres, int kinds,
                   const BoundParams& params, Terms&& terms) {
  PieceEval out;
  out.lower = -params.robot_radius;
  out.covering = params.reach();
  const double outer2 =
      (params.env_radius + params.robot_radius) * (params.env_radius + params.robot_radius);
  double chord[N][N] = {};  // chord[j]: the corner values of the function best at corner j
  double chord_off[N] = {};
  int chord_id[N];
  for (int k = 0; k < N; ++k) {
    out.corner[k] = -params.robot_radius;
    chord_id[k] = -1;
  }
  int id = 0;
  for (const Vec3& e : centres) {
    for (int kind = 0; kind < kinds; ++kind, ++id) {
      double d2_max = 0.0, z_max = 0.0;
      double g[N];  // sqrt((R + r)^2 - D^2) - Z - r at each corner, unclamped
      bool concave = true;
      for (int k = 0; k < N; ++k) {
        double d2, z;
        terms(kind, e, corners[k], d2, z);
        const double h2 = outer2 - d2;
        concave = concave && h2 > 0.0;
        g[k] = h2 > 0.0 ? std::sqrt(h2) - z - params.robot_radius : -params.robot_radius;
        out.corner[k] = std::max(out.corner[k], std::max(g[k], -params.robot_radius));
        d2_max = std::max(d2_max, d2);
        z_max = std::max(z_max, z);
      }
      const double value = bound(d2_max, z_max, params);
      if (value > out.lower) {
        out.lower = value;
        out.covering = std::sqrt(d2_max);
        out.off = z_max;
      }
      if (!concave) continue;
      for (int k = 0; k < N; ++k) {
        if (chord_id[k] < 0 || g[k] > chord[k][k]) {
          for (int l = 0; l < N; ++l) chord[k][l] = g[l];
          chord_off[k] = z_max;
          chord_id[k] = id;
        }
      }
    }
  }
  // The distinct functions among the corners' best ones.
  double f[N][N] = {}, f_off[N] = {};
  int count = 0;
  for (int k = 0; k < N; ++k) {
    if (chord_id[k] < 0) continue;
    bool seen = false;
    for (int j = 0; j < k; ++j) seen = seen || chord_id[j] == chord_id[k];
    if (seen) continue;
    for (int l = 0; l < N; ++l) f[count][l] = chord[k][l];
    f_off[count++] = chord_off[k];
  }
  if (count > 0) {
    double w[N];
    const double value = chord_game_bound<N>(f, count, w);
    if (value > out.lower) {
      out.lower = value;
      out.off = 0.0;
      for (int j = 0; j < count; ++j) out.off = std::max(out.off, w[j] > 0.0 ? f_off[j] : 0.0);
      const double h = value + params.robot_radius + out.off;
      out.covering = std::sqrt(std::max(outer2 - h * h, 0.0));
    }
  }
  return out;
}

// Appends the centres of `from` that can help some point of the piece with corners p: centres
// farther than reach (m) from its corners' ball cannot.
template <int N>
void keep_within_reach(const Vec3 (&p)[N], double reach, const std::vector<Vec3>& from,
                       std::vector<Vec3>& out) {
  Vec3 centre = Vec3::Zero();
  for (int k = 0; k < N; ++k) centre += p[k] / N;
  double radius = 0.0;
  for (int k = 0; k < N; ++k) radius = std::max(radius, (p[k] - centre).norm());
  const double r2 = (reach + radius) * (reach + radius);
  for (const Vec3& e : from) {
    if ((e - centre).squaredNorm() <= r2) out.push_back(e);
  }
}

// A child piece gets its own list of the centres within its reach when its parent's has more than
// this many; smaller lists are shared. Filtering drops only centres that cannot help (the bounds
// are the same); 6 was the fastest of 4, 6, 8 and 16 on a 10 m cube mesh (3.8 s at 16, 2.7 s).
constexpr std::size_t kFilterAbove = 6;

// Depth-first branch and bound over sub-pieces of N corners; split(piece, emit) makes them.
// Each piece keeps the centres that can matter to it: those within reach of its corners' ball.
template <int N, class Terms, class Split>
FeatureResult branch_and_bound(const Vec3 (&root)[N], int max_depth,
                               const std::vector<Vec3>& centres, int kinds,
                               const BoundParams& params, SampledMinima upper, Terms&& terms,
                               Split&& split) {
  struct Piece {
    Vec3 p[N];
    int depth;
    std::size_t list;  // index into `lists`
  };
  const double reach = params.reach();
  std::vector<std::vector<Vec3>> lists(1, centres);
  std::vector<std::size_t> free_lists;
  FeatureResult result;
  result.clearance = std::numeric_limits<double>::infinity();
  std::vector<Piece> stack;
  Piece first;
  for (int k = 0; k < N; ++k) first.p[k] = root[k];
  first.depth = 0;
  first.list = 0;
  stack.push_back(first);
  std::vector<int> users(1, 1);  // pieces on the stack per list
  double local_upper = std::numeric_limits<double>::infinity();
  auto release = [&](std::size_t list) {
    if (--users[list] == 0 && list != 0) {
      lists[list].clear();
      free_lists.push_back(list);
    }
  };
  while (!stack.empty()) {
    const Piece piece = stack.back();
    stack.pop_back();
    const std::vector<Vec3>& mine = lists[piece.list];
    const PieceEval eval = evaluate(piece.p, mine, kinds, params, terms);
    bool failed = false;
    for (int k = 0; k < N && !failed; ++k) {
      if (params.stop_at_failure && eval.corner[k] < params.target) {
        // The caller adds centres at the failing points and measures again; the other pieces go
        // on, so that a large face gets its missing centres in one round, not one a round.
        if (result.failing) {
          result.more_failing.push_back(piece.p[k]);
        } else {
          result.failing = piece.p[k];
        }
        result.clearance = std::min(result.clearance, eval.corner[k]);
        failed = true;
      } else {
        local_upper = std::min(local_upper, eval.corner[k]);
      }
    }
    if (failed) {
      if (result.more_failing.size() >= kMoreFailing) return result;
      release(piece.list);
      continue;
    }
    const double accept_at = std::min({std::min(upper.entry, local_upper) - params.tolerance,
                                       std::min(upper.all, local_upper) + params.near_worst,
                                       params.target + params.good_enough});
    if (eval.lower >= accept_at || piece.depth >= max_depth) {
      if (eval.lower < result.clearance) {
        result.clearance = eval.lower;
        result.covering = eval.covering;
        result.off = eval.off;
      }
      release(piece.list);
      continue;
    }
    split(piece.p, [&](const Vec3(&child)[N]) {
      Piece c;
      for (int k = 0; k < N; ++k) c.p[k] = child[k];
      c.depth = piece.depth + 1;
      c.list = piece.list;
      if (lists[piece.list].size() > kFilterAbove) {
        std::size_t slot;
        if (free_lists.empty()) {
          slot = lists.size();
          lists.emplace_back();
          users.push_back(0);
        } else {
          slot = free_lists.back();
          free_lists.pop_back();
        }
        keep_within_reach(child, reach, lists[piece.list], lists[slot]);
        c.list = slot;
      }
      ++users[c.list];
      stack.push_back(c);
    });
    release(piece.list);
  }
  upper.entry = std::min(upper.entry, local_upper);
  upper.all = std::min(upper.all, local_upper);
  return result;
}

// Pieces longer than this many reaches are split before the search, and the parts searched in
// parallel; a part starts from the caller's minima alone, so the result does not depend on the
// threads. At most kMaxParts parts.
constexpr double kPartLength = 32.0;
constexpr std::size_t kMaxParts = 4096;

template <int N, class Terms, class Split>
FeatureResult branch_and_bound_parts(const Vec3 (&root)[N], int max_depth,
                                     const std::vector<Vec3>& centres, int kinds,
                                     const BoundParams& params, SampledMinima upper, Terms&& terms,
                                     Split&& split) {
  struct Part {
    Vec3 p[N];
    int depth;
    std::vector<Vec3> centres;  // those within reach of the part
  };
  const double reach = params.reach();
  auto longest = [](const Vec3(&p)[N]) {
    double l = 0.0;
    for (int k = 0; k < N; ++k)
      for (int j = k + 1; j < N; ++j) l = std::max(l, (p[k] - p[j]).squaredNorm());
    return std::sqrt(l);
  };
  const double limit = kPartLength * reach;
  if (!(longest(root) > limit) || max_depth <= 0) {
    return branch_and_bound(root, max_depth, centres, kinds, params, upper, terms, split);
  }
  // Long parts are split until none is longer than the limit (or there are enough of them),
  // each child keeping its parent's centres within its reach.
  std::vector<Part> parts(1);
  for (int k = 0; k < N; ++k) parts[0].p[k] = root[k];
  parts[0].depth = 0;
  parts[0].centres = centres;
  for (std::size_t i = 0; i < parts.size();) {
    if (parts[i].depth >= max_depth || !(longest(parts[i].p) > limit) ||
        parts.size() >= kMaxParts) {
      ++i;
      continue;
    }
    Part parent = std::move(parts[i]);
    bool first = true;
    split(parent.p, [&](const Vec3(&child)[N]) {
      Part c;
      for (int k = 0; k < N; ++k) c.p[k] = child[k];
      c.depth = parent.depth + 1;
      keep_within_reach(c.p, reach, parent.centres, c.centres);
      if (first) {
        parts[i] = std::move(c);  // examined again in place
        first = false;
      } else {
        parts.push_back(std::move(c));
      }
    });
  }
  std::vector<FeatureResult> results(parts.size());
  std::vector<double> entry(parts.size(), upper.entry), all(parts.size(), upper.all);
  tbb::parallel_for(std::size_t{0}, parts.size(), [&](std::size_t i) {
    results[i] = branch_and_bound(parts[i].p, max_depth - parts[i].depth, parts[i].centres, kinds,
                                  params, SampledMinima{entry[i], all[i]}, terms, split);
  });
  // Merged in the parts' order: the smallest bound, the first failing point, then the others.
  FeatureResult out;
  out.clearance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const FeatureResult& r = results[i];
    if (r.clearance < out.clearance) {
      out.clearance = r.clearance;
      out.covering = r.covering;
      out.off = r.off;
    }
    std::vector<Vec3> points;
    if (r.failing) points.push_back(*r.failing);
    points.insert(points.end(), r.more_failing.begin(), r.more_failing.end());
    for (const Vec3& q : points) {
      if (!out.failing) {
        out.failing = q;
      } else if (out.more_failing.size() < kMoreFailing) {
        out.more_failing.push_back(q);
      }
    }
    upper.entry = std::min(upper.entry, entry[i]);
    upper.all = std::min(upper.all, all[i]);
  }
  return out;
}

}  // namespace

double BoundParams::reach() const {
  // A centre helps only if D < R + r and Z < R, so |d| < sqrt((R + r)^2 + R^2).
  const double outer = env_radius + robot_radius;
  return std::sqrt(outer * outer + env_radius * env_radius);
}

CentreGrid::CentreGrid(const Vec3& lo, const Vec3& hi, double cell) : lo_(lo) {
  const Vec3 extent = (hi - lo).cwiseMax(0.0);
  cell_ = std::max({cell, extent.maxCoeff() / 256.0, 1e-9});
  for (int k = 0; k < 3; ++k) n_[k] = std::max(1, static_cast<int>(extent[k] / cell_) + 1);
  cells_.resize(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]);
}

std::size_t CentreGrid::cell_index(const Vec3& p) const {
  int c[3];
  for (int k = 0; k < 3; ++k) {
    const double x = std::floor((p[k] - lo_[k]) / cell_);
    c[k] = x < 0.0 ? 0 : x >= n_[k] ? n_[k] - 1 : static_cast<int>(x);
  }
  return (static_cast<std::size_t>(c[2]) * n_[1] + c[1]) * n_[0] + c[0];
}

void CentreGrid::insert(const Vec3& p) {
  cells_[cell_index(p)].push_back(static_cast<std::uint32_t>(points_.size()));
  points_.push_back(p);
}

void CentreGrid::gather(const Vec3& p, double radius, std::vector<Vec3>& out) const {
  int lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    const double a = std::floor((p[k] - radius - lo_[k]) / cell_);
    const double b = std::floor((p[k] + radius - lo_[k]) / cell_);
    lo[k] = a < 0.0 ? 0 : a >= n_[k] ? n_[k] - 1 : static_cast<int>(a);
    hi[k] = b < 0.0 ? 0 : b >= n_[k] ? n_[k] - 1 : static_cast<int>(b);
  }
  const double r2 = radius * radius;
  for (int z = lo[2]; z <= hi[2]; ++z) {
    for (int y = lo[1]; y <= hi[1]; ++y) {
      for (int x = lo[0]; x <= hi[0]; ++x) {
        for (const std::uint32_t i :
             cells_[(static_cast<std::size_t>(z) * n_[1] + y) * n_[0] + x]) {
          if ((points_[i] - p).squaredNorm() <= r2) out.push_back(points_[i]);
        }
      }
    }
  }
}

FeatureResult measure_triangle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& n,
                               const std::vector<Vec3>& centres, const BoundParams& params,
                               SampledMinima upper) {
  // The search runs in the face's frame: x, y along U, V in the plane, z along n, origin a
  // (U, V, n orthonormal, so distances are the world's). A nearest point inside the face has
  // p - q along n: D = in-plane distance, Z = |n . d|, both differences of coordinates there.
  const Vec3 U = ((b - a) - (b - a).dot(n) * n).normalized();
  const Vec3 V = n.cross(U);
  auto local = [&](const Vec3& p) {
    const Vec3 d = p - a;
    return Vec3(U.dot(d), V.dot(d), n.dot(d));
  };
  std::vector<Vec3> near;
  near.reserve(centres.size());
  for (const Vec3& e : centres) near.push_back(local(e));
  auto terms = [](int, const Vec3& e, const Vec3& q, double& d2, double& z) {
    const double du = e.x() - q.x(), dv = e.y() - q.y();
    d2 = du * du + dv * dv;
    z = std::abs(e.z() - q.z());
  };
  auto split = [](const Vec3(&t)[3], auto&& emit) { split_triangle(t, emit); };
  const Vec3 root[3] = {local(a), local(b), local(c)};
  FeatureResult result =
      branch_and_bound_parts(root, kMaxFaceDepth, near, 1, params, upper, terms, split);
  auto world = [&](const Vec3& q) { return a + q.x() * U + q.y() * V + q.z() * n; };
  if (result.failing) result.failing = world(*result.failing);
  for (Vec3& q : result.more_failing) q = world(q);
  return result;
}

FeatureResult measure_edge(const Vec3& p0, const Vec3& p1, const NormalCap& cap,
                           const std::vector<Vec3>& centres, const BoundParams& params,
                           SampledMinima upper) {
  const Vec3 t = (p1 - p0).normalized();
  const Vec3 side = cap.axis.cross(t);  // b: in the cap's plane, across the edge
  const double st = cap.sin_theta;
  // Two bounds, the better one per centre and piece (kind 0, 1). Line: p - q is normal to the
  // edge, so with the centre split into `along` the edge and `off` it, D = along and Z = off.
  // Cap: p - q = h n with n in the cap (n normal to the edge, within theta of +-a); with
  // b = a x t, Z = |a.d| + sin(theta) |b.d| and D^2 = (t.d)^2 + (sin(theta) |a.d| + |b.d|)^2.
  auto terms = [&](int kind, const Vec3& e, const Vec3& q, double& d2, double& z) {
    const Vec3 d = e - q;
    const double along = t.dot(d);
    if (kind == 0) {
      d2 = along * along;
      z = (d - along * t).norm();  // not sqrt(|d|^2 - along^2): it cancels near the line
      return;
    }
    const double A = std::abs(cap.axis.dot(d)), B = std::abs(side.dot(d));
    const double across = st * A + B;
    d2 = along * along + across * across;
    z = A + st * B;
  };
  auto split = [](const Vec3(&s)[2], auto&& emit) {
    const Vec3 m = 0.5 * (s[0] + s[1]);
    const Vec3 c0[2] = {s[0], m}, c1[2] = {m, s[1]};
    emit(c0), emit(c1);
  };
  const Vec3 root[2] = {p0, p1};
  return branch_and_bound_parts(root, kMaxEdgeDepth, centres, cap.valid ? 2 : 1, params, upper,
                                terms, split);
}

FeatureResult measure_vertex(const Vec3& p, const NormalCap& cap, const VertexLine& line,
                             const std::vector<Vec3>& centres, const BoundParams& params,
                             SampledMinima upper) {
  FeatureResult result;
  result.clearance = -params.robot_radius;  // no centre in reach: the surface can be touched
  result.covering = params.reach();
  for (const Vec3& e : centres) {
    const Vec3 d = e - p;
    // The nearest point is the vertex itself: |p_robot - v| >= R + r - |d|.
    double value = params.env_radius - d.norm(), covering = d.norm(), off = 0.0;
    if (cap.valid) {
      const double A = std::abs(cap.axis.dot(d));
      const double flat = (d - cap.axis.dot(d) * cap.axis).norm();
      const double z = A + cap.sin_theta * flat, across = cap.sin_theta * A + flat;
      const double capped = bound(across * across, z, params);
      if (capped > value) value = capped, covering = across, off = z;
    }
    if (line.valid) {
      // |n . t| <= slack: D = along the line, Z = off the line + slack * along.
      const double along = std::abs(line.t.dot(d));
      const double away = (d - line.t.dot(d) * line.t).norm();
      const double z = away + line.slack * along;
      const double lined = bound(along * along, z, params);
      if (lined > value) value = lined, covering = along, off = z;
    }
    if (value > result.clearance) {
      result.clearance = value;
      result.covering = covering;
      result.off = off;
    }
  }
  if (params.stop_at_failure && result.clearance < params.target) {
    // The caller adds a centre here and measures again. Like a failing triangle or edge corner,
    // the value stays out of the sampled minima: it is stale once the centre is added, and
    // features accepted against it (pieces within near_worst of it) would keep a bound far below
    // their own, never measured again.
    result.failing = p;
    return result;
  }
  upper.entry = std::min(upper.entry, result.clearance);
  upper.all = std::min(upper.all, result.clearance);
  return result;
}

}  // namespace sphereguard::internal
