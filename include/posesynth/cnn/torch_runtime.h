#pragma once

namespace posesynth {

// Sets up the process for fast libtorch on the CPU; call it once at the
// start of every program that evaluates the energy network, before any
// torch work.
//   - glibc: ConfigureAllocatorForLargeBuffers (core/large_buffer_allocator.h),
//     so that large activations are not mapped and unmapped on every
//     forward pass, on any thread (measured 4x slower batches without it,
//     DESIGN.md);
//   - torch::set_num_threads(num_threads) (intra-op threads).
void ConfigureAllocatorForTorch(int num_threads);

}  // namespace posesynth
