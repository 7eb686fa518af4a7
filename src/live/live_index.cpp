#include "sphereguard/live/live_index.hpp"

#include <algorithm>
#include <string>

#include "sphereguard/core/error.hpp"

namespace sphereguard {

namespace {

// The part's spheres as offsets from origin_W (m): copied when the part uses that origin already,
// else re-rounded from the world centres.
SphereSet in_frame(const SphereSet& part, const Vec3& origin_W) {
  if (part.origin() == origin_W) return part;
  SphereSet out(part.radius(), origin_W);
  out.reserve(part.size());
  for (std::size_t i = 0; i < part.size(); ++i) out.add(part.center(i));
  return out;
}

[[noreturn]] void unknown_part(PartId id) {
  throw InputError("live index: no live part " + std::to_string(id));
}

}  // namespace

LiveIndex::LiveIndex(double radius, const Vec3& origin_W, const LiveIndexOptions& options)
    : radius_(radius), origin_W_(origin_W), options_(options) {
  (void)SphereSet(radius, origin_W);  // the set's own checks of radius and origin
  if (!(options.merge_ratio >= 1.0) || !(options.compact_fraction > 0.0))
    throw InputError("live index options: expected merge_ratio >= 1 and compact_fraction > 0");
}

PartId LiveIndex::add(const SphereSet& part) {
  if (part.radius() != radius_) {
    throw InputError("live index: part radius " + std::to_string(part.radius()) +
                     " m differs from the index's " + std::to_string(radius_) + " m");
  }
  if (part.empty()) throw InputError("live index: a part needs at least one sphere");
  const PartId id = next_++;
  parts_[id].spheres = in_frame(part, origin_W_);
  live_ += part.size();
  runs_.push_back(build_run({id}, runs_.empty()));
  maintain();
  return id;
}

void LiveIndex::remove(PartId id) {
  const auto it = parts_.find(id);
  if (it == parts_.end()) unknown_part(id);
  LiveRun* run = it->second.run;
  run->live -= it->second.where.size();
  live_ -= it->second.where.size();
  if (run->live == 0) {
    runs_.erase(
        std::find_if(runs_.begin(), runs_.end(), [&](const auto& r) { return r.get() == run; }));
  } else {
    run->index.bury(it->second.where);
  }
  parts_.erase(it);
  maintain();
}

void LiveIndex::compact() {
  runs_.clear();
  if (parts_.empty()) return;
  runs_.push_back(build_run(parts(), true));
}

std::unique_ptr<LiveRun> LiveIndex::build_run(const std::vector<PartId>& ids, bool with_grid) {
  std::size_t n = 0;
  for (const PartId id : ids) n += parts_.at(id).spheres.size();
  SphereSet set(radius_, origin_W_);
  set.reserve(n);
  std::vector<std::int64_t> source;
  source.reserve(n);
  for (const PartId id : ids) {
    const SphereSet& s = parts_.at(id).spheres;
    for (std::size_t k = 0; k < s.size(); ++k) {
      set.add_offset(Eigen::Vector3f(s.x()[k], s.y()[k], s.z()[k]));
      source.push_back(live_sphere_id(id, static_cast<std::uint32_t>(k)));
    }
  }
  GridOptions grid = options_.grid;
  grid.enabled = grid.enabled && with_grid;
  std::vector<std::uint32_t> order;
  auto run = std::make_unique<LiveRun>(LiveRun{SphereIndex(std::move(set), grid, &order), {}, n});
  run->ids.resize(n);
  for (const PartId id : ids) {
    Part& part = parts_.at(id);
    part.run = run.get();
    part.where.assign(part.spheres.size(), 0);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t live_id = source[order[i]];
    run->ids[i] = live_id;
    parts_.at(static_cast<PartId>(live_id >> 32)).where[live_id & 0xffffffff] =
        static_cast<std::uint32_t>(i);
  }
  return run;
}

void LiveIndex::merge_last_two() {
  const LiveRun* older = runs_[runs_.size() - 2].get();
  const LiveRun* newer = runs_.back().get();
  std::vector<PartId> ids;
  for (const auto& [id, part] : parts_) {
    if (part.run == older || part.run == newer) ids.push_back(id);
  }
  runs_.pop_back();
  runs_.back() = build_run(ids, false);
}

void LiveIndex::maintain() {
  if (!options_.auto_maintain) return;
  // runs_[0] is the base: only overlays merge.
  while (runs_.size() >= 3 && static_cast<double>(runs_[runs_.size() - 2]->live) <=
                                  options_.merge_ratio * static_cast<double>(runs_.back()->live))
    merge_last_two();
  std::size_t stale = buried_count();
  for (std::size_t r = 1; r < runs_.size(); ++r) stale += runs_[r]->live;
  if (static_cast<double>(stale) > options_.compact_fraction * static_cast<double>(live_))
    compact();
}

std::vector<PartId> LiveIndex::parts() const {
  std::vector<PartId> out;
  out.reserve(parts_.size());
  for (const auto& entry : parts_) out.push_back(entry.first);
  return out;
}

const SphereSet& LiveIndex::part_spheres(PartId id) const {
  const auto it = parts_.find(id);
  if (it == parts_.end()) unknown_part(id);
  return it->second.spheres;
}

Vec3 LiveIndex::center(std::int64_t id) const {
  const SphereSet& s = part_spheres(static_cast<PartId>(id >> 32));
  const auto k = static_cast<std::size_t>(id & 0xffffffff);
  if (id < 0 || k >= s.size()) throw InputError("live index: no sphere " + std::to_string(id));
  return s.center(k);
}

std::size_t LiveIndex::buried_count() const noexcept {
  std::size_t n = 0;
  for (const auto& run : runs_) n += run->ids.size() - run->live;
  return n;
}

std::size_t LiveIndex::memory_bytes() const noexcept {
  std::size_t bytes = 0;
  for (const auto& [id, part] : parts_)
    bytes += part.spheres.memory_bytes() + part.where.capacity() * sizeof(std::uint32_t);
  for (const auto& run : runs_) {
    bytes += run->index.memory_bytes() + run->index.spheres().memory_bytes() +
             run->ids.capacity() * sizeof(std::int64_t);
  }
  return bytes;
}

}  // namespace sphereguard
