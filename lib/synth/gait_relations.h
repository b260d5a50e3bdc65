#pragma once
// How gait changes with speed: the published relations the generated gait follows, one
// function each (SI units, angles in degrees). Speeds outside the ranges the sources
// measured (walks 0.7-1.8 m/s, runs 2-5 m/s) are refused by the callers, not here.
namespace tclvm::synth {

struct StrideTiming {
  double cadence_hz = 0;     // gait cycles (strides) per second
  double stride_metres = 0;  // distance per cycle; speed = cadence * stride
  double duty_factor = 0;    // fraction of the cycle a foot is on the ground
};

// Walks: cadence and stride from speed through the walk ratio (step length over step
// rate), a stable individual trait that scales with stature.
StrideTiming walk_timing(double speed, double stature_metres, double walk_ratio_gain);
// Runs: stride frequency rises only slowly with speed, stride length carries the rest;
// longer legs run at a lower frequency.
StrideTiming run_timing(double speed, double leg_metres, double cadence_gain);

// Peak-to-peak vertical and lateral excursion of the pelvis in a walk (metres).
double walk_vertical_excursion(double speed, double stature_metres);
double walk_lateral_excursion(double speed, double stature_metres);

// Shoulder flexion-extension amplitude (half the range, degrees).
double arm_swing_amplitude(bool run, double speed);
// Forward trunk lean from speed alone (degrees; a person's own lean adds to it).
double trunk_lean(bool run, double speed);
// Pelvic rotation (transverse) and obliquity (frontal) amplitudes (degrees).
double pelvic_rotation(bool run, double speed);
double pelvic_obliquity(bool run, double speed);

}  // namespace tclvm::synth
