#pragma once
// The embedded default data set: a generated gait (walk and run cycles) on a skeleton
// with the CMU subject-35 topology (same bones, DOFs and :bonedata order), so that every
// command works without downloaded data, and later tests have ground truth (phase,
// foot contacts) that real data lacks.
#include <string>
#include <vector>

#include "mocap/motion.h"
#include "mocap/skeleton.h"

namespace tclvm::synth {

struct GaitOptions {
  unsigned seed = 35;
  int walk_trials = 8;        // distinct walks (speed, stride and style vary with the seed)
  int run_trials = 4;         // distinct runs
  double frames_per_second = 30.0;
  double noise_degrees = 0.3; // measurement-like jitter on every angle
};

struct GaitTrial {
  std::string name;           // "gen_01", ...
  std::string activity;       // "walk" or "run"
  mocap::Motion motion;       // channels in degrees, as an AMC would hold them
  std::vector<double> phase;  // per frame, radians in [0, 2*pi): 0 at right-heel strike
  std::vector<long> right_contacts;  // 0-based frames of right-foot ground contact (heel strike)
  std::vector<long> left_contacts;   // 0-based frames of left-foot ground contact
};

struct GeneratedGait {
  mocap::Skeleton skeleton;
  std::vector<GaitTrial> trials;
};

// Deterministic for given options.
GeneratedGait generate_gait(const GaitOptions& options = {});

// The CMU subject-35 bone topology (names, dofs, limits, hierarchy) with generic
// adult proportions (not copied from any data file).
mocap::Skeleton cmu_topology_skeleton();

}  // namespace tclvm::synth
