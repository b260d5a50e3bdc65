// Hostile input to the ASF, AMC and BVH readers (issue #10): deep and huge files parse in
// bounded stack and linear time, impossible values are refused with file and line, and
// what is read but suspicious (a file cut without its last line ending) is warned about.
#include <catch2/catch.hpp>

#include <algorithm>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#include "mocap/bvh.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"
#include "mocap/text.h"
#include "support/paths.h"
#include "support/time_limits.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::mocap;
using Catch::Matchers::Contains;

namespace {
// CPU time of this thread: on the shared 2-core machine (load 16) wall time measures the
// share the scheduler gave, not the work.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// `depth` joints each nested in the previous one, one frame of zeros.
std::string nested_bvh(int depth) {
  std::string s = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n";
  for (int d = 1; d < depth; ++d) s += "JOINT j" + std::to_string(d) + "\n{\nOFFSET 0 1 0\nCHANNELS 0\n";
  s += "End Site\n{\nOFFSET 0 1 0\n}\n";
  for (int d = 0; d < depth; ++d) s += "}\n";
  return s + "MOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0\n";
}

// `joints` children of the root, side by side; `dup` repeats the last name.
std::string wide_bvh(int joints, bool dup = false) {
  std::string s = "HIERARCHY\nROOT root\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  for (int j = 0; j < joints; ++j)
    s += "JOINT b" + std::to_string(dup && j == joints - 1 ? 0 : j) + "\n{\nOFFSET 0 1 0\nCHANNELS 0\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\n";
  return s + "}\nMOTION\nFrames: 0\nFrame Time: 0.1\n";
}

// A chain of `bones` bones hanging from the root.
std::string chain_asf(int bones) {
  std::string s = ":version 1.10\n:name chain\n:units\n  angle deg\n:root\n  order TX TY TZ RX RY RZ\n  axis XYZ\n"
                  "  position 0 0 0\n  orientation 0 0 0\n:bonedata\n";
  for (int b = 0; b < bones; ++b)
    s += "  begin\n    id " + std::to_string(b + 1) + "\n    name b" + std::to_string(b) +
         "\n    direction 0 1 0\n    length 1\n    axis 0 0 0 XYZ\n    dof rx\n  end\n";
  s += ":hierarchy\n  begin\n    root b0\n";
  for (int b = 1; b < bones; ++b) s += "    b" + std::to_string(b - 1) + " b" + std::to_string(b) + "\n";
  return s + "  end\n";
}

std::string one_bone_asf(const std::string& direction, const std::string& length, const std::string& angle = "deg") {
  return ":version 1.10\n:name one\n:units\n  angle " + angle +
         "\n:root\n  order TX TY TZ RX RY RZ\n  axis XYZ\n  position 0 0 0\n  orientation 0 0 0\n:bonedata\n"
         "  begin\n    id 1\n    name femur\n    direction " + direction + "\n    length " + length +
         "\n    axis 0 0 0 XYZ\n    dof rx\n  end\n:hierarchy\n  begin\n    root femur\n  end\n";
}
}  // namespace

TEST_CASE("a BVH nested 20,000 joints deep parses without recursion", "[mocap][bvh][hostile]") {
  const Bvh b = parse_bvh(nested_bvh(20000), "deep.bvh");
  REQUIRE(b.joints.size() == 20001);  // + the End Site
  CHECK(b.joints[19999].parent == 19998);
  CHECK(b.joints.back().end_site);
  CHECK(b.frames.rows() == 1);
  // Unbalanced braces still end in a clear error, not a crash.
  std::string cut = nested_bvh(50);
  cut.erase(cut.find("}\n}\nMOTION"), 2);
  CHECK_THROWS_WITH(parse_bvh(cut, "cut.bvh"), Contains("cut.bvh:") && Contains("expected JOINT, End Site or '}'"));
}

// The fastest of three reads, so that a busy shared machine does not decide the result
// (a quadratic reader took a minute here, a linear one a fraction of a second). The
// results are kept, so that freeing one is not timed as reading the next.
template <class T, class F>
double best_seconds(std::vector<T>& results, F&& read) {
  double best = 1e9;
  for (int k = 0; k < 3; ++k) {
    const double t0 = cpu_seconds();
    results.push_back(read());
    best = std::min(best, cpu_seconds() - t0);
  }
  return best;
}

TEST_CASE("10^5 BVH joints and 10^5 ASF bones are read in under a second each", "[mocap][hostile][timing]") {
  const std::string bvh = wide_bvh(100000);
  std::vector<Bvh> bvhs;
  const double bvh_s = best_seconds(bvhs, [&] { return parse_bvh(bvh, "wide.bvh"); });
  const Bvh& b = bvhs.back();
  CHECK(b.joints.size() == 200001);
  const std::string asf = chain_asf(100000);
  std::vector<Skeleton> skeletons;
  const double asf_s = best_seconds(skeletons, [&] { return parse_asf(asf, "chain.asf"); });
  const Skeleton& s = skeletons.back();
  CHECK(s.bones.size() == 100000);
  CHECK(s.bones[99999].parent == 99998);
  // And an AMC frame over all of them (slot offsets summed, not searched).
  std::string amc = ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0 0 0 0 0\n";
  for (int i = 0; i < 100000; ++i) amc += "b" + std::to_string(i) + " 1\n";
  std::vector<Motion> motions;
  const double amc_s = best_seconds(motions, [&] { return parse_amc(amc, "chain.amc", s); });
  const Motion& m = motions.back();
  CHECK(m.channels.cols() == 100006);
  CHECK(m.channels(0, 100005) == 1.0);
  INFO("BVH " << bvh_s << " s, ASF " << asf_s << " s, AMC " << amc_s << " s (CPU time, best of 3)");
  CHECK(bvh_s < tclvm::test::time_limit(1.0));
  CHECK(asf_s < tclvm::test::time_limit(1.0));
  CHECK(amc_s < tclvm::test::time_limit(1.0));
  CHECK_THROWS_WITH(parse_bvh(wide_bvh(1000, true), "dup.bvh"),
                    Contains("duplicate joint name 'b0' (first at line"));
}

TEST_CASE("a BVH Frames count beyond the file is refused before allocating", "[mocap][bvh][hostile]") {
  std::string s = wide_bvh(1);
  s.replace(s.find("Frames: 0"), 9, "Frames: 1000000000");
  CHECK_THROWS_WITH(parse_bvh(s, "huge.bvh"), Contains("huge.bvh:") && Contains("'Frames: 1000000000' but the file has only"));
}

TEST_CASE("a 10 MiB token is quoted by its start and size, not whole", "[mocap][hostile]") {
  const std::string token(10 << 20, 'x');
  try {
    parse_bvh("HIERARCHY\nROOT a\n{\nOFFSET " + token + " 0 0\n", "big.bvh");
    FAIL("no error");
  } catch (const ParseError& e) {
    const std::string what = e.what();
    CHECK(what.size() < 300);
    CHECK_THAT(what, Contains("big.bvh:4:") && Contains("...' (10485760 bytes)"));
  }
  CHECK(text::quote("short") == "'short'");
}

TEST_CASE("a directory given as ASF, AMC or BVH is called a directory", "[mocap][hostile]") {
  const auto dir = test::temp_dir("mocap_dir");
  CHECK_THROWS_WITH(read_asf(dir), Contains("is a directory"));
  CHECK_THROWS_WITH(read_bvh(dir), Contains("is a directory"));
  const Skeleton s = read_asf(test::fixtures_dir() / "small" / "tiny.asf");
  CHECK_THROWS_WITH(read_amc(dir, s), Contains("is a directory") && Contains(dir.string()));
}

TEST_CASE("an AMC file without its final line ending is read with a warning", "[mocap][amc][hostile]") {
  const Skeleton s = read_asf(test::fixtures_dir() / "small" / "tiny.asf");
  std::ifstream in(test::fixtures_dir() / "small" / "tiny.amc", std::ios::binary);
  std::string full((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  REQUIRE(full.back() == '\n');
  CHECK(parse_amc(full, "whole.amc", s).warnings.empty());
  // Cut inside the last number: "34" becomes "3", still a number.
  const std::string cut = full.substr(0, full.find_last_not_of("\n"));
  const Motion m = parse_amc(cut, "cut.amc", s);
  REQUIRE(m.warnings.size() == 1);
  CHECK_THAT(m.warnings[0], Contains("cut.amc:") && Contains("does not end with a line ending"));
  // Cut mid-frame (a bone line missing) is an error naming the frame.
  const std::string mid = full.substr(0, full.rfind("femur"));
  CHECK_THROWS_WITH(parse_amc(mid, "mid.amc", s), Contains("mid.amc:") && Contains("truncated frame 2"));
}

TEST_CASE("an AMC in degrees against an ASF in radians is refused", "[mocap][amc][hostile]") {
  const Skeleton rad = parse_asf(one_bone_asf("0 -1 0", "1", "rad"), "rad.asf");
  CHECK_FALSE(rad.angles_in_degrees);
  CHECK_THROWS_WITH(parse_amc(":FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0 0 0 0 0\nfemur 0.5\n", "deg.amc", rad),
                    Contains("deg.amc:3:") && Contains(":DEGREES motion on a skeleton whose :units say 'angle rad'"));
  // Without :DEGREES the numbers are radians, as the skeleton says.
  const Motion m = parse_amc(":FULLY-SPECIFIED\n1\nroot 0 0 0 0 0 0\nfemur 0.5\n", "rad.amc", rad);
  CHECK(m.channels(0, 6) == 0.5);
}

TEST_CASE("a bone with a negative length or no direction is refused", "[mocap][asf][hostile]") {
  CHECK_THROWS_WITH(parse_asf(one_bone_asf("0 0 0", "-1"), "neg.asf"),
                    Contains("neg.asf:") && Contains("bone 'femur' has length -1: expected >= 0"));
  CHECK_THROWS_WITH(parse_asf(one_bone_asf("0 -1 0", "-2.5"), "neg2.asf"), Contains("has length -2.5"));
  CHECK_THROWS_WITH(parse_asf(one_bone_asf("0 0 0", "3"), "zero.asf"),
                    Contains("zero.asf:") && Contains("direction 0 0 0 and length 3"));
  // A zero-length bone with no direction is a joint marker: accepted.
  CHECK(parse_asf(one_bone_asf("0 0 0", "0"), "marker.asf").bones.size() == 1);
}
