#pragma once
// A data set: trials of 59-dim pose vectors with activity labels, and their
// concatenation into one matrix with the sequence boundaries kept (the dynamics must
// never link the last frame of one trial to the first of the next).
#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "mocap/motion.h"

namespace tclvm::data {

struct Trial {
  std::string name;       // "35_01", "gen_01", ...
  std::string activity;   // "walk" or "run"
  // (T-1) x 59 pose vectors (mocap/pose59.h): row r is channel frame r+1 (0-based) of
  // `motion`, since the first frame of a sequence has no predecessor and is dropped.
  Eigen::MatrixXd Y;
  // The T x 62 channel sequence the pose vectors came from, when kept (for rendering,
  // export and pose59_to_channels' starting root).
  std::optional<mocap::Motion> motion;
  // Ground truth of generated gaits, per row of Y (empty for captured data): gait phase
  // in radians [0, 2 pi), 0 at right-heel strike; rows of Y at which a foot strikes.
  std::vector<double> phase;
  std::vector<long> right_contacts;
  std::vector<long> left_contacts;

  long frame_count() const { return Y.rows(); }
};

// Trials concatenated: Y stacks every trial's rows; trial i occupies rows
// starts[i] .. starts[i+1]-1 (starts has one more entry than there are trials).
struct Sequences {
  Eigen::MatrixXd Y;
  std::vector<long> starts;
  std::vector<std::string> names;
  std::vector<std::string> activities;

  int sequence_count() const { return static_cast<int>(names.size()); }
  long length(int i) const { return starts.at(i + 1) - starts.at(i); }
  std::vector<Eigen::Index> lengths() const;  // length(i) for every sequence, in order
  // Index of the sequence holding row `row`.
  int sequence_of(long row) const;
};

// The T x 62 channel sequence (degrees) of 59-dim rows Y (e.g. a reconstruction of
// trial.Y) rendered from the trial's own first frame: frame 0 is the trial's, the rest
// come from pose59_to_channels with the trial's starting root, and the six channels the
// pose vector drops take the trial's first-frame values. tclvm::Error when the trial
// kept no channels (load it with keep_channels) or Y has not 59 columns.
mocap::Motion reconstruct_motion(const Trial& trial, const Eigen::MatrixXd& Y);

struct Dataset {
  std::vector<Trial> trials;
  // The skeleton every trial's channels belong to (for rendering and export).
  std::optional<mocap::Skeleton> skeleton;
  // Trials read from BVH files: their (first file's) hierarchy as BVH text without frames
  // (mocap/bvh_pose.h); the trials' rows are its pose vectors. Empty otherwise.
  std::string bvh_hierarchy;
  // Common column count of every trial (0 when empty); tclvm::Error when trials differ.
  int dim() const;
  long frame_count() const;  // rows over all trials
  // The trial of that name; tclvm::Error listing the names when absent.
  const Trial& find(const std::string& name) const;
  Sequences concatenate() const;
};

}  // namespace tclvm::data
