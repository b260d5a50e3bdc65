// The generated gait's variety (issue #9): several speeds per activity, cadence, stride
// and stance fraction following speed by the published relations, arm swing and trunk
// lean growing with speed, turning trials, and subjects that differ in body and style.
// That contacts and phase stay exact on all of it is checked in test_gait.cpp.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "mocap/kinematics.h"
#include "synth/gait.h"
#include "synth/gait_relations.h"
#include "synth/subject.h"
#include "util/error.h"

using namespace tclvm;

namespace {

const synth::GeneratedGait& three_subjects() {
  static const synth::GeneratedGait g = [] {
    synth::GaitOptions o;
    o.subjects = 3;
    return synth::generate_gait(o);
  }();
  return g;
}

std::vector<const synth::GaitTrial*> trials_of(const synth::GeneratedGait& g, int subject, const char* activity) {
  std::vector<const synth::GaitTrial*> out;
  for (const auto& t : g.trials)
    if (t.subject == subject && t.activity == activity) out.push_back(&t);
  return out;
}

std::vector<double> ranks(const std::vector<double>& x) {
  std::vector<size_t> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return x[a] < x[b]; });
  std::vector<double> r(x.size());
  for (size_t i = 0; i < order.size(); ++i) r[order[i]] = double(i);
  return r;
}

// Spearman's rank correlation (no ties in continuous data).
double rank_correlation(const std::vector<double>& x, const std::vector<double>& y) {
  const std::vector<double> a = ranks(x), b = ranks(y);
  const double n = double(a.size()), mean = (n - 1) / 2;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - mean) * (b[i] - mean);
    saa += (a[i] - mean) * (a[i] - mean);
    sbb += (b[i] - mean) * (b[i] - mean);
  }
  return sab / std::sqrt(saa * sbb);
}

template <class F>
std::vector<double> each(const std::vector<const synth::GaitTrial*>& ts, F f) {
  std::vector<double> v;
  for (const auto* t : ts) v.push_back(f(*t));
  return v;
}

// Range of the right upper arm's angle in the thorax's sagittal plane (degrees): the
// shoulder's flexion-extension swing as a viewer sees it, whatever the heading.
double arm_swing(const mocap::Skeleton& s, const synth::GaitTrial& t) {
  const mocap::ForwardKinematics fk(s);
  const int thorax = s.find_bone("thorax"), humerus = s.find_bone("rhumerus");
  double lo = 1e300, hi = -1e300;
  for (long k = 0; k < t.motion.frame_count(); ++k) {
    const mocap::Pose p = fk.pose(t.motion.channels.row(k).transpose());
    const Eigen::Vector3d arm = p.bone_rotation[thorax].transpose() * (p.bone_end[humerus] - p.bone_start[humerus]);
    const double angle = std::atan2(arm.z(), -arm.y()) * 180 / M_PI;
    lo = std::min(lo, angle);
    hi = std::max(hi, angle);
  }
  return hi - lo;
}

double leg_metres(const mocap::Skeleton& s) {
  return (s.bones[s.find_bone("lfemur")].length + s.bones[s.find_bone("ltibia")].length) * synth::kMetresPerUnit;
}

// Mean angle of the thorax's axis from the vertical (degrees).
double trunk_lean(const mocap::Skeleton& s, const synth::GaitTrial& t) {
  const mocap::ForwardKinematics fk(s);
  const int thorax = s.find_bone("thorax");
  double sum = 0;
  for (long k = 0; k < t.motion.frame_count(); ++k) {
    const mocap::Pose p = fk.pose(t.motion.channels.row(k).transpose());
    sum += std::acos(std::clamp((p.bone_rotation[thorax] * Eigen::Vector3d::UnitY()).y(), -1.0, 1.0));
  }
  return sum / double(t.motion.frame_count()) * 180 / M_PI;
}

}  // namespace

TEST_CASE("the published speed relations hold in gait_relations", "[synth][variety]") {
  // Walk ratio: step length / step rate is the same at every speed (Sekiya & Nagasaki).
  for (double v : {0.9, 1.2, 1.5}) {
    const synth::StrideTiming t = synth::walk_timing(v, 1.75, 1.0);
    CHECK(t.cadence_hz * t.stride_metres == Approx(v));
    const double step_length = t.stride_metres / 2, steps_per_minute = 120 * t.cadence_hz;
    CHECK(step_length / steps_per_minute == Approx(0.0038 * 1.75));
  }
  // A comfortable 1.3 m/s walk of a 1.75 m adult: about 108 steps/min, 0.72 m steps.
  const synth::StrideTiming comfortable = synth::walk_timing(1.3, 1.75, 1.0);
  CHECK(comfortable.cadence_hz * 120 == Approx(108.3).margin(0.5));
  CHECK(comfortable.stride_metres / 2 == Approx(0.72).margin(0.01));
  // A taller walker takes longer, slower steps at the same speed.
  CHECK(synth::walk_timing(1.3, 1.9, 1.0).cadence_hz < synth::walk_timing(1.3, 1.6, 1.0).cadence_hz);
  // Runs: 1.37 Hz at 3.5 m/s for the reference leg, +4 % per m/s, lower for longer legs.
  CHECK(synth::run_timing(3.5, 0.86, 1.0).cadence_hz == Approx(1.37));
  CHECK(synth::run_timing(4.5, 0.86, 1.0).cadence_hz / synth::run_timing(3.5, 0.86, 1.0).cadence_hz ==
        Approx(1.04).margin(0.005));
  CHECK(synth::run_timing(3.0, 0.95, 1.0).cadence_hz < synth::run_timing(3.0, 0.80, 1.0).cadence_hz);
  // Orendurff et al. 2004: vertical excursion 2.7 cm at 0.7 m/s, 4.8 cm at 1.6 m/s;
  // lateral 7.0 and 3.9 cm.
  CHECK(synth::walk_vertical_excursion(0.7, 1.75) == Approx(0.027).margin(0.001));
  CHECK(synth::walk_vertical_excursion(1.6, 1.75) == Approx(0.048).margin(0.001));
  CHECK(synth::walk_lateral_excursion(0.7, 1.75) == Approx(0.070).margin(0.001));
  CHECK(synth::walk_lateral_excursion(1.6, 1.75) == Approx(0.039).margin(0.001));
  for (bool run : {false, true}) {
    const double slow = run ? 2.5 : 1.0, fast = run ? 3.2 : 1.6;
    CHECK(synth::arm_swing_amplitude(run, fast) > synth::arm_swing_amplitude(run, slow));
    CHECK(synth::trunk_lean(run, fast) > synth::trunk_lean(run, slow));
    CHECK(synth::pelvic_rotation(run, fast) > synth::pelvic_rotation(run, slow));
  }
}

TEST_CASE("every subject walks and runs at several speeds, spread over the ranges", "[synth][variety]") {
  const auto& g = three_subjects();
  REQUIRE(g.subjects.size() == 3);
  REQUIRE(g.trials.size() == 36);
  for (int k = 0; k < 3; ++k) {
    INFO("subject " << g.subjects[k].subject.name);
    const auto walks = trials_of(g, k, "walk"), runs = trials_of(g, k, "run");
    REQUIRE(walks.size() == 8);
    REQUIRE(runs.size() == 4);
    const auto walk_speed = each(walks, [](const auto& t) { return t.speed_mps; });
    const auto run_speed = each(runs, [](const auto& t) { return t.speed_mps; });
    // The ranges at the subject's Froude number: a shorter leg, slower speeds.
    const double leg = leg_metres(g.subjects[k].skeleton);
    const synth::SpeedRange walk = synth::speed_range(false, leg), run = synth::speed_range(true, leg);
    CHECK(walk.max / synth::kWalkSpeedMax == Approx(std::sqrt(leg / 0.86)));
    CHECK(run.min / synth::kRunSpeedMin == Approx(std::sqrt(leg / 0.86)));
    for (double v : walk_speed) CHECK((v >= walk.min && v <= walk.max));
    for (double v : run_speed) CHECK((v >= run.min && v <= run.max));
    // One speed per stratum: the seven spread walks cover most of the range.
    const auto [wmin, wmax] = std::minmax_element(walk_speed.begin(), walk_speed.end() - 1);
    CHECK(*wmax - *wmin > 0.6 * (walk.max - walk.min));
    const auto [rmin, rmax] = std::minmax_element(run_speed.begin(), run_speed.end());
    CHECK(*rmax - *rmin > 0.4 * (run.max - run.min));
    // The last walk (the protocol's test trial) is at the subject's comfortable speed.
    CHECK(walk_speed.back() == Approx(g.subjects[k].subject.style.preferred_walk_speed).epsilon(1e-9));
  }
}

TEST_CASE("cadence and stride grow with speed and stance shortens, as in the published relations", "[synth][variety]") {
  const auto& g = three_subjects();
  for (int k = 0; k < 3; ++k) {
    INFO("subject " << g.subjects[k].subject.name);
    const auto walks = trials_of(g, k, "walk"), runs = trials_of(g, k, "run");
    const auto speed = each(walks, [](const auto& t) { return t.speed_mps; });
    CHECK(rank_correlation(speed, each(walks, [](const auto& t) { return t.cadence_hz; })) > 0.8);
    CHECK(rank_correlation(speed, each(walks, [](const auto& t) { return t.stride_metres; })) > 0.8);
    CHECK(rank_correlation(speed, each(walks, [](const auto& t) { return t.duty_factor; })) < -0.8);
    const auto run_speed = each(runs, [](const auto& t) { return t.speed_mps; });
    CHECK(rank_correlation(run_speed, each(runs, [](const auto& t) { return t.stride_metres; })) > 0.7);
    // Runs: quicker and longer strides than any walk, and a flight phase (duty < 0.5).
    for (const auto* r : runs) {
      for (const auto* w : walks) {
        CHECK(r->cadence_hz > w->cadence_hz);
        CHECK(r->stride_metres > w->stride_metres);
      }
      CHECK(r->duty_factor < 0.45);
    }
    for (const auto* w : walks) CHECK(w->duty_factor > 0.55);
  }
}

TEST_CASE("arm swing grows with speed and runs lean further forward than walks (forward kinematics)", "[synth][variety]") {
  const auto& g = three_subjects();
  for (int k = 0; k < 3; ++k) {
    INFO("subject " << g.subjects[k].subject.name);
    const auto& s = g.subjects[k].skeleton;
    const auto walks = trials_of(g, k, "walk"), runs = trials_of(g, k, "run");
    const auto speed = each(walks, [](const auto& t) { return t.speed_mps; });
    const auto swing = each(walks, [&](const auto& t) { return arm_swing(s, t); });
    CHECK(rank_correlation(speed, swing) > 0.7);
    double walk_lean = 0, run_lean = 0;
    for (const auto* w : walks) walk_lean = std::max(walk_lean, trunk_lean(s, *w));
    run_lean = 1e300;
    for (const auto* r : runs) run_lean = std::min(run_lean, trunk_lean(s, *r));
    CHECK(run_lean > walk_lean);
    // Every run swings the arms further than the slowest walk.
    const double slowest_walk_swing = swing[std::min_element(speed.begin(), speed.end()) - speed.begin()];
    for (const auto* r : runs) CHECK(arm_swing(s, *r) > slowest_walk_swing);
  }
}

TEST_CASE("turning trials bend by their curvature, and turning off leaves none", "[synth][variety]") {
  const auto& g = three_subjects();
  int left = 0, right = 0;
  for (const auto& t : g.trials) {
    INFO(t.name << " curvature " << t.turn_curvature);
    if (t.turn_curvature == 0) continue;
    (t.turn_curvature > 0 ? left : right)++;
    CHECK(std::abs(t.turn_curvature) <= 1.0 / 7);
    // The pelvis's travel over the first and over the last whole cycle: their directions
    // differ by the curvature times the distance between the windows' middles.
    const auto& X = t.motion.channels;
    const long T = X.rows(), N = std::lround(t.motion.frames_per_second / t.cadence_hz);
    REQUIRE(T > N + 1);
    const Eigen::Vector3d d0(X(N, 0) - X(0, 0), 0, X(N, 2) - X(0, 2));
    const Eigen::Vector3d d1(X(T - 1, 0) - X(T - 1 - N, 0), 0, X(T - 1, 2) - X(T - 1 - N, 2));
    const double turned = std::atan2(d0.cross(d1).y(), d0.dot(d1));
    const double expected = t.turn_curvature * t.speed_mps * double(T - 1 - N) / t.motion.frames_per_second;
    CHECK(turned == Approx(expected).margin(0.02 + 0.1 * std::abs(expected)));
  }
  CHECK(left >= 3);
  CHECK(right >= 3);
  synth::GaitOptions straight;
  straight.subjects = 2;
  straight.turning = false;
  for (const auto& t : synth::generate_gait(straight).trials) CHECK(t.turn_curvature == 0);
}

TEST_CASE("generated subjects differ in body proportions and style, and keep their trials", "[synth][variety]") {
  const auto& g = three_subjects();
  auto length = [](const mocap::Skeleton& s, const char* bone) { return s.bones[s.find_bone(bone)].length * synth::kMetresPerUnit; };
  // Subject 1 has the reference body; the others their own.
  CHECK(g.subjects[0].subject.body.stature_metres == synth::kReferenceStatureMetres);
  CHECK(length(g.subjects[0].skeleton, "lfemur") == Approx(synth::kThighMetres));
  CHECK(g.skeleton.name == g.subjects[0].skeleton.name);
  for (int a = 0; a < 3; ++a) {
    const auto& A = g.subjects[a];
    CHECK((A.subject.body.stature_metres >= 1.58 && A.subject.body.stature_metres <= 1.90));
    CHECK(A.skeleton.channel_names() == g.skeleton.channel_names());  // one topology
    for (int b = a + 1; b < 3; ++b) {
      const auto& B = g.subjects[b];
      INFO(A.subject.name << " vs " << B.subject.name);
      CHECK(A.skeleton.name != B.skeleton.name);
      CHECK(std::abs(length(A.skeleton, "ltibia") / length(B.skeleton, "ltibia") - 1) > 0.005);
      CHECK(std::abs(length(A.skeleton, "lhumerus") / length(B.skeleton, "lhumerus") - 1) > 0.005);
      CHECK(A.subject.style.arm_swing_gain != B.subject.style.arm_swing_gain);
      CHECK(A.subject.style.preferred_walk_speed != B.subject.style.preferred_walk_speed);
    }
  }
  // Names and indices; a subject's trials do not depend on how many subjects are drawn.
  CHECK(g.trials[0].name == "gen_s1_01");
  CHECK(g.trials[12].name == "gen_s2_01");
  CHECK(g.trials[35].name == "gen_s3_12");
  synth::GaitOptions two;
  two.subjects = 2;
  const synth::GeneratedGait g2 = synth::generate_gait(two);
  REQUIRE(g2.trials.size() == 24);
  for (size_t n = 0; n < g2.trials.size(); ++n) {
    CHECK(g2.trials[n].subject == g.trials[n].subject);
    CHECK(g2.trials[n].motion.channels == g.trials[n].motion.channels);
  }
  // Subject 1 alone is the embedded default's subject.
  const synth::GeneratedGait one = synth::generate_gait();
  CHECK(one.trials[0].name == "gen_01");
  CHECK(one.trials[0].motion.channels == g.trials[0].motion.channels);
  // Same speed, different subjects: different joint angles.
  CHECK((g.trials[7].motion.channels.row(0) - g.trials[19].motion.channels.row(0)).cwiseAbs().maxCoeff() > 1.0);

  synth::GaitOptions bad;
  bad.subjects = 0;
  CHECK_THROWS_WITH(synth::generate_gait(bad), Catch::Contains("subjects must be in 1..20, got 0"));
  synth::BodyProportions giant;
  giant.stature_metres = 3;
  CHECK_THROWS_WITH(synth::cmu_topology_skeleton(giant), Catch::Contains("stature_metres must be in [1, 2.5], got 3"));
}
