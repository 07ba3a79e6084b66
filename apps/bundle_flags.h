#pragma once

// --bundle: a model bundle of posesynth_train_models in place of the flags
// it holds. Defined in a header because each app is one translation unit;
// include it once.

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <optional>
#include <string>

#include "posesynth/bundle/model_bundle.h"

DEFINE_string(bundle, "",
              "a model bundle (posesynth_train_models): its forest, networks, "
              "models and settings; flags given on the command line or in a "
              "--flagfile override its settings");

namespace posesynth {

// Loads --bundle (none when the flag is empty) and sets each flag its
// flagfile names that this program defines and that was not given (gflags'
// SET_FLAG_IF_DEFAULT). Throws posesynth::Error naming the file when the
// bundle is incomplete or newer than this posesynth.
inline std::optional<ModelBundle> ApplyBundleFlags() {
  if (FLAGS_bundle.empty()) return std::nullopt;
  ModelBundle bundle = ModelBundle::Load(FLAGS_bundle);
  int applied = 0;
  for (const auto& [name, value] : bundle.settings()) {
    gflags::CommandLineFlagInfo info;
    if (!gflags::GetCommandLineFlagInfo(name.c_str(), &info)) continue;
    if (!info.is_default) continue;
    gflags::SetCommandLineOptionWithMode(name.c_str(), value.c_str(),
                                         gflags::SET_FLAG_IF_DEFAULT);
    ++applied;
  }
  LOG(INFO) << "bundle " << bundle.root() << " (format "
            << bundle.manifest().format_version << ", commit "
            << bundle.manifest().commit << "): " << applied
            << " settings taken, the others given";
  return bundle;
}

}  // namespace posesynth
