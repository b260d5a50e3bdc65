#pragma once
// CMU subject 35 (walking and jogging) as the missing-data protocol uses it:
// DIR/35.asf and DIR/30fps/35_NN.amc (every 4th frame of the 120 fps capture).
#include <filesystem>
#include <string>
#include <vector>

#include "data/dataset.h"
#include "mocap/skeleton.h"

namespace tclvm::data {

// Trials present in the 30 fps folder: 01-34 without 27.
const std::vector<int>& cmu35_trials();
// The protocol's 31 training trials: 01-17, 19-26, 28, 30-34.
const std::vector<int>& cmu35_training_trials();
constexpr int kCmu35TestTrial = 29;

// "walk" for 01-16 and 28-34, "run" for 17-26; tclvm::Error for a trial that does not exist.
std::string cmu35_activity(int trial);
// "35_07"
std::string cmu35_trial_name(int trial);
// DIR/30fps/35_NN.amc
std::filesystem::path cmu35_trial_path(const std::filesystem::path& dir, int trial);

// DIR/35.asf, checked to have the channel layout of the 59-dim pose vector.
mocap::Skeleton read_cmu35_skeleton(const std::filesystem::path& dir);

// Reads the trials (30 fps, frames_per_second set to 30) into 59-dim pose vectors.
// keep_channels keeps each trial's Motion as well. tclvm::Error naming the path and what
// belongs there when a file is missing; ParseError for a malformed one.
Dataset load_cmu35(const std::filesystem::path& dir, const std::vector<int>& trials, bool keep_channels = false);
Trial load_cmu35_trial(const std::filesystem::path& dir, const mocap::Skeleton& skeleton, int trial, bool keep_channels);

}  // namespace tclvm::data
