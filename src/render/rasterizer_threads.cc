#include "posesynth/render/rasterizer_threads.h"

#include <cstdlib>

namespace posesynth {

void RasterizeOnTheDrawingThread() {
  setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);
}

}  // namespace posesynth
