#include "data/gait_analysis.h"

#include <algorithm>
#include <cmath>

#include "mocap/kinematics.h"
#include "util/error.h"

namespace tclvm::data {

namespace {
// How far down (as a fraction of the drop from the forward-most frame to the stance minimum)
// the ankle must have come for the foot to count as landed.
constexpr double kTouchdownFraction = 0.5;

// Local maxima of s that are the largest within +-half_window frames and above the
// signal's median (a swing-end, not a wobble in stance).
std::vector<long> strike_frames(const Eigen::VectorXd& s, long half_window) {
  std::vector<double> sorted(s.data(), s.data() + s.size());
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  std::vector<long> peaks;
  const long T = s.size();
  for (long t = 0; t < T; ++t) {
    if (s[t] <= median) continue;
    bool is_max = true;
    for (long u = std::max(0L, t - half_window); u <= std::min(T - 1, t + half_window) && is_max; ++u)
      if (s[u] > s[t] || (s[u] == s[t] && u < t)) is_max = false;
    // A maximum at the clip's edge may be a cut-off swing, not a strike.
    if (is_max && t > 0 && t < T - 1) peaks.push_back(t);
  }
  return peaks;
}
}  // namespace

FootContacts detect_foot_contacts(const mocap::Skeleton& skeleton, const mocap::Motion& motion,
                                  long min_step_frames) {
  const int rfoot = skeleton.find_bone("rfoot"), lfoot = skeleton.find_bone("lfoot");
  if (rfoot < 0 || lfoot < 0)
    throw Error("foot contacts: skeleton '" + skeleton.name + "' has no rfoot/lfoot bones");
  const long T = motion.frame_count();
  if (T < 3) throw Error("foot contacts: motion " + motion.source.string() + " has " + std::to_string(T) + " frames, need >= 3");
  if (min_step_frames <= 0) min_step_frames = std::max(2L, std::lround(0.4 * motion.frames_per_second));
  const Eigen::MatrixXd J = mocap::joint_positions(skeleton, motion);
  // Joint 1 + b ends bone b; the ankle is where the foot bone starts (the tibia's end),
  // so take the foot bone's end, the ball of the foot, which leads at heel strike.
  auto joint = [&](long t, int j) { return Eigen::Vector3d(J(t, 3 * j), J(t, 3 * j + 1), J(t, 3 * j + 2)); };
  // The vertical axis is Y in CMU data; the walking direction is the root's horizontal
  // velocity (central differences), which also handles curved paths.
  Eigen::VectorXd sr(T), sl(T);
  for (long t = 0; t < T; ++t) {
    const long a = std::max(0L, t - 2), b = std::min(T - 1, t + 2);
    Eigen::Vector3d v = joint(b, 0) - joint(a, 0);
    v.y() = 0;
    if (v.norm() < 1e-9) v = Eigen::Vector3d::UnitZ();  // standing still: any direction
    v.normalize();
    sr[t] = (joint(t, 1 + rfoot) - joint(t, 0)).dot(v);
    sl[t] = (joint(t, 1 + lfoot) - joint(t, 0)).dot(v);
  }
  const long half = std::max(1L, min_step_frames / 2);
  // The foot reaches furthest forward just before it lands: the strike is the first frame
  // after that where the ankle (the tibia's end) has come down to its stance height.
  const int rtibia = skeleton.find_bone("rtibia"), ltibia = skeleton.find_bone("ltibia");
  auto touchdown = [&](const std::vector<long>& peaks, int tibia) {
    std::vector<long> out;
    for (long t0 : peaks) {
      const long end = std::min(T - 1, t0 + half);
      double lo = joint(t0, 1 + tibia).y();
      for (long t = t0; t <= end; ++t) lo = std::min(lo, joint(t, 1 + tibia).y());
      const double threshold = lo + kTouchdownFraction * (joint(t0, 1 + tibia).y() - lo);
      long t = t0;
      while (t < end && joint(t, 1 + tibia).y() > threshold) ++t;
      // A clip that ends while the foot is still coming down has no strike there.
      const bool truncated = t0 + half > T - 1;
      if (truncated && (t == end || joint(end, 1 + tibia).y() < joint(end - 1, 1 + tibia).y())) continue;
      out.push_back(t);
    }
    return out;
  };
  if (rtibia < 0 || ltibia < 0)
    throw Error("foot contacts: skeleton '" + skeleton.name + "' has no rtibia/ltibia bones");
  return {touchdown(strike_frames(sr, half), rtibia), touchdown(strike_frames(sl, half), ltibia)};
}

std::vector<double> phase_from_contacts(long frames, const FootContacts& c) {
  // Anchors (frame, unwrapped phase): right strikes at 2 pi k, left strikes at pi + 2 pi k.
  std::vector<std::pair<double, int>> events;  // (frame, 0 right / 1 left)
  for (long f : c.right) events.emplace_back(double(f), 0);
  for (long f : c.left) events.emplace_back(double(f), 1);
  std::sort(events.begin(), events.end());
  if (c.right.empty() || events.size() < 2)
    throw Error("phase: need a right heel strike and at least two strikes in all, found " +
                std::to_string(c.right.size()) + " right and " + std::to_string(c.left.size()) + " left");
  std::vector<std::pair<double, double>> anchors;
  double phase = events[0].second == 0 ? 0.0 : M_PI;
  anchors.emplace_back(events[0].first, phase);
  for (std::size_t i = 1; i < events.size(); ++i) {
    // Alternating feet advance by pi; the same foot twice (a missed strike) by 2 pi.
    phase += events[i].second == events[i - 1].second ? 2 * M_PI : M_PI;
    if (events[i].first == events[i - 1].first) continue;
    anchors.emplace_back(events[i].first, phase);
  }
  const double rate = (anchors.back().second - anchors.front().second) /
                      std::max(1.0, anchors.back().first - anchors.front().first);
  std::vector<double> out(frames);
  std::size_t k = 0;
  for (long t = 0; t < frames; ++t) {
    double p;
    if (t <= anchors.front().first || anchors.size() == 1) {
      p = anchors.front().second + rate * (t - anchors.front().first);
    } else if (t >= anchors.back().first) {
      p = anchors.back().second + rate * (t - anchors.back().first);
    } else {
      while (anchors[k + 1].first < t) ++k;
      const auto& [f0, p0] = anchors[k];
      const auto& [f1, p1] = anchors[k + 1];
      p = p0 + (p1 - p0) * (t - f0) / (f1 - f0);
    }
    p = std::fmod(p, 2 * M_PI);
    out[t] = p < 0 ? p + 2 * M_PI : p;
  }
  return out;
}

TrialGait trial_gait(const Trial& trial, const mocap::Skeleton& skeleton) {
  TrialGait g;
  if (!trial.phase.empty()) {  // generated: ground truth
    g.phase = trial.phase;
    g.right_contacts = trial.right_contacts;
    g.left_contacts = trial.left_contacts;
    return g;
  }
  if (!trial.motion)
    throw Error("gait of trial " + trial.name + ": no channels kept to extract it from");
  FootContacts c = detect_foot_contacts(skeleton, *trial.motion);
  const std::vector<double> frame_phase = phase_from_contacts(trial.motion->frame_count(), c);
  // Row r of Y is channel frame r + 1.
  g.phase.assign(frame_phase.begin() + 1, frame_phase.end());
  for (long f : c.right)
    if (f >= 1) g.right_contacts.push_back(f - 1);
  for (long f : c.left)
    if (f >= 1) g.left_contacts.push_back(f - 1);
  return g;
}

DatasetGait dataset_gait(const Dataset& dataset) {
  if (!dataset.skeleton) throw Error("dataset gait: the data set has no skeleton");
  DatasetGait out;
  out.phase.resize(dataset.frame_count());
  out.transitions.names = {"right_contact", "left_contact"};
  out.transitions.rows.assign(2, {});
  long row = 0;
  for (const auto& t : dataset.trials) {
    const TrialGait g = trial_gait(t, *dataset.skeleton);
    if (static_cast<long>(g.phase.size()) != t.frame_count())
      throw Error("dataset gait: trial " + t.name + " has " + std::to_string(t.frame_count()) +
                  " rows but " + std::to_string(g.phase.size()) + " phases");
    for (long r = 0; r < t.frame_count(); ++r) out.phase[row + r] = g.phase[r];
    for (long r : g.right_contacts) out.transitions.rows[0].push_back(row + r);
    for (long r : g.left_contacts) out.transitions.rows[1].push_back(row + r);
    row += t.frame_count();
  }
  return out;
}

}  // namespace tclvm::data
