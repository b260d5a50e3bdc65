#pragma once
// The 59-dimensional pose vector of the CMU-35 missing-data protocol
// (../shared/docs/missing-data-protocol.md) and its inverse.
//
// From a T x 62 channel sequence (CMU subject-35 layout, degrees) frames t = 2..T give
//   columns  0-49: asin(sin(theta)) in radians of the 50 bone angles: 1-based channels
//                  7-38, 41-47, 49-50, 53-59, 61-62 (every bone DOF except lclavicle,
//                  lfingers, rclavicle, rfingers);
//   columns 50-52: TX[t-1] - TX[t], TZ[t-1] - TZ[t], TY[t];
//   columns 53-58: sin RX[t], sin RZ[t], sin RY[t-1] - sin RY[t],
//                  cos RX[t], cos RZ[t], cos RY[t-1] - cos RY[t]   (root angles in radians).
// The first frame of every sequence is dropped (it has no predecessor).
#include <Eigen/Dense>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "mocap/skeleton.h"

namespace tclvm::mocap {

constexpr int kPose59Dim = 59;
constexpr int kPose59Angles = 50;
constexpr int kCmuChannels = 62;
// The root's columns of the pose vector (the layout above): its step (TX, TZ differences),
// its height, and the sin / cos terms of its angles.
constexpr int kPose59StepX = 50, kPose59StepZ = 51, kPose59Height = 52, kPose59SinRx = 53, kPose59SinRz = 54,
              kPose59DSinRy = 55, kPose59CosRx = 56, kPose59CosRz = 57, kPose59DCosRy = 58;

// 0-based channel indices of the 50 angle columns, in column order.
const std::array<int, kPose59Angles>& pose59_angle_channels();
// 0-based channel indices the pose vector leaves out (lclavicle ry rz, lfingers rx,
// rclavicle ry rz, rfingers rx).
const std::array<int, 6>& pose59_dropped_channels();

// Column names: "lfemur.rx", ... (the 50 angles), "root.dtx", "root.dtz", "root.ty",
// "root.sin_rx", "root.sin_rz", "root.dsin_ry", "root.cos_rx", "root.cos_rz", "root.dcos_ry".
std::vector<std::string> pose59_column_names();

// The channel names the pose vector assumes (the CMU-35 layout, 62 channels: root
// TX TY TZ RX RY RZ, then lfemur rx ry rz, ...). tclvm::Error naming the first channel
// that differs when the skeleton has another layout.
void check_pose59_layout(const Skeleton& skeleton);

// T x 62 channels (degrees) -> (T-1) x 59. tclvm::Error when channels has not 62 columns
// or fewer than 2 rows.
Eigen::MatrixXd channels_to_pose59(const Eigen::MatrixXd& channels);

// What the pose vector does not keep: the root's TX, TZ and RY (degrees) of the frame
// before the first pose row (the dropped first frame).
struct Pose59Start {
  double tx = 0;
  double tz = 0;
  double ry_degrees = 0;
};
Pose59Start pose59_start(const Eigen::MatrixXd& channels);  // from row 0 of a T x 62 sequence

// The inverse: N x 59 -> N x 62 channels in degrees (frames 2..N+1 of the sequence
// that starts at `start`). Root translation is integrated from the deltas; RY from the
// integrated sin/cos by atan2, unwrapped to the branch nearest the previous frame's RY;
// RX, RZ by atan2 of their sin/cos; bone angles as asin values in degrees (exact for the
// original angle in [-90, 90] degrees; an angle outside comes back folded,
// 180 - theta). The six dropped channels take their value from `dropped_defaults`
// (a 62-vector of which only the dropped indices are read) or 0.
Eigen::MatrixXd pose59_to_channels(const Eigen::MatrixXd& pose, const Pose59Start& start,
                                   const std::optional<Eigen::RowVectorXd>& dropped_defaults = std::nullopt);

}  // namespace tclvm::mocap
