#include "data/gait_measures.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "data/simulated_motion.h"
#include "mocap/kinematics.h"
#include "util/error.h"
#include "util/lists.h"

namespace tclvm::data {

namespace {
// A foot is on the ground when its lowest point (ankle, ball or toes) is within this of
// the motion's ground level: above mocap marker noise and the stance foot's roll, below
// the clearance of a running flight (>= 5 cm).
constexpr double kContactMetres = 0.035;
// The legs alternate when the feet pass each other by more than this fraction of a leg's
// length on both sides (hysteresis, so a standing or frozen leg's jitter is no stride).
constexpr double kStrideHysteresis = 0.1;
constexpr double kGroundPercentile = 0.2;

int bone(const mocap::Skeleton& s, const char* name) {
  const int b = s.find_bone(name);
  if (b < 0) throw Error(std::string("gait measures: skeleton '") + s.name + "' has no bone '" + name + "'");
  return b;
}

struct Legs {
  int hip_r, femur_r, tibia_r, foot_r, toes_r;
  int hip_l, femur_l, tibia_l, foot_l, toes_l;
  explicit Legs(const mocap::Skeleton& s)
      : hip_r(bone(s, "rhipjoint")), femur_r(bone(s, "rfemur")), tibia_r(bone(s, "rtibia")), foot_r(bone(s, "rfoot")),
        toes_r(bone(s, "rtoes")), hip_l(bone(s, "lhipjoint")), femur_l(bone(s, "lfemur")), tibia_l(bone(s, "ltibia")),
        foot_l(bone(s, "lfoot")), toes_l(bone(s, "ltoes")) {}
};

// Frames where the feet pass each other (the sign of their fore-aft separation flips by more
// than the hysteresis): two per gait cycle.
std::vector<long> foot_crossings(const Eigen::VectorXd& separation, double hysteresis) {
  std::vector<long> events;
  int state = 0;
  for (long t = 0; t < separation.size(); ++t) {
    const int s = separation[t] > hysteresis ? 1 : separation[t] < -hysteresis ? -1 : 0;
    if (s == 0) continue;
    if (state != 0 && s != state) events.push_back(t);
    state = s;
  }
  return events;
}

// The half-period (frames between crossings) each frame lies in; infinite without two
// crossings. Before the first and after the last crossing, an open interval longer than its
// closed neighbour counts as it is (legs that stop alternating slow down the measure).
std::vector<double> half_periods(const std::vector<long>& e, long frames) {
  std::vector<double> hp(frames, std::numeric_limits<double>::infinity());
  if (e.size() < 2) return hp;
  for (long t = 0; t < frames; ++t) {
    if (t < e.front()) {
      hp[t] = std::max<double>(e[1] - e[0], e.front());
    } else if (t >= e.back()) {
      hp[t] = std::max<double>(e.back() - e[e.size() - 2], frames - e.back());
    } else {
      const auto k = std::upper_bound(e.begin(), e.end(), t) - e.begin();
      hp[t] = e[k] - e[k - 1];
    }
  }
  return hp;
}
}  // namespace

std::vector<GaitWindow> gait_windows(const Eigen::MatrixXd& poses, const mocap::Skeleton& skeleton,
                                     const GaitMeasureOptions& o) {
  if (o.window < 2) throw Error("gait measures: window of " + std::to_string(o.window) + " frames, need >= 2");
  if (!(o.frames_per_second > 0)) throw Error("gait measures: frames per second must be > 0");
  if (poses.rows() < o.window)
    throw Error("gait measures: " + std::to_string(poses.rows()) + " poses, fewer than one window of " +
                std::to_string(o.window));
  const Legs legs(skeleton);
  // motion_from_poses checks the shape and finiteness.
  const Eigen::MatrixXd J = mocap::joint_positions(skeleton, motion_from_poses(poses, {}, o.frames_per_second));
  const long T = J.rows();
  const double metres_per_unit = 0.0254 / skeleton.length_unit;  // ASF: length_unit units per inch
  const auto joint = [&](long t, int b) {  // end of bone b
    return Eigen::Vector3d(J(t, 3 * (1 + b)), J(t, 3 * (1 + b) + 1), J(t, 3 * (1 + b) + 2));
  };
  const auto root = [&](long t) { return Eigen::Vector3d(J(t, 0), J(t, 1), J(t, 2)); };
  const auto flexion = [&](long t, int hip, int femur, int tibia) {
    const Eigen::Vector3d thigh = joint(t, femur) - joint(t, hip), shank = joint(t, tibia) - joint(t, femur);
    return std::acos(std::clamp(thigh.normalized().dot(shank.normalized()), -1.0, 1.0)) * 180 / M_PI;
  };
  const auto lowest = [&](long t, int tibia, int foot, int toes) {
    return std::min({joint(t, tibia).y(), joint(t, foot).y(), joint(t, toes).y()});
  };

  Eigen::VectorXd knee_r(T), knee_l(T), foot_r(T), foot_l(T), separation(T);
  double leg_length = 0;
  for (long t = 0; t < T; ++t) {
    knee_r[t] = flexion(t, legs.hip_r, legs.femur_r, legs.tibia_r);
    knee_l[t] = flexion(t, legs.hip_l, legs.femur_l, legs.tibia_l);
    foot_r[t] = lowest(t, legs.tibia_r, legs.foot_r, legs.toes_r);
    foot_l[t] = lowest(t, legs.tibia_l, legs.foot_l, legs.toes_l);
    // Forward = up x (right hip -> left hip): the pelvis's facing, defined even when the
    // body does not travel.
    Eigen::Vector3d lateral = joint(t, legs.hip_l) - joint(t, legs.hip_r);
    lateral.y() = 0;
    const Eigen::Vector3d forward = Eigen::Vector3d::UnitY().cross(lateral).normalized();
    separation[t] = (joint(t, legs.foot_r) - joint(t, legs.foot_l)).dot(forward);
    leg_length = std::max(leg_length, (joint(t, legs.femur_r) - joint(t, legs.hip_r)).norm() +
                                          (joint(t, legs.tibia_r) - joint(t, legs.femur_r)).norm());
  }
  // Ground level around each frame: a low percentile of the lower foot's height within
  // half a second either side. A stance of either foot fills at least a third of any such
  // second of walking or running, so the percentile falls on a stance foot, not on a frame
  // of marker noise or a swing foot that the pose vector's folded knee angle (asin of a
  // flexion over 90 degrees) puts too low; a local level also follows a floor that is not
  // quite level in the capture volume.
  const long reach = std::max(1L, std::lround(0.5 * o.frames_per_second));
  Eigen::VectorXd ground(T);
  std::vector<double> around;
  for (long t = 0; t < T; ++t) {
    around.clear();
    for (long u = std::max(0L, t - reach); u <= std::min(T - 1, t + reach); ++u)
      around.push_back(std::min(foot_r[u], foot_l[u]));
    const auto k = around.begin() + static_cast<long>(kGroundPercentile * (around.size() - 1));
    std::nth_element(around.begin(), k, around.end());
    ground[t] = *k;
  }
  const double tolerance = kContactMetres / metres_per_unit;
  const std::vector<double> hp = half_periods(foot_crossings(separation, kStrideHysteresis * leg_length), T);

  std::vector<GaitWindow> out;
  for (long first = 0; first + o.window <= T; first += o.window) {
    GaitWindow w;
    w.first = first;
    w.frames = o.window;
    const long last = first + o.window - 1;
    Eigen::Vector3d travel = root(last) - root(first);
    travel.y() = 0;
    const double seconds = (o.window - 1) / o.frames_per_second;
    w.speed_kmh = travel.norm() * metres_per_unit / seconds * 3.6;
    double hz = 0;
    long flight = 0;
    for (long t = first; t <= last; ++t) {
      hz += std::isfinite(hp[t]) ? o.frames_per_second / (2 * hp[t]) : 0.0;
      flight += foot_r[t] > ground[t] + tolerance && foot_l[t] > ground[t] + tolerance;
    }
    w.stride_hz = hz / o.window;
    w.stride_m = w.stride_hz > 0 ? w.speed_kmh / 3.6 / w.stride_hz : 0.0;
    const auto range = [&](const Eigen::VectorXd& k) {
      return k.segment(first, o.window).maxCoeff() - k.segment(first, o.window).minCoeff();
    };
    w.knee_range_deg = 0.5 * (range(knee_r) + range(knee_l));
    w.flight_fraction = double(flight) / o.window;
    out.push_back(w);
  }
  return out;
}

Eigen::Vector4d gait_features(const GaitWindow& w) {
  return {w.speed_kmh, w.stride_hz, w.knee_range_deg, w.flight_fraction};
}

std::vector<GaitProfile> gait_profiles(const std::vector<GaitWindow>& windows,
                                       const std::vector<std::string>& activities) {
  require_paired("gait profiles", windows.size(), "windows", activities.size(), "labels");
  std::vector<GaitProfile> out;
  for (std::size_t i = 0; i < windows.size(); ++i) {
    auto it = std::find_if(out.begin(), out.end(), [&](const GaitProfile& p) { return p.activity == activities[i]; });
    if (it == out.end()) {
      out.push_back({activities[i], {}, Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero(), 0, {}});
      it = out.end() - 1;
    }
    const GaitWindow& w = windows[i];
    it->training.push_back(w);
    it->mean.speed_kmh += w.speed_kmh;
    it->mean.stride_hz += w.stride_hz;
    it->mean.stride_m += w.stride_m;
    it->mean.knee_range_deg += w.knee_range_deg;
    it->mean.flight_fraction += w.flight_fraction;
    it->mean.frames += w.frames;
    ++it->windows;
  }
  if (out.empty()) throw Error("gait profiles: no training windows");
  for (auto& p : out) {
    const double n = double(p.windows);
    p.mean.speed_kmh /= n, p.mean.stride_hz /= n, p.mean.stride_m /= n, p.mean.knee_range_deg /= n;
    p.mean.flight_fraction /= n;
    p.mean.frames = static_cast<long>(std::lround(p.mean.frames / n));
    p.mean_features = gait_features(p.mean);
  }
  for (std::size_t i = 0; i < windows.size(); ++i) {
    auto& p = *std::find_if(out.begin(), out.end(), [&](const GaitProfile& q) { return q.activity == activities[i]; });
    p.sd_features += (gait_features(windows[i]) - p.mean_features).cwiseAbs2();
  }
  for (auto& p : out) p.sd_features = (p.sd_features / std::max(1.0, double(p.windows - 1))).cwiseSqrt();
  return out;
}

GaitWindow profile_at_speed(const GaitProfile& p, double speed_kmh, int k) {
  if (k < 1) throw Error("gait profile at a speed: k = " + std::to_string(k) + ", need >= 1");
  if (p.training.empty()) throw Error("gait profile '" + p.activity + "' keeps no training windows");
  std::vector<GaitWindow> w = p.training;
  const auto n = std::min<std::size_t>(static_cast<std::size_t>(k), w.size());
  std::partial_sort(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(n), w.end(), [&](const GaitWindow& a, const GaitWindow& b) {
    return std::abs(a.speed_kmh - speed_kmh) < std::abs(b.speed_kmh - speed_kmh);
  });
  GaitWindow m;
  for (std::size_t i = 0; i < n; ++i) {
    m.speed_kmh += w[i].speed_kmh / double(n);
    m.stride_hz += w[i].stride_hz / double(n);
    m.stride_m += w[i].stride_m / double(n);
    m.knee_range_deg += w[i].knee_range_deg / double(n);
    m.flight_fraction += w[i].flight_fraction / double(n);
  }
  m.frames = w[0].frames;
  return m;
}

std::vector<GaitProfile> dataset_gait_profiles(const Dataset& d, const GaitMeasureOptions& o) {
  if (!d.skeleton) throw Error("gait profiles: the data set has no skeleton");
  std::vector<GaitWindow> windows;
  std::vector<std::string> labels;
  for (const auto& t : d.trials) {
    if (t.Y.rows() < o.window) continue;
    for (const auto& w : gait_windows(t.Y, *d.skeleton, o)) {
      windows.push_back(w);
      labels.push_back(t.activity);
    }
  }
  return gait_profiles(windows, labels);
}

std::string classify_gait(const GaitWindow& w, const std::vector<GaitProfile>& profiles) {
  if (profiles.empty()) throw Error("gait classification: no profiles");
  // Pooled spread per measure; floored at a small part of the measure's scale so that a
  // measure constant within every activity (a walk's flight fraction) does not divide by 0.
  Eigen::Vector4d var = Eigen::Vector4d::Zero(), scale = Eigen::Vector4d::Zero();
  for (const auto& p : profiles) {
    var += p.sd_features.cwiseAbs2();
    scale = scale.cwiseMax(p.mean_features.cwiseAbs());
  }
  const Eigen::Vector4d sd = (var / double(profiles.size())).cwiseSqrt().cwiseMax(0.05 * scale).cwiseMax(1e-9);
  const Eigen::Vector4d f = gait_features(w);
  double best = std::numeric_limits<double>::infinity();
  std::string label;
  for (const auto& p : profiles) {
    const double d = ((f - p.mean_features).array() / sd.array()).square().sum();
    if (d < best) best = d, label = p.activity;
  }
  return label;
}

const GaitProfile& gait_profile(const std::vector<GaitProfile>& profiles, const std::string& activity) {
  for (const auto& p : profiles)
    if (p.activity == activity) return p;
  std::string list;
  for (const auto& p : profiles) list += (list.empty() ? "" : ", ") + p.activity;
  throw Error("gait profiles: no activity '" + activity + "' (have: " + list + ")");
}

}  // namespace tclvm::data
