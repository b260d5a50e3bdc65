#include "data/cmu35.h"

#include <cstdio>
#include <system_error>

#include "mocap/motion.h"
#include "mocap/pose59.h"
#include "util/error.h"

namespace tclvm::data {

namespace fs = std::filesystem;

const std::vector<int>& cmu35_trials() {
  static const std::vector<int> t = [] {
    std::vector<int> v;
    for (int i = 1; i <= 34; ++i)
      if (i != 27) v.push_back(i);
    return v;
  }();
  return t;
}

const std::vector<int>& cmu35_training_trials() {
  static const std::vector<int> t = [] {
    std::vector<int> v;
    for (int i = 1; i <= 34; ++i)
      if (i != 18 && i != 27 && i != 29) v.push_back(i);
    return v;
  }();
  return t;
}

std::string cmu35_activity(int trial) {
  if (trial >= 1 && trial <= 16) return "walk";
  if (trial >= 17 && trial <= 26) return "run";
  if (trial >= 28 && trial <= 34) return "walk";
  throw Error("CMU subject 35 has no trial " + std::to_string(trial) + " (trials are 01-34 without 27)");
}

std::string cmu35_trial_name(int trial) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "35_%02d", trial);
  return buf;
}

fs::path cmu35_trial_path(const fs::path& dir, int trial) { return dir / "30fps" / (cmu35_trial_name(trial) + ".amc"); }

mocap::Skeleton read_cmu35_skeleton(const fs::path& dir) {
  const fs::path asf = dir / "35.asf";
  std::error_code ec;
  if (!fs::is_regular_file(asf, ec))
    throw Error("CMU-35 data folder " + dir.string() + ": missing " + asf.string() + " (expected the subject-35 skeleton there)");
  mocap::Skeleton s = mocap::read_asf(asf);
  mocap::check_pose59_layout(s);
  return s;
}

Trial load_cmu35_trial(const fs::path& dir, const mocap::Skeleton& skeleton, int trial, bool keep_channels) {
  const std::string activity = cmu35_activity(trial);
  const fs::path amc = cmu35_trial_path(dir, trial);
  std::error_code ec;
  if (!fs::is_regular_file(amc, ec))
    throw Error("CMU-35 data folder " + dir.string() + ": missing " + amc.string() + " (expected trial " +
                cmu35_trial_name(trial) + " at 30 fps there, every 4th frame of the capture)");
  mocap::Motion m = mocap::read_amc(amc, skeleton);
  m.frames_per_second = 30.0;
  if (m.frame_count() < 2)
    throw Error(amc.string() + ": " + std::to_string(m.frame_count()) + " frame(s); a trial needs at least 2 for the pose vector");
  Trial t;
  t.name = cmu35_trial_name(trial);
  t.activity = activity;
  t.Y = mocap::channels_to_pose59(m.channels);
  if (keep_channels) t.motion = std::move(m);
  return t;
}

Dataset load_cmu35(const fs::path& dir, const std::vector<int>& trials, bool keep_channels) {
  const mocap::Skeleton s = read_cmu35_skeleton(dir);
  Dataset d;
  d.skeleton = s;
  for (int trial : trials) d.trials.push_back(load_cmu35_trial(dir, s, trial, keep_channels));
  return d;
}

}  // namespace tclvm::data
