// Forward kinematics: a hand-computed fixture, Euler round trips, and invariants on CMU-35
// (bone lengths in every frame, feet lowest in walks).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "mocap/kinematics.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"
#include "support/paths.h"
#include "util/error.h"

using namespace tclvm::mocap;

namespace {

// root -> A (along +Z, axis rotated 90 deg about Z, dof rx) -> B (along +X, dof rz).
Skeleton two_bone_fixture() {
  Skeleton s;
  s.name = "two-bone";
  s.root_order = {"TX", "TY", "TZ", "RX", "RY", "RZ"};
  Bone a;
  a.id = 1;
  a.name = "A";
  a.direction = {0, 0, 1};
  a.length = 2;
  a.axis = {0, 0, 90};
  a.dofs = {"rx"};
  a.limits = {{-180, 180}};
  a.parent = -1;
  a.children = {1};
  Bone b;
  b.id = 2;
  b.name = "B";
  b.direction = {1, 0, 0};
  b.length = 1;
  b.dofs = {"rz"};
  b.limits = {{-180, 180}};
  b.parent = 0;
  s.bones = {a, b};
  s.root_children = {0};
  return s;
}

}  // namespace

TEST_CASE("euler_matrix applies the first letter first and euler_angles inverts it", "[kinematics]") {
  const double q = std::numbers::pi / 2;
  // XYZ with (90, 0, 0) then ... : Rz(c) Ry(b) Rx(a).
  const Eigen::Matrix3d R = euler_matrix("XYZ", {0.3, -0.4, 1.1});
  const Eigen::Matrix3d expected = axis_rotation('Z', 1.1) * axis_rotation('Y', -0.4) * axis_rotation('X', 0.3);
  CHECK((R - expected).norm() < 1e-15);
  // Rx(90) takes +Y to +Z (right-handed).
  CHECK((axis_rotation('X', q) * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm() < 1e-15);

  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.1, 3.1), middle(-1.5, 1.5);
  for (const char* order : {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"}) {
    for (int n = 0; n < 200; ++n) {
      const Eigen::Vector3d a(angle(rng), middle(rng), angle(rng));
      const Eigen::Matrix3d M = euler_matrix(order, a);
      const Eigen::Vector3d back = euler_angles(M, order);
      INFO(order << " " << a.transpose() << " -> " << back.transpose());
      CHECK((back - a).norm() < 1e-9);
    }
    // Gimbal lock: the matrix is still reproduced.
    for (double b : {q, -q}) {
      const Eigen::Matrix3d M = euler_matrix(order, {0.7, b, -0.2});
      CHECK((euler_matrix(order, euler_angles(M, order)) - M).norm() < 1e-9);
    }
  }
  CHECK_THROWS_WITH(euler_angles(R, "XXY"), Catch::Contains("distinct"));
  CHECK_THROWS_WITH(euler_matrix("XQZ", {0, 0, 0}), Catch::Contains("'Q'"));
}

TEST_CASE("forward kinematics of a two-bone fixture matches a hand computation", "[kinematics]") {
  const Skeleton s = two_bone_fixture();
  const ForwardKinematics fk(s);
  REQUIRE(fk.channel_count() == 8);
  Eigen::VectorXd x(8);
  // root at (1,2,3) turned 90 deg about Y; A rx = 90; B rz = 30.
  x << 1, 2, 3, 0, 90, 0, 90, 30;
  const Pose p = fk.pose(x);
  // Root: Ry(90). A: C Rx(90) C^-1 with C = Rz(90) is a 90-degree turn about C*X = +Y,
  // so A's world rotation is Ry(180): (0,0,2) -> (0,0,-2).
  CHECK((p.root_position - Eigen::Vector3d(1, 2, 3)).norm() < 1e-12);
  CHECK((p.bone_end[0] - Eigen::Vector3d(1, 2, 1)).norm() < 1e-12);
  // B: Ry(180) Rz(30) (1,0,0) = Ry(180) (cos30, sin30, 0) = (-cos30, sin30, 0).
  const double c30 = std::cos(std::numbers::pi / 6);
  CHECK((p.bone_end[1] - Eigen::Vector3d(1 - c30, 2.5, 1)).norm() < 1e-12);
  CHECK((p.bone_start[1] - p.bone_end[0]).norm() == 0.0);

  const Eigen::MatrixXd J = fk.joint_positions(x.transpose());
  REQUIRE(J.cols() == 9);
  CHECK((J.block<1, 3>(0, 6).transpose() - p.bone_end[1]).norm() == 0.0);
  CHECK(joint_names(s) == std::vector<std::string>{"root", "A", "B"});

  // Rest pose: every rotation the identity, bones along their directions.
  const Pose rest = fk.pose(Eigen::VectorXd::Zero(8));
  CHECK((rest.bone_end[1] - Eigen::Vector3d(1, 0, 2)).norm() < 1e-12);
}

TEST_CASE("forward kinematics rejects what it cannot compute", "[kinematics]") {
  Skeleton s = two_bone_fixture();
  const ForwardKinematics fk(s);
  CHECK_THROWS_WITH(fk.pose(Eigen::VectorXd::Zero(7)), Catch::Contains("7 values") && Catch::Contains("8 channels"));
  CHECK_THROWS_WITH(fk.joint_positions(Eigen::MatrixXd::Zero(3, 5)), Catch::Contains("3 x 5"));
  Skeleton translating = s;
  translating.bones[1].dofs = {"tx"};
  CHECK_THROWS_WITH(ForwardKinematics(translating), Catch::Contains("'B'") && Catch::Contains("tx"));
  Skeleton orphan = s;
  orphan.bones[0].children.clear();
  CHECK_THROWS_WITH(ForwardKinematics(orphan), Catch::Contains("'B'") && Catch::Contains("not reachable"));
  Skeleton bad_root = s;
  bad_root.root_order[0] = "QX";
  CHECK_THROWS_WITH(ForwardKinematics(bad_root), Catch::Contains("QX"));
}

TEST_CASE("forward kinematics preserves every bone length in every frame of 35_01", "[kinematics][cmu]") {
  TCLVM_REQUIRE_SHARED_DATA(data);
  const Skeleton s = read_asf(data / "cmu35" / "35.asf");
  const Motion m = read_amc(data / "cmu35" / "35_01.amc", s);
  REQUIRE(m.frame_count() == 358);
  const ForwardKinematics fk(s);
  double worst = 0;
  for (long t = 0; t < m.frame_count(); ++t) {
    const Pose p = fk.pose(m.channels.row(t).transpose());
    for (size_t b = 0; b < s.bones.size(); ++b)
      // The ASF's directions are printed to 6 digits, so |direction| is 1 only to ~1e-6:
      // rotation preserves |direction| * length exactly.
      worst = std::max(worst, std::abs((p.bone_end[b] - p.bone_start[b]).norm() -
                                       s.bones[b].direction.norm() * s.bones[b].length));
  }
  CHECK(worst < 1e-12);
  // Frame 1's root is where the AMC puts it.
  const Pose p0 = fk.pose(m.channels.row(0).transpose());
  CHECK((p0.root_position - Eigen::Vector3d(4.40047, 17.8934, -21.0986)).norm() < 1e-12);
}

TEST_CASE("in CMU-35 walks the lowest joint is a foot or toe joint", "[kinematics][cmu]") {
  TCLVM_REQUIRE_SHARED_DATA(data);
  const Skeleton s = read_asf(data / "cmu35" / "35.asf");
  const ForwardKinematics fk(s);
  const std::set<std::string> foot{"lfoot", "ltoes", "rfoot", "rtoes"};
  const std::set<std::string> leg_end{"ltibia", "rtibia"};  // the ankles
  long frames = 0, foot_lowest = 0;
  for (int trial : {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 28, 29, 30, 31, 32, 33, 34}) {
    char name[32];
    std::snprintf(name, sizeof name, "35_%02d.amc", trial);
    const Motion m = read_amc(data / "cmu35" / "30fps" / name, s);
    for (long t = 0; t < m.frame_count(); ++t) {
      const Pose p = fk.pose(m.channels.row(t).transpose());
      int lowest = -1;
      double lowest_foot = 1e300, lowest_other = 1e300;
      for (size_t b = 0; b < s.bones.size(); ++b) {
        const double y = p.bone_end[b].y();
        if (lowest < 0 || y < p.bone_end[lowest].y()) lowest = static_cast<int>(b);
        if (foot.count(s.bones[b].name)) lowest_foot = std::min(lowest_foot, y);
        else if (!leg_end.count(s.bones[b].name)) lowest_other = std::min(lowest_other, y);
      }
      // Every frame: the feet are below every joint that is not a foot or an ankle
      // (knees, hips, hands...), by a clear margin (ASF units; a shin is ~8).
      INFO("trial " << trial << " frame " << t + 1);
      REQUIRE(lowest_foot < lowest_other - 3.0);
      ++frames;
      if (foot.count(s.bones[lowest].name)) ++foot_lowest;
    }
  }
  const double fraction = double(foot_lowest) / double(frames);
  INFO(foot_lowest << " of " << frames << " frames");
  WARN("lowest joint is a foot/toe joint in " << foot_lowest << " of " << frames << " walk frames");
  CHECK(fraction > 0.98);
}
