#pragma once

#include <cstddef>
#include <string>

namespace posesynth {

// The machine's physical memory in bytes (sysconf), 0 when unknown.
double PhysicalMemoryBytes();

// Refuses, before memory runs out, a set whose stored forest predictions
// (one frame's, prediction_bytes, times num_frames frames) would take more
// than three quarters of physical_bytes: throws posesynth::Error naming the
// split (its path), the sizes and --<max_images_flag>, the setting that caps
// the frames. physical_bytes 0 (unknown): no check.
void CheckPredictionsFit(const std::string& split, size_t num_frames,
                         size_t prediction_bytes,
                         const std::string& max_images_flag,
                         double physical_bytes);

}  // namespace posesynth
