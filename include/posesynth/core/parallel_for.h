#pragma once

#include <cstdint>
#include <functional>

namespace posesynth {

// The worker pool of the programs: items 0..count-1 handed out in
// increasing order to num_threads threads, each item exactly once. On each
// thread, make_worker() runs first and returns the function that processes
// one item; what it captures is that thread's own state (renderers and
// energies are used by one thread at a time). One error path: the first
// exception thrown by make_worker or a worker stops every thread from
// taking a new item and is rethrown here once all have joined.
// num_threads < 1 is taken as 1.
using ItemWorker = std::function<void(int64_t item)>;
void ParallelFor(int64_t count, int num_threads,
                 const std::function<ItemWorker()>& make_worker);

}  // namespace posesynth
