// AMC reader/writer: bones by name in any line order, CRLF, exact round trip, the real
// CMU-35 trial, the 30 fps subsampling, and one test per malformed-input case.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "mocap/motion.h"
#include "mocap/skeleton.h"
#include "support/parse_errors.h"
#include "support/paths.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::mocap;
using Catch::Matchers::Contains;

namespace {

const Skeleton& tiny_skeleton() {
  static const Skeleton s = read_asf(test::fixtures_dir() / "small" / "tiny.asf");
  return s;
}

const std::string kHeader = ":FULLY-SPECIFIED\n:DEGREES\n";
const std::string kFrame1 = "1\nroot 1 2 3 4 5 6\nfemur 7 8 9\ntibia 10\nspine 11\n";

void require_parse_error(const std::string& content, long line, const std::string& what) {
  test::require_parse_error_at([&] { parse_amc(content, "test.amc", tiny_skeleton()); }, "test.amc", line, what);
}

void require_file_error(const char* name, const std::string& what) {
  try {
    read_amc(test::fixtures_dir() / "bad" / name, tiny_skeleton());
    FAIL("expected a ParseError containing: " << what);
  } catch (const ParseError& e) {
    CHECK_THAT(e.what(), Contains(std::string(name) + ":") && Contains(what));
  }
}

}  // namespace

TEST_CASE("amc: bones mapped by name, any line order within a frame", "[amc]") {
  const Motion m = read_amc(test::fixtures_dir() / "small" / "tiny.amc", tiny_skeleton());
  REQUIRE(m.frame_count() == 2);
  REQUIRE(m.channels.cols() == 11);
  CHECK(m.frame_numbers == std::vector<long>{1, 2});
  Eigen::RowVectorXd f1(11), f2(11);
  f1 << 1.5, 17.25, -21, -0.5, -8.375, 7, 3.6, 10.1, 34.5, 25.69, -3.22404e-15;
  f2 << 1.25, 17, -20.5, -0.25, -8.5, 7.125, 3.5, 10, 34, 26, 1e-3;
  CHECK(m.channels.row(0) == f1);
  CHECK(m.channels.row(1) == f2);
}

TEST_CASE("amc: CRLF line endings give the same motion", "[amc]") {
  const Motion a = read_amc(test::fixtures_dir() / "small" / "tiny.amc", tiny_skeleton());
  const Motion b = read_amc(test::fixtures_dir() / "small" / "tiny_crlf.amc", tiny_skeleton());
  CHECK(a.channels == b.channels);
  CHECK(a.frame_numbers == b.frame_numbers);
}

TEST_CASE("amc: format_amc / write_amc round trip exactly", "[amc]") {
  const Motion m = read_amc(test::fixtures_dir() / "small" / "tiny.amc", tiny_skeleton());
  const Motion back = parse_amc(format_amc(m, tiny_skeleton()), "formatted.amc", tiny_skeleton());
  CHECK(back.channels == m.channels);
  CHECK(back.frame_numbers == m.frame_numbers);
  // Awkward doubles: the shortest representation still reads back bit for bit.
  Motion odd = m;
  odd.channels(0, 0) = 0.1 + 0.2;
  odd.channels(0, 1) = 1.0 / 3.0;
  odd.channels(1, 2) = -1e-300;
  odd.channels(1, 3) = 123456789.123456789;
  const auto dir = test::temp_dir("amc");
  write_amc(dir / "odd.amc", odd, tiny_skeleton());
  const Motion odd_back = read_amc(dir / "odd.amc", tiny_skeleton());
  CHECK(odd_back.channels == odd.channels);
}

TEST_CASE("amc: with allow_absent_bones a bone in no frame is NaN and one in some frames is still an error", "[amc]") {
  AmcOptions o;
  o.allow_absent_bones = true;
  const std::string no_tibia = "1\nroot 1 2 3 4 5 6\nfemur 7 8 9\nspine 11\n2\nroot 1 2 3 4 5 6\nspine 12\nfemur 7 8 9\n";
  const Motion m = parse_amc(kHeader + no_tibia, "test.amc", tiny_skeleton(), o);
  REQUIRE(m.frame_count() == 2);
  CHECK(m.absent_bones == std::vector<std::string>{"tibia"});
  CHECK(std::isnan(m.channels(0, 9)));
  CHECK(std::isnan(m.channels(1, 9)));
  CHECK(m.channels(1, 10) == 12);
  CHECK(m.channels.leftCols(9).allFinite());
  // Without the option it is the truncated frame it looks like.
  require_parse_error(kHeader + no_tibia, 7, "truncated frame 1 (line 3)");
  // A bone lost after the first frame, or one that appears later, is not an absent bone.
  CHECK_THROWS_WITH(parse_amc(kHeader + kFrame1 + "2\nroot 1 2 3 4 5 6\nfemur 7 8 9\nspine 11\n", "test.amc",
                              tiny_skeleton(), o),
                    Contains("truncated frame 2") && Contains("missing tibia"));
  CHECK_THROWS_WITH(parse_amc(kHeader + "1\nroot 1 2 3 4 5 6\nfemur 7 8 9\nspine 11\n" + "2\nroot 1 2 3 4 5 6\nfemur 7 8 "
                              "9\ntibia 10\nspine 11\n", "test.amc", tiny_skeleton(), o),
                    Contains("bone 'tibia' is in frame 2") && Contains("not in the first frame"));
  // The root is never absent.
  CHECK_THROWS_WITH(parse_amc(kHeader + "1\nfemur 7 8 9\ntibia 10\nspine 11\n", "test.amc", tiny_skeleton(), o),
                    Contains("no 'root' line"));
}

TEST_CASE("amc: format_amc rejects a motion of another skeleton", "[amc]") {
  Motion m;
  m.channels = Eigen::MatrixXd::Zero(2, 5);
  CHECK_THROWS_WITH(format_amc(m, tiny_skeleton()), Contains("5 channels") && Contains("has 11"));
}

TEST_CASE("amc: CMU 35_01 at 120 fps", "[amc][shared-data]") {
  TCLVM_REQUIRE_SHARED_DATA(data);
  const Skeleton s = read_asf(data / "cmu35" / "35.asf");
  const Motion m = read_amc(data / "cmu35" / "35_01.amc", s);
  CHECK(m.frame_count() == 358);
  CHECK(m.channels.cols() == 62);
  CHECK(m.frame_numbers.front() == 1);
  CHECK(m.frame_numbers.back() == 358);
  // Frame 1 as printed in the file (root, then bones at their :bonedata channels).
  CHECK(m.channels(0, 0) == 4.40047);
  CHECK(m.channels(0, 5) == -7.42612);
  CHECK(m.channels(0, s.channel_offset(s.find_bone("lfemur"))) == -27.9936);
  CHECK(m.channels(0, s.channel_offset(s.find_bone("rfemur")) + 2) == 34.5122);
  CHECK(m.channels(0, s.channel_offset(s.find_bone("lclavicle"))) == -3.22404e-015);
  CHECK(m.channels(0, 61) == -6.17659);  // rthumb.rz
  // Exact round trip through format/parse.
  const Motion back = parse_amc(format_amc(m, s), "35_01-formatted.amc", s);
  CHECK(back.channels == m.channels);
  CHECK(back.frame_numbers == m.frame_numbers);
}

TEST_CASE("amc: 30fps/35_01 is every 4th frame of 35_01", "[amc][shared-data]") {
  TCLVM_REQUIRE_SHARED_DATA(data);
  const Skeleton s = read_asf(data / "cmu35" / "35.asf");
  const Motion full = read_amc(data / "cmu35" / "35_01.amc", s);
  const Motion sub = read_amc(data / "cmu35" / "30fps" / "35_01.amc", s);
  REQUIRE(sub.frame_count() == (full.frame_count() + 3) / 4);
  for (long t = 0; t < sub.frame_count(); ++t) {
    INFO("30 fps frame " << t + 1);
    CHECK(sub.frame_numbers[t] == t + 1);
    CHECK(sub.channels.row(t) == full.channels.row(4 * t));
  }
}

// ---- malformed input: one test per case, each checks file, line and message ----

TEST_CASE("amc error: empty file", "[amc][error]") {
  require_parse_error("", 1, "empty file");
  require_parse_error("\n# comment\n\n", 3, "empty file");
  require_file_error("empty.amc", "empty.amc:1: empty file");
}

TEST_CASE("amc error: missing file names the path", "[amc][error]") {
  CHECK_THROWS_WITH(read_amc("/nonexistent/y.amc", tiny_skeleton()), Contains("/nonexistent/y.amc") && Contains("no such file"));
}

TEST_CASE("amc error: header without frames", "[amc][error]") {
  require_parse_error(kHeader, 2, "no frames");
}

TEST_CASE("amc error: missing :FULLY-SPECIFIED header", "[amc][error]") {
  require_parse_error(":DEGREES\n" + kFrame1, 2, "missing :FULLY-SPECIFIED");
}

TEST_CASE("amc error: missing :DEGREES header", "[amc][error]") {
  require_parse_error(":FULLY-SPECIFIED\n" + kFrame1, 2, "missing :DEGREES");
}

TEST_CASE("amc error: unknown header keyword", "[amc][error]") {
  require_parse_error(":FULLY-SPECIFIED\n:DEGRES\n" + kFrame1, 2, "unknown header keyword ':DEGRES'");
}

TEST_CASE("amc error: bone data before the first frame number", "[amc][error]") {
  require_parse_error(kHeader + "root 1 2 3 4 5 6\n", 3, "expected a frame number before the first bone line, got 'root'");
}

TEST_CASE("amc error: truncated frame", "[amc][error]") {
  // The frame ends (next frame number at line 8) without tibia and spine.
  require_parse_error(kHeader + "1\nroot 1 2 3 4 5 6\nfemur 7 8 9\n" + "2\n" + kFrame1.substr(2), 6,
                      "truncated frame 1 (line 3): expected a line for every bone with DOFs, missing tibia, spine");
  // The file ends inside the last frame.
  require_parse_error(kHeader + kFrame1 + "2\nroot 1 2 3 4 5 6\nfemur 7 8 9\n", 10, "truncated frame 2 (line 8)");
  require_file_error("truncated_frame.amc", "truncated_frame.amc:10: truncated frame 2 (line 8)");
}

TEST_CASE("amc error: unknown bone", "[amc][error]") {
  require_parse_error(kHeader + kFrame1 + "knee 1\n", 8, "unknown bone 'knee' in frame 1");
  require_file_error("unknown_bone.amc", "unknown_bone.amc:7: unknown bone 'knee'");
}

TEST_CASE("amc error: bone without DOFs has values", "[amc][error]") {
  require_parse_error(kHeader + kFrame1 + "hip 1\n", 8, "bone 'hip' has no degrees of freedom");
}

TEST_CASE("amc error: wrong number of values", "[amc][error]") {
  require_parse_error(kHeader + "1\nroot 1 2 3 4 5 6\nfemur 7 8\ntibia 10\nspine 11\n", 5,
                      "wrong number of values for 'femur': expected 3 (rx ry rz), got 2");
  require_parse_error(kHeader + "1\nroot 1 2 3 4 5\n", 4, "wrong number of values for 'root': expected 6 (TX TY TZ RX RY RZ), got 5");
}

TEST_CASE("amc error: non-numeric token", "[amc][error]") {
  require_parse_error(kHeader + "1\nroot 1 2 3 4 5 6\nfemur 7 x8 9\n", 5,
                      "non-numeric value for femur.ry: expected a finite number, got 'x8'");
  require_parse_error(kHeader + "1\nroot 1 2 3 4 5 nan\n", 4, "non-numeric value for root.RZ");
  require_parse_error(kHeader + "1\nroot 1 2 3 4 5 6\ntibia 1.#QNAN\n", 5, "got '1.#QNAN'");
}

TEST_CASE("amc error: missing root", "[amc][error]") {
  require_parse_error(kHeader + "1\nfemur 7 8 9\ntibia 10\nspine 11\n", 6, "frame 1 (line 3) has no 'root' line: missing root");
}

TEST_CASE("amc error: bone twice in a frame", "[amc][error]") {
  require_parse_error(kHeader + kFrame1 + "tibia 3\n", 8, "bone 'tibia' appears twice in frame 1 (first at line 6)");
}

TEST_CASE("amc error: duplicate frame numbers", "[amc][error]") {
  require_parse_error(kHeader + kFrame1 + kFrame1, 8, "duplicate frame number 1 (already begun at line 3)");
}

TEST_CASE("amc error: decreasing frame numbers", "[amc][error]") {
  require_parse_error(kHeader + "5\n" + kFrame1.substr(2) + kFrame1, 8, "frame number 1 after frame 5: expected increasing");
}

// A gap joined the motion across it silently (fuzzing: frames 40-89 cut out, trained and
// reconstructed as if 39 -> 90 were one frame apart).
TEST_CASE("amc error: a gap in the frame numbers", "[amc][error]") {
  const std::string frame2 = "2" + kFrame1.substr(1), frame4 = "4" + kFrame1.substr(1), frame9 = "9" + kFrame1.substr(1);
  require_parse_error(kHeader + kFrame1 + frame4, 8, "frame number 4 after frame 1: frames 2-3 are missing (expected consecutive");
  require_parse_error(kHeader + kFrame1 + frame2 + "3" + kFrame1.substr(1) + frame9, 18, "frames 4-8 are missing");
  require_parse_error(kHeader + kFrame1 + "3" + kFrame1.substr(1), 8, "frame number 3 after frame 1: frame 2 is missing");
}

TEST_CASE("amc error: non-integer frame number", "[amc][error]") {
  require_parse_error(kHeader + kFrame1 + "2.5\n", 8, "expected an integer frame number, got '2.5'");
}

TEST_CASE("amc error: CRLF files report the same lines", "[amc][error]") {
  std::string crlf;
  for (char c : kHeader + "1\nroot 1 2 3 4 5 6\nfemur 7 8\n") {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  require_parse_error(crlf, 5, "wrong number of values for 'femur'");
}
