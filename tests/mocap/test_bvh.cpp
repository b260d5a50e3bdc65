// BVH: a hand-written file read with hand-computed positions, malformed input, and the
// export checked against the Acclaim forward kinematics (fixture and CMU-35).
#include <catch2/catch.hpp>

#include <cmath>

#include "mocap/bvh.h"
#include "mocap/kinematics.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"
#include "support/paths.h"
#include "util/error.h"

using namespace tclvm::mocap;

namespace {

// Largest distance between each Acclaim joint (root, bone ends) and the BVH node at the
// same place (the ROOT; for bone b, the node after joint b: its first child or End Site).
double max_joint_distance(const Skeleton& s, const Motion& m, const Bvh& bvh) {
  const Eigen::MatrixXd acclaim = joint_positions(s, m);
  const Eigen::MatrixXd positions = bvh_positions(bvh);
  REQUIRE(positions.rows() == acclaim.rows());
  std::vector<int> end_node(s.bones.size(), -1);
  for (size_t b = 0; b < s.bones.size(); ++b) {
    const int j = bvh.find_joint(s.bones[b].name);
    REQUIRE(j >= 0);
    for (size_t k = 0; k < bvh.joints.size(); ++k)
      if (bvh.joints[k].parent == j) {
        end_node[b] = static_cast<int>(k);
        break;
      }
    REQUIRE(end_node[b] >= 0);
  }
  double worst = 0;
  for (long t = 0; t < acclaim.rows(); ++t) {
    worst = std::max(worst, (acclaim.block<1, 3>(t, 0) - positions.block<1, 3>(t, 0)).norm());
    for (size_t b = 0; b < s.bones.size(); ++b)
      worst = std::max(worst, (acclaim.block<1, 3>(t, 3 * (b + 1)) - positions.block<1, 3>(t, 3 * end_node[b])).norm());
  }
  return worst;
}

Skeleton chain_fixture() {
  Skeleton s;
  s.name = "chain";
  s.root_order = {"TX", "TY", "TZ", "RX", "RY", "RZ"};
  auto bone = [](const char* name, Eigen::Vector3d dir, double len, Eigen::Vector3d axis,
                 std::vector<std::string> dofs, int parent) {
    Bone b;
    b.name = name;
    b.direction = dir.normalized();
    b.length = len;
    b.axis = axis;
    b.dofs = dofs;
    b.limits.assign(dofs.size(), {-180, 180});
    b.parent = parent;
    return b;
  };
  s.bones = {bone("hip", {0.6, -0.7, 0.2}, 2.5, {0, 0, 0}, {}, -1),
             bone("femur", {0.34, -0.94, 0}, 7.4, {0, 0, 20}, {"rx", "ry", "rz"}, 0),
             bone("tibia", {0.34, -0.94, 0}, 7.9, {0, 0, 20}, {"rx"}, 1),
             bone("foot", {0.08, -0.2, 0.97}, 2.3, {-90, 0, 20}, {"rx", "rz"}, 2),
             bone("spine", {0, 1, 0}, 2, {10, 0, 0}, {"ry", "rz"}, -1),
             bone("arm", {1, 0, 0}, 5, {180, -30, -90}, {"rx", "ry", "rz"}, 4),
             bone("other_arm", {-1, 0, 0}, 5, {180, 30, 90}, {"rz"}, 4)};
  s.bones[0].children = {1};
  s.bones[1].children = {2};
  s.bones[2].children = {3};
  s.bones[4].children = {5, 6};
  s.root_children = {0, 4};
  return s;
}

}  // namespace

TEST_CASE("a hand-written BVH file reads and has the hand-computed joint positions", "[bvh]") {
  const Bvh bvh = read_bvh(tclvm::test::fixtures_dir() / "small" / "two_joint.bvh");
  REQUIRE(bvh.joints.size() == 3);
  CHECK(bvh.joints[2].end_site);
  CHECK(bvh.joints[2].name == "knee/End Site");
  CHECK(bvh.channel_count() == 7);
  CHECK(bvh.frame_time == 0.04);
  const Eigen::MatrixXd P = bvh_positions(bvh);
  REQUIRE(P.rows() == 2);
  // Frame 1: hips at offset + position = (1, 5, 0); knee 2 below; end 3 below that.
  CHECK((P.block<1, 3>(0, 3) - Eigen::RowVector3d(1, 3, 0)).norm() < 1e-12);
  CHECK((P.block<1, 3>(0, 6) - Eigen::RowVector3d(1, 0, 0)).norm() < 1e-12);
  // Frame 2: hips R = Rz(90) Rx(0) Ry(0): (0,-2,0) -> (2, 0, 0); knee Rx(90): the end
  // offset (0,-3,0) -> Rx(90) (0,-3,0) = (0, 0, -3) -> Rz(90) (0,0,-3) = (0, 0, -3).
  CHECK((P.block<1, 3>(1, 3) - Eigen::RowVector3d(3, 5, 0)).norm() < 1e-12);
  CHECK((P.block<1, 3>(1, 6) - Eigen::RowVector3d(3, 5, -3)).norm() < 1e-12);
  // format_bvh -> parse_bvh reproduces the file's content exactly.
  const Bvh again = parse_bvh(format_bvh(bvh), "again.bvh");
  CHECK(again.frames == bvh.frames);
  CHECK(again.joints.size() == bvh.joints.size());
  CHECK(again.joints[1].offset == bvh.joints[1].offset);
}

TEST_CASE("malformed BVH input is reported with file, line and what was expected", "[bvh]") {
  const std::string head =
      "HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n End Site\n {\n  OFFSET 0 1 0\n }\n}\n";
  struct Case {
    std::string text, message;
  };
  const std::vector<Case> cases{
      {"", "bad.bvh:1: expected HIERARCHY, got an empty file"},
      {"HIERARCH\n", "bad.bvh:1: expected HIERARCHY, got 'HIERARCH'"},
      {"HIERARCHY\nROOT r\n{\n OFFSET 0 x 0\n", "bad.bvh:4: expected an OFFSET coordinate (a number), got 'x'"},
      {"HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 2 Xposition Wrotation\n",
       "bad.bvh:5: expected a channel name (Xposition Yposition Zposition Xrotation Yrotation Zrotation), got 'Wrotation'"},
      {"HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 9\n", "bad.bvh:5: expected a channel count 0..6, got '9'"},
      {"HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 0\n BONE b\n", "bad.bvh:6: expected JOINT, End Site or '}', got 'BONE'"},
      {"HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 0\n", "bad.bvh:5: expected JOINT, End Site or '}', got end of file"},
      {head, "bad.bvh:10: expected MOTION, got end of file"},
      {head + "MOTION\nFrames 2\n", "bad.bvh:12: expected 'Frames: N' (N >= 0), got 'Frames 2'"},
      {head + "MOTION\nFrames: 1\nFrame Time: 0\n", "bad.bvh:13: expected 'Frame Time: SECONDS' (> 0), got 'Frame Time: 0'"},
      {head + "MOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3\n", "bad.bvh:14: expected 2 frames (the Frames: line), got 1"},
      {head + "MOTION\nFrames: 1\nFrame Time: 0.1\n1 2\n", "bad.bvh:14: expected 3 channel values in frame 1, got 2"},
      {head + "MOTION\nFrames: 1\nFrame Time: 0.1\n1 2 z\n",
       "bad.bvh:14: expected a number for channel 3 of frame 1, got 'z'"},
      {head + "MOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3\n4 5 6\n",
       "bad.bvh:15: expected end of file after 1 frames, got '4 5 6'"},
      {"HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 0\n JOINT r\n", "bad.bvh:6: duplicate joint name 'r' (first at line 2)"},
  };
  for (const auto& c : cases) {
    INFO(c.text);
    CHECK_THROWS_WITH(parse_bvh(c.text, "bad.bvh"), c.message);
  }
  // CRLF line endings are accepted.
  std::string crlf;
  for (char ch : head + "MOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3\n") crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
  CHECK(parse_bvh(crlf, "crlf.bvh").frames(0, 2) == 3.0);
}

// What the writer writes reads back: `tclvm export --scale 1e308` wrote offsets of "inf",
// which the reader then refused.
TEST_CASE("the BVH writer refuses offsets, frame times and channel values that are not finite", "[bvh]") {
  const std::string text =
      "HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n End Site\n {\n  OFFSET 0 1 0\n }\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3\n4 5 6\n";
  const Bvh good = parse_bvh(text, "good.bvh");
  CHECK(parse_bvh(format_bvh(good), "again.bvh").frames == good.frames);
  Bvh b = good;
  b.joints[1].offset.y() = INFINITY;
  CHECK_THROWS_WITH(format_bvh(b), Catch::Matchers::Contains("joint 'r/End Site' has OFFSET 0 inf 0, not finite"));
  b = good;
  b.frames(1, 2) = NAN;
  CHECK_THROWS_WITH(format_bvh(b), Catch::Matchers::Contains("BVH: frame 2, channel 3 is nan, not finite"));
  b = good;
  b.frame_time = INFINITY;
  CHECK_THROWS_WITH(format_bvh(b), Catch::Matchers::Contains("BVH: frame time inf, expected a finite number > 0"));
}

TEST_CASE("BVH export reproduces the Acclaim joint positions of a fixture with axis rotations", "[bvh]") {
  const Skeleton s = chain_fixture();
  const ForwardKinematics fk(s);
  Motion m;
  m.frames_per_second = 30;
  m.channels = Eigen::MatrixXd::Random(25, fk.channel_count()) * 170.0;  // any angles, gimbal-ish ones too
  m.channels(3, 9) = 90;  // femur ry at 90 degrees
  const Bvh bvh = parse_bvh(format_bvh(motion_to_bvh(s, m)), "fixture.bvh");
  CHECK(std::abs(bvh.frame_time - 1.0 / 30) < 1e-15);
  CHECK(max_joint_distance(s, m, bvh) < 1e-9);
  // Scaled export: every position scales.
  const Bvh metres = motion_to_bvh(s, m, 0.5);
  const Eigen::MatrixXd a = bvh_positions(motion_to_bvh(s, m)), b = bvh_positions(metres);
  CHECK((a * 0.5 - b).cwiseAbs().maxCoeff() < 1e-9);
  CHECK_THROWS_WITH(motion_to_bvh(s, m, 0.0), Catch::Contains("scale must be > 0"));
}

TEST_CASE("BVH export of CMU 35_01 re-read matches the AMC forward kinematics", "[bvh][cmu]") {
  TCLVM_REQUIRE_SHARED_DATA(data);
  const Skeleton s = read_asf(data / "cmu35" / "35.asf");
  const Motion m = read_amc(data / "cmu35" / "35_01.amc", s);
  const auto dir = tclvm::test::temp_dir("bvh");
  write_bvh(dir / "35_01.bvh", motion_to_bvh(s, m));
  const Bvh bvh = read_bvh(dir / "35_01.bvh");
  CHECK(bvh.frames.rows() == 358);
  CHECK(bvh.joints.size() == 1 + 30 + 7);  // root, 30 bones, End Sites at the 7 leaves (toes, head, fingers, thumbs)
  CHECK(std::abs(bvh.frame_time - 1.0 / 120) < 1e-15);
  double shortest = 1e300;
  for (const auto& b : s.bones) shortest = std::min(shortest, b.length);
  const double worst = max_joint_distance(s, m, bvh);
  WARN("35_01: largest BVH-vs-AMC joint distance " << worst << " (shortest bone " << shortest << ")");
  CHECK(worst < 1e-6 * shortest);
}
