// Gait measures per window (forward kinematics of the 59-dim poses), their profiles and
// the window classification: against the ground truth of the generated gait (speed,
// cadence, which frames have both feet off the ground), on a motion with frozen legs, on
// CMU when the shared data is there, and on bad input.
#include <catch2/catch.hpp>

#include <cmath>

#include "data/cmu35.h"
#include "data/gait_measures.h"
#include "data/generated.h"
#include "support/paths.h"
#include "synth/gait.h"
#include "util/error.h"

using namespace tclvm;
using Catch::Contains;

namespace {
synth::GeneratedGait gait() {
  synth::GaitOptions g;
  g.walk_trials = 3;
  g.run_trials = 3;
  return synth::generate_gait(g);
}

double mean_of(const std::vector<data::GaitWindow>& w, double data::GaitWindow::*field) {
  double s = 0;
  for (const auto& x : w) s += x.*field;
  return s / double(w.size());
}
}  // namespace

TEST_CASE("gait measures match the generated gait's speed, cadence and flight", "[data][gait-measures]") {
  const auto g = gait();
  const data::Dataset d = data::dataset_from_gait(g);
  std::vector<data::GaitWindow> all;
  std::vector<std::string> labels;
  for (std::size_t i = 0; i < d.trials.size(); ++i) {
    const auto& t = d.trials[i];
    const auto& truth = g.trials[i];
    INFO(t.name << " " << t.activity);
    const auto w = data::gait_windows(t.Y, *d.skeleton);
    REQUIRE(!w.empty());
    CHECK(w[0].first == 0);
    CHECK(w[0].frames == 30);
    const double speed = truth.stride_metres * truth.cadence_hz * 3.6;
    CHECK(mean_of(w, &data::GaitWindow::speed_kmh) == Approx(speed).epsilon(0.08));
    CHECK(mean_of(w, &data::GaitWindow::stride_hz) == Approx(truth.cadence_hz).epsilon(0.12));
    CHECK(mean_of(w, &data::GaitWindow::stride_m) == Approx(truth.stride_metres).epsilon(0.15));
    // The true flight fraction: frames (rows of Y are frames 1..) with neither foot in stance.
    long flight = 0, frames = 0;
    for (std::size_t f = 1; f < truth.right_stance.size() && frames < long(w.size()) * 30; ++f, ++frames)
      flight += !truth.right_stance[f] && !truth.left_stance[f];
    const double measured = mean_of(w, &data::GaitWindow::flight_fraction);
    // Within a quarter of the frames of the truth (a foot counts as off the ground 3.5 cm up
    // from the local ground level, the generator's stance ends at toe-off): enough to tell a
    // flight phase, which is what the classification uses it for.
    const double truth_flight = double(flight) / double(frames);
    INFO("flight measured " << measured << ", true " << truth_flight);
    CHECK(std::abs(measured - truth_flight) < 0.25);
    if (t.activity == "walk") CHECK(measured < 0.1);
    else CHECK(measured >= 0.1);
    CHECK(mean_of(w, &data::GaitWindow::knee_range_deg) > 35);
    for (const auto& x : w) all.push_back(x), labels.push_back(t.activity);
  }
  const auto profiles = data::gait_profiles(all, labels);
  REQUIRE(profiles.size() == 2);
  const auto& walk = data::gait_profile(profiles, "walk");
  const auto& run = data::gait_profile(profiles, "run");
  CHECK(run.mean.speed_kmh > 1.8 * walk.mean.speed_kmh);
  CHECK(run.mean.stride_hz > walk.mean.stride_hz);
  CHECK(walk.windows + run.windows == long(all.size()));
  // Every training window is classified as its own activity.
  for (std::size_t i = 0; i < all.size(); ++i) CHECK(data::classify_gait(all[i], profiles) == labels[i]);
  CHECK_THROWS_WITH(data::gait_profile(profiles, "jog"), Contains("have: walk, run"));
  CHECK_THROWS_WITH(data::gait_profiles(all, {"walk"}), Contains("1 labels"));
}

TEST_CASE("gait measures see legs that do not move", "[data][gait-measures]") {
  const data::Dataset d = data::dataset_from_gait(gait());
  // Every row the first walk's first pose, the root gliding on: speed, but no stride.
  Eigen::MatrixXd frozen = d.trials[0].Y.topRows(60);
  for (Eigen::Index r = 1; r < frozen.rows(); ++r) frozen.row(r) = frozen.row(0);
  const auto w = data::gait_windows(frozen, *d.skeleton);
  REQUIRE(w.size() == 2);
  for (const auto& x : w) {
    CHECK(x.knee_range_deg < 1e-6);
    CHECK(x.stride_hz == 0);
    CHECK(x.stride_m == 0);
    CHECK(x.speed_kmh > 0.5);
    CHECK(x.flight_fraction == 0);
  }
}

TEST_CASE("gait measures on CMU walks and runs tell them apart", "[data][gait-measures][shared-data]") {
  TCLVM_REQUIRE_SHARED_DATA(data);
  const auto dir = data / "cmu35";
  data::Dataset d = data::load_cmu35(dir, {1, 2, 17, 18}, true);
  const auto skel = data::read_cmu35_skeleton(dir);
  for (const auto& t : d.trials) {
    INFO(t.name);
    const auto w = data::gait_windows(t.Y, skel);
    const double speed = mean_of(w, &data::GaitWindow::speed_kmh), flight = mean_of(w, &data::GaitWindow::flight_fraction);
    if (t.activity == "walk") {
      CHECK(speed > 3.5);
      CHECK(speed < 6);
      CHECK(flight < 0.1);
    } else {
      CHECK(speed > 9);
      CHECK(flight >= 0.1);
    }
  }
}

TEST_CASE("gait measures reject bad input naming it", "[data][gait-measures]") {
  const data::Dataset d = data::dataset_from_gait(gait());
  const Eigen::MatrixXd& Y = d.trials[0].Y;
  CHECK_THROWS_WITH(data::gait_windows(Y.topRows(10), *d.skeleton), Contains("fewer than one window of 30"));
  CHECK_THROWS_WITH(data::gait_windows(Y.leftCols(50), *d.skeleton), Contains("50 columns, expected 59"));
  Eigen::MatrixXd bad = Y;
  bad(3, 4) = std::nan("");
  CHECK_THROWS_WITH(data::gait_windows(bad, *d.skeleton), Contains("NaN"));
  data::GaitMeasureOptions o;
  o.window = 1;
  CHECK_THROWS_WITH(data::gait_windows(Y, *d.skeleton, o), Contains("need >= 2"));
  mocap::Skeleton s = *d.skeleton;
  for (auto& b : s.bones)
    if (b.name == "rtoes") b.name = "rtoe_renamed";
  CHECK_THROWS_WITH(data::gait_windows(Y, s, {}), Contains("no bone 'rtoes'"));
}
