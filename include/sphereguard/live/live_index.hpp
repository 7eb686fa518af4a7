#pragma once
// LiveIndex: environment spheres in named parts (the CAD, a scan patch, an added object) that come
// and go without a full rebuild (docs/queries.md, "Live updates").
#include <cstddef>
#include <cstdint>
#include <future>
#include <map>
#include <memory>
#include <vector>

#include "sphereguard/core/types.hpp"
#include "sphereguard/spheres/sphere_index.hpp"

namespace sphereguard {

/// A part of a LiveIndex; ids count up from 0 and are never reused.
using PartId = std::uint32_t;

/// The live id of sphere k of part `part` (the witness the live queries report).
constexpr std::int64_t live_sphere_id(PartId part, std::uint32_t k) noexcept {
  return static_cast<std::int64_t>(part) << 32 | k;
}

/// How a LiveIndex keeps its runs.
struct LiveIndexOptions {
  GridOptions grid;  ///< the base run's candidate grid (overlay runs are tree-only)
  /// The two newest overlay runs merge while the older holds at most this many times the newer's
  /// spheres (a binary counter for ratio 2: O(log n) overlays, each sphere rebuilt O(log n) times).
  double merge_ratio = 2.0;
  /// Everything is rebuilt into one base run (with its grid) once the overlays' spheres plus the
  /// buried ones exceed this fraction of the live spheres.
  double compact_fraction = 0.25;
  /// true: that rebuild runs on a thread of its own while the runs in place keep answering; it is
  /// installed by the first add, remove or poll() after it is done. false: add or remove waits.
  bool background = true;
  bool auto_maintain = true;  ///< false: add and remove never merge or compact (call compact())
};

/// One run: a SphereIndex over the spheres of some parts (frame I of the LiveIndex) and the live
/// id of each of its positions.
struct LiveRun {
  SphereIndex index;
  std::vector<std::int64_t> ids;  ///< live id of each position (index order)
  std::size_t live = 0;           ///< positions not buried
};

/// Equal-radius environment spheres as parts. Each part is its own SphereSet in the index frame I
/// (origin_W, a translation of W); the spheres live in runs: a base run with a candidate grid and
/// a few tree-only overlay runs. Adding a part builds a run of its spheres only; removing one
/// drops its run or buries its spheres there (SphereIndex::bury); merges and compactions keep the
/// runs few (LiveIndexOptions). The live queries (live/live_queries.hpp) search every run and
/// answer exactly as one SphereIndex over the live spheres would.
class LiveIndex {
 public:
  /// An empty index of spheres of `radius` (m, > 0) with frame I at origin_W (m, W, finite).
  explicit LiveIndex(double radius, const Vec3& origin_W = Vec3::Zero(),
                     const LiveIndexOptions& options = {});

  /// Adds the spheres of `part` (radius equal to radius(), else InputError; not empty). Offsets
  /// are copied as stored when part's origin is origin(), else re-rounded from its world centres.
  PartId add(const SphereSet& part);
  /// Removes part `id` (InputError when it is not live).
  void remove(PartId id);
  /// Rebuilds every live part into one base run with its grid, now (a pending background rebuild
  /// is waited for and dropped).
  void compact();
  /// Installs a finished background rebuild; true when one was installed.
  bool poll();
  /// Waits for the pending background rebuild and installs it, and so on while an install leaves
  /// another one due (no-op without one): afterwards no rebuild runs or is due.
  void wait_for_compaction();
  /// True while a background rebuild runs or waits to be installed.
  bool compacting() const noexcept { return pending_.valid(); }

  bool contains(PartId id) const noexcept { return parts_.count(id) != 0; }
  /// The live parts, ascending.
  std::vector<PartId> parts() const;
  /// The spheres of part `id` as stored (frame I offsets); InputError when not live.
  const SphereSet& part_spheres(PartId id) const;
  /// World centre (m, W) of the sphere with live id `id`; InputError when its part is not live.
  Vec3 center(std::int64_t id) const;
  std::size_t size() const noexcept { return live_; }
  bool empty() const noexcept { return live_ == 0; }
  double radius() const noexcept { return radius_; }
  const Vec3& origin() const noexcept { return origin_W_; }
  /// The runs, base first (empty runs are dropped); the queries search all of them.
  const std::vector<std::unique_ptr<LiveRun>>& runs() const noexcept { return runs_; }
  /// Buried positions over all runs.
  std::size_t buried_count() const noexcept;
  /// Bytes held: the parts' sets, the runs' sets, trees, grids and id tables.
  std::size_t memory_bytes() const noexcept;

 private:
  struct Part {
    SphereSet spheres;                 ///< frame I offsets, the part's own order
    LiveRun* run = nullptr;            ///< the run holding its spheres
    std::vector<std::uint32_t> where;  ///< position in that run of each sphere
  };
  /// The spheres of parts `ids` (this order) and their live ids.
  SphereSet gather(const std::vector<PartId>& ids, std::vector<std::int64_t>& source) const;
  /// A run over `set` (ids `source`), built where the caller runs it: reads nothing of *this.
  static std::unique_ptr<LiveRun> make_run(SphereSet set, std::vector<std::int64_t> source,
                                           const GridOptions& grid);
  /// Points the parts of `run` (those still live; removed ones are buried there) at it.
  void adopt(LiveRun& run);
  std::unique_ptr<LiveRun> build_run(const std::vector<PartId>& ids, bool with_grid);
  void start_compaction();
  void install(std::unique_ptr<LiveRun> base);
  void merge_last_two();
  void maintain();
  double radius_ = 0.0;
  Vec3 origin_W_ = Vec3::Zero();
  LiveIndexOptions options_;
  PartId next_ = 0;
  std::size_t live_ = 0;
  std::map<PartId, Part> parts_;
  std::vector<std::unique_ptr<LiveRun>> runs_;     ///< runs_[0]: the base (it has the grid)
  std::future<std::unique_ptr<LiveRun>> pending_;  ///< a background rebuild of every live part
  std::size_t first_new_ = 0;  ///< runs_[first_new_..]: made after it started (they may merge)
};

}  // namespace sphereguard
