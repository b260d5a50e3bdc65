#include "mocap/kinematics.h"

#include <cmath>
#include <numbers>

#include "util/error.h"

namespace tclvm::mocap {

namespace {

int axis_index(char axis) {
  switch (axis) {
    case 'X': case 'x': return 0;
    case 'Y': case 'y': return 1;
    case 'Z': case 'z': return 2;
    default: return -1;
  }
}

int checked_axis(char axis, const std::string& where) {
  const int i = axis_index(axis);
  if (i < 0) throw Error(where + ": rotation axis '" + std::string(1, axis) + "' is not one of X, Y, Z");
  return i;
}

}  // namespace

Eigen::Matrix3d axis_rotation(char axis, double radians) {
  const int i = checked_axis(axis, "axis_rotation");
  return Eigen::AngleAxisd(radians, Eigen::Vector3d::Unit(i)).toRotationMatrix();
}

Eigen::Matrix3d euler_matrix(const std::string& order, const Eigen::Vector3d& radians) {
  if (order.size() != 3) throw Error("euler_matrix: order '" + order + "' must have three letters X/Y/Z");
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  // First letter applied first: it is the rightmost factor.
  for (int n = 0; n < 3; ++n) R = axis_rotation(order[n], radians[n]) * R;
  return R;
}

Eigen::Vector3d euler_angles(const Eigen::Matrix3d& R, const std::string& order) {
  if (order.size() != 3) throw Error("euler_angles: order '" + order + "' must have three letters X/Y/Z");
  const int i = checked_axis(order[0], "euler_angles"), j = checked_axis(order[1], "euler_angles"),
            k = checked_axis(order[2], "euler_angles");
  if (i == j || j == k || i == k)
    throw Error("euler_angles: order '" + order + "' must name three distinct axes");
  // R = Rk(c) Rj(b) Ri(a); s = +1 when (i, j, k) is a cyclic permutation of (X, Y, Z).
  const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const double cb = std::hypot(R(i, i), R(j, i));
  const double b = std::atan2(-s * R(k, i), cb);
  double a, c;
  if (cb > 1e-12) {
    a = std::atan2(s * R(k, j), R(k, k));
    c = std::atan2(s * R(j, i), R(i, i));
  } else {  // gimbal lock: only a + c (or a - c) is defined; put it all in c
    a = 0;
    c = std::atan2(-s * R(i, j), R(j, j));
  }
  return {a, b, c};
}

ForwardKinematics::ForwardKinematics(const Skeleton& skeleton) : skeleton_(skeleton) {
  const auto& bones = skeleton_.bones;
  const int B = static_cast<int>(bones.size());
  angle_scale_ = skeleton_.angles_in_degrees ? std::numbers::pi / 180.0 : 1.0;

  int channel = 0;
  for (size_t n = 0; n < skeleton_.root_order.size(); ++n) {
    const std::string& token = skeleton_.root_order[n];
    if (token.size() == 2 && (token[0] == 'T' || token[0] == 't') && axis_index(token[1]) >= 0) {
      root_translation_[axis_index(token[1])] = channel;
    } else if (token.size() == 2 && (token[0] == 'R' || token[0] == 'r') && axis_index(token[1]) >= 0) {
      root_rotations_.emplace_back(token[1], channel);
    } else {
      throw Error("forward kinematics: root order token '" + token +
                  "' is not one of TX TY TZ RX RY RZ");
    }
    ++channel;
  }
  if (skeleton_.root_axis.size() != 3)
    throw Error("forward kinematics: root axis '" + skeleton_.root_axis + "' must be three letters X/Y/Z");
  root_C_ = euler_matrix(skeleton_.root_axis, skeleton_.root_orientation * angle_scale_);
  root_Cinv_ = root_C_.transpose();

  C_.resize(B);
  Cinv_.resize(B);
  offset_.assign(B, -1);
  for (int b = 0; b < B; ++b) {
    const Bone& bone = bones[b];
    if (bone.axis_order.size() != 3)
      throw Error("forward kinematics: bone '" + bone.name + "' axis order '" + bone.axis_order +
                  "' must be three letters X/Y/Z");
    C_[b] = euler_matrix(bone.axis_order, bone.axis * angle_scale_);
    Cinv_[b] = C_[b].transpose();
    for (const auto& dof : bone.dofs) {
      if (dof.size() != 2 || (dof[0] != 'r' && dof[0] != 'R') || axis_index(dof[1]) < 0)
        throw Error("forward kinematics: bone '" + bone.name + "' has dof '" + dof +
                    "'; supported dofs are rx, ry, rz (translation and length dofs are not)");
    }
    if (!bone.dofs.empty()) offset_[b] = channel;
    channel += static_cast<int>(bone.dofs.size());
  }
  channel_count_ = channel;

  // Parent-before-child order, walking the hierarchy from the root.
  std::vector<int> stack(skeleton_.root_children.rbegin(), skeleton_.root_children.rend());
  std::vector<char> seen(B, 0);
  while (!stack.empty()) {
    const int b = stack.back();
    stack.pop_back();
    if (b < 0 || b >= B) throw Error("forward kinematics: hierarchy names bone index " + std::to_string(b) +
                                     " of a skeleton with " + std::to_string(B) + " bones");
    if (seen[b]) throw Error("forward kinematics: bone '" + bones[b].name + "' appears twice in the hierarchy");
    seen[b] = 1;
    order_.push_back(b);
    for (auto it = bones[b].children.rbegin(); it != bones[b].children.rend(); ++it) stack.push_back(*it);
  }
  for (int b = 0; b < B; ++b)
    if (!seen[b]) throw Error("forward kinematics: bone '" + bones[b].name + "' is not reachable from the root in the hierarchy");
}

Eigen::Matrix3d ForwardKinematics::root_rotation(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  for (const auto& [axis, ch] : root_rotations_) M = axis_rotation(axis, x[ch] * angle_scale_) * M;
  return root_C_ * M * root_Cinv_;
}

Eigen::Matrix3d ForwardKinematics::local_rotation(int b, const Eigen::Ref<const Eigen::VectorXd>& x) const {
  const Bone& bone = skeleton_.bones[b];
  if (bone.dofs.empty()) return Eigen::Matrix3d::Identity();
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  for (size_t d = 0; d < bone.dofs.size(); ++d)
    M = axis_rotation(bone.dofs[d][1], x[offset_[b] + static_cast<long>(d)] * angle_scale_) * M;
  return C_[b] * M * Cinv_[b];
}

Pose ForwardKinematics::pose(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  if (x.size() != channel_count_)
    throw Error("forward kinematics: channel vector has " + std::to_string(x.size()) +
                " values, the skeleton has " + std::to_string(channel_count_) + " channels");
  const auto& bones = skeleton_.bones;
  const size_t B = bones.size();
  Pose p;
  p.root_position = skeleton_.root_position;
  for (int a = 0; a < 3; ++a)
    if (root_translation_[a] >= 0) p.root_position[a] += x[root_translation_[a]];
  p.root_rotation = root_rotation(x);
  p.bone_start.resize(B);
  p.bone_end.resize(B);
  p.bone_rotation.resize(B);
  for (int b : order_) {
    const Bone& bone = bones[b];
    const Eigen::Matrix3d& parent_R = bone.parent < 0 ? p.root_rotation : p.bone_rotation[bone.parent];
    const Eigen::Vector3d& start = bone.parent < 0 ? p.root_position : p.bone_end[bone.parent];
    p.bone_rotation[b] = parent_R * local_rotation(b, x);
    p.bone_start[b] = start;
    p.bone_end[b] = start + p.bone_rotation[b] * (bone.direction * bone.length);
  }
  return p;
}

Eigen::MatrixXd ForwardKinematics::joint_positions(const Eigen::MatrixXd& channels) const {
  if (channels.cols() != channel_count_)
    throw Error("forward kinematics: channel matrix is " + std::to_string(channels.rows()) + " x " +
                std::to_string(channels.cols()) + ", the skeleton has " + std::to_string(channel_count_) +
                " channels");
  const long B = static_cast<long>(skeleton_.bones.size());
  Eigen::MatrixXd out(channels.rows(), 3 * (B + 1));
  for (long t = 0; t < channels.rows(); ++t) {
    const Eigen::VectorXd row = channels.row(t).transpose();
    const Pose p = pose(row);
    out.block<1, 3>(t, 0) = p.root_position.transpose();
    for (long b = 0; b < B; ++b) out.block<1, 3>(t, 3 * (b + 1)) = p.bone_end[b].transpose();
  }
  return out;
}

std::vector<std::string> joint_names(const Skeleton& skeleton) {
  std::vector<std::string> names{"root"};
  for (const auto& b : skeleton.bones) names.push_back(b.name);
  return names;
}

Eigen::MatrixXd joint_positions(const Skeleton& skeleton, const Motion& motion) {
  return ForwardKinematics(skeleton).joint_positions(motion.channels);
}

}  // namespace tclvm::mocap
