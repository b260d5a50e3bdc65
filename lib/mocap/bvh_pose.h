#pragma once
// The pose vector of a BVH motion of any hierarchy, for training (tclvm train --data *.bvh;
// examples/bvh_motion.py does the same in numpy), and its inverse, for simulated motion.
//
// From T frames of C channels, frames t = 2..T give C columns: every channel as written
// (positions in the file's units, rotations in degrees, unwrapped along the motion so that
// 179 -> -179 is a step of 2 degrees, not of 358), except the ROOT's horizontal position
// channels (Xposition and Zposition: BVH's Y is up), which become the step from the previous
// frame: a walk's position grows without bound, its steps repeat. The first frame is
// dropped (it has no predecessor), as the 59-dim CMU vector does (mocap/pose59.h).
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "mocap/bvh.h"

namespace tclvm::mocap {

// The columns of the ROOT's Xposition and Zposition channels (those it has).
std::vector<int> bvh_root_steps(const Bvh& bvh);

// T x C frames -> (T-1) x C pose vectors; tclvm::Error naming `what` for fewer than 2 frames.
Eigen::MatrixXd bvh_to_pose(const Bvh& bvh, const std::string& what);

// The inverse: N x C pose vectors -> N x C frames of `hierarchy`, the root's horizontal
// position summed from its steps starting at 0 (rotations come back unwrapped, which a BVH
// reads as the same angles). tclvm::Error when the columns are not the hierarchy's channels.
Eigen::MatrixXd bvh_frames_from_pose(const Bvh& hierarchy, const Eigen::MatrixXd& pose);

// The hierarchy alone (no frames) as BVH text, the form a model file keeps it in (parse_bvh
// reads it back).
std::string bvh_hierarchy_text(const Bvh& bvh);

}  // namespace tclvm::mocap
