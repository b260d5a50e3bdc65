// ASF reader: every field of a hand-written skeleton, CRLF, the real CMU-35 skeleton,
// format/parse round trip, and one test per malformed-input case (file, line, message).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "mocap/skeleton.h"
#include "support/parse_errors.h"
#include "support/paths.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::mocap;
using Catch::Matchers::Contains;

namespace {

Skeleton tiny() { return read_asf(test::fixtures_dir() / "small" / "tiny.asf"); }

void require_same(const Skeleton& a, const Skeleton& b) {
  CHECK(a.name == b.name);
  CHECK(a.mass_unit == b.mass_unit);
  CHECK(a.length_unit == b.length_unit);
  CHECK(a.angles_in_degrees == b.angles_in_degrees);
  CHECK(a.root_order == b.root_order);
  CHECK(a.root_axis == b.root_axis);
  CHECK(a.root_position == b.root_position);
  CHECK(a.root_orientation == b.root_orientation);
  CHECK(a.root_children == b.root_children);
  REQUIRE(a.bones.size() == b.bones.size());
  for (std::size_t i = 0; i < a.bones.size(); ++i) {
    const Bone &x = a.bones[i], &y = b.bones[i];
    CHECK(x.id == y.id);
    CHECK(x.name == y.name);
    CHECK(x.direction == y.direction);
    CHECK(x.length == y.length);
    CHECK(x.axis == y.axis);
    CHECK(x.axis_order == y.axis_order);
    CHECK(x.dofs == y.dofs);
    CHECK(x.limits == y.limits);
    CHECK(x.parent == y.parent);
    CHECK(x.children == y.children);
  }
}

// A valid skeleton text with one piece replaced, for the malformed cases.
const std::string kValid =
    ":version 1.10\n:name t\n:units\n  mass 1\n  length 1\n  angle deg\n"
    ":root\n  order TX TY TZ RX RY RZ\n  axis XYZ\n  position 0 0 0\n  orientation 0 0 0\n"
    ":bonedata\n  begin\n    id 1\n    name femur\n    direction 0 -1 0\n    length 7\n"
    "    axis 0 0 0 XYZ\n    dof rx ry\n    limits (-10 10)\n           (-20 20)\n  end\n"
    ":hierarchy\n  begin\n    root femur\n  end\n";

std::string replaced(const std::string& from, const std::string& to) {
  std::string s = kValid;
  const auto pos = s.find(from);
  REQUIRE(pos != std::string::npos);
  return s.replace(pos, from.size(), to);
}

// Parses text expecting a ParseError at `line` whose message contains `what`.
void require_parse_error(const std::string& content, long line, const std::string& what) {
  test::require_parse_error_at([&] { parse_asf(content, "test.asf"); }, "test.asf", line, what);
}

}  // namespace

TEST_CASE("asf: every field of a hand-written skeleton", "[asf]") {
  const Skeleton s = tiny();
  CHECK(s.name == "tiny");
  CHECK(s.version == "1.10");
  CHECK(s.mass_unit == 1.0);
  CHECK(s.length_unit == 0.5);
  CHECK(s.angles_in_degrees);
  CHECK(s.root_order == std::vector<std::string>{"TX", "TY", "TZ", "RX", "RY", "RZ"});
  CHECK(s.root_axis == "XYZ");
  REQUIRE(s.bones.size() == 4);
  const Bone& hip = s.bones[0];
  CHECK(hip.id == 1);
  CHECK(hip.name == "hip");
  CHECK(hip.direction == Eigen::Vector3d(0.6, -0.8, 0));
  CHECK(hip.length == 2.5);
  CHECK(hip.dofs.empty());
  CHECK(hip.limits.empty());
  const Bone& femur = s.bones[1];
  CHECK(femur.axis == Eigen::Vector3d(0, 0, 20));
  CHECK(femur.dofs == std::vector<std::string>{"rx", "ry", "rz"});
  REQUIRE(femur.limits.size() == 3);
  CHECK(femur.limits[0] == std::pair<double, double>(-160, 20));
  CHECK(femur.limits[2] == std::pair<double, double>(-60, 70));
  const Bone& spine = s.bones[3];
  CHECK(spine.axis_order == "ZYX");
  CHECK(spine.axis.y() == 1e-16);  // three-digit exponent as Windows writes it
  // Hierarchy: parents and children as indices.
  CHECK(s.root_children == std::vector<int>{0, 3});
  CHECK(hip.parent == -1);
  CHECK(femur.parent == 0);
  CHECK(s.bones[2].parent == 1);
  CHECK(hip.children == std::vector<int>{1});
  CHECK(femur.children == std::vector<int>{2});
}

TEST_CASE("asf: channel layout is root then bones with DOFs in :bonedata order", "[asf]") {
  const Skeleton s = tiny();
  CHECK(s.channel_count() == 11);
  CHECK(s.channel_names() == std::vector<std::string>{"root.tx", "root.ty", "root.tz", "root.rx", "root.ry", "root.rz",
                                                      "femur.rx", "femur.ry", "femur.rz", "tibia.rx", "spine.rz"});
  CHECK(s.find_bone("tibia") == 2);
  CHECK(s.find_bone("nope") == -1);
  CHECK(s.channel_offset(0) == -1);
  CHECK(s.channel_offset(1) == 6);
  CHECK(s.channel_offset(2) == 9);
  CHECK(s.channel_offset(3) == 10);
}

TEST_CASE("asf: CRLF line endings give the same skeleton", "[asf]") {
  require_same(read_asf(test::fixtures_dir() / "small" / "tiny_crlf.asf"), tiny());
}

TEST_CASE("asf: format_asf round trip", "[asf]") {
  const Skeleton s = tiny();
  const Skeleton back = parse_asf(format_asf(s), "formatted.asf");
  require_same(back, s);
  CHECK(format_asf(back) == format_asf(s));
}

TEST_CASE("asf: a bone without limits is unbounded and round-trips", "[asf]") {
  const Skeleton s = parse_asf(replaced("    limits (-10 10)\n           (-20 20)\n", ""), "t.asf");
  REQUIRE(s.bones[0].limits.size() == 2);
  CHECK(std::isinf(s.bones[0].limits[1].second));
  require_same(parse_asf(format_asf(s), "f.asf"), s);
}

TEST_CASE("asf: CMU subject 35", "[asf][shared-data]") {
  TCLVM_REQUIRE_SHARED_DATA(data);
  const Skeleton s = read_asf(data / "cmu35" / "35.asf");
  CHECK(s.bones.size() == 30);
  int with_dofs = 0;
  for (const auto& b : s.bones) with_dofs += b.dofs.empty() ? 0 : 1;
  CHECK(with_dofs == 28);
  CHECK(s.channel_count() == 62);
  CHECK(s.length_unit == 0.45);
  const auto names = s.channel_names();
  CHECK(names[0] == "root.tx");
  CHECK(names[6] == "lfemur.rx");
  CHECK(names[13] == "rfemur.rx");  // 1-based channel 14
  CHECK(names[61] == "rthumb.rz");
  // The protocol's dropped channels (1-based 39-40, 48, 51-52, 60).
  CHECK(names[38] == "lclavicle.ry");
  CHECK(names[39] == "lclavicle.rz");
  CHECK(names[47] == "lfingers.rx");
  CHECK(names[50] == "rclavicle.ry");
  CHECK(names[51] == "rclavicle.rz");
  CHECK(names[59] == "rfingers.rx");
  const Bone& lfoot = s.bones[s.find_bone("lfoot")];
  CHECK(lfoot.id == 4);
  CHECK(lfoot.axis == Eigen::Vector3d(-90, 7.62852e-016, 20));
  CHECK(lfoot.limits[1] == std::pair<double, double>(-70, 20));
  CHECK(s.root_children.size() == 3);
  CHECK(s.bones[s.find_bone("lthumb")].parent == s.find_bone("lwrist"));
  require_same(parse_asf(format_asf(s), "35-formatted.asf"), s);
}

// ---- malformed input: one test per case, each checks file, line and message ----

TEST_CASE("asf error: empty file", "[asf][error]") {
  require_parse_error("", 1, "empty file");
  try {
    read_asf(test::fixtures_dir() / "bad" / "empty.asf");
    FAIL("no error");
  } catch (const ParseError& e) {
    CHECK_THAT(e.what(), Contains("empty.asf:3: empty file"));
  }
}

TEST_CASE("asf error: missing file names the path", "[asf][error]") {
  CHECK_THROWS_WITH(read_asf("/nonexistent/x.asf"), Contains("/nonexistent/x.asf") && Contains("no such file"));
}

TEST_CASE("asf error: missing root section", "[asf][error]") {
  require_parse_error(replaced(":root\n  order TX TY TZ RX RY RZ\n  axis XYZ\n  position 0 0 0\n  orientation 0 0 0\n", ""),
                      21, "missing :root");
}

TEST_CASE("asf error: root without order", "[asf][error]") {
  require_parse_error(replaced("  order TX TY TZ RX RY RZ\n", ""), 7, "no 'order'");
}

TEST_CASE("asf error: bad root channel", "[asf][error]") {
  require_parse_error(replaced("order TX TY TZ RX RY RZ", "order TX TY TQ"), 8, "expected a root channel (TX TY TZ RX RY RZ) in 'order', got 'TQ'");
}

TEST_CASE("asf error: non-numeric token", "[asf][error]") {
  require_parse_error(replaced("length 7", "length seven"), 17, "expected a number for length, got 'seven'");
}

TEST_CASE("asf error: wrong number of values", "[asf][error]") {
  require_parse_error(replaced("direction 0 -1 0", "direction 0 -1"), 16, "expected 'direction X Y Z' (3 values after 'direction'), got 2");
}

TEST_CASE("asf error: limits count differs from dof count", "[asf][error]") {
  require_parse_error(replaced("           (-20 20)\n", ""), 21, "has 2 dof but 1 limits");
}

TEST_CASE("asf error: malformed limits pair", "[asf][error]") {
  require_parse_error(replaced("(-20 20)", "(-20 20"), 21, "expected ')' closing a limits pair");
  require_parse_error(replaced("(-20 20)", "(-20)"), 21, "expected 2 numbers in a limits pair");
}

TEST_CASE("asf error: unknown dof", "[asf][error]") {
  require_parse_error(replaced("dof rx ry", "dof rx qq"), 19, "expected a degree of freedom (rx ry rz tx ty tz l), got 'qq'");
}

TEST_CASE("asf error: unknown bone field", "[asf][error]") {
  require_parse_error(replaced("    length 7\n", "    lenght 7\n"), 17, "expected a bone field");
}

TEST_CASE("asf error: bone without end", "[asf][error]") {
  require_parse_error(replaced("           (-20 20)\n  end\n", "           (-20 20)\n"), 22, "expected 'end' closing the bone that begins at line 13");
}

TEST_CASE("asf error: bone without name", "[asf][error]") {
  require_parse_error(replaced("    name femur\n", ""), 21, "has no 'name'");
}

TEST_CASE("asf error: duplicate bone", "[asf][error]") {
  const std::string bone = "  begin\n    id 2\n    name femur\n    direction 0 -1 0\n    length 7\n    axis 0 0 0 XYZ\n  end\n";
  require_parse_error(replaced(":hierarchy\n", bone + ":hierarchy\n"), 29, "bone 'femur' is defined twice");
}

TEST_CASE("asf error: unknown section", "[asf][error]") {
  require_parse_error(replaced(":units\n", ":unitz\n"), 3, "unknown section ':unitz'");
}

TEST_CASE("asf error: bad hierarchy reference", "[asf][error]") {
  require_parse_error(replaced("    root femur\n", "    root femur\n    femur shin\n"), 26,
                      "unknown bone 'shin' in :hierarchy");
  require_parse_error(replaced("    root femur\n", "    pelvis femur\n"), 25, "unknown bone 'pelvis' in :hierarchy");
  try {
    read_asf(test::fixtures_dir() / "bad" / "missing_hierarchy_bone.asf");
    FAIL("no error");
  } catch (const ParseError& e) {
    CHECK_THAT(e.what(), Contains("missing_hierarchy_bone.asf:23: unknown bone 'shin'"));
  }
}

TEST_CASE("asf error: bone missing from hierarchy", "[asf][error]") {
  require_parse_error(replaced("    root femur\n", ""), 13, "bone 'femur' is not attached to anything in :hierarchy");
}

TEST_CASE("asf error: bone with two parents", "[asf][error]") {
  const std::string bone = "  begin\n    id 2\n    name shin\n    direction 0 -1 0\n    length 7\n    axis 0 0 0 XYZ\n  end\n";
  std::string s = replaced(":hierarchy\n", bone + ":hierarchy\n");
  const auto pos = s.find("    root femur\n");
  s.replace(pos, 15, "    root femur shin\n    femur shin\n");
  require_parse_error(s, 33, "bone 'shin' has a second parent in :hierarchy (first attached at line 32)");
}

TEST_CASE("asf error: missing hierarchy", "[asf][error]") {
  require_parse_error(replaced(":hierarchy\n  begin\n    root femur\n  end\n", ""), 22, "missing :hierarchy");
}

TEST_CASE("asf error: hierarchy without end", "[asf][error]") {
  require_parse_error(replaced("    root femur\n  end\n", "    root femur\n"), 25, "end of file inside :hierarchy");
}
