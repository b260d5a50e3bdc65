// The motion-capture subcommands through the built binary: info, export, resample,
// generate; --help, unknown flags and bad values.
#include <catch2/catch.hpp>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "mocap/bvh.h"
#include "mocap/kinematics.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"
#include "run_tclvm.h"
#include "support/paths.h"
#include "synth/gait.h"

using tclvm::test::run_tclvm;
using Catch::Contains;
namespace fs = std::filesystem;

TEST_CASE("every mocap subcommand has --help and rejects unknown flags and bad values", "[cli]") {
  for (const char* cmd : {"info", "export", "generate", "resample"}) {
    INFO(cmd);
    const auto help = run_tclvm({cmd, "--help"});
    CHECK(help.status == 0);
    CHECK_THAT(help.out, Contains(std::string("tclvm ") + cmd));
    const auto bad = run_tclvm({cmd, "--no-such-flag"});
    CHECK(bad.status == 1);
    CHECK_THAT(bad.err, Contains("unrecognised option '--no-such-flag'") || Contains("unrecognized option '--no-such-flag'"));
    CHECK_THAT(bad.err, Contains("accepted options:") && Contains("--help"));
  }
  const auto scale = run_tclvm({"export", "--amc", "x.amc", "--bvh", "x.bvh", "--scale", "big"});
  CHECK(scale.status == 1);
  CHECK_THAT(scale.err, Contains("--scale") && Contains("accepted options:"));
  const auto negative = run_tclvm({"export", "--amc", "x.amc", "--bvh", "x.bvh", "--scale", "-2"});
  CHECK_THAT(negative.err, Contains("--scale -2") && Contains("must be > 0"));
  const auto layout = run_tclvm({"generate", "--out", "x", "--layout", "cmu"});
  CHECK_THAT(layout.err, Contains("--layout 'cmu': accepted gen, cmu35"));
  const auto every = run_tclvm({"resample", "--amc", "x.amc", "--out", "y.amc", "--every", "0"});
  CHECK_THAT(every.err, Contains("--every 0: must be >= 1"));
  const auto missing = run_tclvm({"export", "--bvh", "x.bvh"});
  CHECK_THAT(missing.err, Contains("--amc is required"));
}

TEST_CASE("tclvm info dispatches on the extension and lists the accepted kinds", "[cli]") {
  const auto dir = tclvm::test::temp_dir("cli-info");
  const auto unknown = run_tclvm({"info", (dir / "model.xyz").string()});
  CHECK(unknown.status == 1);
  CHECK_THAT(unknown.err, Contains("unknown file kind '.xyz'") && Contains(".asf") && Contains(".amc") && Contains(".bvh"));
  const auto none = run_tclvm({"info"});
  CHECK_THAT(none.err, Contains("no FILE given; accepted files: .asf"));
  const auto gen = run_tclvm({"generate", "--out", dir.string()});
  REQUIRE(gen.status == 0);
  CHECK_THAT(gen.out, Contains("12 trials") && Contains("8 walks, 4 runs"));
  // The AMC finds its skeleton through its header (gen.asf one folder up).
  const auto amc = run_tclvm({"info", (dir / "30fps" / "gen_08.amc").string()});
  CHECK(amc.status == 0);
  CHECK_THAT(amc.out, Contains("frames: 125") && Contains("frame rate: 30 fps") && Contains("bones: 30 (28 with DOFs)") &&
                          Contains("channels: 62"));
  const auto asf = run_tclvm({"info", (dir / "gen.asf").string()});
  CHECK_THAT(asf.out, Contains("ASF skeleton 'tclvm-generated'") && Contains("bones: 30 (28 with DOFs)"));
  const auto asf_with_flag = run_tclvm({"info", (dir / "gen.asf").string(), "--asf", "x.asf"});
  CHECK_THAT(asf_with_flag.err, Contains("apply to .amc files only"));
  // A malformed file is reported with file and line.
  const auto bad = dir / "bad.bvh";
  { std::ofstream(bad) << "HIERARCHY\nROOT r\n{\n OFFSET 0 0 q\n"; }
  const auto parse = run_tclvm({"info", bad.string()});
  CHECK(parse.status == 1);
  CHECK_THAT(parse.err, Contains(bad.string() + ":4: expected an OFFSET coordinate (a number), got 'q'"));
}

// (No ";" in test names: CTest splits the discovered name there and runs nothing.)
// Found by fuzzing: a missing AMC (no --asf) was reported as a file that names no skeleton;
// a CR-only file's header ran to the end of the file and came back as a path too long; a
// UTF-8 byte-order mark hid the header; a FIFO blocked info forever.
TEST_CASE("tclvm info on a missing AMC, a FIFO, CR-only line ends and a byte-order mark", "[cli][hostile]") {
  const auto dir = tclvm::test::temp_dir("cli-info-odd");
  REQUIRE(run_tclvm({"generate", "--out", dir.string(), "--walks", "1", "--runs", "0"}).status == 0);
  const auto missing = run_tclvm({"info", (dir / "30fps" / "none.amc").string()});
  CHECK(missing.status == 1);
  CHECK_THAT(missing.err, Contains("cannot read AMC motion '" + (dir / "30fps" / "none.amc").string() + "': no such file"));
  std::string text;
  {
    std::ifstream in(dir / "30fps" / "gen_01.amc", std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::string cr = text;
  std::replace(cr.begin(), cr.end(), '\n', '\r');
  std::ofstream(dir / "30fps" / "cr.amc", std::ios::binary) << cr;
  std::ofstream(dir / "30fps" / "bom.amc", std::ios::binary) << "\xEF\xBB\xBF" + text;
  for (const char* name : {"cr.amc", "bom.amc"}) {
    const auto r = run_tclvm({"info", (dir / "30fps" / name).string()});
    INFO(name << ": " << r.err);
    CHECK(r.status == 0);
    CHECK_THAT(r.out, Contains("read against " + (dir / "gen.asf").lexically_normal().string()) && Contains("frames: "));
  }
  const auto fifo = dir / "30fps" / "pipe.amc";
  REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
  const auto blocked = run_tclvm({"info", fifo.string()});
  CHECK(blocked.status == 1);
  CHECK_THAT(blocked.err, Contains("'" + fifo.string() + "': not a regular file"));
}

TEST_CASE("tclvm generate writes the generated gait with its ground truth, cmu35 layout", "[cli]") {
  const auto dir = tclvm::test::temp_dir("cli-generate");
  REQUIRE(run_tclvm({"generate", "--out", dir.string(), "--layout", "cmu35", "--noise", "0"}).status == 0);
  CHECK(fs::is_regular_file(dir / "35.asf"));
  int amcs = 0;
  for (const auto& e : fs::directory_iterator(dir / "30fps")) amcs += e.path().extension() == ".amc";
  CHECK(amcs == 33);
  CHECK(!fs::exists(dir / "30fps" / "35_27.amc"));
  const auto s = tclvm::mocap::read_asf(dir / "35.asf");
  const auto m29 = tclvm::mocap::read_amc(dir / "30fps" / "35_29.amc", s);
  CHECK(m29.frame_count() == 125);
  // The files hold exactly what generate_gait makes (the last of 23 walks is 35_29).
  tclvm::synth::GaitOptions o;
  o.walk_trials = 23;
  o.run_trials = 10;
  o.noise_degrees = 0;
  const auto g = tclvm::synth::generate_gait(o);
  CHECK(m29.channels == g.trials[22].motion.channels);
  const auto m17 = tclvm::mocap::read_amc(dir / "30fps" / "35_17.amc", s);
  CHECK(m17.channels == g.trials[23].motion.channels);
  std::ifstream csv(dir / "trials.csv");
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  CHECK(header ==
        "trial,subject,activity,frames,fps,speed_mps,stride_m,cadence_hz,duty_factor,turn_curvature_per_m,"
        "right_heel_strikes,left_heel_strikes");
  CHECK(first.rfind("35_01,s1,walk,", 0) == 0);
  CHECK(fs::is_regular_file(dir / "ground_truth" / "35_29.csv"));
  CHECK(fs::is_regular_file(dir / "subjects.csv"));
  const auto several = run_tclvm({"generate", "--out", (dir / "x").string(), "--layout", "cmu35", "--subjects", "2"});
  CHECK(several.status == 1);
  CHECK_THAT(several.err, Contains("--subjects applies to --layout gen"));
}

TEST_CASE("tclvm generate --subjects writes one skeleton per subject and the subjects' bodies", "[cli]") {
  const auto dir = tclvm::test::temp_dir("cli-generate-subjects");
  const auto r = run_tclvm({"generate", "--out", dir.string(), "--subjects", "3", "--walks", "2", "--runs", "1"});
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("3 subjects") && Contains("9 trials") && Contains("6 walks, 3 runs"));
  tclvm::synth::GaitOptions o;
  o.subjects = 3;
  o.walk_trials = 2;
  o.run_trials = 1;
  const auto g = tclvm::synth::generate_gait(o);
  for (int k = 1; k <= 3; ++k) {
    INFO("subject " << k);
    const auto asf = dir / ("gen_s" + std::to_string(k) + ".asf");
    REQUIRE(fs::is_regular_file(asf));
    const auto s = tclvm::mocap::read_asf(asf);
    CHECK(s.bones[s.find_bone("lfemur")].length == Approx(g.subjects[k - 1].skeleton.bones[s.find_bone("lfemur")].length));
    const auto m = tclvm::mocap::read_amc(dir / "30fps" / ("gen_s" + std::to_string(k) + "_02.amc"), s);
    CHECK(m.channels == g.trials[3 * (k - 1) + 1].motion.channels);
  }
  std::ifstream csv(dir / "subjects.csv");
  std::string header, line;
  std::getline(csv, header);
  CHECK(header == "subject,asf,stature_m,leg_m,preferred_walk_speed_mps,arm_swing_gain,lean_deg,step_width_m");
  int rows = 0;
  while (std::getline(csv, line)) rows += line.rfind("s" + std::to_string(rows + 1) + ",gen_s", 0) == 0;
  CHECK(rows == 3);
  const auto bad = run_tclvm({"generate", "--out", (dir / "y").string(), "--subjects", "0"});
  CHECK(bad.status == 1);
  CHECK_THAT(bad.err, Contains("--subjects 0: must be in [1, 20]"));
}

// The trials' folder names their rate, which the readers take when --fps is not given:
// at --fps 120 generate wrote 30fps/, and info, export and view read them at 30 fps.
TEST_CASE("tclvm generate --fps R writes Rfps/, which info reads as R fps", "[cli]") {
  const auto dir = tclvm::test::temp_dir("cli-generate-fps");
  const auto r = run_tclvm({"generate", "--out", dir.string(), "--fps", "120", "--walks", "1", "--runs", "0"});
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("1 trials in 120fps/"));
  CHECK_FALSE(fs::exists(dir / "30fps"));
  const auto amc = dir / "120fps" / "gen_01.amc";
  REQUIRE(fs::is_regular_file(amc));
  CHECK_THAT(run_tclvm({"info", amc.string()}).out, Contains("120 fps (assumed: in a 120fps/ folder"));
  CHECK_THAT(run_tclvm({"info", amc.string(), "--fps", "60"}).out, Contains("60 fps (from --fps)"));
  const auto cmu = run_tclvm({"generate", "--out", (dir / "c").string(), "--layout", "cmu35", "--fps", "60"});
  CHECK(cmu.status == 1);
  CHECK_THAT(cmu.err, Contains("--layout cmu35 --fps 60: CMU's layout holds its trials at 30 fps in 30fps/"));
}

TEST_CASE("tclvm export writes a BVH whose joints match the AMC forward kinematics", "[cli]") {
  const auto dir = tclvm::test::temp_dir("cli-export");
  REQUIRE(run_tclvm({"generate", "--out", dir.string()}).status == 0);
  const auto bvh = dir / "gen_09.bvh";
  const auto r = run_tclvm({"export", "--asf", (dir / "gen.asf").string(), "--amc", (dir / "30fps" / "gen_09.amc").string(),
                            "--bvh", bvh.string()});
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("31 joints (+7 End Sites), 96 channels") && Contains("at 30 fps"));
  const auto b = tclvm::mocap::read_bvh(bvh);
  CHECK(b.frame_time == Approx(1.0 / 30));
  const auto s = tclvm::mocap::read_asf(dir / "gen.asf");
  const auto m = tclvm::mocap::read_amc(dir / "30fps" / "gen_09.amc", s);
  const Eigen::MatrixXd A = tclvm::mocap::joint_positions(s, m), P = tclvm::mocap::bvh_positions(b);
  // Root and the left toe tip (the End Site under ltoes).
  const int toes = b.find_joint("ltoes");
  CHECK((A.block(0, 0, A.rows(), 3) - P.block(0, 0, P.rows(), 3)).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((A.block(0, 3 * (1 + s.find_bone("ltoes")), A.rows(), 3) - P.block(0, 3 * (toes + 1), P.rows(), 3))
            .cwiseAbs()
            .maxCoeff() < 1e-9);
  const auto info = run_tclvm({"info", bvh.string()});
  CHECK_THAT(info.out, Contains("joints: 31 (+7 End Sites)") && Contains("channels: 96") && Contains("frames: ") &&
                           Contains("(30 fps)"));
}

TEST_CASE("tclvm on CMU 35: info reports 358 frames, 30 bones (28 with DOFs), 62 channels, resample makes 30fps/", "[cli][cmu]") {
  TCLVM_REQUIRE_SHARED_DATA(data);
  const auto cmu = data / "cmu35";
  const auto info = run_tclvm({"info", "--asf", (cmu / "35.asf").string(), (cmu / "35_01.amc").string()});
  REQUIRE(info.status == 0);
  CHECK_THAT(info.out, Contains("frames: 358") && Contains("bones: 30 (28 with DOFs)") && Contains("channels: 62") &&
                           Contains("frame rate: 120 fps"));
  // Without --asf: the header names rory3.ASF, which is not there.
  const auto no_asf = run_tclvm({"info", (cmu / "35_01.amc").string()});
  CHECK_THAT(no_asf.err, Contains("give --asf SKELETON.asf") && Contains("rory3.ASF"));
  const auto dir = tclvm::test::temp_dir("cli-resample");
  const auto out = dir / "35_01.amc";
  const auto r = run_tclvm({"resample", "--asf", (cmu / "35.asf").string(), "--amc", (cmu / "35_01.amc").string(),
                            "--every", "4", "--out", out.string()});
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("90 of 358 frames"));
  const auto s = tclvm::mocap::read_asf(cmu / "35.asf");
  const auto mine = tclvm::mocap::read_amc(out, s);
  const auto reference = tclvm::mocap::read_amc(cmu / "30fps" / "35_01.amc", s);
  CHECK(mine.frame_numbers == reference.frame_numbers);
  CHECK(mine.channels == reference.channels);  // to the last printed digit
  const auto bvh = dir / "35_01.bvh";
  const auto e = run_tclvm({"export", "--asf", (cmu / "35.asf").string(), "--amc", (cmu / "35_01.amc").string(),
                            "--bvh", bvh.string(), "--scale", "0.056444"});
  REQUIRE(e.status == 0);
  CHECK_THAT(e.out, Contains("358 frames at 120 fps"));
}
