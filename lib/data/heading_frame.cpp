#include "data/heading_frame.h"

#include <string>

#include "mocap/pose59.h"
#include "mocap/pose59_heading.h"
#include "util/error.h"

namespace tclvm::data {

Eigen::MatrixXd trial_in_heading_frame(const Trial& t) {
  if (!t.motion) throw Error("heading frame: trial " + t.name + " has no channels to take its heading from");
  try {
    return mocap::pose59_to_heading_frame(t.Y, mocap::pose59_start(t.motion->channels).ry_degrees);
  } catch (const Error& e) {
    throw Error("trial " + t.name + ": " + e.what());
  }
}

void to_heading_frame(Dataset& dataset) {
  for (Trial& t : dataset.trials) t.Y = trial_in_heading_frame(t);
}

Eigen::MatrixXd heading_frame_rows(const GaitCycleSet& set, const Dataset& dataset) {
  if (set.names.size() != dataset.trials.size())
    throw Error("heading frame: the gait cycles hold " + std::to_string(set.names.size()) + " trials, the data set " +
                std::to_string(dataset.trials.size()));
  Eigen::MatrixXd H(set.Y.rows(), set.Y.cols());
  long at = 0;
  for (std::size_t i = 0; i < set.names.size(); ++i) {
    const Trial& t = dataset.trials[i];
    if (t.name != set.names[i])
      throw Error("heading frame: trial " + std::to_string(i) + " is " + t.name + " in the data set, " +
                  set.names[i] + " in the gait cycles");
    H.middleRows(at, set.lengths[i]) = trial_in_heading_frame(t).middleRows(set.first_rows[i], set.lengths[i]);
    at += set.lengths[i];
  }
  return H;
}

}  // namespace tclvm::data
