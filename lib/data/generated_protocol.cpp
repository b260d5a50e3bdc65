// Kept apart from generated_dataset.cpp: only this file calls the generator itself.
#include "data/generated.h"

namespace tclvm::data {

MissingDataProtocol generated_missing_data(const synth::GaitOptions& options, std::optional<long> missing_from_frame) {
  Dataset all = dataset_from_gait(synth::generate_gait(options));
  const int test_index = generated_test_index(all);
  Trial test = std::move(all.trials[test_index]);
  all.trials.erase(all.trials.begin() + test_index);
  if (!missing_from_frame) missing_from_frame = test.Y.rows() >= 63 ? 63 : test.Y.rows() / 2 + 1;
  std::string source = "embedded generated gait (seed " + std::to_string(options.seed) + ", test trial " + test.name +
                       ", the last walk)";
  return make_missing_data(std::move(source), std::move(all), std::move(test), missing_from_frame);
}

}  // namespace tclvm::data
