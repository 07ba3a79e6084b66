#pragma once

// The command-line settings of forest prediction, shared by the apps that
// predict. Defined in a header because each app is one translation unit;
// include it once.

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <string>
#include <vector>

#include "posesynth/core/error.h"
#include "posesynth/forest/forest.h"
#include "posesynth/forest/neighbourhood_consensus.h"

// The neighbourhood consensus that filters the forest's prediction
// (posesynth's addition, NeighbourhoodConsensus).
DEFINE_int32(forest_consensus_radius_px, 0,
             "neighbourhood consensus window radius, px (0: off)");
DEFINE_double(forest_consensus_inlier_mm, 30.0,
              "consensus: coordinates this close to the median are averaged");
DEFINE_double(forest_consensus_min_probability, 0.3,
              "consensus: pixels below this object probability do not vote "
              "on coordinates");
DEFINE_bool(forest_consensus_smooth_probability, true,
            "consensus: probabilities become their window's mean");

namespace posesynth {

inline NeighbourhoodConsensus NeighbourhoodConsensusFromFlags() {
  NeighbourhoodConsensus consensus;
  consensus.radius_px = FLAGS_forest_consensus_radius_px;
  consensus.inlier_mm = static_cast<float>(FLAGS_forest_consensus_inlier_mm);
  consensus.min_probability =
      static_cast<float>(FLAGS_forest_consensus_min_probability);
  consensus.smooth_probability = FLAGS_forest_consensus_smooth_probability;
  consensus.Validate();
  return consensus;
}

// Forest::Load(path), predicting with the consensus of the flags (which it
// logs).
inline Forest LoadForestWithFlags(const std::string& path) {
  Forest forest = Forest::Load(path);
  forest.set_neighbourhood_consensus(NeighbourhoodConsensusFromFlags());
  LOG(INFO) << "forest " << path << " predicts with "
            << forest.neighbourhood_consensus().ToString();
  return forest;
}

// Throws posesynth::Error naming the forest file unless the forest was
// trained for every object of obj_ids.
inline void CheckForestKnows(const Forest& forest, const std::string& path,
                             const std::vector<int>& obj_ids) {
  for (int obj_id : obj_ids) {
    bool known = false;
    for (const ForestObject& object : forest.objects()) {
      known = known || object.obj_id == obj_id;
    }
    if (!known) {
      throw Error(path + ": the forest was not trained for object " +
                  std::to_string(obj_id));
    }
  }
}

}  // namespace posesynth
