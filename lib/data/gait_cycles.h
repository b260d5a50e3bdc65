#pragma once
// The training sets of the paper's Figs. 2-3: about one gait cycle (or a few) of each
// trial, from its first right heel strike to the right heel strike `cycles` cycles later
// (inclusive, so the cycle closes; the left foot's strikes when there are fewer than two
// right ones), with the phase and the foot contacts (the two
// transition sets) of every kept row.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "data/dataset.h"

namespace tclvm::data {

struct GaitCycleSet {
  Eigen::MatrixXd Y;                       // kept rows of every trial, stacked (original units)
  std::vector<std::string> names, activities;
  std::vector<long> lengths;               // rows per trial, in order
  std::vector<long> first_rows;            // per trial: its first kept row (of the trial's own Y)
  Eigen::VectorXd phase;                   // per row, radians
  // Per row: its trial's gait cycles per frame over the kept rows (the phase's mean advance
  // over 2 pi), the cadence that tells walks from runs across people.
  Eigen::VectorXd cycle_rate;
  // Per row: its trial's mean root step per frame over the kept rows (|(dTX, dTZ)| of the
  // pose vector, the data's length units), which with the cadence tells a fast run from a
  // slow one.
  Eigen::VectorXd step_length;
  std::vector<long> right_contacts, left_contacts;  // rows of Y
  std::vector<long> trial_of_row;          // index into names per row
};

// Trials with fewer than `cycles` complete cycles keep what they have after the first right
// contact (at least one cycle is required: tclvm::Error naming the trial otherwise).
// cycles <= 0 keeps every row of each trial. The skeleton is needed for captured trials
// (contacts are detected from their channels; generated trials carry ground truth).
GaitCycleSet gait_cycles(const Dataset& dataset, int cycles);

}  // namespace tclvm::data
