// Phase extraction and transition-point detection: against the ground truth of the
// generated gait, and on real CMU walks.
#include <catch2/catch.hpp>

#include <cmath>

#include "data/cmu35.h"
#include "data/gait_analysis.h"
#include "data/generated.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"
#include "support/paths.h"
#include "synth/gait.h"
#include "util/error.h"

using namespace tclvm;

namespace {
double circular_error(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 2 * M_PI);
  return std::min(d, 2 * M_PI - d);
}
// Each detected strike lies within `tol` frames of a true one, and every true strike away
// from the clip's edges (where the swing before it is cut off) is found.
void check_strikes(const std::vector<long>& found, const std::vector<long>& truth, long T, long tol) {
  for (long f : found) {
    long best = 1 << 30;
    for (long t : truth) best = std::min(best, std::abs(f - t));
    INFO("detected strike at " << f);
    CHECK(best <= tol);
  }
  for (long t : truth) {
    if (t <= 2 * tol || t >= T - 1 - 2 * tol) continue;
    long best = 1 << 30;
    for (long f : found) best = std::min(best, std::abs(f - t));
    INFO("true strike at " << t);
    CHECK(best <= tol);
  }
}
}  // namespace

TEST_CASE("foot contacts and phase are recovered from the generated gait", "[data][gait]") {
  const synth::GeneratedGait gait = synth::generate_gait();
  REQUIRE(!gait.trials.empty());
  for (const auto& trial : gait.trials) {
    INFO(trial.name << " (" << trial.activity << ")");
    const long T = trial.motion.frame_count();
    const data::FootContacts c = data::detect_foot_contacts(gait.skeleton, trial.motion);
    check_strikes(c.right, trial.right_contacts, T, 3);
    check_strikes(c.left, trial.left_contacts, T, 3);
    const std::vector<double> phase = data::phase_from_contacts(T, c);
    // Strikes within 3 frames of the truth: a step of ~15 frames gives ~0.6 rad at worst.
    double worst = 0, mean = 0;
    for (long t = 0; t < T; ++t) {
      const double e = circular_error(phase[t], trial.phase[t]);
      worst = std::max(worst, e);
      mean += e / T;
    }
    CHECK(mean < 0.25);
    CHECK(worst < 0.7);
  }
}

TEST_CASE("phase interpolates between contacts and extrapolates at the ends", "[data][gait]") {
  data::FootContacts c{{10, 30}, {20}};
  const auto p = data::phase_from_contacts(41, c);
  CHECK(p[10] == Approx(0.0).margin(1e-12));
  CHECK(p[15] == Approx(M_PI / 2));
  CHECK(p[20] == Approx(M_PI));
  CHECK(p[25] == Approx(1.5 * M_PI));
  CHECK(p[0] == Approx(M_PI));        // 10 frames before the first strike, pi/10 per frame
  CHECK(p[40] == Approx(M_PI));
  CHECK_THROWS_WITH(data::phase_from_contacts(10, {{}, {3, 6}}), Catch::Contains("right heel strike"));
}

TEST_CASE("CMU walks: strikes alternate at a walking cadence", "[data][gait][cmu]") {
  TCLVM_REQUIRE_SHARED_DATA(root);
  const auto dir = root / "cmu35";
  const mocap::Skeleton sk = mocap::read_asf(dir / "35.asf");
  for (const char* trial : {"35_01", "35_05", "35_12"}) {
    mocap::Motion m = mocap::read_amc(dir / "30fps" / (std::string(trial) + ".amc"), sk);
    m.frames_per_second = 30;
    const auto c = data::detect_foot_contacts(sk, m);
    INFO(trial << ": " << c.right.size() << " right, " << c.left.size() << " left strikes");
    REQUIRE(c.right.size() >= 1);
    REQUIRE(c.right.size() + c.left.size() >= 3);
    // Stride (same foot) about 1.0-1.3 s in these walks: 25-45 frames at 30 fps.
    for (std::size_t i = 1; i < c.right.size(); ++i) {
      CHECK(c.right[i] - c.right[i - 1] >= 25);
      CHECK(c.right[i] - c.right[i - 1] <= 45);
    }
    // Between two right strikes there is exactly one left strike.
    for (std::size_t i = 1; i < c.right.size(); ++i) {
      int lefts = 0;
      for (long l : c.left) lefts += l > c.right[i - 1] && l < c.right[i];
      CHECK(lefts == 1);
    }
  }
}
