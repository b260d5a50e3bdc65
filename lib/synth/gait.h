#pragma once
// The embedded default data set: a generated gait (walk and run cycles) on a skeleton
// with the CMU subject-35 topology (same bones, DOFs and :bonedata order), so that every
// command works without downloaded data, and later tests have ground truth (phase,
// foot contacts) that real data lacks.
//
// How it is made (gait.cpp): each trial is one subject (subject.h: body proportions and
// style) at one speed; cadence, stride, stance fraction, pelvis excursions, arm swing and
// trunk lean follow that speed by published relations (gait_relations.h). The pelvis
// moves along the trial's course (straight, or a circular turn) with a smooth vertical bob
// (walks: highest at mid-stance; runs: lowest at mid-stance, with the curvature of a
// ballistic flight), sway, and pelvic yaw/roll/tilt; each foot follows a rocker model on
// flat ground (heel strike, foot flat, push-off about the ball with the toes flat on the
// ground, then a swing arc to the next heel strike), each stance a rigid copy of a
// straight one turned to the course's heading where the heel lands; hip, knee and ankle
// angles come from exact two-link inverse kinematics, so knee flexion peaks in swing and
// stance feet do not slide; spine, head and counter-phase arm swing follow the pelvis.
// Contacts and phase are therefore true in the generated kinematics, not just labels.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "mocap/kinematics.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"
#include "synth/subject.h"

namespace tclvm::synth {

// Proportions of the reference adult (metres; other subjects scale them, subject.h) and
// the CMU length unit (1/0.45 inch).
constexpr double kMetresPerUnit = 0.0254 / 0.45;
constexpr double kThighMetres = 0.43;
constexpr double kShankMetres = 0.43;
constexpr double kFootMetres = 0.155;   // ankle to the ball of the foot
constexpr double kFootDrop = 0.45;      // vertical part of the foot's unit direction
constexpr double kToesMetres = 0.055;
constexpr double kHeelBackMetres = 0.06;  // heel behind the ankle (the heel is on the ground when the foot is flat);
                                          // scales with the foot's length

// Speed ranges of the generated trials (m/s) for the reference leg (thigh + shank
// 0.86 m): ordinary slow to fast walks, and jogs (CMU subject 35's runs are jogs). Faster
// walks and runs would need more hip extension than the CMU skeleton's limits allow in
// this gait model. Other subjects move at the same Froude numbers v^2 / (g * leg), the
// condition of dynamic similarity (Alexander 1989, Physiol Rev 69:1199-1227): their
// ranges scale with sqrt(leg / 0.86 m).
constexpr double kWalkSpeedMin = 0.85, kWalkSpeedMax = 1.6;
constexpr double kRunSpeedMin = 2.2, kRunSpeedMax = 3.0;
struct SpeedRange {
  double min = 0, max = 0;
};
SpeedRange speed_range(bool run, double leg_metres);

struct GaitOptions {
  unsigned seed = 35;
  int subjects = 1;           // generated subjects (draw_subject(seed, 0 .. subjects-1))
  int walk_trials = 8;        // walks per subject: speeds spread over the walk range, the
                              // last at the subject's comfortable speed
  int run_trials = 4;         // runs per subject: speeds spread over the run range
  bool turning = true;        // about half the trials turn (radius 7-25 m walks, 12-50 m runs)
  double frames_per_second = 30.0;
  double noise_degrees = 0.3; // measurement-like jitter on every angle (root height re-solved
                              // afterwards so that stance feet stay on the ground)
};

struct GaitTrial {
  std::string name;           // "gen_01", ... (one subject) or "gen_s2_01", ... (several)
  int subject = 0;            // index into GeneratedGait::subjects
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
  double speed_mps = 0;       // speed along the course = stride_metres * cadence_hz
  double stride_metres = 0;   // distance the pelvis moves per gait cycle along the course
  double cadence_hz = 0;      // gait cycles per second
  double duty_factor = 0;     // fraction of the cycle a foot is on the ground
  double turn_curvature = 0;  // 1 / turn radius (1/m; + turns left, 0 straight)
};

struct GeneratedSubject {
  Subject subject;
  mocap::Skeleton skeleton;   // cmu_topology_skeleton(subject.body)
};

struct GeneratedGait {
  mocap::Skeleton skeleton;   // subjects[0]'s, the skeleton of every trial when there is one subject
  std::vector<GeneratedSubject> subjects;
  std::vector<GaitTrial> trials;  // subject by subject: walks, then runs
  const mocap::Skeleton& skeleton_of(const GaitTrial& t) const { return subjects.at(t.subject).skeleton; }
};

// Deterministic for given options; a subject's trials do not depend on how many subjects
// are drawn. tclvm::Error when an option is out of range (subjects 1..20, trial counts
// 0..99 with at least one trial, fps in [10, 240], noise in [0, 5]).
GeneratedGait generate_gait(const GaitOptions& options = {});

// The points of a foot that touch the ground, in world coordinates (ASF units). The CMU
// topology has no heel joint: the heel is modelled as a point fixed to the foot bone,
// behind the ankle (kHeelBackMetres for the reference foot, scaled with the foot bone's
// length) at the height of the ball in the rest pose.
struct FootPoints {
  Eigen::Vector3d heel, ankle, ball, toe;  // ankle = tibia end, ball = foot end, toe = toes end
  double lowest() const;                   // smallest height (y) of the four
};
enum class Side { left, right };
FootPoints foot_points(const mocap::Skeleton& skeleton, const mocap::Pose& pose, Side side);

}  // namespace tclvm::synth
