#include "posesynth/cnn/torch_runtime.h"

#include <ATen/Parallel.h>
#include <malloc.h>

#include <string>

#include "posesynth/core/error.h"
#include "torch_errors.h"

namespace posesynth {

void ConfigureAllocatorForTorch(int num_threads) {
  if (num_threads <= 0) {
    throw Error("ConfigureAllocatorForTorch: num_threads " +
                std::to_string(num_threads) + " must be positive");
  }
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  TranslateTorchErrors("ConfigureAllocatorForTorch",
                       [num_threads] { at::set_num_threads(num_threads); });
}

}  // namespace posesynth
