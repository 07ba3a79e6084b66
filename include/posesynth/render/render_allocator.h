#pragma once

namespace posesynth {

// Sets up glibc's allocator of the whole process for fast off-screen
// rendering; programs that render call it once at start-up, before their
// threads (the Renderer never changes process-wide settings itself):
// ConfigureAllocatorForLargeBuffers (core/large_buffer_allocator.h), so that
// freed memory is kept instead of returned to the system. llvmpipe
// allocates its vertex and binning buffers per draw; glibc would otherwise
// map and unmap them on every draw and fault their pages in again (measured
// 6x slower at 40k triangles, DESIGN.md). ConfigureAllocatorForTorch
// (cnn/torch_runtime.h) makes the same settings.
void ConfigureAllocatorForRendering();

}  // namespace posesynth
