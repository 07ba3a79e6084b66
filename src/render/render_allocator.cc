#include "posesynth/render/render_allocator.h"

#include <malloc.h>

namespace posesynth {

void ConfigureAllocatorForRendering() {
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

}  // namespace posesynth
