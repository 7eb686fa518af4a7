#include "sphereguard/live/live_index.hpp"

#include <algorithm>
#include <chrono>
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
    const auto at =
        std::find_if(runs_.begin(), runs_.end(), [&](const auto& r) { return r.get() == run; });
    if (static_cast<std::size_t>(at - runs_.begin()) < first_new_) --first_new_;
    runs_.erase(at);
  } else {
    run->index.bury(it->second.where);
  }
  parts_.erase(it);
  maintain();
}

void LiveIndex::compact() {
  if (pending_.valid()) pending_.get();  // superseded
  first_new_ = runs_.size();
  std::vector<std::int64_t> source;
  SphereSet set = gather(parts(), source);
  install(make_run(std::move(set), std::move(source), options_.grid));
}

bool LiveIndex::poll() {
  if (!pending_.valid() || pending_.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
    return false;
  install(pending_.get());
  return true;
}

void LiveIndex::wait_for_compaction() {
  // An installed rebuild may leave enough buried (parts removed while it ran) to start the next.
  while (pending_.valid()) {
    install(pending_.get());
    maintain();
  }
}

SphereSet LiveIndex::gather(const std::vector<PartId>& ids,
                            std::vector<std::int64_t>& source) const {
  std::size_t n = 0;
  for (const PartId id : ids) n += parts_.at(id).spheres.size();
  SphereSet set(radius_, origin_W_);
  set.reserve(n);
  source.clear();
  source.reserve(n);
  for (const PartId id : ids) {
    const SphereSet& s = parts_.at(id).spheres;
    for (std::size_t k = 0; k < s.size(); ++k) {
      set.add_offset(Eigen::Vector3f(s.x()[k], s.y()[k], s.z()[k]));
      source.push_back(live_sphere_id(id, static_cast<std::uint32_t>(k)));
    }
  }
  return set;
}

std::unique_ptr<LiveRun> LiveIndex::make_run(SphereSet set, std::vector<std::int64_t> source,
                                             const GridOptions& grid) {
  const std::size_t n = set.size();
  std::vector<std::uint32_t> order;
  auto run = std::make_unique<LiveRun>(LiveRun{SphereIndex(std::move(set), grid, &order), {}, n});
  run->ids.resize(n);
  for (std::size_t i = 0; i < n; ++i) run->ids[i] = source[order[i]];
  return run;
}

void LiveIndex::adopt(LiveRun& run) {
  std::vector<std::uint32_t> gone;
  for (std::size_t i = 0; i < run.ids.size(); ++i) {
    const std::int64_t id = run.ids[i];
    const auto it = parts_.find(static_cast<PartId>(id >> 32));
    if (it == parts_.end()) {
      gone.push_back(static_cast<std::uint32_t>(i));
      continue;
    }
    Part& part = it->second;
    if (part.run != &run) {
      part.run = &run;
      part.where.assign(part.spheres.size(), 0);
    }
    part.where[static_cast<std::size_t>(id & 0xffffffff)] = static_cast<std::uint32_t>(i);
  }
  run.live = run.ids.size() - gone.size();
  if (!gone.empty()) run.index.bury(gone);
}

std::unique_ptr<LiveRun> LiveIndex::build_run(const std::vector<PartId>& ids, bool with_grid) {
  std::vector<std::int64_t> source;
  SphereSet set = gather(ids, source);
  GridOptions grid = options_.grid;
  grid.enabled = grid.enabled && with_grid;
  auto run = make_run(std::move(set), std::move(source), grid);
  adopt(*run);
  return run;
}

void LiveIndex::start_compaction() {
  std::vector<std::int64_t> source;
  SphereSet set = gather(parts(), source);
  first_new_ = runs_.size();
  if (!options_.background) {
    install(make_run(std::move(set), std::move(source), options_.grid));
    return;
  }
  // The thread reads only its own copies: the runs in place keep answering meanwhile.
  pending_ = std::async(std::launch::async, [set = std::move(set), source = std::move(source),
                                             grid = options_.grid]() mutable {
    return make_run(std::move(set), std::move(source), grid);
  });
}

void LiveIndex::install(std::unique_ptr<LiveRun> base) {
  // The rebuild holds the parts live when it started: those still live move to it (their old runs,
  // all made before it started, go), those removed since are buried in it; the runs made since
  // stay as overlays.
  std::vector<std::unique_ptr<LiveRun>> runs;
  runs.push_back(std::move(base));
  for (std::size_t r = first_new_; r < runs_.size(); ++r) runs.push_back(std::move(runs_[r]));
  adopt(*runs.front());
  if (runs.front()->live == 0) runs.erase(runs.begin());
  runs_ = std::move(runs);
  first_new_ = 0;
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
  poll();
  // runs_[0] is the base, and while a rebuild runs only the runs made since it started merge.
  const std::size_t first = std::max<std::size_t>(1, compacting() ? first_new_ : 1);
  while (runs_.size() >= first + 2 &&
         static_cast<double>(runs_[runs_.size() - 2]->live) <=
             options_.merge_ratio * static_cast<double>(runs_.back()->live))
    merge_last_two();
  if (compacting() || runs_.empty()) return;
  std::size_t stale = buried_count();
  for (std::size_t r = 1; r < runs_.size(); ++r) stale += runs_[r]->live;
  if (static_cast<double>(stale) > options_.compact_fraction * static_cast<double>(live_))
    start_compaction();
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
