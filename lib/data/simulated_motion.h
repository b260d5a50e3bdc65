#pragma once
// A motion from simulated (or reconstructed) 59-dim pose rows in original units, for
// animation and BVH export: the root is integrated from its per-frame velocities by
// pose59_to_channels from a starting root (default: tx = tz = 0, heading 0; a model file
// keeps no root of its training data), on the CMU subject-35 topology skeleton when no
// skeleton of the training data is at hand.
#include <Eigen/Dense>
#include <optional>

#include "mocap/bvh.h"
#include "mocap/motion.h"
#include "mocap/pose59.h"
#include "mocap/skeleton.h"

namespace tclvm::data {

// T x 62 channels (degrees) at `frames_per_second`; tclvm::Error unless poses has 59 columns
// and finite values.
mocap::Motion motion_from_poses(const Eigen::MatrixXd& poses, const mocap::Pose59Start& start = {},
                                double frames_per_second = 30.0);

// The BVH of that motion on `skeleton` (default: synth::cmu_topology_skeleton()).
mocap::Bvh bvh_from_poses(const Eigen::MatrixXd& poses, const mocap::Pose59Start& start = {},
                          double frames_per_second = 30.0,
                          const std::optional<mocap::Skeleton>& skeleton = std::nullopt);

}  // namespace tclvm::data
