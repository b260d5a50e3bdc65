#include "mocap/pose59.h"

#include <cmath>
#include <numbers>

#include "util/error.h"

namespace tclvm::mocap {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// 0-based channel indices of the root in the CMU layout (order TX TY TZ RX RY RZ).
constexpr int TX = 0, TY = 1, TZ = 2, RX = 3, RY = 4, RZ = 5;

// The CMU subject-35 channel layout the protocol's 1-based indices refer to.
const std::vector<std::string>& cmu_channel_names() {
  static const std::vector<std::string> names = [] {
    const std::vector<std::pair<std::string, std::vector<std::string>>> bones = {
        {"lfemur", {"rx", "ry", "rz"}}, {"ltibia", {"rx"}},         {"lfoot", {"rx", "rz"}},
        {"ltoes", {"rx"}},              {"rfemur", {"rx", "ry", "rz"}}, {"rtibia", {"rx"}},
        {"rfoot", {"rx", "rz"}},        {"rtoes", {"rx"}},          {"lowerback", {"rx", "ry", "rz"}},
        {"upperback", {"rx", "ry", "rz"}}, {"thorax", {"rx", "ry", "rz"}}, {"lowerneck", {"rx", "ry", "rz"}},
        {"upperneck", {"rx", "ry", "rz"}}, {"head", {"rx", "ry", "rz"}},   {"lclavicle", {"ry", "rz"}},
        {"lhumerus", {"rx", "ry", "rz"}},  {"lradius", {"rx"}},            {"lwrist", {"ry"}},
        {"lhand", {"rx", "rz"}},        {"lfingers", {"rx"}},       {"lthumb", {"rx", "rz"}},
        {"rclavicle", {"ry", "rz"}},    {"rhumerus", {"rx", "ry", "rz"}}, {"rradius", {"rx"}},
        {"rwrist", {"ry"}},             {"rhand", {"rx", "rz"}},    {"rfingers", {"rx"}},
        {"rthumb", {"rx", "rz"}}};
    std::vector<std::string> n = {"root.tx", "root.ty", "root.tz", "root.rx", "root.ry", "root.rz"};
    for (const auto& [bone, dofs] : bones)
      for (const auto& d : dofs) n.push_back(bone + "." + d);
    return n;
  }();
  return names;
}

void check_channels(const Eigen::MatrixXd& channels, const char* what) {
  if (channels.cols() != kCmuChannels)
    throw Error(std::string(what) + ": expected " + std::to_string(kCmuChannels) + " channels (CMU-35 layout), got a " +
                std::to_string(channels.rows()) + " x " + std::to_string(channels.cols()) + " matrix");
}

}  // namespace

const std::array<int, kPose59Angles>& pose59_angle_channels() {
  static const std::array<int, kPose59Angles> idx = [] {
    std::array<int, kPose59Angles> a{};
    int k = 0;
    // 1-based ranges of the protocol: 7-38, 41-47, 49-50, 53-59, 61-62.
    for (auto [lo, hi] : {std::pair{7, 38}, {41, 47}, {49, 50}, {53, 59}, {61, 62}})
      for (int c = lo; c <= hi; ++c) a[k++] = c - 1;
    return a;
  }();
  return idx;
}

const std::array<int, 6>& pose59_dropped_channels() {
  static const std::array<int, 6> idx = {38, 39, 47, 50, 51, 59};
  return idx;
}

std::vector<std::string> pose59_column_names() {
  std::vector<std::string> names;
  for (int c : pose59_angle_channels()) names.push_back(cmu_channel_names()[c]);
  for (const char* n : {"root.dtx", "root.dtz", "root.ty", "root.sin_rx", "root.sin_rz", "root.dsin_ry", "root.cos_rx",
                        "root.cos_rz", "root.dcos_ry"})
    names.push_back(n);
  return names;
}

void check_pose59_layout(const Skeleton& skeleton) {
  const auto names = skeleton.channel_names();
  const auto& want = cmu_channel_names();
  const std::string where = skeleton.source.empty() ? std::string("skeleton '") + skeleton.name + "'" : skeleton.source.string();
  if (names.size() != want.size())
    throw Error(where + ": the 59-dim pose vector needs the CMU subject-35 channel layout (62 channels), got " +
                std::to_string(names.size()) + " channels");
  for (std::size_t i = 0; i < want.size(); ++i)
    if (names[i] != want[i])
      throw Error(where + ": the 59-dim pose vector needs the CMU subject-35 channel layout: channel " + std::to_string(i + 1) +
                  " should be " + want[i] + ", got " + names[i]);
}

Eigen::MatrixXd channels_to_pose59(const Eigen::MatrixXd& channels) {
  check_channels(channels, "channels_to_pose59");
  if (channels.rows() < 2)
    throw Error("channels_to_pose59: a sequence needs at least 2 frames (the first is dropped), got " +
                std::to_string(channels.rows()));
  const long N = channels.rows() - 1;
  Eigen::MatrixXd pose(N, kPose59Dim);
  const auto& angles = pose59_angle_channels();
  for (long r = 0; r < N; ++r) {
    const auto prev = channels.row(r);
    const auto cur = channels.row(r + 1);
    for (int j = 0; j < kPose59Angles; ++j) pose(r, j) = std::asin(std::sin(cur(angles[j]) * kDeg));
    pose(r, kPose59StepX) = prev(TX) - cur(TX);
    pose(r, kPose59StepZ) = prev(TZ) - cur(TZ);
    pose(r, kPose59Height) = cur(TY);
    pose(r, kPose59SinRx) = std::sin(cur(RX) * kDeg);
    pose(r, kPose59SinRz) = std::sin(cur(RZ) * kDeg);
    pose(r, kPose59DSinRy) = std::sin(prev(RY) * kDeg) - std::sin(cur(RY) * kDeg);
    pose(r, kPose59CosRx) = std::cos(cur(RX) * kDeg);
    pose(r, kPose59CosRz) = std::cos(cur(RZ) * kDeg);
    pose(r, kPose59DCosRy) = std::cos(prev(RY) * kDeg) - std::cos(cur(RY) * kDeg);
  }
  return pose;
}

Pose59Start pose59_start(const Eigen::MatrixXd& channels) {
  check_channels(channels, "pose59_start");
  if (channels.rows() < 1) throw Error("pose59_start: the channel sequence has no frames");
  return {channels(0, TX), channels(0, TZ), channels(0, RY)};
}

Eigen::MatrixXd pose59_to_channels(const Eigen::MatrixXd& pose, const Pose59Start& start,
                                   const std::optional<Eigen::RowVectorXd>& dropped_defaults) {
  if (pose.cols() != kPose59Dim)
    throw Error("pose59_to_channels: expected " + std::to_string(kPose59Dim) + " columns, got a " +
                std::to_string(pose.rows()) + " x " + std::to_string(pose.cols()) + " matrix");
  if (dropped_defaults && dropped_defaults->size() != kCmuChannels)
    throw Error("pose59_to_channels: dropped_defaults must have " + std::to_string(kCmuChannels) + " values, got " +
                std::to_string(dropped_defaults->size()));
  // A non-finite start would make every frame's root NaN or Inf, silently.
  if (!std::isfinite(start.tx) || !std::isfinite(start.tz) || !std::isfinite(start.ry_degrees))
    throw Error("pose59_to_channels: the start (tx " + std::to_string(start.tx) + ", tz " + std::to_string(start.tz) +
                ", ry " + std::to_string(start.ry_degrees) + " degrees) must be finite");
  const long N = pose.rows();
  Eigen::MatrixXd channels = Eigen::MatrixXd::Zero(N, kCmuChannels);
  const auto& angles = pose59_angle_channels();
  double tx = start.tx, tz = start.tz, ry = start.ry_degrees;
  double sin_ry = std::sin(ry * kDeg), cos_ry = std::cos(ry * kDeg);
  for (long r = 0; r < N; ++r) {
    for (int j = 0; j < kPose59Angles; ++j) channels(r, angles[j]) = pose(r, j) / kDeg;
    if (dropped_defaults)
      for (int c : pose59_dropped_channels()) channels(r, c) = (*dropped_defaults)(c);
    tx -= pose(r, kPose59StepX);
    tz -= pose(r, kPose59StepZ);
    channels(r, TX) = tx;
    channels(r, TZ) = tz;
    channels(r, TY) = pose(r, kPose59Height);
    channels(r, RX) = std::atan2(pose(r, kPose59SinRx), pose(r, kPose59CosRx)) / kDeg;
    channels(r, RZ) = std::atan2(pose(r, kPose59SinRz), pose(r, kPose59CosRz)) / kDeg;
    // Integrate sin/cos of RY; atan2 gives the angle modulo 360, unwrapped so that the
    // heading turns continuously from the previous frame (a walk that turns past 180
    // degrees keeps turning instead of jumping).
    sin_ry -= pose(r, kPose59DSinRy);
    cos_ry -= pose(r, kPose59DCosRy);
    const double wrapped = std::atan2(sin_ry, cos_ry) / kDeg;
    ry = wrapped + 360.0 * std::round((ry - wrapped) / 360.0);
    channels(r, RY) = ry;
  }
  return channels;
}

}  // namespace tclvm::mocap
