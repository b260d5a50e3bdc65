#pragma once
// Training data in the body's heading frame (mocap/pose59_heading.h), trial by trial: each
// trial's rows from the heading its channels start at, so that trials going different
// ways share their steps. figures --pose-frame and tclvm train --pose-frame use it.
#include <Eigen/Dense>

#include "data/dataset.h"
#include "data/gait_cycles.h"

namespace tclvm::data {

// The trial's pose rows (Trial::Y) in the heading frame. tclvm::Error naming the trial when
// it kept no channels to take its start heading from (Trial::motion) or Y is not pose59.
Eigen::MatrixXd trial_in_heading_frame(const Trial& trial);

// Every trial's Y turned into the heading frame, in place.
void to_heading_frame(Dataset& dataset);

// The kept rows of `set` (made by gait_cycles from `dataset`) in the heading frame.
// tclvm::Error when the two do not match.
Eigen::MatrixXd heading_frame_rows(const GaitCycleSet& set, const Dataset& dataset);

}  // namespace tclvm::data
