// The missing_data driver end to end: it is run as a program (built next to this test,
// <build>/experiments/missing_data) so that flags, output and the CSV are what a user sees.
#include <catch2/catch.hpp>

#include "support/csv_fields.h"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "support/paths.h"
#include "support/text.h"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;
namespace test = tclvm::test;
using tclvm::test::lines;
using tclvm::test::read_all;

namespace {

fs::path driver() {
  // /proc/self/exe is <build>/tests/test_experiments.
  const fs::path self = fs::read_symlink("/proc/self/exe");
  return self.parent_path().parent_path() / "experiments" / "missing_data";
}

struct Run {
  int status;
  std::string output;
};

Run run(const std::string& env, const std::string& args) {
  const fs::path exe = driver();
  INFO("build the missing_data target first: " << exe.string());
  REQUIRE(fs::exists(exe));
  const fs::path log = test::temp_dir("md-log") / "log.txt";
  const std::string cmd = env + " '" + exe.string() + "' " + args + " > '" + log.string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, read_all(log)};
}

std::vector<std::string> fields(const std::string& line) { return test::csv_fields(line); }

}  // namespace

TEST_CASE("missing_data --method nn on CMU-35 prints 4.11 / 3.20", "[missing_data][shared-data]") {
  TCLVM_REQUIRE_SHARED_DATA(data);
  const fs::path out = test::temp_dir("md-cmu");
  const Run r = run("", "--method nn --data '" + (data / "cmu35").string() + "' --out '" + out.string() + "'");
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.output, Contains("training: 31 trials, 2613 x 59; test: 35_29, 124 frames; parts removed from frame 63 (62 frames)"));
  CHECK_THAT(r.output, Contains("nearest neighbour    -    - -          -         -    4.11    3.20   4.11 / 3.20"));
  // The CSV holds the unrounded values; they round to the published ones.
  const auto csv = lines(read_all(out / "missing_data.csv"));
  REQUIRE(csv.size() == 2);
  CHECK(csv[0] == "data,test_sequence,missing_from,method,latent_dim,inducing,reconstruction,dynamics,seed,leg_rms_deg,body_rms_deg,train_seconds");
  const auto f = fields(csv[1]);
  REQUIRE(f.size() == 12);
  CHECK(f[0] == "CMU subject 35 (" + (data / "cmu35").string() + ")");
  CHECK(f[1] == "35_29");
  CHECK(f[2] == "63");
  CHECK(f[3] == "nn");
  CHECK(f[4] == "");
  CHECK(f[5] == "");
  CHECK(std::stod(f[9]) == Approx(4.11).margin(0.005));
  CHECK(std::stod(f[10]) == Approx(3.20).margin(0.005));
  // A second run writes the file anew; with --append it adds its row under the same header.
  const std::string again = "--method nn --data '" + (data / "cmu35").string() + "' --out '" + out.string() + "'";
  const Run r2 = run("", again);
  REQUIRE(r2.status == 0);
  CHECK_THAT(r2.output, Contains("replacing"));
  CHECK(lines(read_all(out / "missing_data.csv")) == csv);
  REQUIRE(run("", again + " --append").status == 0);
  const auto csv2 = lines(read_all(out / "missing_data.csv"));
  REQUIRE(csv2.size() == 3);
  CHECK(csv2[2] == csv2[1]);
}

TEST_CASE("missing_data accepts the data folder's parent and TCLVM_DATA", "[missing_data][shared-data]") {
  TCLVM_REQUIRE_SHARED_DATA(data);
  const fs::path out = test::temp_dir("md-env");
  const Run r = run("env TCLVM_DATA='" + data.string() + "'", "--method nn --out '" + out.string() + "'");
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.output, Contains("CMU subject 35") && Contains("4.11    3.20"));
}

TEST_CASE("missing_data other test trial and frame: no published column", "[missing_data][shared-data]") {
  TCLVM_REQUIRE_SHARED_DATA(data);
  const fs::path out = test::temp_dir("md-other");
  const Run r = run("", "--method nn --data '" + (data / "cmu35").string() + "' --test-sequence 5 --missing-from 40 --out '" +
                            out.string() + "'");
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.output, Contains("training: 30 trials") && Contains("test: 35_05") && Contains("removed from frame 40"));
  CHECK_THAT(r.output, Contains("published values apply to CMU-35, test 29"));
}

TEST_CASE("missing_data runs on the embedded generated gait without --data", "[missing_data]") {
  const fs::path out = test::temp_dir("md-gen");
  const Run r = run("env -u TCLVM_DATA", "--method nn --out '" + out.string() + "'");
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.output, Contains("using the embedded generated gait"));
  const auto csv = lines(read_all(out / "missing_data.csv"));
  REQUIRE(csv.size() == 2);
  const auto f = fields(csv[1]);
  REQUIRE(f.size() == 12);
  CHECK_THAT(f[0], Contains("embedded generated gait"));
  CHECK(f[1] == "gen_08");
  const double leg = std::stod(f[9]), body = std::stod(f[10]);
  CHECK(leg > 0);
  CHECK(leg < 90);
  CHECK(body > 0);
  CHECK(body < 90);
}

TEST_CASE("missing_data rejects bad flags, listing what is accepted", "[missing_data]") {
  const fs::path out = test::temp_dir("md-bad");
  Run r = run("", "--method svm --out '" + out.string() + "'");
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Contains("--method svm: accepted values are nn, gplvm, all"));
  r = run("", "--method gplvm --reconstruction joint --out '" + out.string() + "'");
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Contains("--reconstruction joint: 'joint' is not one of authors, per-frame, sequence, all"));
  r = run("", "--method gplvm --latent-dims 3,x --out '" + out.string() + "'");
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Contains("--latent-dims 3,x") && Contains("'x'"));
  r = run("", "--out '" + out.string() + "'");
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Contains("method") && Contains("usage: missing_data"));
  r = run("", "--method nn --bogus");
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Contains("bogus"));
  r = run("", "--method nn --data /nonexistent/cmu35 --out '" + out.string() + "'");
  CHECK(r.status == 1);
  CHECK_THAT(r.output, Contains("--data /nonexistent/cmu35: no such directory"));
  r = run("", "--method nn --missing-from abc");
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Contains("missing-from"));
  r = run("", "--help");
  CHECK(r.status == 0);
  CHECK_THAT(r.output, Contains("--test-sequence") && Contains("--missing-from") && Contains("--out") && Contains("accepted: nn,") && Contains("gplvm, all") && Contains("--latent-dims") && Contains("--seeds"));
}
