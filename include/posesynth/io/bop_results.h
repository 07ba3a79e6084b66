#pragma once

#include <string>
#include <vector>

#include "posesynth/core/pose.h"

namespace posesynth {

// One row of BOP's results CSV:
//   scene_id,im_id,obj_id,score,R,t,time
// with R the 9 entries of cam_R_m2c and t the 3 of cam_t_m2c (mm), each
// space-separated, and time in seconds (-1 when unknown).
struct PoseEstimate {
  int scene_id = 0;
  int im_id = 0;
  int obj_id = 0;
  double score = 0.0;
  Pose pose;
  double time_s = -1.0;
};

// Reads a results CSV; the header line is optional, as in the BOP toolkit.
// R is accepted when |R^T R - I| <= 1e-2 and replaced by the nearest
// rotation. Throws posesynth::Error naming the file and the line at fault
// ("results.csv:3: column 'R' has 8 values, expected 9").
std::vector<PoseEstimate> ReadBopResults(const std::string& path);
void WriteBopResults(const std::string& path,
                     const std::vector<PoseEstimate>& estimates);
// One CSV line without the newline (for writers that stream rows).
std::string FormatBopResultsRow(const PoseEstimate& estimate);
extern const char
    kBopResultsHeader[];  // "scene_id,im_id,obj_id,score,R,t,time"

}  // namespace posesynth
