#pragma once
// BVH (Biovision hierarchy): export of any Acclaim motion so that it opens in Blender and
// other tools, a reader, and BVH forward kinematics (to check the export).
//
// BVH conventions used here: a joint's OFFSET is its position relative to its parent joint
// in the parent's frame; its rotation channels, read left to right, multiply left to right
// (CHANNELS 3 Zrotation Yrotation Xrotation: R = Rz * Ry * Rx), in degrees; world rotation
// = parent world rotation * R; world position = parent position + parent rotation * OFFSET
// (+ the position channels, for a joint that has them).
//
// Export (motion_to_bvh): the Acclaim rest pose has every world rotation equal to the
// identity with the bone directions in world axes, so a BVH joint per bone, placed at the
// bone's start with its children at OFFSET = direction * length, reproduces the Acclaim
// pose exactly when its local rotation is the bone's C * M * C^-1 (the axis rotation is
// baked into that matrix, which is written as Z-Y-X Euler angles).
#include <Eigen/Dense>
#include <filesystem>
#include <string>
#include <vector>

#include "mocap/motion.h"
#include "mocap/skeleton.h"

namespace tclvm::mocap {

enum class BvhChannel { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };
const char* bvh_channel_name(BvhChannel c);

struct BvhJoint {
  std::string name;              // End Site nodes are named "<parent name>/End Site"
  int parent = -1;               // index into Bvh::joints; -1 for the ROOT
  bool end_site = false;
  Eigen::Vector3d offset{0, 0, 0};
  std::vector<BvhChannel> channels;
  int first_channel = 0;         // column of its first channel in Bvh::frames
};

struct Bvh {
  std::vector<BvhJoint> joints;  // in file (depth-first) order; joints[0] is the ROOT
  double frame_time = 1.0 / 120.0;
  Eigen::MatrixXd frames;        // frames x channel_count(), as in the MOTION section

  int channel_count() const;
  // "<joint>.<channel>" (e.g. "Hips.Zrotation") of every column of frames, in order.
  std::vector<std::string> channel_names() const;
  // Index of the joint (not End Site) with this name, or -1.
  int find_joint(const std::string& name) const;
};

// ParseError "<file>:<line>: expected ..., got ..." on malformed input.
Bvh parse_bvh(const std::string& text, const std::string& file_name);
Bvh read_bvh(const std::filesystem::path& file);
// Numbers in the shortest form that reads back to the same double.
std::string format_bvh(const Bvh& bvh);
void write_bvh(const std::filesystem::path& file, const Bvh& bvh);

// World positions of every node (joints and End Sites): frames x 3*joints.size().
Eigen::MatrixXd bvh_positions(const Bvh& bvh);

// The BVH of an Acclaim motion: ROOT "root" with 6 channels (position then Z Y X
// rotation), a JOINT per bone at the bone's start with 3 rotation channels (bones without
// dofs too, set to their constant C*M*C^-1 = identity), an End Site at each leaf bone's end.
// `scale` multiplies every length (e.g. 0.056444 for CMU ASF units -> metres).
Bvh motion_to_bvh(const Skeleton& skeleton, const Motion& motion, double scale = 1.0);

}  // namespace tclvm::mocap
