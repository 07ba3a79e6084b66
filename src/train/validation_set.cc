#include "posesynth/train/validation_set.h"

#include <algorithm>

#include "posesynth/core/error.h"
#include "posesynth/eval/evaluation_summary.h"

namespace posesynth {

ValidationSet DrawValidationSet(const BopDataset& dataset,
                                const std::string& split,
                                const std::vector<int>& obj_ids, int max_images,
                                Rng& draw) {
  std::vector<FrameToRun> frames = ListFrames(dataset, split);
  std::shuffle(frames.begin(), frames.end(), draw.engine());
  if (max_images > 0 && static_cast<int>(frames.size()) > max_images) {
    frames.resize(max_images);
  }
  std::sort(frames.begin(), frames.end(),
            [](const FrameToRun& a, const FrameToRun& b) {
              return a.index < b.index;
            });
  ValidationSet set;
  set.frames = SelectInstances(dataset, split, frames, obj_ids);
  set.evaluation.split = split;
  set.evaluation.obj_ids = obj_ids;
  for (const FrameToRun& frame : set.frames) {
    set.evaluation.images.insert({frame.scene_id, frame.im_id});
    set.num_instances += frame.gt_indices ? frame.gt_indices->size() : 0;
  }
  if (set.num_instances == 0) {
    throw Error(dataset.root() + "/" + split +
                ": no drawn image shows any of the validation objects");
  }
  return set;
}

Validation ValidateOnSet(const DatasetRunInputs& inputs,
                         const ValidationSet& set, uint64_t seed,
                         const EstimatorThreadFactory& make_thread) {
  const DatasetEstimates estimates =
      EstimateDataset(inputs, set.frames, seed, make_thread);
  const AccuracyCount all =
      Summarize(EvaluatePoseEstimates(*inputs.dataset, estimates.Results(),
                                      set.evaluation))
          .all_instances;
  return Validation{all.PercentCorrect(), all.num_instances};
}

}  // namespace posesynth
