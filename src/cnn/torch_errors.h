#pragma once

// Where libtorch's exceptions become posesynth's: every function of the cnn
// module that calls libtorch runs its work through TranslateTorchErrors, so
// that a c10::Error (a failed allocation, a setting or shape torch refuses)
// leaves the module as the posesynth::Error its callers catch, naming the
// function, and torch's types stay behind the module's interface.

#include <c10/util/Exception.h>

#include <string>

#include "posesynth/core/error.h"

namespace posesynth {

// Returns work(); a c10::Error thrown by it is rethrown as
// posesynth::Error("<function>: <torch's message without its backtrace>").
template <typename Work>
auto TranslateTorchErrors(const char* function, Work&& work)
    -> decltype(work()) {
  try {
    return work();
  } catch (const c10::Error& error) {
    throw Error(std::string(function) + ": " + error.what_without_backtrace());
  }
}

}  // namespace posesynth
