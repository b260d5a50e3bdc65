#pragma once
// What a motion looks like as a gait, measured with forward kinematics on short windows:
// how fast the body travels, how often and how far it strides, how much the knees bend,
// and how long both feet are off the ground. The paper judges its simulations (Figs. 4-5:
// a run that turns into a natural walk; runs of different styles and speeds) by eye; these
// measures make that judgement a number, on simulated and training motion alike.
//
// Each window is classified as the activity whose training windows it resembles most
// (nearest mean in units of the training windows' spread, per measure), so that a window is
// called a walk because it moves like one, not because its latent point is near one.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "data/dataset.h"
#include "mocap/skeleton.h"

namespace tclvm::data {

struct GaitWindow {
  long first = 0, frames = 0;       // rows of the pose sequence
  double speed_kmh = 0;             // horizontal root travel / duration
  double stride_hz = 0;             // gait cycles per second (0: the legs do not alternate)
  double stride_m = 0;              // speed / stride frequency (0 when that is 0)
  double knee_range_deg = 0;        // max - min knee flexion in the window, mean of both legs
  double flight_fraction = 0;       // frames with both feet off the ground / frames
};

struct GaitMeasureOptions {
  long window = 30;                 // frames per window (the last, shorter one is dropped)
  double frames_per_second = 30;
};

// poses: N x 59 (the missing-data protocol's pose vector, original units) of one continuous
// motion; skeleton: the one it was captured or generated on (CMU-35 layout). Windows tile
// the sequence from row 0. tclvm::Error for a wrong shape, NaN, fewer rows than a window,
// or a skeleton without the leg bones.
std::vector<GaitWindow> gait_windows(const Eigen::MatrixXd& poses, const mocap::Skeleton& skeleton,
                                     const GaitMeasureOptions& options = {});

// The four measures a window is classified by, in a fixed order.
Eigen::Vector4d gait_features(const GaitWindow& w);  // speed, stride frequency, knee range, flight

// Per activity: the mean window of its training motions, the spread of each measure, and
// the windows themselves (a data set of walks at 3-6 km/h has no one "walk": a slow walk
// strides shorter than the mean, naturally).
struct GaitProfile {
  std::string activity;
  GaitWindow mean;
  Eigen::Vector4d mean_features, sd_features;
  long windows = 0;
  std::vector<GaitWindow> training;  // the `windows` windows, in input order
};

// The mean of the `k` training windows of `profile` nearest in speed to `speed_kmh` (all
// of them when it has fewer): what a training motion of the activity looks like at that
// speed. tclvm::Error when k < 1.
GaitWindow profile_at_speed(const GaitProfile& profile, double speed_kmh, int k = 3);

// From labelled training windows (one label per window). Throws when an activity has no
// window.
std::vector<GaitProfile> gait_profiles(const std::vector<GaitWindow>& windows,
                                       const std::vector<std::string>& activities);

// The profiles of a data set's trials (every window of every trial at least a window long,
// labelled by its trial's activity). Throws when the data set has no skeleton.
std::vector<GaitProfile> dataset_gait_profiles(const Dataset& dataset, const GaitMeasureOptions& options = {});

// The activity whose mean is nearest, each measure scaled by the pooled spread of the
// training windows (so km/h and degrees weigh alike).
std::string classify_gait(const GaitWindow& w, const std::vector<GaitProfile>& profiles);

// The profile named `activity`; tclvm::Error listing the profiles' activities otherwise.
const GaitProfile& gait_profile(const std::vector<GaitProfile>& profiles, const std::string& activity);

}  // namespace tclvm::data
