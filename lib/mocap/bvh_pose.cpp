#include "mocap/bvh_pose.h"

#include <cmath>

#include "util/error.h"

namespace tclvm::mocap {

std::vector<int> bvh_root_steps(const Bvh& bvh) {
  std::vector<int> cols;
  if (bvh.joints.empty()) return cols;
  const BvhJoint& root = bvh.joints[0];
  for (std::size_t c = 0; c < root.channels.size(); ++c)
    if (root.channels[c] == BvhChannel::Xposition || root.channels[c] == BvhChannel::Zposition)
      cols.push_back(root.first_channel + static_cast<int>(c));
  return cols;
}

namespace {
bool is_rotation(BvhChannel c) {
  return c == BvhChannel::Xrotation || c == BvhChannel::Yrotation || c == BvhChannel::Zrotation;
}
}  // namespace

Eigen::MatrixXd bvh_to_pose(const Bvh& bvh, const std::string& what) {
  const Eigen::Index T = bvh.frames.rows();
  if (T < 2) throw Error(what + ": " + std::to_string(T) + " frame(s); the pose vector needs at least 2");
  Eigen::MatrixXd f = bvh.frames;
  // Unwrapped: each rotation moves from the previous frame's by its step in (-180, 180].
  for (const BvhJoint& j : bvh.joints)
    for (std::size_t c = 0; c < j.channels.size(); ++c) {
      if (!is_rotation(j.channels[c])) continue;
      const Eigen::Index col = j.first_channel + static_cast<Eigen::Index>(c);
      for (Eigen::Index t = 1; t < T; ++t) {
        const double step = std::remainder(bvh.frames(t, col) - bvh.frames(t - 1, col), 360.0);
        f(t, col) = f(t - 1, col) + step;
      }
    }
  Eigen::MatrixXd pose = f.bottomRows(T - 1);
  for (const int c : bvh_root_steps(bvh)) pose.col(c) = f.col(c).tail(T - 1) - f.col(c).head(T - 1);
  return pose;
}

Eigen::MatrixXd bvh_frames_from_pose(const Bvh& hierarchy, const Eigen::MatrixXd& pose) {
  if (pose.cols() != hierarchy.channel_count())
    throw Error("BVH frames from poses: " + std::to_string(pose.cols()) + " columns, the hierarchy has " +
                std::to_string(hierarchy.channel_count()) + " channels");
  Eigen::MatrixXd f = pose;
  for (const int c : bvh_root_steps(hierarchy)) {
    double at = 0;
    for (Eigen::Index t = 0; t < f.rows(); ++t) f(t, c) = at += pose(t, c);
  }
  return f;
}

std::string bvh_hierarchy_text(const Bvh& bvh) {
  Bvh h;  // without copying the frames
  h.joints = bvh.joints;
  h.frame_time = bvh.frame_time;
  h.frames.resize(0, bvh.channel_count());
  return format_bvh(h);
}

}  // namespace tclvm::mocap
