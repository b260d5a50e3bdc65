#pragma once
// The embedded default data set: the generated gait of lib/synth (walks and runs on the
// CMU subject-35 topology) as 59-dim trials, and the missing-data protocol on it.
#include <optional>

#include "data/dataset.h"
#include "data/missing_data_protocol.h"
#include "synth/gait.h"

namespace tclvm::data {

// Every generated trial as a Trial (59-dim Y, the Motion kept, phase and foot contacts
// moved to the rows of Y: row r is frame r+1; a contact at frame 0 has no row). The pose
// vectors are joint angles, so trials of several subjects (synth::GaitOptions::subjects,
// one topology) share one data set, as CMU subjects do; the data set's skeleton is then
// subject 1's and a trial's motion renders exactly only on gait.skeleton_of(its trial).
Dataset dataset_from_gait(const synth::GeneratedGait& gait);
// Only the trials of subject `subject` (0-based), with that subject's skeleton.
// tclvm::Error when there is no such subject.
Dataset dataset_from_gait(const synth::GeneratedGait& gait, int subject);

// The held-out test trial of the generated protocol: the last walk.
int generated_test_index(const Dataset& d);

// The protocol on synth::generate_gait(options): test = the last walk, training = every
// other trial. missing_from_frame (1-based) defaults to 63, or to the middle of the test
// trial when it has fewer than 63 frames.
MissingDataProtocol generated_missing_data(const synth::GaitOptions& options = {},
                                           std::optional<long> missing_from_frame = std::nullopt);

}  // namespace tclvm::data
