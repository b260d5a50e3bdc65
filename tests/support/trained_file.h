#pragma once
// A model file for the tests that run the binary on one (tclvm reconstruct, simulate): the
// model trained in-process for a few iterations and saved.
#include <filesystem>
#include <string>

#include "model/latent_variable_model.h"
#include "optimise/train.h"

namespace tclvm::test {

// Trains m for `iterations` L-BFGS iterations (without the trainer's SIGINT handler: a
// test does not take Ctrl-C from ctest) and saves it as `file`; returns the path.
inline std::string train_and_save(model::LatentVariableModel& m, long iterations, const std::filesystem::path& file) {
  optimise::TrainOptions o;
  o.lbfgs.max_iterations = iterations;
  o.lbfgs.stop_on_signal = false;
  optimise::train(m, o);
  m.save(file.string());
  return file.string();
}

}  // namespace tclvm::test
