#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "posesynth/core/camera.h"
#include "posesynth/core/pose.h"
#include "posesynth/forest/forest_prediction.h"
#include "posesynth/io/object_model.h"

namespace posesynth {

// The observation x of Krull et al. 2015, Sec. 3.1, for one object: the
// recorded depth image and the forest's predictions for the object, with the
// camera that took them and the model of the object sought. Holds
// references: the caller keeps the images, prediction and model alive.
struct Observation {
  const Camera* camera = nullptr;
  const cv::Mat* depth_mm = nullptr;             // CV_32FC1, 0 = no depth
  const ObjectPrediction* prediction = nullptr;  // forest output for obj_id
  const ObjectModel* model = nullptr;
};

// What evaluating an energy has cost so far.
struct EnergyCost {
  int64_t evaluations = 0;  // poses scored
  int64_t renders = 0;      // render passes
};

// An energy E(H, x) (Krull et al. 2015, Eq. 1-2): low where the pose H
// explains the observation x. Implementations render the model at H; an
// instance is used by one thread at a time (it owns a renderer).
class Energy {
 public:
  virtual ~Energy() = default;

  virtual double Evaluate(const Observation& observation, const Pose& pose) = 0;
  // E for many poses at once; the CNN energy evaluates them in one batch.
  // The default loops over Evaluate.
  virtual std::vector<double> EvaluateBatch(const Observation& observation,
                                            const std::vector<Pose>& poses);

  const EnergyCost& cost() const { return cost_; }
  void ResetCost() { cost_ = EnergyCost(); }

 protected:
  EnergyCost cost_;
};

}  // namespace posesynth
