#pragma once

#include <string>
#include <vector>

#include "posesynth/bundle/model_bundle.h"

namespace posesynth {

// One step of a long chain of programs (posesynth_train_models): a program
// run as a child process, its output shown as it comes.
struct Stage {
  std::string name;               // "generate_forest_tables", ...
  std::vector<std::string> argv;  // argv[0] the program's path
  std::string working_dir;        // the child's; empty: this process's
};

// The command line of argv, each word shell-quoted where it needs it.
std::string QuoteCommand(const std::vector<std::string>& argv);

// Runs the stage unless records_dir/<name>.json says it finished: the child
// inherits stdout and stderr; its wall time and peak resident memory
// (wait4's ru_maxrss) are written, atomically, to that record once it exits
// with 0, so a chain killed anywhere and started again repeats only the
// stage it was in. Returns the record (the old one for a stage already
// done). Throws posesynth::Error naming the stage, its command and its exit
// status or signal when it fails.
StageRecord RunStage(const Stage& stage, const std::string& records_dir);

// Whether RunStage would reuse the stage's record.
bool StageDone(const std::string& name, const std::string& records_dir);

// records_dir/<name>.json, written atomically, and read back (throws
// posesynth::Error naming a record that cannot be read): for a stage that
// runs inside the calling program.
void WriteStageRecord(const StageRecord& record,
                      const std::string& records_dir);
StageRecord ReadStageRecord(const std::string& name,
                            const std::string& records_dir);

}  // namespace posesynth
