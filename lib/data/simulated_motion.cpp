#include "data/simulated_motion.h"

#include "synth/gait.h"
#include "util/error.h"

namespace tclvm::data {

mocap::Motion motion_from_poses(const Eigen::MatrixXd& poses, const mocap::Pose59Start& start,
                                double frames_per_second) {
  if (poses.cols() != mocap::kPose59Dim)
    throw Error("motion from poses: " + std::to_string(poses.cols()) + " columns, expected " +
                std::to_string(mocap::kPose59Dim));
  if (poses.rows() == 0) throw Error("motion from poses: no rows");
  if (!poses.allFinite()) throw Error("motion from poses: poses contain NaN or Inf");
  if (!(frames_per_second > 0)) throw Error("motion from poses: frames per second must be > 0");
  mocap::Motion m;
  m.channels = mocap::pose59_to_channels(poses, start);
  m.frames_per_second = frames_per_second;
  for (long f = 0; f < m.channels.rows(); ++f) m.frame_numbers.push_back(f + 1);
  return m;
}

mocap::Bvh bvh_from_poses(const Eigen::MatrixXd& poses, const mocap::Pose59Start& start, double frames_per_second,
                          const std::optional<mocap::Skeleton>& skeleton) {
  const mocap::Skeleton s = skeleton ? *skeleton : synth::cmu_topology_skeleton();
  mocap::Bvh b = mocap::motion_to_bvh(s, motion_from_poses(poses, start, frames_per_second));
  b.frame_time = 1.0 / frames_per_second;
  return b;
}

}  // namespace tclvm::data
