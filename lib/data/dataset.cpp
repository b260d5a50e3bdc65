#include "data/dataset.h"

#include <algorithm>

#include "mocap/pose59.h"
#include "util/error.h"

namespace tclvm::data {

std::vector<Eigen::Index> Sequences::lengths() const {
  std::vector<Eigen::Index> out;
  for (int i = 0; i < sequence_count(); ++i) out.push_back(length(i));
  return out;
}

int Sequences::sequence_of(long row) const {
  if (row < 0 || starts.empty() || row >= starts.back())
    throw Error("Sequences::sequence_of: row " + std::to_string(row) + " outside 0.." +
                std::to_string(starts.empty() ? -1 : starts.back() - 1));
  const auto it = std::upper_bound(starts.begin(), starts.end(), row);
  return static_cast<int>(it - starts.begin()) - 1;
}

mocap::Motion reconstruct_motion(const Trial& trial, const Eigen::MatrixXd& Y) {
  if (!trial.motion)
    throw Error("reconstruct_motion: trial " + trial.name + " kept no channels (load it with keep_channels)");
  const Eigen::MatrixXd& original = trial.motion->channels;
  if (original.rows() < 1 || original.cols() != mocap::kCmuChannels)
    throw Error("reconstruct_motion: trial " + trial.name + " has a " + std::to_string(original.rows()) + " x " +
                std::to_string(original.cols()) + " channel matrix, expected T x 62");
  const Eigen::MatrixXd rest = mocap::pose59_to_channels(Y, mocap::pose59_start(original), original.row(0));
  mocap::Motion m;
  m.channels.resize(rest.rows() + 1, mocap::kCmuChannels);
  m.channels.row(0) = original.row(0);
  m.channels.bottomRows(rest.rows()) = rest;
  for (long t = 0; t < m.channels.rows(); ++t) m.frame_numbers.push_back(t + 1);
  m.frames_per_second = trial.motion->frames_per_second;
  return m;
}

int Dataset::dim() const {
  if (trials.empty()) return 0;
  const auto d = trials.front().Y.cols();
  for (const auto& t : trials)
    if (t.Y.cols() != d)
      throw Error("Dataset: trial " + t.name + " has " + std::to_string(t.Y.cols()) + " columns but " + trials.front().name +
                  " has " + std::to_string(d));
  return static_cast<int>(d);
}

long Dataset::frame_count() const {
  long n = 0;
  for (const auto& t : trials) n += t.Y.rows();
  return n;
}

const Trial& Dataset::find(const std::string& name) const {
  for (const auto& t : trials)
    if (t.name == name) return t;
  std::string names;
  for (const auto& t : trials) names += (names.empty() ? "" : ", ") + t.name;
  throw Error("no trial named '" + name + "' in the data set (it has: " + names + ")");
}

Sequences Dataset::concatenate() const {
  Sequences s;
  const int D = dim();
  s.Y.resize(frame_count(), D);
  s.starts.push_back(0);
  for (const auto& t : trials) {
    s.Y.middleRows(s.starts.back(), t.Y.rows()) = t.Y;
    s.starts.push_back(s.starts.back() + t.Y.rows());
    s.names.push_back(t.name);
    s.activities.push_back(t.activity);
  }
  return s;
}

}  // namespace tclvm::data
