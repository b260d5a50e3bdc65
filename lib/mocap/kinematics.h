#pragma once
// Forward kinematics of an Acclaim skeleton (ASF) driven by a channel vector (AMC frame).
//
// Acclaim conventions (the ASF/AMC specification and the CMU mocap player):
//  - a bone's `axis` angles give C = the rotation of the bone's local frame, in the
//    bone's axis order with the first letter applied first ("XYZ": C = Rz*Ry*Rx);
//  - the frame's DOF values give M, applied in the order of the `dof` line (dof rx ry rz:
//    M = Rz(rz)*Ry(ry)*Rx(rx)), about the axes of that local frame;
//  - world rotation of a bone: R = R_parent * C * M * C^-1 (the root's parent is the
//    identity; the root's C comes from `orientation` in the root's `axis` order and its M
//    from the R* channels in `order` order);
//  - a bone starts where its parent ends (the root position for children of the root)
//    and ends at start + R * (direction * length). `direction` is given in the world
//    frame of the rest pose (every rotation the identity).
// Column vectors throughout; positions in ASF length units as written (no :units scaling).
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "mocap/motion.h"
#include "mocap/skeleton.h"

namespace tclvm::mocap {

// Rotation by `radians` about the axis 'X', 'Y' or 'Z' (upper or lower case).
Eigen::Matrix3d axis_rotation(char axis, double radians);

// The rotation of Euler angles applied in `order` (letters X/Y/Z, first applied first):
// order "XYZ" with angles (a, b, c) gives Rz(c)*Ry(b)*Rx(a).
Eigen::Matrix3d euler_matrix(const std::string& order, const Eigen::Vector3d& radians);

// Inverse of euler_matrix for a three-letter order of distinct axes (e.g. "ZYX", "XYZ"):
// angles with euler_matrix(order, angles) == R. The middle angle lies in [-pi/2, pi/2];
// at gimbal lock the first angle is set to 0.
Eigen::Vector3d euler_angles(const Eigen::Matrix3d& R, const std::string& order);

// The world pose of one frame.
struct Pose {
  Eigen::Vector3d root_position{0, 0, 0};
  Eigen::Matrix3d root_rotation = Eigen::Matrix3d::Identity();
  std::vector<Eigen::Vector3d> bone_start;   // per bone, :bonedata order
  std::vector<Eigen::Vector3d> bone_end;     // per bone: the joint at the bone's far end
  std::vector<Eigen::Matrix3d> bone_rotation;  // per bone: world R = R_parent * C * M * C^-1
};

class ForwardKinematics {
 public:
  // Precomputes C, C^-1, the channel layout and a parent-before-child order. Throws
  // tclvm::Error when a bone has a non-rotational dof (tx, ty, tz, l: not used by CMU and
  // not supported), when the hierarchy does not reach every bone, or when the root order
  // names something other than TX TY TZ RX RY RZ.
  explicit ForwardKinematics(const Skeleton& skeleton);

  const Skeleton& skeleton() const { return skeleton_; }
  int channel_count() const { return channel_count_; }

  // One frame (channel vector in Skeleton::channel_names() order, file units).
  Pose pose(const Eigen::Ref<const Eigen::VectorXd>& channels) const;

  // Local rotation C * M * C^-1 of bone b (relative to its parent) for one frame.
  Eigen::Matrix3d local_rotation(int bone, const Eigen::Ref<const Eigen::VectorXd>& channels) const;
  // The root's world rotation C * M * C^-1 for one frame.
  Eigen::Matrix3d root_rotation(const Eigen::Ref<const Eigen::VectorXd>& channels) const;

  // T x 3*(B+1): row t = joint_positions of frame t, joint 0 the root, joint 1+b the end
  // of bone b, as (x, y, z) triples.
  Eigen::MatrixXd joint_positions(const Eigen::MatrixXd& channels) const;

  // C of bone b (the rotation of its `axis`).
  const Eigen::Matrix3d& axis_matrix(int bone) const { return C_[bone]; }
  // Bones in an order where every parent comes before its children.
  const std::vector<int>& topological_order() const { return order_; }
  // First channel of bone b (-1 when it has no dofs).
  int channel_offset(int bone) const { return offset_[bone]; }

 private:
  Skeleton skeleton_;
  int channel_count_ = 0;
  double angle_scale_ = 1.0;  // file angle units -> radians
  std::vector<Eigen::Matrix3d> C_, Cinv_;
  Eigen::Matrix3d root_C_, root_Cinv_;
  std::vector<int> offset_;
  std::vector<int> order_;
  int root_translation_[3] = {-1, -1, -1};  // channel of TX, TY, TZ (or -1)
  std::vector<std::pair<char, int>> root_rotations_;  // (axis, channel) in order
};

// "root", then every bone's name: the joints of joint_positions (joint 1+b ends bone b).
std::vector<std::string> joint_names(const Skeleton& skeleton);

// Convenience: joint_positions of a whole motion (checks its channel count).
Eigen::MatrixXd joint_positions(const Skeleton& skeleton, const Motion& motion);

}  // namespace tclvm::mocap
