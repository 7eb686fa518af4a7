#pragma once
// Engine code: the public queries' body and batch checks and the batches' thread loop, shared
// with the live index's queries (src/live); the request checks are in unchecked_queries.hpp.
#include <cstddef>
#include <span>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "sphereguard/query/query_types.hpp"

namespace sphereguard::internal {

/// InputError naming the first body with a non-finite centre or radius or a negative radius.
void check_bodies(std::span<const QuerySphere> bodies);
/// InputError for a bad batch: per_config 0, bodies not a multiple of it, threads < 0, bad bodies.
void validate_batch(std::span<const QuerySphere> bodies, std::size_t per_config,
                    const BatchOptions& options);

/// Runs fn(c) for every configuration c in [0, configs) on options.threads TBB threads.
template <typename Fn>
void parallel_configs(std::size_t configs, const BatchOptions& options, Fn&& fn) {
  const int threads = options.threads > 0 ? options.threads : tbb::task_arena::automatic;
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, configs, 64),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t c = range.begin(); c != range.end(); ++c) fn(c);
                      });
  });
}

}  // namespace sphereguard::internal
