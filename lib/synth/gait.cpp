// The generated gait: see gait.h for the model. Everything is computed in the walker's
// heading frame (X left, Y up, Z forward, ASF units) and turned to the trial's heading at
// the end; local joint rotations do not depend on the heading.
#include "synth/gait.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <tuple>

#include "util/error.h"

namespace tclvm::synth {

namespace {

using mocap::axis_rotation;
using mocap::euler_angles;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kUnitsPerMetre = 1.0 / kMetresPerUnit;
constexpr double kReach = 0.995;     // longest hip-ankle distance, as a fraction of thigh + shank
constexpr double kSoftReach = 0.003; // width of the soft clamp below it (stance legs stay below)

double frac(double x) { return x - std::floor(x); }
// Minimum-jerk 0 -> 1 on [0, 1] (zero velocity and acceleration at both ends).
double ease(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10 - 15 * u + 6 * u * u);
}

// Portable, seed-determined random numbers (the engine is fully specified by the
// standard; the distributions are written out so results do not depend on the library).
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  double normal() {
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * kPi * u2);
  }

 private:
  std::mt19937_64 engine_;
};

struct Params {
  bool run = false;
  double cadence = 1;       // cycles per second
  double stride = 1;        // units per cycle
  double duty = 0.6;        // stance fraction
  double step_width = 0;    // units between the feet's tracks
  double bob = 0;           // amplitude of the pelvis's vertical motion (units)
  double lift = 0;          // peak ankle lift in swing (units)
  double sway = 0;          // lateral pelvis motion (units)
  double yaw = 0, roll = 0, tilt0 = 0, tilt = 0;  // pelvis rotation (radians)
  double lean = 0;          // trunk lean (radians)
  double arm_swing = 0, arm_bias = 0, abduction = 0;  // shoulder (radians)
  double elbow0 = 0, elbow1 = 0;                      // elbow flexion (degrees)
  double strike_pitch = 0, toe_off_pitch = 0;         // foot pitch (radians; + = toe down)
  double heel_rocker_end = 0.15, heel_off = 0.6;      // fractions of stance
  double heading = 0;       // radians about +Y
  double start_phase = 0;   // cycles
  Eigen::Vector2d start{0, 0};  // (x, z) of the pelvis at phase 0 (units)
  long frames = 0;
};

struct Geometry {
  double L1 = 0, L2 = 0;
  Eigen::Vector3d ball;   // ankle -> ball in the rest pose
  Eigen::Vector3d heel;   // ankle -> heel in the rest pose
  double toes = 0;        // toes length
  Eigen::Vector3d hip[2];  // pelvis centre -> hip centre (rest), [left, right]
};

Geometry geometry(const mocap::Skeleton& s) {
  auto bone = [&](const char* name) -> const mocap::Bone& { return s.bones[s.find_bone(name)]; };
  Geometry g;
  g.L1 = bone("lfemur").length;
  g.L2 = bone("ltibia").length;
  g.ball = bone("lfoot").direction * bone("lfoot").length;
  g.heel = Eigen::Vector3d(0, g.ball.y(), -kHeelBackMetres * kUnitsPerMetre);
  g.toes = bone("ltoes").length;
  g.hip[0] = bone("lhipjoint").direction * bone("lhipjoint").length;
  g.hip[1] = bone("rhipjoint").direction * bone("rhipjoint").length;
  return g;
}

struct FootState {
  Eigen::Vector3d ankle;
  double pitch = 0;  // rotation about X (+ = toe down)
  double toes = 0;   // toes rx
  bool stance = false;
  double q = 0;      // the foot's own phase in [0, 1): 0 at its heel strike
  // In swing: progress u in [0, 1] and the cycle phases of the toe-off it started at and
  // the heel strike it ends at (the foot's pitch then follows the shank, see leg_pose).
  double swing_u = -1;
  double toe_off_P = 0, strike_P = 0;
};

// side 0 = left (half a cycle after the right), 1 = right.
FootState foot_state(const Params& p, const Geometry& g, int side, double P) {
  const double offset = side == 1 ? 0.0 : 0.5;
  const double Q = P - offset;
  const double m = std::floor(Q);
  const double q = Q - m;
  const double x = (side == 1 ? -0.5 : 0.5) * p.step_width;
  // The flat foot's ankle lies under the hip at 45% of stance.
  auto heel_strike = [&](double stride) {
    return Eigen::Vector3d(x, 0, p.stride * (stride + offset + 0.45 * p.duty) + g.heel.z());
  };
  auto ankle_at_heel = [&](const Eigen::Vector3d& heel, double pitch) {
    return Eigen::Vector3d(heel - axis_rotation('X', pitch) * g.heel);
  };
  auto ankle_at_ball = [&](const Eigen::Vector3d& heel, double pitch) {
    const Eigen::Vector3d ball = heel - g.heel + g.ball;
    return Eigen::Vector3d(ball - axis_rotation('X', pitch) * g.ball);
  };
  FootState f;
  f.q = q;
  if (q < p.duty) {
    f.stance = true;
    const double u = q / p.duty;
    const Eigen::Vector3d heel = heel_strike(m);
    if (u < p.heel_rocker_end) {  // heel rocker: the heel stays put, the foot comes down
      f.pitch = p.strike_pitch * (1 - ease(u / p.heel_rocker_end));
      f.ankle = ankle_at_heel(heel, f.pitch);
    } else if (u < p.heel_off) {  // foot flat
      f.pitch = 0;
      f.ankle = ankle_at_heel(heel, 0);
    } else {  // forefoot rocker: the heel rises about the ball, the toes stay flat
      f.pitch = p.toe_off_pitch * ease((u - p.heel_off) / (1 - p.heel_off));
      f.ankle = ankle_at_ball(heel, f.pitch);
      f.toes = -f.pitch;
    }
    return f;
  }
  // Swing: from toe-off to the next heel strike along a lifted arc.
  const double u = (q - p.duty) / (1 - p.duty);
  const Eigen::Vector3d a0 = ankle_at_ball(heel_strike(m), p.toe_off_pitch);
  const Eigen::Vector3d a1 = ankle_at_heel(heel_strike(m + 1), p.strike_pitch);
  const double w = 1 - std::pow(1 - u, 1.6);  // lift peaks early in swing (u ~ 0.35)
  f.ankle = a0 + (a1 - a0) * ease(u) + Eigen::Vector3d(0, p.lift * std::sin(kPi * w), 0);
  f.toes = -p.toe_off_pitch * (1 - ease(u / 0.5));
  f.swing_u = u;
  f.toe_off_P = std::floor(Q) + offset + p.duty;
  f.strike_P = std::floor(Q) + offset + 1.0;
  return f;
}

struct RootState {
  Eigen::Vector3d position;  // heading frame
  Eigen::Matrix3d rotation;
};

RootState root_state(const Params& p, double P, double y0) {
  const double ph = frac(P);
  const double mid = p.duty / 2;  // middle of the right stance
  RootState r;
  // Walks: highest just after mid-stance, lowest in double support; runs: lowest at
  // mid-stance, highest in flight.
  const double bob = p.run ? -p.bob * std::cos(4 * kPi * (ph - mid)) : p.bob * std::cos(4 * kPi * (ph - mid - 0.03));
  r.position = Eigen::Vector3d(-p.sway * std::cos(2 * kPi * (ph - mid)), y0 + bob, p.stride * P);
  const double yaw = p.yaw * std::cos(2 * kPi * ph);  // right hip forward at right heel strike
  const double roll = -p.roll * std::cos(2 * kPi * (ph - mid));  // swing-side hip drops
  const double tilt = p.tilt0 + p.tilt * std::cos(4 * kPi * (ph - mid));
  r.rotation = axis_rotation('Y', yaw) * axis_rotation('X', tilt) * axis_rotation('Z', roll);
  return r;
}

struct LegPose {
  Eigen::Matrix3d thigh, shank;  // world (heading-frame) rotations of femur and tibia
  double knee = 0;               // radians
  double pitch = 0;              // the foot's world pitch (+ = toe down)
  double foot_rx = 0, foot_rz = 0;  // foot dofs (radians)
};

// Two-link inverse kinematics in the leg's plane: abduction a about +Z, then flexion f
// and knee k about the leg's X, so that the ankle lands exactly on its target.
LegPose leg_ik(const Params& p, const Geometry& g, int side, double P, double y0, const FootState& f) {
  const RootState r = root_state(p, P, y0);
  const Eigen::Vector3d hip = r.position + r.rotation * g.hip[side];
  const Eigen::Vector3d v = f.ankle - hip;
  const double a = std::atan2(v.x(), -v.y());
  const double wy = -std::hypot(v.x(), v.y());
  // A swing target beyond the stance reach is pulled in smoothly (C1): the swing foot
  // then falls short of its target by a little, the knee never locks straight.
  const double Dmax = kReach * (g.L1 + g.L2), delta = kSoftReach * (g.L1 + g.L2);
  double D = std::hypot(wy, v.z());
  if (D > Dmax - delta) D = Dmax - delta * std::exp(-(D - (Dmax - delta)) / delta);
  const double k = kPi - std::acos(std::clamp((g.L1 * g.L1 + g.L2 * g.L2 - D * D) / (2 * g.L1 * g.L2), -1.0, 1.0));
  const double gamma = std::atan2(g.L2 * std::sin(k), g.L1 + g.L2 * std::cos(k));
  const double fl = std::atan2(-v.z(), -wy) - gamma;
  LegPose leg;
  leg.thigh = axis_rotation('Z', a) * axis_rotation('X', fl);
  leg.shank = leg.thigh * axis_rotation('X', k);
  leg.knee = k;
  leg.pitch = f.pitch;
  return leg;
}

// The shank's pitch in the sagittal plane (+ = ankle behind the knee).
double shank_pitch(const Eigen::Matrix3d& shank) {
  const Eigen::Vector3d down = shank * Eigen::Vector3d(0, -1, 0);
  return std::atan2(-down.z(), -down.y());
}

// Foot dofs (rx, rz: M = Rz(rz) Rx(rx)) that put the foot's sagittal points at the
// heights of a foot pitched by `pitch` about X: the y-row of shank * Rz * Rx must be
// (0, cos pitch, -sin pitch), which two angles satisfy exactly.
std::pair<double, double> foot_angles(const Eigen::Matrix3d& shank, double pitch) {
  const Eigen::RowVector3d s = shank.row(1);
  const double rz = std::abs(s[1]) > 1e-9 ? std::atan(-s[0] / s[1]) : std::copysign(kPi / 2, -s[0]);
  const double u1 = -s[0] * std::sin(rz) + s[1] * std::cos(rz), u2 = s[2];
  const double beta = std::atan2(-u2, u1);
  return {pitch - beta, rz};
}

// The lowest point (heel, ankle, ball, toe) of a foot with the given shank and foot dofs.
double lowest_foot_point(const Geometry& g, const Eigen::Vector3d& ankle, const Eigen::Matrix3d& shank, double rx,
                         double rz, double toes) {
  const Eigen::Matrix3d foot = shank * axis_rotation('Z', rz) * axis_rotation('X', rx);
  const Eigen::Vector3d ball = ankle + foot * g.ball;
  const Eigen::Vector3d toe = ball + foot * axis_rotation('X', toes) * Eigen::Vector3d(0, 0, g.toes);
  return std::min({ankle.y(), (ankle + foot * g.heel).y(), ball.y(), toe.y()});
}

// The full leg pose at phase P. In stance the foot's pitch comes from the rocker model and
// the foot dofs put the sole exactly on the ground. In swing the foot dofs (the ankle
// angle relative to the shank) move smoothly from their toe-off values to their
// heel-strike values, reached by mid-swing (the foot dorsiflexes early to clear the
// ground, as in human gait); where the swing foot would still touch the ground the ankle
// target is raised until it does not.
LegPose leg_pose(const Params& p, const Geometry& g, int side, double P, double y0, FootState* state = nullptr) {
  FootState f = foot_state(p, g, side, P);
  LegPose leg = leg_ik(p, g, side, P, y0, f);
  if (f.swing_u < 0) {
    std::tie(leg.foot_rx, leg.foot_rz) = foot_angles(leg.shank, f.pitch);
    if (state) *state = f;
    return leg;
  }
  auto stance_angles = [&](double at) {
    const FootState s = foot_state(p, g, side, at);
    return foot_angles(leg_ik(p, g, side, at, y0, s).shank, s.pitch);
  };
  const auto [rx0, rz0] = stance_angles(f.toe_off_P - 1e-9);
  const auto [rx1, rz1] = stance_angles(f.strike_P + 1e-9);
  const double e = ease(f.swing_u / 0.5);
  leg.foot_rx = rx0 + (rx1 - rx0) * e;
  leg.foot_rz = rz0 + (rz1 - rz0) * ease(f.swing_u);
  for (int iteration = 0; iteration < 12; ++iteration) {
    const double low = lowest_foot_point(g, f.ankle, leg.shank, leg.foot_rx, leg.foot_rz, f.toes);
    if (low >= 0) break;
    f.ankle.y() -= low;
    leg = LegPose{leg_ik(p, g, side, P, y0, f).thigh, leg_ik(p, g, side, P, y0, f).shank,
                  leg_ik(p, g, side, P, y0, f).knee, leg.pitch, leg.foot_rx, leg.foot_rz};
  }
  if (state) *state = f;
  return leg;
}

// Pelvis height offset: the highest y0 for which every stance leg's hip-ankle distance
// over a cycle is at most kReach * (thigh + shank).
double pelvis_height(const Params& p, const Geometry& g) {
  // Below the start of leg_ik's soft clamp, so stance ankles land exactly on target.
  const double reach = (kReach - kSoftReach) * (g.L1 + g.L2);
  double y0 = 1e300;
  const int samples = 720;
  for (int n = 0; n < samples; ++n) {
    const double P = double(n) / samples;
    const RootState r = root_state(p, P, 0.0);
    for (int side = 0; side < 2; ++side) {
      const Eigen::Vector3d hip = r.position + r.rotation * g.hip[side];
      const FootState f = foot_state(p, g, side, P);
      if (!f.stance) continue;  // a swing leg may fall short of its target; stance legs never do
      const Eigen::Vector3d d = hip - f.ankle;
      const double horizontal2 = d.x() * d.x() + d.z() * d.z();
      if (horizontal2 >= reach * reach)
        throw Error("generate_gait: stride " + std::to_string(p.stride * kMetresPerUnit) +
                    " m is out of the legs' reach");
      y0 = std::min(y0, f.ankle.y() + std::sqrt(reach * reach - horizontal2) - hip.y());
    }
  }
  return y0;
}

Params draw_params(bool run, Random& rng, long frames) {
  Params p;
  p.run = run;
  const double m = kUnitsPerMetre;
  if (!run) {
    p.cadence = rng.uniform(0.85, 1.0);
    p.stride = rng.uniform(1.1, 1.35) * m;
    p.duty = rng.uniform(0.58, 0.63);
    p.bob = rng.uniform(0.015, 0.025) * m;
    p.lift = rng.uniform(0.04, 0.07) * m;
    p.sway = rng.uniform(0.015, 0.03) * m;
    p.yaw = rng.uniform(3, 6) * kDeg;
    p.roll = rng.uniform(2, 4) * kDeg;
    p.tilt0 = rng.uniform(3, 7) * kDeg;
    p.tilt = rng.uniform(0.5, 1.5) * kDeg;
    p.lean = rng.uniform(2, 5) * kDeg;
    p.arm_swing = rng.uniform(12, 22) * kDeg;
    p.arm_bias = rng.uniform(0, 6) * kDeg;
    p.elbow0 = rng.uniform(15, 25);
    p.elbow1 = rng.uniform(5, 12);
    p.strike_pitch = -rng.uniform(10, 18) * kDeg;
    p.toe_off_pitch = rng.uniform(35, 45) * kDeg;
    p.heel_rocker_end = 0.17;
    p.heel_off = rng.uniform(0.55, 0.65);
  } else {
    p.cadence = rng.uniform(1.35, 1.5);
    p.stride = rng.uniform(1.8, 2.1) * m;
    p.duty = rng.uniform(0.32, 0.37);
    // Mid-flight curvature of the bob equals gravity: bob * (4 pi f)^2 = g.
    p.bob = 9.81 / std::pow(4 * kPi * p.cadence, 2) * m;
    p.lift = rng.uniform(0.14, 0.20) * m;
    p.sway = rng.uniform(0.01, 0.02) * m;
    p.yaw = rng.uniform(5, 9) * kDeg;
    p.roll = rng.uniform(3, 6) * kDeg;
    p.tilt0 = rng.uniform(6, 10) * kDeg;
    p.tilt = rng.uniform(1, 2) * kDeg;
    p.lean = rng.uniform(6, 10) * kDeg;
    p.arm_swing = rng.uniform(25, 35) * kDeg;
    p.arm_bias = rng.uniform(5, 12) * kDeg;
    p.elbow0 = rng.uniform(80, 95);
    p.elbow1 = rng.uniform(5, 15);
    p.strike_pitch = -rng.uniform(4, 10) * kDeg;
    p.toe_off_pitch = rng.uniform(30, 40) * kDeg;
    p.heel_rocker_end = 0.15;
    p.heel_off = rng.uniform(0.35, 0.45);
  }
  p.step_width = rng.uniform(0.08, 0.14) * m;
  p.abduction = rng.uniform(6, 12) * kDeg;
  p.heading = rng.uniform(-75, 75) * kDeg;
  p.start_phase = rng.uniform();
  p.start = Eigen::Vector2d(rng.uniform(-10, 10), rng.uniform(-20, 0));
  p.frames = frames;
  return p;
}

// Writes the dof angles (degrees) of local rotation `R` (C = identity) into bone b.
void set_rotation(const mocap::ForwardKinematics& fk, Eigen::VectorXd& x, int b, const Eigen::Matrix3d& R) {
  const mocap::Bone& bone = fk.skeleton().bones[b];
  const Eigen::Matrix3d M = fk.axis_matrix(b).transpose() * R * fk.axis_matrix(b);
  const Eigen::Vector3d xyz = euler_angles(M, "XYZ") / kDeg;  // M = Rz Ry Rx
  for (size_t d = 0; d < bone.dofs.size(); ++d) x[fk.channel_offset(b) + static_cast<long>(d)] = xyz[bone.dofs[d][1] - 'x'];
}

// `R` to the power 1/n (same axis, 1/n of the angle).
Eigen::Matrix3d root_of(const Eigen::Matrix3d& R, double n) {
  Eigen::AngleAxisd aa(R);
  return Eigen::AngleAxisd(aa.angle() / n, aa.axis()).toRotationMatrix();
}

GaitTrial make_trial(const mocap::Skeleton& skeleton, const mocap::ForwardKinematics& fk, const Geometry& g,
                     const Params& p, const GaitOptions& options, Random& rng, const std::string& name) {
  auto bone = [&](const char* n) { return skeleton.find_bone(n); };
  const double y0 = pelvis_height(p, g);
  const long T = p.frames;
  const int C = fk.channel_count();
  GaitTrial trial;
  trial.name = name;
  trial.activity = p.run ? "run" : "walk";
  trial.stride_metres = p.stride * kMetresPerUnit;
  trial.cadence_hz = p.cadence;
  trial.duty_factor = p.duty;
  trial.motion.frames_per_second = options.frames_per_second;
  trial.motion.channels.resize(T, C);
  const Eigen::Matrix3d heading = axis_rotation('Y', p.heading);
  const char* femur[2] = {"lfemur", "rfemur"};
  const char* tibia[2] = {"ltibia", "rtibia"};
  const char* foot[2] = {"lfoot", "rfoot"};
  const char* toes[2] = {"ltoes", "rtoes"};
  std::vector<double> Q(T);
  for (long t = 0; t < T; ++t) {
    const double P = p.start_phase + p.cadence * double(t) / options.frames_per_second;
    Q[t] = P;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(C);
    const RootState r = root_state(p, P, y0);
    // Root: world position and rotation (heading applied), RX RY RZ with M = Rz Ry Rx.
    const Eigen::Vector3d world = heading * (r.position - Eigen::Vector3d(0, 0, 0)) +
                                  Eigen::Vector3d(p.start.x(), 0, p.start.y());
    x.head<3>() = world;
    x.segment<3>(3) = euler_angles(heading * r.rotation, "XYZ") / kDeg;
    // Legs: exact inverse kinematics; hipjoint has no dofs, so the femur's parent
    // rotation is the pelvis's.
    for (int side = 0; side < 2; ++side) {
      FootState f;
      const LegPose leg = leg_pose(p, g, side, P, y0, &f);
      set_rotation(fk, x, bone(femur[side]), r.rotation.transpose() * leg.thigh);
      x[fk.channel_offset(bone(tibia[side]))] = leg.knee / kDeg;
      x[fk.channel_offset(bone(foot[side]))] = leg.foot_rx / kDeg;
      x[fk.channel_offset(bone(foot[side])) + 1] = leg.foot_rz / kDeg;
      x[fk.channel_offset(bone(toes[side]))] = f.toes / kDeg;
    }
    // Trunk: the thorax counter-rotates the pelvis's yaw and leans; spread over 3 bones.
    const double ph = frac(P);
    const double yaw = p.yaw * std::cos(2 * kPi * ph);
    const Eigen::Matrix3d thorax = axis_rotation('Y', -0.6 * yaw) * axis_rotation('X', p.lean);
    const Eigen::Matrix3d spine = root_of(r.rotation.transpose() * thorax, 3);
    for (const char* b : {"lowerback", "upperback", "thorax"}) set_rotation(fk, x, bone(b), spine);
    // Neck and head keep the gaze level and forward.
    const Eigen::Matrix3d neck = root_of(thorax.transpose() * axis_rotation('X', -0.3 * p.lean), 3);
    for (const char* b : {"lowerneck", "upperneck", "head"}) set_rotation(fk, x, bone(b), neck);
    // Arms swing in counter-phase with the legs: the right arm is back at right heel strike.
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? 1.0 : -1.0;  // left, right
      const double swing = p.arm_bias + sign * p.arm_swing * std::cos(2 * kPi * ph);
      const Eigen::Matrix3d clavicle = axis_rotation('Z', sign * 3 * kDeg) * axis_rotation('Y', -sign * 3 * kDeg);
      const Eigen::Matrix3d arm = axis_rotation('X', -swing) * axis_rotation('Z', -sign * (kPi / 2 - p.abduction));
      const std::string s = side == 0 ? "l" : "r";
      set_rotation(fk, x, bone((s + "clavicle").c_str()), clavicle);
      set_rotation(fk, x, bone((s + "humerus").c_str()), clavicle.transpose() * arm);
      x[fk.channel_offset(bone((s + "radius").c_str()))] = p.elbow0 + p.elbow1 * (swing - p.arm_bias) / p.arm_swing;
      x[fk.channel_offset(bone((s + "wrist").c_str()))] = -10;
      x[fk.channel_offset(bone((s + "hand").c_str()))] = -5;
      x[fk.channel_offset(bone((s + "fingers").c_str()))] = 10;
      x[fk.channel_offset(bone((s + "thumb").c_str()))] = 5;
      x[fk.channel_offset(bone((s + "thumb").c_str())) + 1] = -5 * sign;
    }
    trial.motion.channels.row(t) = x.transpose();
    trial.phase.push_back(2 * kPi * ph);
    trial.left_stance.push_back(foot_state(p, g, 0, P).stance);
    trial.right_stance.push_back(foot_state(p, g, 1, P).stance);
  }
  // Measurement-like jitter on every angle.
  if (options.noise_degrees > 0)
    for (long t = 0; t < T; ++t)
      for (int c = 3; c < C; ++c) trial.motion.channels(t, c) += options.noise_degrees * rng.normal();
  // Re-solve the root height so that the lowest point of the stance feet is on the ground
  // (the jitter and the 2-dof ankle move it by millimetres); in flight interpolate.
  std::vector<double> correction(T, 0.0);
  std::vector<bool> known(T, false);
  for (long t = 0; t < T; ++t) {
    if (!trial.left_stance[t] && !trial.right_stance[t]) continue;
    const mocap::Pose pose = fk.pose(trial.motion.channels.row(t).transpose());
    double lowest = 1e300;
    if (trial.left_stance[t]) lowest = std::min(lowest, foot_points(skeleton, pose, Side::left).lowest());
    if (trial.right_stance[t]) lowest = std::min(lowest, foot_points(skeleton, pose, Side::right).lowest());
    correction[t] = -lowest;
    known[t] = true;
  }
  for (long t = 0; t < T; ++t) {
    if (known[t]) continue;
    long a = t, b = t;
    while (a >= 0 && !known[a]) --a;
    while (b < T && !known[b]) ++b;
    if (a >= 0 && b < T) correction[t] = correction[a] + (correction[b] - correction[a]) * double(t - a) / double(b - a);
    else if (a >= 0) correction[t] = correction[a];
    else if (b < T) correction[t] = correction[b];
  }
  for (long t = 0; t < T; ++t) trial.motion.channels(t, 1) += correction[t];
  for (long t = 1; t < T; ++t) {
    if (!trial.right_stance[t - 1] && trial.right_stance[t]) trial.right_contacts.push_back(t);
    if (!trial.left_stance[t - 1] && trial.left_stance[t]) trial.left_contacts.push_back(t);
    if (trial.right_stance[t - 1] && !trial.right_stance[t]) trial.right_toe_offs.push_back(t);
    if (trial.left_stance[t - 1] && !trial.left_stance[t]) trial.left_toe_offs.push_back(t);
  }
  trial.motion.frame_numbers.resize(T);
  for (long t = 0; t < T; ++t) trial.motion.frame_numbers[t] = t + 1;
  return trial;
}

}  // namespace

double FootPoints::lowest() const { return std::min({heel.y(), ankle.y(), ball.y(), toe.y()}); }

FootPoints foot_points(const mocap::Skeleton& skeleton, const mocap::Pose& pose, Side side) {
  const std::string s = side == Side::left ? "l" : "r";
  const int tibia = skeleton.find_bone(s + "tibia"), foot = skeleton.find_bone(s + "foot"),
            toes = skeleton.find_bone(s + "toes");
  if (tibia < 0 || foot < 0 || toes < 0)
    throw Error("foot_points: skeleton '" + skeleton.name + "' lacks " + s + "tibia, " + s + "foot or " + s + "toes");
  const mocap::Bone& f = skeleton.bones[foot];
  const Eigen::Vector3d ball = f.direction * f.length;
  const Eigen::Vector3d heel(0, ball.y(), -kHeelBackMetres / kMetresPerUnit);
  FootPoints p;
  p.ankle = pose.bone_end[tibia];
  p.ball = pose.bone_end[foot];
  p.toe = pose.bone_end[toes];
  p.heel = p.ankle + pose.bone_rotation[foot] * heel;
  return p;
}

GeneratedGait generate_gait(const GaitOptions& options) {
  if (options.walk_trials < 0 || options.walk_trials > 99 || options.run_trials < 0 || options.run_trials > 99 ||
      options.walk_trials + options.run_trials < 1)
    throw Error("generate_gait: walk_trials and run_trials must be in 0..99 with at least one trial, got " +
                std::to_string(options.walk_trials) + " and " + std::to_string(options.run_trials));
  if (!(options.frames_per_second >= 10 && options.frames_per_second <= 240))
    throw Error("generate_gait: frames_per_second must be in [10, 240], got " + std::to_string(options.frames_per_second));
  if (!(options.noise_degrees >= 0 && options.noise_degrees <= 5))
    throw Error("generate_gait: noise_degrees must be in [0, 5], got " + std::to_string(options.noise_degrees));
  GeneratedGait out;
  out.skeleton = cmu_topology_skeleton();
  const mocap::ForwardKinematics fk(out.skeleton);
  const Geometry g = geometry(out.skeleton);
  const double seconds_scale = options.frames_per_second / 30.0;
  const int total = options.walk_trials + options.run_trials;
  for (int n = 0; n < total; ++n) {
    const bool run = n >= options.walk_trials;
    Random rng((std::uint64_t(options.seed) << 20) ^ (0x9E3779B97F4A7C15ULL * std::uint64_t(n + 1)));
    // Lengths at 30 fps: walks 80-115 frames and the last walk 125 (like CMU 35_29, the
    // protocol's test sequence); runs 38-48 frames (like CMU's jogs).
    long frames = run ? 38 + long(rng.uniform() * 11) : 80 + long(rng.uniform() * 36);
    if (!run && n == options.walk_trials - 1) frames = 125;
    frames = std::lround(double(frames) * seconds_scale);
    const Params p = draw_params(run, rng, frames);
    char name[16];
    std::snprintf(name, sizeof name, "gen_%02d", n + 1);
    out.trials.push_back(make_trial(out.skeleton, fk, g, p, options, rng, name));
  }
  return out;
}

}  // namespace tclvm::synth
