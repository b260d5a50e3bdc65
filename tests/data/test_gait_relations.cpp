// Exact relations of the phase and contacts that trial_gait / dataset_gait extract by
// detection (captured trials, and generated ones with their ground truth withheld), which
// hold whatever the motion: phase 0 at every right heel strike and pi at every left one,
// a constant phase rate between consecutive strikes, contacts as rows of Y (frame - 1),
// and the dataset's rows offset by each trial's start.
#include <catch2/catch.hpp>

#include <cmath>

#include "data/cmu35.h"
#include "data/gait_analysis.h"
#include "data/generated.h"
#include "support/paths.h"
#include "synth/gait.h"

using namespace tclvm;

namespace {
double circular_distance(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 2 * M_PI);
  return std::min(d, 2 * M_PI - d);
}
// Phase advance from row r to r + 1, in (-pi, pi].
double advance(const std::vector<double>& p, long r) { return std::remainder(p[r + 1] - p[r], 2 * M_PI); }

void check_detected_gait(const data::Trial& trial, const mocap::Skeleton& skeleton) {
  INFO("trial " << trial.name);
  REQUIRE(trial.phase.empty());  // the detection path, not the ground truth
  REQUIRE(trial.motion.has_value());
  const data::TrialGait g = data::trial_gait(trial, skeleton);
  const long T = trial.frame_count();
  REQUIRE(static_cast<long>(g.phase.size()) == T);
  for (double p : g.phase) {
    CHECK(p >= 0);
    CHECK(p < 2 * M_PI);
  }
  // Contacts are the detected strike frames moved to rows of Y (row r is frame r + 1).
  const data::FootContacts c = data::detect_foot_contacts(skeleton, *trial.motion);
  std::vector<long> right, left;
  for (long f : c.right)
    if (f >= 1) right.push_back(f - 1);
  for (long f : c.left)
    if (f >= 1) left.push_back(f - 1);
  CHECK(g.right_contacts == right);
  CHECK(g.left_contacts == left);
  REQUIRE(!g.right_contacts.empty());
  for (long r : g.right_contacts) {
    INFO("right contact at row " << r);
    CHECK(circular_distance(g.phase[r], 0) < 1e-9);
  }
  for (long r : g.left_contacts) {
    INFO("left contact at row " << r);
    CHECK(circular_distance(g.phase[r], M_PI) < 1e-9);
  }
  // Between two consecutive strikes the phase advances at one constant rate, forwards.
  std::vector<long> all = g.right_contacts;
  all.insert(all.end(), g.left_contacts.begin(), g.left_contacts.end());
  std::sort(all.begin(), all.end());
  for (std::size_t i = 1; i < all.size(); ++i) {
    const long a = all[i - 1], b = all[i];
    if (b - a < 2) continue;
    const double rate = advance(g.phase, a);
    INFO("strikes at rows " << a << " and " << b);
    CHECK(rate > 0);
    for (long r = a + 1; r < b; ++r) CHECK(advance(g.phase, r) == Approx(rate).margin(1e-9));
  }
}

// dataset_gait places each trial's phase and contacts at its rows of the concatenation.
void check_dataset_gait(const data::Dataset& d) {
  const data::DatasetGait dg = data::dataset_gait(d);
  REQUIRE(dg.phase.size() == d.frame_count());
  REQUIRE(dg.transitions.names == std::vector<std::string>{"right_contact", "left_contact"});
  std::vector<long> right, left;
  long start = 0;
  for (const auto& t : d.trials) {
    const data::TrialGait g = data::trial_gait(t, *d.skeleton);
    for (long r = 0; r < t.frame_count(); ++r) CHECK(dg.phase[start + r] == g.phase[r]);
    for (long r : g.right_contacts) right.push_back(start + r);
    for (long r : g.left_contacts) left.push_back(start + r);
    start += t.frame_count();
  }
  CHECK(dg.transitions.rows[0] == right);
  CHECK(dg.transitions.rows[1] == left);
  for (long r : dg.transitions.rows[0]) CHECK(circular_distance(dg.phase[r], 0) < 1e-9);
  for (long r : dg.transitions.rows[1]) CHECK(circular_distance(dg.phase[r], M_PI) < 1e-9);
}
}  // namespace

TEST_CASE("generated trials with the ground truth withheld: detected phase and contacts", "[data][gait]") {
  const synth::GeneratedGait gait = synth::generate_gait();
  data::Dataset d = data::dataset_from_gait(gait);
  REQUIRE(!d.trials.empty());
  for (auto& t : d.trials) {
    const std::vector<long> true_right = t.right_contacts, true_left = t.left_contacts;
    t.phase.clear();
    t.right_contacts.clear();
    t.left_contacts.clear();
    check_detected_gait(t, gait.skeleton);
    // Rows, not frames: each detected strike is within 3 rows of a true one.
    const data::TrialGait g = data::trial_gait(t, gait.skeleton);
    for (const auto& [found, truth] : {std::pair(&g.right_contacts, &true_right), std::pair(&g.left_contacts, &true_left)})
      for (long f : *found) {
        long best = 1L << 30;
        for (long r : *truth) best = std::min(best, std::abs(f - r));
        INFO(t.name << ": detected strike at row " << f);
        CHECK(best <= 3);
      }
  }
  check_dataset_gait(d);
}

TEST_CASE("CMU trials: detected phase is 0 at every right contact and pi at every left one", "[data][gait][cmu]") {
  TCLVM_REQUIRE_SHARED_DATA(root);
  const data::Dataset d = data::load_cmu35(root / "cmu35", data::cmu35_trials(), /*keep_channels=*/true);
  REQUIRE(d.skeleton.has_value());
  REQUIRE(d.trials.size() == data::cmu35_trials().size());
  for (const auto& t : d.trials) check_detected_gait(t, *d.skeleton);
  check_dataset_gait(d);
}
