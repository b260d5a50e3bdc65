// The generated gait: see gait.h for the model. Everything is computed in the walker's
// course frame (X left, Y up, Z forward at the start, ASF units; a turning course bends
// to the left or right from there) and turned to the trial's heading at the end; local
// joint rotations do not depend on the heading.
#include "synth/gait.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <tuple>

#include "synth/gait_relations.h"
#include "synth/random.h"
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
  double curvature = 0;     // of the course, per unit (+ turns left)
  double heading = 0;       // radians about +Y
  double start_phase = 0;   // cycles
  Eigen::Vector2d start{0, 0};  // (x, z) of the pelvis at phase 0 (units)
  long frames = 0;
};

// A station of the course: where the walker is and which way it faces after travelling
// s units along it. A point (x, y, s + dz) of the straight walk maps rigidly to
// origin + turn * (x, y, dz): the course is the straight walk bent onto a circle.
struct Station {
  Eigen::Vector3d origin;
  Eigen::Matrix3d turn;
  double yaw = 0;
  Eigen::Vector3d place(const Eigen::Vector3d& straight, double s) const {
    return origin + turn * (straight - Eigen::Vector3d(0, 0, s));
  }
};

Station station(const Params& p, double s) {
  Station st;
  st.yaw = p.curvature * s;
  st.turn = axis_rotation('Y', st.yaw);
  // Forward at s is (sin k s, 0, cos k s); its integral is the circle of radius 1/k.
  st.origin = p.curvature == 0 ? Eigen::Vector3d(0, 0, s)
                               : Eigen::Vector3d((1 - std::cos(st.yaw)) / p.curvature, 0, std::sin(st.yaw) / p.curvature);
  return st;
}

struct Geometry {
  double L1 = 0, L2 = 0;
  Eigen::Vector3d ball;   // ankle -> ball in the rest pose
  Eigen::Vector3d heel;   // ankle -> heel in the rest pose
  double toes = 0;        // toes length
  Eigen::Vector3d hip[2];  // pelvis centre -> hip centre (rest), [left, right]
};

// The heel's distance behind the ankle (ASF units): the reference foot's, scaled with
// the foot bone.
double heel_back(const mocap::Bone& foot) { return kHeelBackMetres / kFootMetres * foot.length; }

Geometry geometry(const mocap::Skeleton& s) {
  auto bone = [&](const char* name) -> const mocap::Bone& { return s.bones[s.find_bone(name)]; };
  Geometry g;
  g.L1 = bone("lfemur").length;
  g.L2 = bone("ltibia").length;
  g.ball = bone("lfoot").direction * bone("lfoot").length;
  g.heel = Eigen::Vector3d(0, g.ball.y(), -heel_back(bone("lfoot")));
  g.toes = bone("ltoes").length;
  g.hip[0] = bone("lhipjoint").direction * bone("lhipjoint").length;
  g.hip[1] = bone("rhipjoint").direction * bone("rhipjoint").length;
  return g;
}

struct FootState {
  Eigen::Vector3d ankle;  // course frame
  double yaw = 0;    // the foot's heading on the course (fixed through stance)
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
  // Each stance is a straight one placed rigidly at the station where its heel lands.
  auto landing = [&](double stride) { return station(p, heel_strike(stride).z()); };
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
    const Station st = landing(m);
    f.yaw = st.yaw;
    if (u < p.heel_rocker_end) {  // heel rocker: the heel stays put, the foot comes down
      f.pitch = p.strike_pitch * (1 - ease(u / p.heel_rocker_end));
      f.ankle = st.place(ankle_at_heel(heel, f.pitch), heel.z());
    } else if (u < p.heel_off) {  // foot flat
      f.pitch = 0;
      f.ankle = st.place(ankle_at_heel(heel, 0), heel.z());
    } else {  // forefoot rocker: the heel rises about the ball, the toes stay flat
      f.pitch = p.toe_off_pitch * ease((u - p.heel_off) / (1 - p.heel_off));
      f.ankle = st.place(ankle_at_ball(heel, f.pitch), heel.z());
      f.toes = -f.pitch;
    }
    return f;
  }
  // Swing: from toe-off to the next heel strike along a lifted arc.
  const double u = (q - p.duty) / (1 - p.duty);
  const Station s0 = landing(m), s1 = landing(m + 1);
  const Eigen::Vector3d a0 = s0.place(ankle_at_ball(heel_strike(m), p.toe_off_pitch), heel_strike(m).z());
  const Eigen::Vector3d a1 = s1.place(ankle_at_heel(heel_strike(m + 1), p.strike_pitch), heel_strike(m + 1).z());
  const double w = 1 - std::pow(1 - u, 1.6);  // lift peaks early in swing (u ~ 0.35)
  f.ankle = a0 + (a1 - a0) * ease(u) + Eigen::Vector3d(0, p.lift * std::sin(kPi * w), 0);
  f.yaw = s0.yaw + (s1.yaw - s0.yaw) * ease(u);
  f.toes = -p.toe_off_pitch * (1 - ease(u / 0.5));
  f.swing_u = u;
  f.toe_off_P = std::floor(Q) + offset + p.duty;
  f.strike_P = std::floor(Q) + offset + 1.0;
  return f;
}

struct RootState {
  Eigen::Vector3d position;  // course frame
  Eigen::Matrix3d rotation;  // course frame: the course's turn times the pelvis's own rotation
  Eigen::Matrix3d turn;      // the course's turn at the pelvis
};

RootState root_state(const Params& p, double P, double y0) {
  const double ph = frac(P);
  const double mid = p.duty / 2;  // middle of the right stance
  RootState r;
  // Walks: highest just after mid-stance, lowest in double support; runs: lowest at
  // mid-stance, highest in flight.
  const double bob = p.run ? -p.bob * std::cos(4 * kPi * (ph - mid)) : p.bob * std::cos(4 * kPi * (ph - mid - 0.03));
  const Station st = station(p, p.stride * P);
  r.position = st.place(Eigen::Vector3d(-p.sway * std::cos(2 * kPi * (ph - mid)), y0 + bob, p.stride * P), p.stride * P);
  const double yaw = p.yaw * std::cos(2 * kPi * ph);  // right hip forward at right heel strike
  const double roll = -p.roll * std::cos(2 * kPi * (ph - mid));  // swing-side hip drops
  const double tilt = p.tilt0 + p.tilt * std::cos(4 * kPi * (ph - mid));
  r.turn = st.turn;
  r.rotation = st.turn * axis_rotation('Y', yaw) * axis_rotation('X', tilt) * axis_rotation('Z', roll);
  return r;
}

struct LegPose {
  Eigen::Matrix3d thigh, shank;  // world (heading-frame) rotations of femur and tibia
  double knee = 0;               // radians
  double pitch = 0;              // the foot's world pitch (+ = toe down)
  double foot_rx = 0, foot_rz = 0;  // foot dofs (radians)
};

// Two-link inverse kinematics in the leg's plane, turned to the foot's heading: abduction
// a about +Z, then flexion f and knee k about the leg's X, so that the ankle lands exactly
// on its target and the foot points along the course where it stands.
LegPose leg_ik(const Params& p, const Geometry& g, int side, double P, double y0, const FootState& f) {
  const RootState r = root_state(p, P, y0);
  const Eigen::Vector3d hip = r.position + r.rotation * g.hip[side];
  const Eigen::Matrix3d facing = axis_rotation('Y', f.yaw);
  const Eigen::Vector3d v = facing.transpose() * (f.ankle - hip);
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
  leg.thigh = facing * axis_rotation('Z', a) * axis_rotation('X', fl);
  leg.shank = leg.thigh * axis_rotation('X', k);
  leg.knee = k;
  leg.pitch = f.pitch;
  return leg;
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

// One trial's parameters: the subject's style at this speed (gait_relations.h), with a
// little trial-to-trial variation (a person never walks twice quite alike).
Params draw_params(bool run, double speed, double curvature_per_metre, const Subject& subject, const Geometry& g,
                   Random& rng, long frames) {
  const GaitStyle& s = subject.style;
  const double H = subject.body.stature_metres;
  const double leg = (g.L1 + g.L2) * kMetresPerUnit;
  const double leg_scale = leg / (kThighMetres + kShankMetres);
  const double m = kUnitsPerMetre;
  auto vary = [&](double x, double relative) { return x * (1 + relative * rng.normal()); };
  Params p;
  p.run = run;
  const StrideTiming timing = run ? run_timing(speed, leg, s.run_cadence_gain) : walk_timing(speed, H, s.walk_ratio_gain);
  p.cadence = vary(timing.cadence_hz, 0.015);
  p.stride = speed / p.cadence * m;
  p.duty = timing.duty_factor + 0.005 * rng.normal();
  p.yaw = s.pelvis_gain * vary(pelvic_rotation(run, speed), 0.05) * kDeg;
  p.roll = s.pelvis_gain * vary(pelvic_obliquity(run, speed), 0.05) * kDeg;
  p.lean = (s.lean + vary(trunk_lean(run, speed), 0.1)) * kDeg;
  p.arm_swing = s.arm_swing_gain * vary(arm_swing_amplitude(run, speed), 0.05) * kDeg;
  p.abduction = s.abduction * kDeg;
  if (!run) {
    p.bob = s.bob_gain * vary(walk_vertical_excursion(speed, H), 0.05) / 2 * m;
    p.sway = vary(walk_lateral_excursion(speed, H), 0.05) / 2 * m;
    p.lift = s.lift_gain * (0.025 + 0.025 * speed) * leg_scale * m;
    p.tilt0 = s.pelvic_tilt * kDeg;
    p.tilt = s.pelvis_gain * (0.4 + 0.5 * speed) * kDeg;
    p.arm_bias = s.arm_bias * kDeg;
    p.elbow0 = s.elbow_walk + 5 * (speed - 1.3);
    p.elbow1 = 4 + 5 * speed;
    // The foot strikes steeper and pushes off further the faster the walk.
    p.strike_pitch = -(s.strike_pitch + 5 * (speed - 1.3)) * kDeg;
    p.toe_off_pitch = (s.toe_off_pitch + 6 * (speed - 1.3)) * kDeg;
    p.heel_rocker_end = 0.17;
    p.heel_off = 0.6 - 0.05 * (speed - 1.3);
    p.step_width = s.step_width * m;
  } else {
    // Mid-flight curvature of the bob equals gravity: bob * (4 pi f)^2 = g.
    p.bob = 9.81 / std::pow(4 * kPi * p.cadence, 2) * m;
    p.sway = 0.015 * H / kReferenceStatureMetres * m;
    p.lift = s.lift_gain * (0.08 + 0.03 * speed) * leg_scale * m;
    // Runners tilt the pelvis further forward than walkers (Schache et al. 2002, Hum Mov
    // Sci 21:273-293), which keeps the hip's extension at push-off within its range.
    p.tilt0 = (s.pelvic_tilt + 7) * kDeg;
    p.tilt = s.pelvis_gain * (0.8 + 0.3 * speed) * kDeg;
    p.arm_bias = (s.arm_bias + 5) * kDeg;
    p.elbow0 = s.elbow_run;
    p.elbow1 = 10;
    // Runners land flatter than walkers and push off less far.
    p.strike_pitch = -0.5 * s.strike_pitch * kDeg;
    p.toe_off_pitch = (s.toe_off_pitch - 7 + 3 * (speed - 3)) * kDeg;
    p.heel_rocker_end = 0.15;
    p.heel_off = 0.4;
    p.step_width = 0.7 * s.step_width * m;  // runners narrow their base
  }
  p.curvature = curvature_per_metre * kMetresPerUnit;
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
                     const Params& p, const GaitOptions& options, Random& rng, const std::string& name, int subject) {
  auto bone = [&](const char* n) { return skeleton.find_bone(n); };
  const double y0 = pelvis_height(p, g);
  const long T = p.frames;
  const int C = fk.channel_count();
  GaitTrial trial;
  trial.name = name;
  trial.activity = p.run ? "run" : "walk";
  trial.subject = subject;
  trial.speed_mps = p.stride * kMetresPerUnit * p.cadence;
  trial.turn_curvature = p.curvature / kMetresPerUnit;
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
    // Trunk: the thorax follows the course, counter-rotates the pelvis's yaw and leans;
    // spread over 3 bones.
    const double ph = frac(P);
    const double yaw = p.yaw * std::cos(2 * kPi * ph);
    const Eigen::Matrix3d thorax = r.turn * axis_rotation('Y', -0.6 * yaw) * axis_rotation('X', p.lean);
    const Eigen::Matrix3d spine = root_of(r.rotation.transpose() * thorax, 3);
    for (const char* b : {"lowerback", "upperback", "thorax"}) set_rotation(fk, x, bone(b), spine);
    // Neck and head keep the gaze level and forward.
    const Eigen::Matrix3d neck = root_of(thorax.transpose() * r.turn * axis_rotation('X', -0.3 * p.lean), 3);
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
  const Eigen::Vector3d heel(0, ball.y(), -heel_back(f));
  FootPoints p;
  p.ankle = pose.bone_end[tibia];
  p.ball = pose.bone_end[foot];
  p.toe = pose.bone_end[toes];
  p.heel = p.ankle + pose.bone_rotation[foot] * heel;
  return p;
}

namespace {

// Speeds of n trials, one in each of n equal strata of [lo, hi] in a seeded order (so a
// set covers the range and neighbouring trials are not neighbouring speeds).
std::vector<double> stratified_speeds(int n, double lo, double hi, Random& rng) {
  std::vector<int> order(static_cast<size_t>(std::max(n, 0)));
  std::iota(order.begin(), order.end(), 0);
  for (int i = n - 1; i > 0; --i) std::swap(order[i], order[static_cast<int>(rng.uniform() * (i + 1))]);
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(lo + (hi - lo) * (order[i] + rng.uniform()) / n);
  return v;
}

}  // namespace

SpeedRange speed_range(bool run, double leg_metres) {
  const double froude = std::sqrt(leg_metres / (kThighMetres + kShankMetres));
  return run ? SpeedRange{kRunSpeedMin * froude, kRunSpeedMax * froude}
             : SpeedRange{kWalkSpeedMin * froude, kWalkSpeedMax * froude};
}

GeneratedGait generate_gait(const GaitOptions& options) {
  if (options.subjects < 1 || options.subjects > 20)
    throw Error("generate_gait: subjects must be in 1..20, got " + std::to_string(options.subjects));
  if (options.walk_trials < 0 || options.walk_trials > 99 || options.run_trials < 0 || options.run_trials > 99 ||
      options.walk_trials + options.run_trials < 1)
    throw Error("generate_gait: walk_trials and run_trials must be in 0..99 with at least one trial, got " +
                std::to_string(options.walk_trials) + " and " + std::to_string(options.run_trials));
  if (!(options.frames_per_second >= 10 && options.frames_per_second <= 240))
    throw Error("generate_gait: frames_per_second must be in [10, 240], got " + std::to_string(options.frames_per_second));
  if (!(options.noise_degrees >= 0 && options.noise_degrees <= 5))
    throw Error("generate_gait: noise_degrees must be in [0, 5], got " + std::to_string(options.noise_degrees));
  GeneratedGait out;
  const double seconds_scale = options.frames_per_second / 30.0;
  const int per_subject = options.walk_trials + options.run_trials;
  for (int k = 0; k < options.subjects; ++k) {
    GeneratedSubject subject{draw_subject(options.seed, k), {}};
    subject.skeleton = cmu_topology_skeleton(subject.subject.body);
    if (options.subjects > 1) subject.skeleton.name += "-" + subject.subject.name;
    const mocap::ForwardKinematics fk(subject.skeleton);
    const Geometry g = geometry(subject.skeleton);
    // Walks spread over slow to fast, the last at the subject's comfortable speed (the
    // protocol's test trial, like CMU 35_29, is an ordinary walk); runs from jog to run.
    Random speeds_rng(options.seed, 500000 + static_cast<std::uint64_t>(k));
    const double leg = (g.L1 + g.L2) * kMetresPerUnit;
    const SpeedRange walk = speed_range(false, leg), jog = speed_range(true, leg);
    std::vector<double> walk_speeds = stratified_speeds(options.walk_trials - 1, walk.min, walk.max, speeds_rng);
    if (options.walk_trials > 0) walk_speeds.push_back(subject.subject.style.preferred_walk_speed);
    const std::vector<double> run_speeds = stratified_speeds(options.run_trials, jog.min, jog.max, speeds_rng);
    for (int n = 0; n < per_subject; ++n) {
      const bool run = n >= options.walk_trials;
      Random rng(options.seed, 100 * static_cast<std::uint64_t>(k) + static_cast<std::uint64_t>(n));
      // Lengths at 30 fps: walks 80-115 frames and the last walk 125 (like CMU 35_29, the
      // protocol's test sequence); runs 38-48 frames (like CMU's jogs).
      long frames = run ? 38 + long(rng.uniform() * 11) : 80 + long(rng.uniform() * 36);
      if (!run && n == options.walk_trials - 1) frames = 125;
      frames = std::lround(double(frames) * seconds_scale);
      // About half the trials turn, gently: walks on radii of 7-25 m, runs 12-50 m.
      double curvature = 0;
      const bool turns = rng.uniform() < 0.5;
      const double radius = run ? rng.uniform(12, 50) : rng.uniform(7, 25);
      const double sign = rng.sign();
      if (options.turning && turns) curvature = sign / radius;
      const double speed = run ? run_speeds[n - options.walk_trials] : walk_speeds[n];
      const Params p = draw_params(run, speed, curvature, subject.subject, g, rng, frames);
      char name[32];
      if (options.subjects == 1) std::snprintf(name, sizeof name, "gen_%02d", n + 1);
      else std::snprintf(name, sizeof name, "gen_s%d_%02d", k + 1, n + 1);
      out.trials.push_back(make_trial(subject.skeleton, fk, g, p, options, rng, name, k));
    }
    out.subjects.push_back(std::move(subject));
  }
  out.skeleton = out.subjects.front().skeleton;
  return out;
}

}  // namespace tclvm::synth
