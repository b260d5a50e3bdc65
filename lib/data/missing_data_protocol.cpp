#include "data/missing_data_protocol.h"

#include <algorithm>

#include "data/cmu35.h"
#include "mocap/pose59.h"
#include "util/error.h"

namespace tclvm::data {

std::vector<MissingSet> protocol_missing_sets() {
  MissingSet leg{"leg", "right leg (columns 8-14)", {}};
  for (int c = 8; c <= 14; ++c) leg.columns.push_back(c - 1);
  MissingSet body{"body", "upper body (columns 21-50)", {}};
  for (int c = 21; c <= 50; ++c) body.columns.push_back(c - 1);
  return {leg, body};
}

std::vector<int> MissingDataProtocol::present_columns(const MissingSet& set) const {
  std::vector<int> present;
  for (int c = 0; c < static_cast<int>(test.Y.cols()); ++c)
    if (std::find(set.columns.begin(), set.columns.end(), c) == set.columns.end()) present.push_back(c);
  return present;
}

MissingDataProtocol make_missing_data(std::string source, Dataset training, Trial test,
                                      std::optional<long> missing_from_frame) {
  if (training.trials.empty()) throw Error("missing-data protocol (" + source + "): no training trials");
  if (test.Y.cols() != mocap::kPose59Dim || training.dim() != mocap::kPose59Dim)
    throw Error("missing-data protocol (" + source + "): expected 59-dim pose vectors, got " + std::to_string(training.dim()) +
                " (training) and " + std::to_string(test.Y.cols()) + " (test)");
  const long rows = test.Y.rows();
  const long frame = missing_from_frame.value_or(63);
  if (frame < 1 || frame > rows)
    throw Error("--missing-from " + std::to_string(frame) + ": the test sequence " + test.name + " has " + std::to_string(rows) +
                " frames of the 59-dim vector; expected a 1-based frame in 1.." + std::to_string(rows));
  MissingDataProtocol p;
  p.source = std::move(source);
  p.normalisation = Normalisation::fit(training.concatenate().Y);
  p.training = std::move(training);
  p.test = std::move(test);
  p.missing_sets = protocol_missing_sets();
  p.missing_from = frame - 1;
  return p;
}

MissingDataProtocol cmu35_missing_data(const std::filesystem::path& dir, const MissingDataOptions& options) {
  const auto& all = cmu35_trials();
  if (std::find(all.begin(), all.end(), options.test_trial) == all.end())
    throw Error("--test-sequence " + std::to_string(options.test_trial) +
                ": CMU subject 35 has trials 01-34 without 27");
  std::vector<int> train;
  for (int t : cmu35_training_trials())
    if (t != options.test_trial) train.push_back(t);
  const mocap::Skeleton skeleton = read_cmu35_skeleton(dir);
  Dataset training;
  training.skeleton = skeleton;
  for (int t : train) training.trials.push_back(load_cmu35_trial(dir, skeleton, t, options.keep_channels));
  Trial test = load_cmu35_trial(dir, skeleton, options.test_trial, options.keep_channels);
  return make_missing_data("CMU subject 35 (" + dir.string() + ")", std::move(training), std::move(test),
                           options.missing_from_frame);
}

}  // namespace tclvm::data
