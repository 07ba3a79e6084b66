#include "posesynth/core/large_buffer_allocator.h"

#include <malloc.h>

namespace posesynth {

void ConfigureAllocatorForLargeBuffers() {
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_ARENA_MAX, 1);
}

}  // namespace posesynth
