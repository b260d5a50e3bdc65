#pragma once
// The embedded default data set: a generated gait (walk and run cycles) on a skeleton
// with the CMU subject-35 topology (same bones, DOFs and :bonedata order), so that every
// command works without downloaded data, and later tests have ground truth (phase,
// foot contacts) that real data lacks.
//
// How it is made (gait.cpp): the pelvis moves forward at constant speed (stride length x
// cadence) with a smooth vertical bob (walks: highest at mid-stance; runs: lowest at
// mid-stance, with the curvature of a ballistic flight), sway, and pelvic yaw/roll/tilt;
// each foot follows a rocker model on flat ground (heel strike, foot flat, push-off about
// the ball with the toes flat on the ground, then a swing arc to the next heel strike);
// hip, knee and ankle angles come from exact two-link inverse kinematics, so knee flexion
// peaks in swing and stance feet do not slide; spine, head and counter-phase arm swing
// follow the pelvis. Contacts and phase are therefore true in the generated kinematics,
// not just labels.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "mocap/kinematics.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"

namespace tclvm::synth {

// Proportions of the generic adult (metres) and the CMU length unit (1/0.45 inch).
constexpr double kMetresPerUnit = 0.0254 / 0.45;
constexpr double kThighMetres = 0.43;
constexpr double kShankMetres = 0.43;
constexpr double kFootMetres = 0.155;   // ankle to the ball of the foot
constexpr double kFootDrop = 0.45;      // vertical part of the foot's unit direction
constexpr double kToesMetres = 0.055;
constexpr double kHeelBackMetres = 0.06;  // heel behind the ankle (the heel is on the ground when the foot is flat)

struct GaitOptions {
  unsigned seed = 35;
  int walk_trials = 8;        // distinct walks (speed, stride and style vary with the seed)
  int run_trials = 4;         // distinct runs
  double frames_per_second = 30.0;
  double noise_degrees = 0.3; // measurement-like jitter on every angle (root height re-solved
                              // afterwards so that stance feet stay on the ground)
};

struct GaitTrial {
  std::string name;           // "gen_01", ...
  std::string activity;       // "walk" or "run"
  mocap::Motion motion;       // channels in degrees, as an AMC would hold them
  std::vector<double> phase;  // per frame, radians in [0, 2*pi): 0 at right-heel strike
  std::vector<long> right_contacts;  // 0-based frames of right-foot ground contact (heel strike)
  std::vector<long> left_contacts;   // 0-based frames of left-foot ground contact
  // Extensions: 0-based first frames after each toe-off, and per frame whether the foot
  // is in stance (on the ground) by construction.
  std::vector<long> right_toe_offs, left_toe_offs;
  std::vector<bool> right_stance, left_stance;
  // The trial's gait parameters (metres, Hz), for tests and summaries.
  double stride_metres = 0;   // distance the pelvis moves per gait cycle
  double cadence_hz = 0;      // gait cycles per second
  double duty_factor = 0;     // fraction of the cycle a foot is on the ground
};

struct GeneratedGait {
  mocap::Skeleton skeleton;
  std::vector<GaitTrial> trials;
};

// Deterministic for given options. tclvm::Error when an option is out of range
// (trial counts 0..99 with at least one trial, fps in [10, 240], noise in [0, 5]).
GeneratedGait generate_gait(const GaitOptions& options = {});

// The CMU subject-35 bone topology (names, dofs, limits, hierarchy) with generic
// adult proportions (not copied from any data file).
mocap::Skeleton cmu_topology_skeleton();

// The points of a foot that touch the ground, in world coordinates (ASF units). The CMU
// topology has no heel joint: the heel is modelled as a point fixed to the foot bone,
// kHeelBackMetres behind the ankle at the height of the ball in the rest pose.
struct FootPoints {
  Eigen::Vector3d heel, ankle, ball, toe;  // ankle = tibia end, ball = foot end, toe = toes end
  double lowest() const;                   // smallest height (y) of the four
};
enum class Side { left, right };
FootPoints foot_points(const mocap::Skeleton& skeleton, const mocap::Pose& pose, Side side);

}  // namespace tclvm::synth
