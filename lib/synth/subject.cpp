// Drawing generated subjects. Ranges follow adult anthropometry and gait studies:
// - stature 1.58-1.90 m (about the 5th-95th percentile range of adult women and men
//   together); segment lengths as fractions of stature after Drillis & Contini (1966) as
//   tabulated by Winter, "Biomechanics and Motor Control of Human Movement" (2009), ch. 4:
//   thigh 0.245 H, shank 0.246 H, foot 0.152 H, upper arm 0.186 H, forearm 0.146 H (the
//   reference skeleton keeps these fractions), individuals varying by a few percent;
// - comfortable walking speed 1.2-1.45 m/s (Bohannon 1997, Age Ageing 26:15-19, adults
//   20-59 years) for the reference leg, scaled to the subject's at equal Froude number;
// - the walk ratio (step length / step rate) is a stable individual trait within about
//   +-8 % of the population's (Sekiya & Nagasaki 1998, Gait Posture 7:225-227).
#include "synth/subject.h"

#include <cmath>

#include "synth/random.h"
#include "util/error.h"

namespace tclvm::synth {

Subject draw_subject(std::uint64_t seed, int index) {
  if (index < 0 || index > 99) throw Error("draw_subject: index must be in 0..99, got " + std::to_string(index));
  // Streams from 1000000 on are the subjects'; the trials and their speeds use lower ones (gait.cpp).
  Random rng(seed, 1000000 + static_cast<std::uint64_t>(index));
  Subject s;
  s.name = "s";
  s.name += std::to_string(index + 1);
  if (index > 0) {
    BodyProportions& b = s.body;
    b.stature_metres = rng.uniform(1.58, 1.90);
    b.leg = rng.uniform(0.96, 1.04);
    b.thigh_share = rng.uniform(0.485, 0.515);
    b.foot = rng.uniform(0.95, 1.05);
    b.trunk = rng.uniform(0.95, 1.05);
    b.arms = rng.uniform(0.95, 1.05);
    b.hip_width = rng.uniform(0.9, 1.12);
    b.shoulders = rng.uniform(0.9, 1.1);
  }
  GaitStyle& g = s.style;
  // At the same Froude number as the reference adult (see speed_range in gait.h).
  const double leg = s.body.stature_metres / kReferenceStatureMetres * s.body.leg;  // relative to the reference leg
  g.preferred_walk_speed = rng.uniform(1.2, 1.45) * std::sqrt(leg);
  g.walk_ratio_gain = rng.uniform(0.92, 1.08);
  g.run_cadence_gain = rng.uniform(0.95, 1.05);
  g.arm_swing_gain = rng.uniform(0.75, 1.25);
  g.arm_bias = rng.uniform(0, 6);
  g.abduction = rng.uniform(6, 12);
  g.elbow_walk = rng.uniform(14, 26);
  g.elbow_run = rng.uniform(78, 98);
  g.lean = rng.uniform(0, 4);
  g.pelvic_tilt = rng.uniform(3, 8);
  g.pelvis_gain = rng.uniform(0.75, 1.25);
  g.bob_gain = rng.uniform(0.85, 1.15);
  g.lift_gain = rng.uniform(0.85, 1.15);
  g.step_width = rng.uniform(0.07, 0.15);
  g.strike_pitch = rng.uniform(10, 18);
  g.toe_off_pitch = rng.uniform(35, 45);
  return s;
}

}  // namespace tclvm::synth
