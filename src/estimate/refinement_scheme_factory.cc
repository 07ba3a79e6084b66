#include "posesynth/estimate/refinement_scheme_factory.h"

#include "posesynth/core/error.h"
#include "posesynth/estimate/ceres_scheme.h"
#include "posesynth/estimate/inlier_refinement.h"

namespace posesynth {

std::unique_ptr<RefinementScheme> MakeRefinementScheme(
    const std::string& name, const RefinementConfig& config) {
  if (name == "none") return std::make_unique<NoRefinement>();
  if (name == "inlier") return std::make_unique<InlierRefinement>(config);
  if (name == "ceres")
    return std::make_unique<CeresScheme>(config.ceres, config.ceres_num_starts);
  if (name == "inlier+ceres") {
    return std::make_unique<ChainedScheme>(
        std::make_unique<InlierRefinement>(config),
        std::make_unique<CeresScheme>(config.ceres, 1));
  }
  if (name == "anneal")
    return std::make_unique<AnnealingScheme>(config.anneal, config.ceres);
  std::string known;
  for (const std::string& scheme : RefinementSchemeNames()) {
    known += (known.empty() ? "" : ", ") + scheme;
  }
  throw Error("unknown refinement scheme '" + name + "' (known: " + known +
              ")");
}

std::vector<std::string> RefinementSchemeNames() {
  return {"none", "inlier", "ceres", "inlier+ceres", "anneal"};
}

}  // namespace posesynth
