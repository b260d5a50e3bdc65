#include "mocap/pose59_heading.h"

#include <cmath>
#include <numbers>
#include <string>

#include "mocap/pose59.h"
#include "util/error.h"

namespace tclvm::mocap {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kStepX = 50, kStepZ = 51, kSinRy = 55, kCosRy = 58;

void check(const Eigen::MatrixXd& m, const char* who) {
  if (m.cols() != kPose59Dim)
    throw Error(std::string(who) + ": " + std::to_string(m.cols()) + " columns, expected " +
                std::to_string(kPose59Dim));
  if (!m.allFinite()) throw Error(std::string(who) + ": the poses contain NaN or Inf");
}
}  // namespace

Eigen::MatrixXd pose59_to_heading_frame(const Eigen::MatrixXd& pose, double start_ry_degrees) {
  check(pose, "pose59 to heading frame");
  if (!std::isfinite(start_ry_degrees)) throw Error("pose59 to heading frame: the start heading is not finite");
  Eigen::MatrixXd h = pose;
  // The absolute heading integrated as pose59_to_channels does, from its sin and cos.
  double ry = start_ry_degrees * kDeg, sin_ry = std::sin(ry), cos_ry = std::cos(ry);
  for (Eigen::Index r = 0; r < pose.rows(); ++r) {
    const double dx = pose(r, kStepX), dz = pose(r, kStepZ);
    h(r, kStepX) = -(dx * cos_ry - dz * std::sin(ry));
    h(r, kStepZ) = -(dx * std::sin(ry) + dz * cos_ry);
    sin_ry -= pose(r, kSinRy);
    cos_ry -= pose(r, kCosRy);
    const double next = std::atan2(sin_ry, cos_ry);
    const double turn = next - ry;
    h(r, kSinRy) = std::sin(turn);
    h(r, kCosRy) = 1 - std::cos(turn);
    ry = next;
    cos_ry = std::cos(ry);
    sin_ry = std::sin(ry);
  }
  return h;
}

Eigen::MatrixXd pose59_from_heading_frame(const Eigen::MatrixXd& heading, double start_ry_degrees) {
  check(heading, "pose59 from heading frame");
  if (!std::isfinite(start_ry_degrees)) throw Error("pose59 from heading frame: the start heading is not finite");
  Eigen::MatrixXd p = heading;
  double ry = start_ry_degrees * kDeg;
  for (Eigen::Index r = 0; r < heading.rows(); ++r) {
    const double side = heading(r, kStepX), ahead = heading(r, kStepZ);
    p(r, kStepX) = -(side * std::cos(ry) + ahead * std::sin(ry));
    p(r, kStepZ) = -(-side * std::sin(ry) + ahead * std::cos(ry));
    const double next = ry + std::atan2(heading(r, kSinRy), 1 - heading(r, kCosRy));
    p(r, kSinRy) = std::sin(ry) - std::sin(next);
    p(r, kCosRy) = std::cos(ry) - std::cos(next);
    ry = next;
  }
  return p;
}

}  // namespace tclvm::mocap
