#pragma once

namespace posesynth {

// Sets up glibc's allocator of the whole process for fast off-screen
// rendering; programs that render call it once at start-up (the Renderer
// never changes process-wide settings itself):
//   mallopt(M_MMAP_MAX, 0), mallopt(M_TRIM_THRESHOLD, 1 << 30),
// so that freed memory is kept instead of returned to the system. llvmpipe
// allocates its vertex and binning buffers per draw; glibc would otherwise
// map and unmap them on every draw and fault their pages in again (measured
// 6x slower at 40k triangles, DESIGN.md). The same settings as
// ConfigureAllocatorForTorch (cnn/torch_runtime.h), which needs them too.
void ConfigureAllocatorForRendering();

}  // namespace posesynth
