// The pose vector of a BVH motion (mocap/bvh_pose.h): channels as written with rotations
// unwrapped, the root's horizontal position as steps, the first frame dropped; the inverse
// sums the steps back; the hierarchy alone survives its text.
#include <catch2/catch.hpp>

#include "mocap/bvh.h"
#include "mocap/bvh_pose.h"
#include "support/paths.h"
#include "util/error.h"

using namespace tclvm::mocap;
using Catch::Matchers::Contains;

namespace {
Bvh two_joint() { return read_bvh(tclvm::test::fixtures_dir() / "small" / "two_joint.bvh"); }
}  // namespace

TEST_CASE("a BVH's pose vector: root steps, unwrapped rotations, the first frame dropped", "[mocap][bvh]") {
  Bvh b = two_joint();  // channels: hips X Y Z position, Z X Y rotation; knee X rotation
  CHECK(bvh_root_steps(b) == std::vector<int>{0, 2});
  b.frames.resize(4, 7);
  b.frames << 1, 5, 2, 170, 0, 0, 10,   //
      3, 5.5, 2, -175, 0, 0, 20,        // z rotation: +15 across the wrap
      6, 5, 1, -160, 0, 0, 30,          //
      7, 4.5, 0, 179, 0, 0, -170;       // z rotation: -21 across the wrap; the knee +160 (no wrap)
  const Eigen::MatrixXd pose = bvh_to_pose(b, "walk.bvh");
  REQUIRE(pose.rows() == 3);
  CHECK(pose.col(0).transpose() == Eigen::RowVector3d(2, 3, 1));   // x steps
  CHECK(pose.col(1).transpose() == Eigen::RowVector3d(5.5, 5, 4.5));  // height as written
  CHECK(pose.col(2).transpose() == Eigen::RowVector3d(0, -1, -1));  // z steps
  CHECK(pose.col(3).transpose() == Eigen::RowVector3d(185, 200, 179));  // 170 -> 185 -> 200 -> 179, unwrapped
  CHECK(pose.col(6).transpose() == Eigen::RowVector3d(20, 30, 190));   // a step of -200 is one of +160
  // The inverse sums the steps from 0; the rotations come back unwrapped (the same angles).
  const Eigen::MatrixXd back = bvh_frames_from_pose(b, pose);
  CHECK(back.col(0).transpose() == Eigen::RowVector3d(2, 5, 6));
  CHECK(back.col(2).transpose() == Eigen::RowVector3d(0, -1, -2));
  CHECK(back.col(1) == pose.col(1));
  CHECK(back.col(3) == pose.col(3));
  CHECK_THROWS_WITH(bvh_frames_from_pose(b, Eigen::MatrixXd::Zero(2, 6)), Contains("6 columns, the hierarchy has 7"));
  b.frames.conservativeResize(1, 7);
  CHECK_THROWS_WITH(bvh_to_pose(b, "one.bvh"), Contains("one.bvh: 1 frame(s); the pose vector needs at least 2"));
}

TEST_CASE("a BVH hierarchy is kept as text without frames and read back", "[mocap][bvh]") {
  const Bvh b = two_joint();
  const std::string text = bvh_hierarchy_text(b);
  CHECK_THAT(text, Contains("Frames: 0"));
  const Bvh h = parse_bvh(text, "record");
  CHECK(h.channel_count() == b.channel_count());
  CHECK(h.joints.size() == b.joints.size());
  CHECK(h.frame_time == b.frame_time);
  CHECK(h.frames.rows() == 0);
  CHECK_THROWS_WITH(parse_bvh("HIERARCHY\nROOT x\n{\n", "record"), Contains("record:"));
}
