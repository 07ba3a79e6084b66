#include "posesynth/render/render_allocator.h"

#include "posesynth/core/large_buffer_allocator.h"

namespace posesynth {

void ConfigureAllocatorForRendering() { ConfigureAllocatorForLargeBuffers(); }

}  // namespace posesynth
