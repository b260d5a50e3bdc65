#pragma once
// tclvm train's flags, read and checked in one place: a value that cannot work fails
// before any data is read or any device is opened.
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "commands.h"
#include "model/latent_variable_model.h"
#include "optimise/train_config.h"

namespace tclvm::cli {

struct TrainFlags {
  std::vector<std::string> data;  // --data: a CMU-35 folder or AMC files (empty: the default source)
  std::string asf, out, device, resume, activities;
  // --pose-frame: "world" (the pose vector as captured) or "heading" (data/heading_frame.h).
  std::string pose_frame = "world";
  optimise::TrainConfig cfg;  // the model and run flags, shared with Python's tclvm.train
  bool check_gradients = false;
  std::set<std::string> given;  // the flags the command line set (not left at their default)
};

// The exit code when the command ends here (--help: 0), else nullopt; a bad flag throws
// tclvm::Error naming it (with the usage text where boost rejected the command line).
std::optional<int> parse_train_flags(const Args& args, TrainFlags& flags);

// A resumed training continues the model in the file: a flag that would describe another
// model is refused instead of silently ignored.
void check_resume_flags(const TrainFlags& flags, const model::LatentVariableModel& m);

}  // namespace tclvm::cli
