// The speed relations of gait_relations.h, with their sources. Where a source gives a
// curve, the linear fits below reproduce its values over the measured range to within a
// few percent; they are approximations read from the papers, not the papers' own fits.
#include "synth/gait_relations.h"

#include <algorithm>
#include <cmath>

namespace tclvm::synth {

namespace {
constexpr double kReferenceStature = 1.75;  // metres
constexpr double kReferenceLeg = 0.86;      // thigh + shank of the reference adult (metres)
}  // namespace

StrideTiming walk_timing(double speed, double stature_metres, double walk_ratio_gain) {
  // Walk ratio WR = step length / step rate is nearly constant across walking speeds,
  // about 0.0065 m/(steps/min) in young adults (Sekiya & Nagasaki 1998, Gait Posture
  // 7:225-227); taken here proportional to stature, 0.0038 H. speed = step length * rate / 60 = WR * rate^2 / 60.
  const double walk_ratio = 0.0038 * stature_metres * walk_ratio_gain;
  const double steps_per_minute = std::sqrt(60.0 * speed / walk_ratio);
  StrideTiming t;
  t.cadence_hz = steps_per_minute / 120.0;
  t.stride_metres = 2.0 * walk_ratio * steps_per_minute;
  // Stance shortens as speed rises, from about 63 % of the cycle at 0.8 m/s to about 58 %
  // at 1.8 m/s (Kirtley, Whittle & Jefferson 1985, J Biomed Eng 7:282-288; the double
  // support shrinks).
  t.duty_factor = 0.68 - 0.06 * speed;
  return t;
}

StrideTiming run_timing(double speed, double leg_metres, double cadence_gain) {
  // From 3 to 5 m/s runners lengthen the stride far more than they quicken it: stride
  // frequency rises by only about 4 % per m/s, near 1.37 Hz at 3.5 m/s (Cavanagh & Kram
  // 1989, Med Sci Sports Exerc 21:467-479; Dorn, Schache & Pandy 2012, J Exp Biol
  // 215:1944-1956). Between runners of different size frequency scales as
  // 1/sqrt(leg length), as dynamic similarity predicts (Alexander 1989, Physiol Rev
  // 69:1199-1227).
  StrideTiming t;
  t.cadence_hz = cadence_gain * (1.37 + 0.055 * (speed - 3.5)) * std::sqrt(kReferenceLeg / leg_metres);
  t.stride_metres = speed / t.cadence_hz;
  // Ground contact time falls with speed faster than the stride time does (Weyand,
  // Sternlight, Bellizzi & Wright 2000, J Appl Physiol 89:1991-1999): the duty factor
  // falls from about 0.40 at 2.2 m/s to 0.33 at 4 m/s.
  t.duty_factor = 0.40 - 0.04 * (speed - 2.2);
  return t;
}

double walk_vertical_excursion(double speed, double stature_metres) {
  // Centre-of-mass vertical excursion 2.7 cm at 0.7 m/s rising to 4.8 cm at 1.6 m/s
  // (Orendurff et al. 2004, J Rehabil Res Dev 41:829-834), scaled with stature.
  return (0.011 + 0.0233 * speed) * stature_metres / kReferenceStature;
}

double walk_lateral_excursion(double speed, double stature_metres) {
  // Mediolateral excursion falls with speed, 7.0 cm at 0.7 m/s to 3.9 cm at 1.6 m/s
  // (Orendurff et al. 2004).
  return std::max(0.02, 0.0945 - 0.035 * speed) * stature_metres / kReferenceStature;
}

double arm_swing_amplitude(bool run, double speed) {
  // Arm swing grows with speed (review: Meyns, Bruijn & Duysens 2013, Gait Posture
  // 38:555-562): shoulder amplitude about 15 degrees at 1 m/s, 21 at 1.7 m/s; in running
  // about 30 degrees at 3 m/s.
  return run ? 18.0 + 4.0 * speed : 6.0 + 9.0 * speed;
}

double trunk_lean(bool run, double speed) {
  // The trunk leans further forward the faster one goes, a few degrees in walking and
  // 5-10 degrees in running (Thorstensson, Nilsson, Carlson & Zomlefer 1984, Acta Physiol
  // Scand 121:9-22).
  return run ? 3.0 + 1.5 * speed : 1.5 * speed;
}

double pelvic_rotation(bool run, double speed) {
  // Transverse pelvic rotation grows with stride length, about +-4-6 degrees in walking
  // (Murray, Kory & Sepic 1970, Arch Phys Med Rehabil 51:637-650; Thorstensson et al. 1984).
  return run ? 3.0 + 1.2 * speed : 1.5 + 2.5 * speed;
}

double pelvic_obliquity(bool run, double speed) {
  // Frontal pelvic obliquity (the swing-side hip drops), about +-3-5 degrees, slightly
  // larger when faster (Thorstensson et al. 1984).
  return run ? 2.0 + 0.8 * speed : 1.5 + 1.2 * speed;
}

}  // namespace tclvm::synth
