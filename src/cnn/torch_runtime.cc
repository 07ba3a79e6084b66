#include "posesynth/cnn/torch_runtime.h"

#include <ATen/Parallel.h>

#include <string>

#include "posesynth/core/error.h"
#include "posesynth/core/large_buffer_allocator.h"
#include "torch_errors.h"

namespace posesynth {

void ConfigureAllocatorForTorch(int num_threads) {
  if (num_threads <= 0) {
    throw Error("ConfigureAllocatorForTorch: num_threads " +
                std::to_string(num_threads) + " must be positive");
  }
  ConfigureAllocatorForLargeBuffers();
  TranslateTorchErrors("ConfigureAllocatorForTorch",
                       [num_threads] { at::set_num_threads(num_threads); });
}

}  // namespace posesynth
