#pragma once
// The pose vector in the body's heading frame: the same 59 columns as mocap/pose59.h, but
// the root's travel and turn no longer depend on which way the trial happens to go.
//
// In the protocol's vector (pose59.h) the root's step (columns 50-51: TX[t-1] - TX[t],
// TZ[t-1] - TZ[t]) is in world axes and its turn (55, 58: sin RY[t-1] - sin RY[t], cos
// RY[t-1] - cos RY[t]) depends on the absolute heading RY. Two walks at one speed in
// different directions then have different vectors, and a GP mapping that puts both at
// one latent point (the topological models do: the latent point is the phase and the
// style, not the direction) predicts their mean, a shorter step: generated subjects
// walking at headings -73 to +71 degrees came out at 0.7 of their speed.
//
// Here columns 50-51 hold the step turned into the heading frame of the frame before, RY[t-1]:
//   50: -(d_x cos RY - d_z sin RY)   sideways step (0 when walking straight ahead)
//   51: -(d_x sin RY + d_z cos RY)   forward step (the distance travelled per frame)
// with (d_x, d_z) the protocol's columns 50-51 (so a step forward is positive), and
// columns 55, 58 the turn itself,
//   55: sin(RY[t] - RY[t-1]),  58: 1 - cos(RY[t] - RY[t-1]),
// both 0 when the heading holds. Every other column is the protocol's. Only models of the
// motion's shape use it (`figures --pose-frame` and `tclvm train --pose-frame heading`); the
// missing-data protocol's Table 1 keeps its own vector.
#include <Eigen/Dense>

namespace tclvm::mocap {

// N x 59 protocol vectors of one continuous sequence whose frame before row 0 had heading
// start_ry_degrees (Pose59Start::ry_degrees) -> N x 59 in the heading frame. tclvm::Error
// for a wrong shape or a non-finite entry.
Eigen::MatrixXd pose59_to_heading_frame(const Eigen::MatrixXd& pose, double start_ry_degrees);

// The inverse: heading-frame rows of one sequence starting at heading start_ry_degrees ->
// the protocol's vectors (for pose59_to_channels with the same start heading).
Eigen::MatrixXd pose59_from_heading_frame(const Eigen::MatrixXd& heading, double start_ry_degrees);

}  // namespace tclvm::mocap
