#pragma once

namespace posesynth {

// Sets up glibc's allocator of the whole process for programs that allocate
// and free buffers of many megabytes over and over (torch's activations,
// llvmpipe's per-draw buffers); call it once at start-up, before any thread
// is started:
//   mallopt(M_MMAP_MAX, 0)          large blocks come from the heap, not from
//                                   a mapping of their own,
//   mallopt(M_TRIM_THRESHOLD, 1 GiB) freed memory stays in the heap,
//   mallopt(M_ARENA_MAX, 1)         every thread allocates from that heap.
// Otherwise each such block is mapped, faulted in page by page and unmapped
// again at every use: forward passes 4x and renders 6x slower (DESIGN.md).
// The third matters on worker threads: glibc gives them arenas of their own,
// whose heaps are at most 64 MiB, so a larger block there is mapped
// whatever M_MMAP_MAX says (a 96 MiB block written on a worker thread: 225
// ms without it, 2.4 ms with it; the paper-size CNN estimated on two frames
// at once: 46 s without it, 31.5 s with it, on 8 frames of 640x480).
void ConfigureAllocatorForLargeBuffers();

}  // namespace posesynth
