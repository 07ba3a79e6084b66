#pragma once

namespace posesynth {

// Sets up the process for fast libtorch on the CPU; call it once at the
// start of every program that evaluates the energy network, before any
// torch work.
//   - glibc: mallopt(M_MMAP_MAX, 0) and mallopt(M_TRIM_THRESHOLD, 1 << 30),
//     so that large activations are not mapped and unmapped on every
//     forward pass (measured 4x slower batches without it, DESIGN.md);
//   - torch::set_num_threads(num_threads) (intra-op threads).
void ConfigureAllocatorForTorch(int num_threads);

}  // namespace posesynth
