#pragma once
// Phase extraction and transition-point detection from motion data (section 6.1): the
// two kinds of prior knowledge the topology and transition constraints use.
//
// Transition points are foot contacts (heel strikes): the paper's transition sets are
// "one in which the left foot makes ground contact, and one for the right foot". A heel
// strike is detected kinematically as the frame where the foot is furthest ahead of the
// pelvis along the walking direction (the end of the swing), which holds for walks and
// runs alike. The phase is then "detecting key postures and interpolating the phases
// between them" (footnote 3): 0 at each right heel strike, pi at each left one, linear in
// between, and extrapolated with the mean step time before the first and after the last.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "data/dataset.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"

namespace tclvm::data {

struct FootContacts {
  std::vector<long> right;  // 0-based channel frames of right heel strikes
  std::vector<long> left;
};

// Heel strikes of one motion. min_step_frames: the shortest time between two strikes of
// the same foot (default: 0.4 s at the motion's frame rate).
FootContacts detect_foot_contacts(const mocap::Skeleton& skeleton, const mocap::Motion& motion,
                                  long min_step_frames = 0);

// Per-frame phase in [0, 2 pi) from contact frames, over `frames` frames. Throws when
// there is no right contact, or fewer than two contacts in all (no period to extrapolate with).
std::vector<double> phase_from_contacts(long frames, const FootContacts& contacts);

// Phase per row of a trial's pose matrix (its ground truth when generated, else extracted
// from its channels; row r is channel frame r + 1), and its contacts as row indices.
struct TrialGait {
  std::vector<double> phase;
  std::vector<long> right_contacts, left_contacts;  // rows of Trial::Y
};
TrialGait trial_gait(const Trial& trial, const mocap::Skeleton& skeleton);

// The paper's transition sets over the rows of Dataset::concatenate(): every right heel
// strike in one set and every left one in the other; plus the phase of every row.
struct TransitionSet {
  std::vector<std::string> names;           // "right_contact", "left_contact"
  std::vector<std::vector<long>> rows;      // rows of the concatenated data, per set
};
struct DatasetGait {
  Eigen::VectorXd phase;                    // per concatenated row
  TransitionSet transitions;
};
DatasetGait dataset_gait(const Dataset& dataset);

}  // namespace tclvm::data
