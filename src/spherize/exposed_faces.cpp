#include "sphereguard/spherize/exposed_faces.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>

namespace sphereguard {

namespace {

constexpr double kTol = 1e-9;  // m: contact tolerance for coplanar faces

struct Interval2 {
  double lo[2], hi[2];
  bool empty() const { return hi[0] - lo[0] <= kTol || hi[1] - lo[1] <= kTol; }
};

// Closed rectangle `r` minus the open rectangle `cut`, as up to four closed rectangles.
void subtract(const Interval2& r, const Interval2& cut, std::vector<Interval2>& out) {
  Interval2 c;
  for (int d = 0; d < 2; ++d) {
    c.lo[d] = std::max(r.lo[d], cut.lo[d]);
    c.hi[d] = std::min(r.hi[d], cut.hi[d]);
  }
  if (c.empty()) {
    out.push_back(r);
    return;
  }
  const Interval2 pieces[4] = {
      {{r.lo[0], r.lo[1]}, {r.hi[0], c.lo[1]}},  // below the cut, full width
      {{r.lo[0], c.hi[1]}, {r.hi[0], r.hi[1]}},  // above the cut, full width
      {{r.lo[0], c.lo[1]}, {c.lo[0], c.hi[1]}},  // left of the cut, in its band
      {{c.hi[0], c.lo[1]}, {r.hi[0], c.hi[1]}},  // right of the cut, in its band
  };
  for (const Interval2& piece : pieces) {
    if (!piece.empty()) out.push_back(piece);
  }
}

bool same_orientation(const Box& a, const Box& b) {
  return (a.rotation - b.rotation).cwiseAbs().maxCoeff() < 1e-12;
}

// For each box, the other boxes whose world bounds come within 1 um of its own, in index order
// (a sweep along x): only these can cover part of one of its faces.
std::vector<std::vector<std::uint32_t>> touching_boxes(const std::vector<Box>& boxes) {
  constexpr double kSlack = 1e-6;  // m, far above kTol and the rotations' rounding
  std::vector<Vec3> lo(boxes.size()), hi(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Vec3 reach = boxes[i].rotation.cwiseAbs() * boxes[i].half_extents;
    lo[i] = boxes[i].center - reach - Vec3::Constant(kSlack);
    hi[i] = boxes[i].center + reach + Vec3::Constant(kSlack);
  }
  std::vector<std::uint32_t> order(boxes.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return lo[a].x() < lo[b].x() || (lo[a].x() == lo[b].x() && a < b);
  });
  std::vector<std::vector<std::uint32_t>> touching(boxes.size());
  std::vector<std::uint32_t> active;  // boxes whose x range may still reach the sweep position
  for (const std::uint32_t i : order) {
    std::erase_if(active, [&](std::uint32_t j) { return hi[j].x() < lo[i].x(); });
    for (const std::uint32_t j : active) {
      if ((lo[i].array() <= hi[j].array()).all() && (lo[j].array() <= hi[i].array()).all()) {
        touching[i].push_back(j);
        touching[j].push_back(i);
      }
    }
    active.push_back(i);
  }
  for (auto& list : touching) std::sort(list.begin(), list.end());
  return touching;
}

}  // namespace

std::vector<ExposedRect> exposed_rectangles(const Structure& structure) {
  std::vector<ExposedRect> result;
  const auto& boxes = structure.boxes;
  const std::vector<std::vector<std::uint32_t>> touching = touching_boxes(boxes);
  for (std::size_t ia = 0; ia < boxes.size(); ++ia) {
    const Box& a = boxes[ia];
    for (int axis = 0; axis < 3; ++axis) {
      const int iu = (axis + 1) % 3, iv = (axis + 2) % 3;
      for (const int sign : {1, -1}) {
        const double plane = sign * a.half_extents[axis];
        std::vector<Interval2> pieces = {
            {{-a.half_extents[iu], -a.half_extents[iv]}, {a.half_extents[iu], a.half_extents[iv]}}};
        for (const std::uint32_t ib : touching[ia]) {
          if (pieces.empty()) break;
          const Box& b = boxes[ib];
          if (!same_orientation(a, b)) continue;
          const Vec3 c = a.rotation.transpose() * (b.center - a.center);  // B's centre in A's frame
          const double lo = c[axis] - b.half_extents[axis], hi = c[axis] + b.half_extents[axis];
          const bool covers_outside = sign > 0 ? (lo <= plane + kTol && hi > plane + kTol)
                                               : (hi >= plane - kTol && lo < plane - kTol);
          if (!covers_outside) continue;
          const Interval2 cut = {{c[iu] - b.half_extents[iu], c[iv] - b.half_extents[iv]},
                                 {c[iu] + b.half_extents[iu], c[iv] + b.half_extents[iv]}};
          std::vector<Interval2> next;
          for (const Interval2& piece : pieces) subtract(piece, cut, next);
          pieces.swap(next);
        }
        for (const Interval2& piece : pieces) {
          ExposedRect rect;
          rect.box = ia;
          rect.axis = axis;
          rect.sign = sign;
          Vec3 corner_B = Vec3::Zero();
          corner_B[axis] = plane;
          corner_B[iu] = piece.lo[0];
          corner_B[iv] = piece.lo[1];
          rect.origin = a.center + a.rotation * corner_B;
          rect.u = a.rotation.col(iu);
          rect.v = a.rotation.col(iv);
          rect.normal = sign * a.rotation.col(axis);
          rect.length_u = piece.hi[0] - piece.lo[0];
          rect.length_v = piece.hi[1] - piece.lo[1];
          result.push_back(rect);
        }
      }
    }
  }
  return result;
}

std::string face_label(const Structure& structure, const ExposedRect& rect) {
  static const char* kAxis[3] = {"x", "y", "z"};
  return structure.boxes[rect.box].name + " " + (rect.sign > 0 ? "+" : "-") + kAxis[rect.axis] +
         " face";
}

}  // namespace sphereguard
