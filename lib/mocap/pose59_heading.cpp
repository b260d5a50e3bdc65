#include "mocap/pose59_heading.h"

#include <cmath>
#include <numbers>
#include <string>

#include "mocap/pose59.h"
#include "util/error.h"

namespace tclvm::mocap {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

// Both directions read one continuous sequence of pose59 rows from a finite start heading.
void check(const Eigen::MatrixXd& m, double start_ry_degrees, const char* who) {
  if (m.cols() != kPose59Dim)
    throw Error(std::string(who) + ": " + std::to_string(m.cols()) + " columns, expected " +
                std::to_string(kPose59Dim));
  if (!m.allFinite()) throw Error(std::string(who) + ": the poses contain NaN or Inf");
  if (!std::isfinite(start_ry_degrees)) throw Error(std::string(who) + ": the start heading is not finite");
}
}  // namespace

Eigen::MatrixXd pose59_to_heading_frame(const Eigen::MatrixXd& pose, double start_ry_degrees) {
  check(pose, start_ry_degrees, "pose59 to heading frame");
  Eigen::MatrixXd h = pose;
  // The absolute heading integrated as pose59_to_channels does, from its sin and cos.
  double ry = start_ry_degrees * kDeg, sin_ry = std::sin(ry), cos_ry = std::cos(ry);
  for (Eigen::Index r = 0; r < pose.rows(); ++r) {
    const double dx = pose(r, kPose59StepX), dz = pose(r, kPose59StepZ);
    h(r, kPose59StepX) = -(dx * cos_ry - dz * sin_ry);
    h(r, kPose59StepZ) = -(dx * sin_ry + dz * cos_ry);
    sin_ry -= pose(r, kPose59DSinRy);
    cos_ry -= pose(r, kPose59DCosRy);
    const double next = std::atan2(sin_ry, cos_ry);
    const double turn = next - ry;
    h(r, kPose59DSinRy) = std::sin(turn);
    h(r, kPose59DCosRy) = 1 - std::cos(turn);
    ry = next;
    cos_ry = std::cos(ry);
    sin_ry = std::sin(ry);
  }
  return h;
}

Eigen::MatrixXd pose59_from_heading_frame(const Eigen::MatrixXd& heading, double start_ry_degrees) {
  check(heading, start_ry_degrees, "pose59 from heading frame");
  Eigen::MatrixXd p = heading;
  double ry = start_ry_degrees * kDeg, sin_ry = std::sin(ry), cos_ry = std::cos(ry);
  for (Eigen::Index r = 0; r < heading.rows(); ++r) {
    const double side = heading(r, kPose59StepX), ahead = heading(r, kPose59StepZ);
    p(r, kPose59StepX) = -(side * cos_ry + ahead * sin_ry);
    p(r, kPose59StepZ) = -(-side * sin_ry + ahead * cos_ry);
    ry += std::atan2(heading(r, kPose59DSinRy), 1 - heading(r, kPose59DCosRy));
    const double sin_next = std::sin(ry), cos_next = std::cos(ry);
    p(r, kPose59DSinRy) = sin_ry - sin_next;
    p(r, kPose59DCosRy) = cos_ry - cos_next;
    sin_ry = sin_next, cos_ry = cos_next;
  }
  return p;
}

}  // namespace tclvm::mocap
