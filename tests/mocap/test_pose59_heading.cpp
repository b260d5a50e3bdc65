// The pose vector in the body's heading frame (mocap/pose59_heading.h): the same motion
// going another way gives the same rows, and the rows turn back into the protocol's vector.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include "mocap/pose59.h"
#include "mocap/pose59_heading.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::mocap;
using Catch::Matchers::Contains;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A walk along a curving course: the root advances ~1 unit per frame in the direction of
// its heading RY (TX along sin RY, TZ along cos RY, as the generated gait moves), with a
// sideways sway, while RY turns through more than half a circle; bone angles random.
Eigen::MatrixXd course(int T, double start_heading_degrees, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-60, 60), small(-1, 1);
  Eigen::MatrixXd c(T, kCmuChannels);
  double x = 5, z = -3, ry = start_heading_degrees;
  for (int t = 0; t < T; ++t) {
    for (int j = 6; j < kCmuChannels; ++j) c(t, j) = angle(rng);
    const double step = 1.0 + 0.2 * std::sin(0.3 * t), sway = 0.1 * std::sin(0.6 * t);
    x += step * std::sin(ry * kDeg) + sway * std::cos(ry * kDeg);
    z += step * std::cos(ry * kDeg) - sway * std::sin(ry * kDeg);
    ry += 4.0 + small(rng);
    c(t, 0) = x, c(t, 1) = 17 + small(rng), c(t, 2) = z;
    c(t, 3) = 5 * small(rng), c(t, 4) = ry, c(t, 5) = 5 * small(rng);
  }
  return c;
}

// The same course turned by `degrees` about the vertical and shifted: TX, TZ rotated, RY + degrees.
Eigen::MatrixXd turned(const Eigen::MatrixXd& channels, double degrees) {
  Eigen::MatrixXd c = channels;
  const double a = degrees * kDeg;
  for (Eigen::Index t = 0; t < c.rows(); ++t) {
    const double x = channels(t, 0), z = channels(t, 2);
    c(t, 0) = x * std::cos(a) + z * std::sin(a) + 40;
    c(t, 2) = -x * std::sin(a) + z * std::cos(a) - 7;
    c(t, 4) = channels(t, 4) + degrees;
  }
  return c;
}

}  // namespace

TEST_CASE("heading frame: a course turned another way gives the same rows", "[pose59][heading]") {
  const Eigen::MatrixXd c = course(60, -30, 3);
  const Eigen::MatrixXd h = pose59_to_heading_frame(channels_to_pose59(c), pose59_start(c).ry_degrees);
  for (double degrees : {73.0, -140.0, 181.0}) {
    const Eigen::MatrixXd t = turned(c, degrees);
    const Eigen::MatrixXd ht = pose59_to_heading_frame(channels_to_pose59(t), pose59_start(t).ry_degrees);
    INFO("turned by " << degrees);
    CHECK((ht - h).cwiseAbs().maxCoeff() < 1e-9);
    // ... while the protocol's own vector differs in the root's step and turn.
    CHECK((channels_to_pose59(t) - channels_to_pose59(c)).col(50).cwiseAbs().maxCoeff() > 0.1);
  }
}

TEST_CASE("heading frame: the forward step is the distance travelled, the sideways step the sway", "[pose59][heading]") {
  const Eigen::MatrixXd c = course(40, 100, 5);
  const Eigen::MatrixXd h = pose59_to_heading_frame(channels_to_pose59(c), pose59_start(c).ry_degrees);
  for (Eigen::Index r = 0; r < h.rows(); ++r) {
    const int t = static_cast<int>(r) + 1;  // row r is frame r + 1's step from frame r
    INFO("row " << r);
    CHECK(h(r, 51) == Approx(1.0 + 0.2 * std::sin(0.3 * t)).margin(1e-9));
    CHECK(h(r, 50) == Approx(0.1 * std::sin(0.6 * t)).margin(1e-9));
    // The turn of the next frame's heading (3-5 degrees), as sin and 1 - cos.
    const double turn = (c(t, 4) - c(t - 1, 4)) * kDeg;
    CHECK(h(r, 55) == Approx(std::sin(turn)).margin(1e-12));
    CHECK(h(r, 58) == Approx(1 - std::cos(turn)).margin(1e-12));
  }
  // Every other column is the protocol's.
  const Eigen::MatrixXd p = channels_to_pose59(c);
  for (int j = 0; j < kPose59Dim; ++j)
    if (j != 50 && j != 51 && j != 55 && j != 58) CHECK((h.col(j) - p.col(j)).cwiseAbs().maxCoeff() == 0);
}

TEST_CASE("heading frame: the rows turn back into the protocol's vector and the same channels", "[pose59][heading]") {
  const Eigen::MatrixXd c = course(80, 170, 7);  // the heading passes 180 and 360
  const Eigen::MatrixXd p = channels_to_pose59(c);
  const Pose59Start start = pose59_start(c);
  const Eigen::MatrixXd back = pose59_from_heading_frame(pose59_to_heading_frame(p, start.ry_degrees), start.ry_degrees);
  CHECK((back - p).cwiseAbs().maxCoeff() < 1e-12);
  // From another start heading the same rows give the same motion, turned: same step lengths.
  const Eigen::MatrixXd other = pose59_from_heading_frame(pose59_to_heading_frame(p, start.ry_degrees), 0);
  for (Eigen::Index r = 0; r < p.rows(); ++r)
    CHECK(std::hypot(other(r, 50), other(r, 51)) == Approx(std::hypot(p(r, 50), p(r, 51))).epsilon(1e-12));
  const Eigen::MatrixXd again = pose59_to_channels(back, start);
  CHECK((again.col(0) - c.col(0).tail(c.rows() - 1)).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((again.col(4) - c.col(4).tail(c.rows() - 1)).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("heading frame: a wrong shape, NaN or a non-finite start heading is refused", "[pose59][heading]") {
  const Eigen::MatrixXd p = channels_to_pose59(course(10, 0, 1));
  CHECK_THROWS_WITH(pose59_to_heading_frame(Eigen::MatrixXd::Zero(4, 58), 0), Contains("58 columns, expected 59"));
  CHECK_THROWS_WITH(pose59_from_heading_frame(Eigen::MatrixXd::Zero(4, 60), 0), Contains("60 columns, expected 59"));
  Eigen::MatrixXd bad = p;
  bad(3, 51) = std::nan("");
  CHECK_THROWS_WITH(pose59_to_heading_frame(bad, 0), Contains("NaN or Inf"));
  CHECK_THROWS_WITH(pose59_from_heading_frame(p, INFINITY), Contains("start heading is not finite"));
}
