// The 59-dim pose vector of the missing-data protocol and its inverse.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "mocap/motion.h"
#include "mocap/pose59.h"
#include "mocap/skeleton.h"
#include "support/paths.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::mocap;
using Catch::Matchers::Contains;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A random walk-like sequence: bone angles in (-85, 85), root translation drifting,
// heading RY turning through more than a full circle (to exercise the unwrapping).
Eigen::MatrixXd synthetic_channels(int T, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-85, 85), small(-1, 1);
  Eigen::MatrixXd c(T, kCmuChannels);
  for (int t = 0; t < T; ++t) {
    for (int j = 6; j < kCmuChannels; ++j) c(t, j) = angle(rng);
    c(t, 0) = 3.0 * t + small(rng);
    c(t, 1) = 17 + small(rng);
    c(t, 2) = -2.0 * t + small(rng);
    c(t, 3) = 10 * small(rng);
    c(t, 4) = -170 + 37.0 * t + small(rng);  // passes 180 and 540
    c(t, 5) = 10 * small(rng);
  }
  return c;
}

int one_based_column(const std::string& name) {
  const auto names = pose59_column_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i) + 1;
  return -1;
}

}  // namespace

TEST_CASE("pose59: angle columns are the protocol's 1-based channel ranges", "[pose59]") {
  std::vector<int> want;
  for (auto [lo, hi] : {std::pair{7, 38}, {41, 47}, {49, 50}, {53, 59}, {61, 62}})
    for (int c = lo; c <= hi; ++c) want.push_back(c - 1);
  const auto& got = pose59_angle_channels();
  CHECK(std::vector<int>(got.begin(), got.end()) == want);
  const auto names = pose59_column_names();
  REQUIRE(names.size() == 59);
  // The missing-data sets: right leg 8-14, upper body 21-50 (1-based).
  CHECK(one_based_column("rfemur.rx") == 8);
  CHECK(one_based_column("rtoes.rx") == 14);
  CHECK(one_based_column("thorax.rx") == 21);
  CHECK(one_based_column("rthumb.rz") == 50);
  CHECK(one_based_column("root.dtx") == 51);
  CHECK(one_based_column("root.dcos_ry") == 59);
  for (const char* dropped : {"lclavicle.ry", "lfingers.rx", "rclavicle.rz", "rfingers.rx"})
    CHECK(one_based_column(dropped) == -1);
}

TEST_CASE("pose59: each column follows the protocol's formula", "[pose59]") {
  const Eigen::MatrixXd c = synthetic_channels(4, 1);
  const Eigen::MatrixXd p = channels_to_pose59(c);
  REQUIRE(p.rows() == 3);
  REQUIRE(p.cols() == 59);
  for (int t = 1; t < 4; ++t) {
    const int r = t - 1;
    CHECK(p(r, 0) == std::asin(std::sin(c(t, 6) * kDeg)));    // lfemur.rx, channel 7
    CHECK(p(r, 38) == std::asin(std::sin(c(t, 46) * kDeg)));  // channel 47 (lhand.rz)
    CHECK(p(r, 39) == std::asin(std::sin(c(t, 48) * kDeg)));  // channel 49 (lthumb.rx)
    CHECK(p(r, 49) == std::asin(std::sin(c(t, 61) * kDeg)));  // channel 62
    CHECK(p(r, 50) == c(t - 1, 0) - c(t, 0));
    CHECK(p(r, 51) == c(t - 1, 2) - c(t, 2));
    CHECK(p(r, 52) == c(t, 1));
    CHECK(p(r, 53) == std::sin(c(t, 3) * kDeg));
    CHECK(p(r, 54) == std::sin(c(t, 5) * kDeg));
    CHECK(p(r, 55) == std::sin(c(t - 1, 4) * kDeg) - std::sin(c(t, 4) * kDeg));
    CHECK(p(r, 56) == std::cos(c(t, 3) * kDeg));
    CHECK(p(r, 57) == std::cos(c(t, 5) * kDeg));
    CHECK(p(r, 58) == std::cos(c(t - 1, 4) * kDeg) - std::cos(c(t, 4) * kDeg));
  }
  // An angle beyond 90 degrees folds: asin(sin(100 deg)) = 80 deg.
  Eigen::MatrixXd f = c;
  f(1, 6) = 100;
  CHECK(channels_to_pose59(f)(0, 0) == Approx(80 * kDeg).epsilon(1e-14));
}

TEST_CASE("pose59: inverse reproduces frames 2..T of a synthetic sequence", "[pose59]") {
  const Eigen::MatrixXd c = synthetic_channels(40, 2);
  Eigen::RowVectorXd defaults = Eigen::RowVectorXd::Constant(kCmuChannels, -99);
  for (int d : pose59_dropped_channels()) defaults(d) = 0.5 * d;
  const Eigen::MatrixXd back = pose59_to_channels(channels_to_pose59(c), pose59_start(c), defaults);
  REQUIRE(back.rows() == 39);
  REQUIRE(back.cols() == 62);
  const Eigen::MatrixXd want = c.bottomRows(39);
  for (int j = 0; j < kCmuChannels; ++j) {
    INFO("channel " << j + 1);
    const bool dropped = std::find(pose59_dropped_channels().begin(), pose59_dropped_channels().end(), j) !=
                         pose59_dropped_channels().end();
    if (dropped) {
      CHECK((back.col(j).array() == 0.5 * j).all());
    } else {
      CHECK((back.col(j) - want.col(j)).cwiseAbs().maxCoeff() < 1e-9);
    }
  }
  // Heading went past 180 and 540 degrees and still came back on its own branch.
  CHECK(back(38, 4) > 540);
  // Without defaults the dropped channels are zero.
  const Eigen::MatrixXd zero = pose59_to_channels(channels_to_pose59(c), pose59_start(c));
  for (int d : pose59_dropped_channels()) CHECK(zero.col(d).isZero(0));
}

TEST_CASE("pose59: bad shapes are errors naming the shape", "[pose59]") {
  CHECK_THROWS_WITH(channels_to_pose59(Eigen::MatrixXd::Zero(5, 61)), Contains("62 channels") && Contains("5 x 61"));
  CHECK_THROWS_WITH(channels_to_pose59(Eigen::MatrixXd::Zero(1, 62)), Contains("at least 2 frames"));
  CHECK_THROWS_WITH(pose59_to_channels(Eigen::MatrixXd::Zero(3, 58), {}), Contains("59 columns") && Contains("3 x 58"));
  // A NaN start made every root channel NaN without a word.
  CHECK_THROWS_WITH(pose59_to_channels(Eigen::MatrixXd::Zero(3, 59), {0, std::nan(""), 0}), Contains("must be finite"));
  CHECK_THROWS_WITH(pose59_to_channels(Eigen::MatrixXd::Zero(3, 59), {0, 0, INFINITY}), Contains("must be finite"));
  CHECK_THROWS_WITH(pose59_to_channels(Eigen::MatrixXd::Zero(3, 59), {}, Eigen::RowVectorXd::Zero(5)),
                    Contains("62 values"));
}

TEST_CASE("pose59: layout check accepts CMU-35 and names the first difference", "[pose59]") {
  const Skeleton tiny = read_asf(test::fixtures_dir() / "small" / "tiny.asf");
  CHECK_THROWS_WITH(check_pose59_layout(tiny), Contains("tiny.asf") && Contains("62 channels") && Contains("got 11"));
}

TEST_CASE("pose59: CMU-35 channels -> pose59 -> channels", "[pose59][shared-data]") {
  TCLVM_REQUIRE_SHARED_DATA(data);
  const Skeleton s = read_asf(data / "cmu35" / "35.asf");
  REQUIRE_NOTHROW(check_pose59_layout(s));
  for (const char* file : {"35_01.amc", "30fps/35_29.amc", "30fps/35_26.amc"}) {
    INFO(file);
    const Motion m = read_amc(data / "cmu35" / file, s);
    const Eigen::MatrixXd p = channels_to_pose59(m.channels);
    REQUIRE(p.rows() == m.frame_count() - 1);
    const Eigen::MatrixXd back = pose59_to_channels(p, pose59_start(m.channels), m.channels.row(0));
    const Eigen::MatrixXd want = m.channels.bottomRows(p.rows());
    const auto& dropped = pose59_dropped_channels();
    long compared = 0;
    for (long t = 0; t < want.rows(); ++t) {
      for (int j = 0; j < kCmuChannels; ++j) {
        if (std::find(dropped.begin(), dropped.end(), j) != dropped.end()) {
          CHECK(back(t, j) == m.channels(0, j));  // filled from the given defaults
        } else if (std::abs(want(t, j)) < 90 || j < 6) {
          ++compared;
          if (std::abs(back(t, j) - want(t, j)) >= 1e-9) {
            FAIL_CHECK("frame " << t + 2 << " channel " << s.channel_names()[j] << ": " << back(t, j) << " vs " << want(t, j));
          }
        } else {
          // Outside (-90, 90) the protocol's asin(sin) folds the angle.
          CHECK(back(t, j) == Approx(std::asin(std::sin(want(t, j) * kDeg)) / kDeg).margin(1e-9));
        }
      }
    }
    CHECK(compared > 50 * want.rows());
    if (std::string(file) == "30fps/35_29.amc") {
      CHECK(p.rows() == 124);  // the protocol's test sequence: 124 x 59
    }
  }
}
