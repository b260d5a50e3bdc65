#pragma once
// Generated subjects: a person is a body (proportions) and a style (how they move at any
// speed). Subject 1 of every seed has the reference adult's body (1.75 m, the lengths in
// gait.h); further subjects draw stature and segment proportions around anthropometric
// means, so several generated subjects differ as real ones do (for Fig. 3's "different
// subjects"). Styles are drawn for every subject.
#include <cstdint>
#include <string>

#include "mocap/skeleton.h"

namespace tclvm::synth {

// Reference stature of the generic adult whose segment lengths gait.h lists.
constexpr double kReferenceStatureMetres = 1.75;

// Segment lengths are the reference adult's scaled by stature / 1.75 m, then by the
// segment-group factors below (1 = the reference proportions).
struct BodyProportions {
  double stature_metres = kReferenceStatureMetres;
  double leg = 1;         // thigh and shank
  double thigh_share = 0.5;  // thigh / (thigh + shank)
  double foot = 1;        // foot and toes
  double trunk = 1;       // spine, neck and head
  double arms = 1;        // upper arm, forearm, hand
  double hip_width = 1;   // pelvis centre to hip centres
  double shoulders = 1;   // clavicles
};

// Speed-independent traits of a person's gait (the speed-dependent part is in
// gait_relations.h). Angles in degrees, lengths in metres.
struct GaitStyle {
  double preferred_walk_speed = 1.3;  // m/s, the comfortable walk
  double walk_ratio_gain = 1;   // the person's walk ratio relative to the population's
  double run_cadence_gain = 1;  // the person's running stride frequency relative to the population's
  double arm_swing_gain = 1;    // multiplies the speed-dependent arm swing amplitude
  double arm_bias = 3;          // shoulders held forward of the swing's centre
  double abduction = 9;         // arms held away from the body
  double elbow_walk = 20, elbow_run = 88;  // mean elbow flexion
  double lean = 2;              // trunk lean forward beyond the speed-dependent part
  double pelvic_tilt = 5;       // anterior pelvic tilt
  double pelvis_gain = 1;       // multiplies pelvic rotation, obliquity and tilt oscillation
  double bob_gain = 1;          // multiplies the walk's vertical excursion
  double lift_gain = 1;         // multiplies swing-foot clearance
  double step_width = 0.11;     // distance between the feet's tracks
  double strike_pitch = 14;     // foot dorsiflexion at heel strike (walks; runs land flatter)
  double toe_off_pitch = 40;    // foot plantar flexion at toe-off (walks)
};

struct Subject {
  std::string name;  // "s1", "s2", ...
  BodyProportions body;
  GaitStyle style;
};

// Subject `index` (0-based) of a seed: deterministic, and independent of how many
// subjects are drawn. Index 0 has the reference body.
Subject draw_subject(std::uint64_t seed, int index);

// The CMU subject-35 bone topology (names, dofs, limits, hierarchy) with the given
// proportions (default: the reference adult), not copied from any data file.
mocap::Skeleton cmu_topology_skeleton(const BodyProportions& body = {});

}  // namespace tclvm::synth
