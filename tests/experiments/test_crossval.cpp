// The every-trial-held-out driver end to end on the embedded generated gait (two trials,
// a walk and a run, few iterations): per-trial rows for nearest neighbour and the three
// GP-LVM reconstructions, the summary split by activity, resumption that redoes nothing,
// and a refusal to mix results made with other settings.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <sys/wait.h>
#include <vector>

#include "support/csv_fields.h"
#include "support/paths.h"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;
using namespace tclvm;

namespace {
struct Output {
  int status;
  std::string text;
};
Output crossval(const std::string& args, const fs::path& out) {
  const fs::path exe = fs::read_symlink("/proc/self/exe").parent_path().parent_path() / "experiments" / "crossval";
  const fs::path log = out.string() + ".log";
  const std::string cmd = "env -u TCLVM_DATA '" + exe.string() + "' " + args + " --out '" + out.string() + "' > '" +
                          log.string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, s.str()};
}
// One generated trial, quickly: what the variant tests below run.
const std::string kOneTrial = "--trials 8 --iterations 15 --inducing 15 --reconstruction-iterations 15 --no-plots";

// kOneTrial with a variant's flags: it runs, and its three procedures' rows carry `suffix`.
Output run_variant(const std::string& flags, const std::string& suffix, const fs::path& out) {
  const Output r = crossval(kOneTrial + " " + flags, out);
  INFO(r.text);
  REQUIRE(r.status == 0);
  for (const char* procedure : {"authors", "per-frame", "sequence"})
    CHECK_THAT(r.text, Contains(std::string("GP-LVM ") + procedure + suffix));
  return r;
}

// The leg error of the row labelled `label` in a crossval.csv (-1: none).
double authors_leg(const fs::path& csv, const std::string& label) {
  std::ifstream f(csv);
  std::string line;
  while (std::getline(f, line)) {
    const auto v = test::csv_fields(line);
    if (v.size() == 15 && v[8] == label) return std::stod(v[10]);
  }
  return -1.0;
}

// The GP-LVM rows of a crossval.csv, each checked to have the header's 15 fields.
std::vector<std::vector<std::string>> gplvm_rows(const fs::path& csv) {
  std::ifstream f(csv);
  std::string line;
  std::getline(f, line);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(f, line)) {
    auto v = test::csv_fields(line);
    REQUIRE(v.size() == 15);
    if (v[4] == "gplvm") rows.push_back(std::move(v));
  }
  return rows;
}

// A folder made with other settings is not resumed with these.
void check_not_resumed(const std::string& args, const fs::path& out) {
  const Output o = crossval(args, out);
  CHECK(o.status != 0);
  CHECK_THAT(o.text, Contains("gen_08.csv was made from other data or settings"));
}
}  // namespace

TEST_CASE("crossval holds out each chosen trial, summarises walks and runs apart and resumes", "[crossval]") {
  const fs::path out = test::temp_dir("crossval") / "cv";
  const std::string args = "--trials 8,10 --iterations 15 --inducing 15 --reconstruction-iterations 15 --jobs 2 --no-plots";
  const Output r = crossval(args, out);
  INFO(r.text);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.text, Contains("holding out 2") && Contains("0 trial(s) already done, 2 to run"));
  CHECK_THAT(r.text, Contains("[2/2]") && Contains("ETA"));
  CHECK_THAT(r.text, Contains("walks  GP-LVM authors") && Contains("runs   GP-LVM authors") && Contains("wins"));
  std::ifstream f(out / "crossval.csv");
  std::string line;
  std::getline(f, line);
  CHECK(line == "data,test_sequence,activity,missing_from,method,latent_dim,inducing,iterations,reconstruction,"
                "dynamics,leg_rms_deg,body_rms_deg,train_seconds,dynamics_fit,reconstruction_iterations");
  int rows = 0;
  std::map<std::string, int> per_trial;
  std::map<std::string, double> set_rms;  // trial|method|reconstruction|set -> its RMS
  while (std::getline(f, line)) {
    const auto v = test::csv_fields(line);
    REQUIRE(v.size() == 15);
    ++rows, ++per_trial[v[1]];
    const std::string key = v[1] + "|" + v[4] + "|" + v[8] + "|";
    set_rms[key + "leg"] = std::stod(v[10]);
    set_rms[key + "body"] = std::stod(v[11]);
    CHECK(v[0] == "embedded generated gait");
    CHECK(v[2] == (v[1] == "gen_08" ? "walk" : "run"));
    // The last third removed: gen_08 has 124 pose rows, gen_10 39.
    CHECK(v[3] == (v[1] == "gen_08" ? "84" : "27"));
    CHECK(std::stod(v[10]) > 0);
    CHECK(std::stod(v[11]) > 0);
    CHECK(v[14] == "15");
    if (v[4] == "gplvm" && v[8] != "per-frame") CHECK((v[9] == "walk" || v[9] == "run"));
  }
  CHECK(rows == 8);  // nn + authors + per-frame + sequence, two trials
  CHECK(per_trial["gen_08"] == 4);
  CHECK(per_trial["gen_10"] == 4);
  // Each removed column's error, per trial, method and set; together they make the set's RMS
  // (every column has the same removed frames).
  std::ifstream jf(out / "crossval_joints.csv");
  std::getline(jf, line);
  CHECK(line == "data,test_sequence,activity,method,reconstruction,set,column,rms_deg");
  std::map<std::string, std::pair<double, int>> squares;
  while (std::getline(jf, line)) {
    const auto v = test::csv_fields(line);
    REQUIRE(v.size() == 8);
    auto& s = squares[v[1] + "|" + v[3] + "|" + v[4] + "|" + v[5]];
    s.first += std::pow(std::stod(v[7]), 2), ++s.second;
    if (v[5] == "leg") CHECK(v[6].rfind("r", 0) == 0);  // the right leg's columns, by name
  }
  REQUIRE(squares.size() == set_rms.size());  // 2 trials x 4 methods x 2 sets
  for (const auto& [key, s] : squares) {
    INFO(key);
    CHECK(s.second == (key.substr(key.rfind('|') + 1) == "leg" ? 7 : 30));
    REQUIRE(set_rms.count(key));
    CHECK(std::sqrt(s.first / s.second) == Approx(set_rms[key]).epsilon(1e-12));
  }
  // Resumed: nothing to redo, same rows.
  const Output again = crossval(args, out);
  INFO(again.text);
  CHECK(again.status == 0);
  CHECK_THAT(again.text, Contains("2 trial(s) already done, 0 to run"));
  // Other settings in the same folder: refused.
  const Output other = crossval("--trials 8 --iterations 16 --inducing 15 --no-plots", out);
  CHECK(other.status != 0);
  CHECK_THAT(other.text, Contains("gen_08.csv was made from other data or settings"));
  // So are other reconstruction iterations (the rows would not say which made them).
  check_not_resumed("--trials 8 --iterations 15 --inducing 15 --reconstruction-iterations 16 --no-plots", out);
  const Output bad = crossval("--trials 99 --no-plots", out);
  CHECK(bad.status != 0);
  CHECK_THAT(bad.text, Contains("no trial 99"));
  const Output twice = crossval("--trials 8,10,8 --no-plots", out);  // summarised as two rows of trial 8
  CHECK(twice.status != 0);
  CHECK_THAT(twice.text, Contains("--trials 8,10,8: trial 8 is named twice"));
}

TEST_CASE("crossval --diagnostics adds the mapping's error floor and normalised nearest neighbour per trial, unmixed",
          "[crossval]") {
  const fs::path out = test::temp_dir("crossval_oracle") / "cv";
  const std::string& args = kOneTrial;
  const Output r = crossval(args + " --diagnostics", out);
  INFO(r.text);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.text, Contains("oracle-latent ") && Contains("GP-LVM oracle-latent") && Contains("nn-normalised "));
  std::ifstream f(out / "crossval.csv");
  std::string line;
  std::getline(f, line);
  std::map<std::string, std::vector<std::string>> by;
  while (std::getline(f, line)) {
    const auto v = test::csv_fields(line);
    REQUIRE(v.size() == 15);
    by[v[4] == "gplvm" ? v[8] : v[4]] = v;
  }
  REQUIRE(by.count("nn-normalised"));
  CHECK(by["nn-normalised"][8].empty());
  CHECK(std::stod(by["nn-normalised"][10]) > 0);
  REQUIRE(by.count("oracle-latent"));
  REQUIRE(by.count("per-frame"));
  const auto& o = by["oracle-latent"];
  CHECK(o[4] == "gplvm");
  CHECK(o[9].empty());  // no dynamics: each frame's point is fitted alone
  // Chosen by the removed columns' true values, its points predict them better than the
  // per-frame procedure's, which saw only the present columns, unless that procedure found a
  // latent point off the training points better still (not on this trial).
  CHECK(std::stod(o[10]) > 0);
  CHECK(std::stod(o[10]) <= std::stod(by["per-frame"][10]));
  CHECK(std::stod(o[11]) <= std::stod(by["per-frame"][11]));
  // The same folder without the flag (or a folder made without it with the flag) is refused.
  check_not_resumed(args, out);
}

TEST_CASE("crossval --training-starts labels its rows and does not mix with the protocol's starts", "[crossval]") {
  const fs::path out = test::temp_dir("crossval_starts") / "cv";
  const std::string& args = kOneTrial;
  const Output r = run_variant("--training-starts", "-x", out);
  CHECK_THAT(r.text, !Contains("GP-LVM authors "));
  check_not_resumed(args, out);
}

TEST_CASE("crossval --metric-weights labels its rows, and keeps them apart from the model's weighting", "[crossval]") {
  const fs::path out = test::temp_dir("crossval_weights") / "cv";
  const std::string& args = kOneTrial;
  run_variant("--metric-weights", "-w", out);
  // Both variants together are one more label, and a folder of one is not resumed as the other.
  check_not_resumed(args + " --metric-weights --training-starts", out);
  const fs::path plain_out = test::temp_dir("crossval_weights_plain") / "cv";
  const Output plain = crossval(args, plain_out);
  REQUIRE(plain.status == 0);
  CHECK_THAT(plain.text, Contains("GP-LVM authors ") && !Contains("authors-w"));
  // The weights change what the procedures find (the generated gait's columns differ in scale).
  const double weighted = authors_leg(out / "crossval.csv", "authors-w");
  const double model = authors_leg(plain_out / "crossval.csv", "authors");
  CHECK(weighted > 0);
  CHECK(model > 0);
  CHECK(weighted != model);
}

TEST_CASE("crossval --learn-scales trains the scales, labels its rows -s and keeps them apart", "[crossval]") {
  const fs::path out = test::temp_dir("crossval_scales") / "cv";
  run_variant("--learn-scales", "-s", out);
  check_not_resumed(kOneTrial, out);
  check_not_resumed(kOneTrial + " --learn-scales --metric-weights", out);
}

TEST_CASE("crossval --dynamics-starts labels its rows -d, names the dynamics of every row and keeps them apart",
          "[crossval]") {
  const fs::path out = test::temp_dir("crossval_dynamics_starts") / "cv";
  run_variant("--dynamics-starts", "-d", out);
  const auto rows = gplvm_rows(out / "crossval.csv");
  CHECK(rows.size() == 3);
  for (const auto& v : rows) CHECK((v[9] == "walk" || v[9] == "run"));  // per-frame-d too: its starts follow the dynamics
  check_not_resumed(kOneTrial, out);
  check_not_resumed(kOneTrial + " --dynamics-starts --metric-weights", out);
}

TEST_CASE("crossval --per-activity-inducing trains on per-activity frames, labels its rows -a and keeps them apart",
          "[crossval]") {
  const fs::path out = test::temp_dir("crossval_per_activity") / "cv";
  run_variant("--per-activity-inducing --metric-weights", "-a-w", out);
  // The placement is the model's: its errors differ from the evenly spaced frames' model.
  const fs::path plain = test::temp_dir("crossval_per_activity") / "plain";
  REQUIRE(crossval(kOneTrial + " --metric-weights", plain).status == 0);
  const double split = authors_leg(out / "crossval.csv", "authors-a-w");
  const double spaced = authors_leg(plain / "crossval.csv", "authors-w");
  CHECK(split > 0);
  CHECK(spaced > 0);
  CHECK(split != spaced);
  check_not_resumed(kOneTrial + " --metric-weights", out);
}

TEST_CASE("crossval --dynamics-choice validation labels its rows -v, names each set's dynamics and keeps them apart",
          "[crossval]") {
  const fs::path out = test::temp_dir("crossval_validation") / "cv";
  run_variant("--dynamics-choice validation", "-v", out);
  int dynamics_rows = 0;
  for (const auto& v : gplvm_rows(out / "crossval.csv")) {
    if (v[8] != "authors-v" && v[8] != "sequence-v") continue;
    ++dynamics_rows;
    // One activity when both sets chose it, else the leg's and the body's in that order.
    const std::set<std::string> names{"walk", "run", "walk/run", "run/walk"};
    CHECK(names.count(v[9]) == 1);
  }
  CHECK(dynamics_rows == 2);
  check_not_resumed(kOneTrial, out);
  const Output bad = crossval(kOneTrial + " --dynamics-choice likelihood", out);
  CHECK(bad.status == 2);
  CHECK_THAT(bad.text, Contains("--dynamics-choice 'likelihood': accepted evidence, validation"));
}
