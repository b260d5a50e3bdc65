// The generated gait: CMU topology, determinism, and that its phase and contacts are true
// in its own forward kinematics (feet on the ground, no sliding, no penetration).
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <numbers>
#include <set>

#include "mocap/bvh.h"
#include "mocap/kinematics.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"
#include "support/paths.h"
#include "support/time_limits.h"
#include "synth/gait.h"
#include "util/error.h"

using namespace tclvm;
using synth::Side;

namespace {

constexpr double kMm = 0.001 / synth::kMetresPerUnit;  // one millimetre in ASF units

// Three subjects (three bodies, styles, speed sets), about half the trials turning.
const synth::GeneratedGait& exact_gait() {  // without jitter: contacts hold exactly
  static const synth::GeneratedGait g = [] {
    synth::GaitOptions o;
    o.subjects = 3;
    o.noise_degrees = 0;
    return synth::generate_gait(o);
  }();
  return g;
}

const synth::GeneratedGait& three_subjects() {  // with the default jitter
  static const synth::GeneratedGait g = [] {
    synth::GaitOptions o;
    o.subjects = 3;
    return synth::generate_gait(o);
  }();
  return g;
}

const synth::GeneratedGait& default_gait() {
  static const synth::GeneratedGait g = synth::generate_gait();
  return g;
}

}  // namespace

TEST_CASE("the generated skeleton has the CMU subject-35 topology", "[synth]") {
  const mocap::Skeleton s = synth::cmu_topology_skeleton();
  REQUIRE(s.bones.size() == 30);
  int with_dofs = 0;
  for (const auto& b : s.bones) with_dofs += b.dofs.empty() ? 0 : 1;
  CHECK(with_dofs == 28);
  CHECK(s.channel_count() == 62);
  const auto names = s.channel_names();
  CHECK(names[6] == "lfemur.rx");
  CHECK(names[38] == "lclavicle.ry");
  CHECK(names[61] == "rthumb.rz");
  // Limb and spine lengths of a ~1.75 m adult.
  const auto length_m = [&](const char* n) { return s.bones[s.find_bone(n)].length * synth::kMetresPerUnit; };
  CHECK(length_m("lfemur") == Approx(0.43));
  CHECK(length_m("rtibia") == Approx(0.43));

  TCLVM_REQUIRE_SHARED_DATA(data);
  const mocap::Skeleton cmu = mocap::read_asf(data / "cmu35" / "35.asf");
  REQUIRE(cmu.bones.size() == s.bones.size());
  CHECK(cmu.channel_names() == names);
  CHECK(cmu.root_order == s.root_order);
  CHECK(cmu.root_children == s.root_children);
  int same_geometry = 0;
  for (size_t b = 0; b < s.bones.size(); ++b) {
    INFO(cmu.bones[b].name);
    CHECK(cmu.bones[b].name == s.bones[b].name);
    CHECK(cmu.bones[b].id == s.bones[b].id);
    CHECK(cmu.bones[b].dofs == s.bones[b].dofs);
    CHECK(cmu.bones[b].limits == s.bones[b].limits);
    CHECK(cmu.bones[b].parent == s.bones[b].parent);
    CHECK(cmu.bones[b].children == s.bones[b].children);
    if (std::abs(cmu.bones[b].length - s.bones[b].length) < 1e-3) ++same_geometry;
  }
  CHECK(same_geometry == 0);  // proportions are our own
}

TEST_CASE("generate_gait is deterministic, fast and has the promised trials", "[synth]") {
  const auto t0 = std::chrono::steady_clock::now();
  const synth::GeneratedGait a = synth::generate_gait();
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  WARN("generate_gait: " << ms << " ms");
  CHECK(ms < tclvm::test::time_limit(2000));
  const synth::GeneratedGait b = synth::generate_gait();
  REQUIRE(a.trials.size() == 12);
  for (size_t n = 0; n < a.trials.size(); ++n) CHECK(a.trials[n].motion.channels == b.trials[n].motion.channels);
  synth::GaitOptions other;
  other.seed = 36;
  CHECK(synth::generate_gait(other).trials[0].motion.channels.rows() > 0);
  CHECK(!(synth::generate_gait(other).trials[0].motion.channels.row(0) == a.trials[0].motion.channels.row(0)));

  int walks = 0, runs = 0;
  for (const auto& t : a.trials) {
    INFO(t.name);
    CHECK(t.motion.frames_per_second == 30.0);
    CHECK(t.motion.channels.cols() == 62);
    CHECK(static_cast<long>(t.phase.size()) == t.motion.frame_count());
    CHECK(static_cast<long>(t.motion.frame_numbers.size()) == t.motion.frame_count());
    if (t.activity == "walk") {
      ++walks;
      CHECK(t.motion.frame_count() >= 80);
    } else {
      REQUIRE(t.activity == "run");
      ++runs;
      CHECK(t.motion.frame_count() >= 38);
    }
  }
  CHECK(walks == 8);
  CHECK(runs == 4);
  CHECK(a.trials[7].name == "gen_08");
  CHECK(a.trials[7].motion.frame_count() == 125);  // like CMU 35_29, the protocol's test trial

  synth::GaitOptions bad;
  bad.walk_trials = 0;
  bad.run_trials = 0;
  CHECK_THROWS_WITH(synth::generate_gait(bad), Catch::Contains("at least one trial"));
  bad = {};
  bad.frames_per_second = 5;
  CHECK_THROWS_WITH(synth::generate_gait(bad), Catch::Contains("frames_per_second must be in [10, 240], got 5"));
}

TEST_CASE("phase advances at the cadence and is 0 at right heel strike", "[synth]") {
  for (const auto& t : exact_gait().trials) {
    INFO(t.name);
    const double step = 2 * std::numbers::pi * t.cadence_hz / t.motion.frames_per_second;
    for (long k = 1; k < t.motion.frame_count(); ++k) {
      double d = t.phase[k] - t.phase[k - 1];
      if (d < 0) d += 2 * std::numbers::pi;
      CHECK(d == Approx(step).epsilon(1e-9));
      CHECK(t.phase[k] >= 0);
      CHECK(t.phase[k] < 2 * std::numbers::pi);
    }
    REQUIRE(!t.right_contacts.empty());
    REQUIRE(!t.left_contacts.empty());
    for (long c : t.right_contacts) CHECK(t.phase[c] < step + 1e-12);  // first frame after the strike
    for (long c : t.left_contacts) CHECK(std::abs(t.phase[c] - std::numbers::pi) < step + 1e-12);
  }
}

TEST_CASE("contacts are true in the generated kinematics: feet on the ground, no sliding, no penetration", "[synth]") {
  const auto& g = exact_gait();
  const std::set<std::string> foot{"lfoot", "ltoes", "rfoot", "rtoes"};
  long frames = 0, foot_lowest = 0, turning = 0;
  double worst_slide = 0;
  for (const auto& t : g.trials) {
    INFO(t.name << " (" << t.activity << ", " << t.speed_mps << " m/s, curvature " << t.turn_curvature << " /m)");
    const mocap::Skeleton& skeleton = g.skeleton_of(t);
    const mocap::ForwardKinematics fk(skeleton);
    turning += t.turn_curvature != 0;
    std::vector<mocap::Pose> poses;
    for (long k = 0; k < t.motion.frame_count(); ++k) poses.push_back(fk.pose(t.motion.channels.row(k).transpose()));
    bool flight = false;
    for (long k = 0; k < t.motion.frame_count(); ++k) {
      const auto L = synth::foot_points(skeleton, poses[k], Side::left);
      const auto R = synth::foot_points(skeleton, poses[k], Side::right);
      // Stance feet are on the ground, swing feet are not below it.
      if (t.left_stance[k]) CHECK(std::abs(L.lowest()) < 1e-6 * kMm);
      if (t.right_stance[k]) CHECK(std::abs(R.lowest()) < 1e-6 * kMm);
      CHECK(L.lowest() > -1e-3 * kMm);  // swing feet: raised iteratively, to a micrometre
      CHECK(R.lowest() > -1e-3 * kMm);
      if (!t.left_stance[k] && !t.right_stance[k]) flight = true;
      // The lowest joint of the body is a foot or toe joint.
      int lowest = 0;
      for (size_t b = 0; b < skeleton.bones.size(); ++b)
        if (poses[k].bone_end[b].y() < poses[k].bone_end[lowest].y()) lowest = static_cast<int>(b);
      ++frames;
      if (foot.count(skeleton.bones[lowest].name)) ++foot_lowest;
    }
    CHECK(flight == (t.activity == "run"));  // runs have a flight phase, walks never do
    // At heel strike the heel touches down: on the ground now, in the air before (a
    // frame earlier it is landing, and in the last 15 % of the cycle before the strike it
    // is clearly up).
    const long late_swing = std::lround(0.15 * t.motion.frames_per_second / t.cadence_hz);
    for (Side side : {Side::left, Side::right}) {
      for (long c : side == Side::left ? t.left_contacts : t.right_contacts) {
        CHECK(std::abs(synth::foot_points(skeleton, poses[c], side).heel.y()) < 1e-6 * kMm);
        CHECK(synth::foot_points(skeleton, poses[c - 1], side).lowest() > 1e-3 * kMm);
        double late_height = 0;
        for (long k = std::max(0L, c - late_swing); k < c; ++k)
          late_height = std::max(late_height, synth::foot_points(skeleton, poses[k], side).lowest());
        if (c >= late_swing) CHECK(late_height > 10 * kMm);
      }
    }
    // No sliding: from heel strike to heel-off the heel stays where it landed (to within
    // the few millimetres the two-dof ankle lets the foot turn about the vertical).
    for (long c : t.right_contacts) {
      const Eigen::Vector3d heel0 = synth::foot_points(skeleton, poses[c], Side::right).heel;
      for (long k = c; k < t.motion.frame_count() && t.right_stance[k]; ++k) {
        const auto R = synth::foot_points(skeleton, poses[k], Side::right);
        if (R.heel.y() > 1e-6 * kMm) break;  // heel-off
        worst_slide = std::max(worst_slide, (R.heel - heel0).norm());
      }
    }
    // The pelvis travels one stride per cycle along its course (sway is lateral and
    // small): on a turn the start and end are a chord of the circle apart.
    const long T = t.motion.frame_count();
    const Eigen::Vector2d start(t.motion.channels(0, 0), t.motion.channels(0, 2));
    const Eigen::Vector2d end(t.motion.channels(T - 1, 0), t.motion.channels(T - 1, 2));
    const double arc = t.stride_metres * t.cadence_hz * double(T - 1) / 30.0;
    const double k = t.turn_curvature;
    const double chord = k == 0 ? arc : 2 * std::sin(k * arc / 2) / k;
    CHECK(std::abs((end - start).norm() - chord / synth::kMetresPerUnit) < 60 * kMm);
    CHECK(t.speed_mps == Approx(t.stride_metres * t.cadence_hz).epsilon(1e-12));
  }
  INFO(foot_lowest << " of " << frames);
  CHECK(foot_lowest == frames);
  CHECK(turning >= 6);  // the checks above held on turns too
  WARN("largest heel slide during heel rocker and foot flat: " << worst_slide / kMm << " mm");
  CHECK(worst_slide < 4 * kMm);
}

TEST_CASE("the generated gait looks like walking and running", "[synth]") {
  const auto& g = three_subjects();
  double walk_knee_max = 0, run_knee_min = 1e9;
  for (const auto& t : g.trials) {
    INFO(t.name << " (" << t.speed_mps << " m/s)");
    const mocap::Skeleton& skeleton = g.skeleton_of(t);
    const mocap::ForwardKinematics fk(skeleton);
    const int knee = fk.channel_offset(skeleton.find_bone("rtibia"));
    const auto& X = t.motion.channels;
    // Every angle within the skeleton's limits (1.5 degrees of slack for the jitter).
    int c = 6;
    for (const auto& b : skeleton.bones)
      for (size_t d = 0; d < b.dofs.size(); ++d, ++c) {
        INFO(b.name << "." << b.dofs[d]);
        CHECK(X.col(c).minCoeff() >= b.limits[d].first - 1.5);
        CHECK(X.col(c).maxCoeff() <= b.limits[d].second + 1.5);
      }
    // Knee flexion peaks in swing.
    long peak = 0;
    X.col(knee).maxCoeff(&peak);
    CHECK(!t.right_stance[peak]);
    if (t.activity == "walk") walk_knee_max = std::max(walk_knee_max, X.col(knee).maxCoeff());
    else run_knee_min = std::min(run_knee_min, X.col(knee).maxCoeff());
    // Arms swing in counter-phase: the right hand is forward when the right foot is back
    // ("forward": along the pelvis's travel over the next frames, so turns count too).
    std::vector<double> hand, ankle;
    for (long k = 0; k < X.rows(); ++k) {
      const auto p = fk.pose(X.row(k).transpose());
      const long a = std::min<long>(k, X.rows() - 9), b = a + 8;
      const Eigen::Vector2d dir = Eigen::Vector2d(X(b, 0) - X(a, 0), X(b, 2) - X(a, 2)).normalized();
      auto forward = [&](const char* bone) {
        const Eigen::Vector3d v = p.bone_end[skeleton.find_bone(bone)] - p.root_position;
        return v.x() * dir.x() + v.z() * dir.y();
      };
      hand.push_back(forward("rwrist"));
      ankle.push_back(forward("rtibia"));
    }
    const auto mean = [](const std::vector<double>& v) { double s = 0; for (double x : v) s += x; return s / double(v.size()); };
    const double mh = mean(hand), ma = mean(ankle);
    double sxy = 0, sxx = 0, syy = 0;
    for (size_t k = 0; k < hand.size(); ++k) {
      sxy += (hand[k] - mh) * (ankle[k] - ma);
      sxx += (hand[k] - mh) * (hand[k] - mh);
      syy += (ankle[k] - ma) * (ankle[k] - ma);
    }
    CHECK(sxy / std::sqrt(sxx * syy) < -0.5);
    // With the jitter the stance feet are still within a centimetre or so of the ground.
    for (long k = 0; k < X.rows(); ++k) {
      const auto p = fk.pose(X.row(k).transpose());
      const auto R = synth::foot_points(skeleton, p, Side::right);
      if (t.right_stance[k]) CHECK(std::abs(R.lowest()) < 20 * kMm);
      CHECK(R.lowest() > -15 * kMm);
    }
  }
  CHECK(run_knee_min > walk_knee_max);  // runs flex the knee more
}

TEST_CASE("generated trials export to BVH with the same joint positions", "[synth][bvh]") {
  const auto& g = default_gait();
  for (const auto& t : {g.trials[0], g.trials[9]}) {
    const mocap::Bvh bvh = mocap::parse_bvh(mocap::format_bvh(mocap::motion_to_bvh(g.skeleton, t.motion)), t.name + ".bvh");
    const Eigen::MatrixXd acclaim = mocap::joint_positions(g.skeleton, t.motion);
    const Eigen::MatrixXd P = mocap::bvh_positions(bvh);
    double worst = 0;
    for (size_t b = 0; b < g.skeleton.bones.size(); ++b) {
      const int j = bvh.find_joint(g.skeleton.bones[b].name);
      int end = -1;
      for (size_t k = 0; k < bvh.joints.size() && end < 0; ++k)
        if (bvh.joints[k].parent == j) end = static_cast<int>(k);
      REQUIRE(end >= 0);
      for (long k = 0; k < P.rows(); ++k)
        worst = std::max(worst, (P.block<1, 3>(k, 3 * end) - acclaim.block<1, 3>(k, 3 * (b + 1))).norm());
    }
    CHECK(worst < 1e-6 * 0.04 / synth::kMetresPerUnit);  // 1e-6 of the shortest bone
  }
}

TEST_CASE("the generated skeleton and motions survive ASF/AMC text", "[synth]") {
  const auto& g = default_gait();
  const mocap::Skeleton s = mocap::parse_asf(mocap::format_asf(g.skeleton), "gen.asf");
  CHECK(s.channel_names() == g.skeleton.channel_names());
  const mocap::Motion m = mocap::parse_amc(mocap::format_amc(g.trials[0].motion, s), "gen_01.amc", s);
  CHECK(m.channels == g.trials[0].motion.channels);
  const Eigen::MatrixXd a = mocap::joint_positions(g.skeleton, g.trials[0].motion), b = mocap::joint_positions(s, m);
  CHECK((a - b).cwiseAbs().maxCoeff() < 1e-9);
}
