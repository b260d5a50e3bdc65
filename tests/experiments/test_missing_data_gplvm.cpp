// The GP-LVM rows of the missing-data experiment on the embedded generated gait (fast:
// few iterations, few inducing points): the driver end to end, and the reconstruction
// wiring of experiments::gplvm in-process.
#include <catch2/catch.hpp>

#include "support/csv_fields.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "common/gplvm_method.h"
#include "common/metrics.h"
#include "common/missing_data_methods.h"
#include "data/generated.h"
#include "support/paths.h"
#include "support/text.h"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;
namespace test = tclvm::test;
using tclvm::test::lines;
using tclvm::test::read_all;
using namespace tclvm;

namespace {

fs::path driver() {
  const fs::path self = fs::read_symlink("/proc/self/exe");
  return self.parent_path().parent_path() / "experiments" / "missing_data";
}

std::vector<std::string> fields(const std::string& line) { return test::csv_fields(line); }

// The trivial baseline: every removed value predicted by its training mean.
std::vector<double> training_mean_rms(const data::MissingDataProtocol& p) {
  std::vector<double> rms;
  for (const auto& set : p.missing_sets) {
    Eigen::MatrixXd pred(p.missing_rows(), set.columns.size());
    for (std::size_t j = 0; j < set.columns.size(); ++j) pred.col(j).setConstant(p.normalisation.bias(set.columns[j]));
    rms.push_back(experiments::missing_rms_degrees(p, set, pred));
  }
  return rms;
}

experiments::GplvmOptions fast_options() {
  experiments::GplvmOptions o;
  o.latent_dim = 3;
  o.inducing = 20;
  o.iterations = 300;
  o.device = "cpu";
  o.reconstruction_iterations = 50;
  return o;
}

}  // namespace

TEST_CASE("missing_data --method all on the generated gait: finite GP-LVM rows that beat the training mean",
          "[missing_data][gplvm]") {
  const fs::path out = test::temp_dir("md-gplvm");
  const fs::path exe = driver();
  REQUIRE(fs::exists(exe));
  const fs::path log = out / "log.txt";
  const std::string cmd = "env -u TCLVM_DATA '" + exe.string() +
                          "' --method all --latent-dims 3 --inducing 20 --iterations 60 --reconstruction-iterations 50"
                          " --device cpu --no-plots --out '" + out.string() + "' > '" + log.string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string output = read_all(log);
  INFO(output);
  REQUIRE(WIFEXITED(rc));
  REQUIRE(WEXITSTATUS(rc) == 0);
  CHECK_THAT(output, Contains("iteration    50/60") && Contains("s/it") && Contains("ETA"));
  CHECK_THAT(output, Contains("GP-LVM               3   20 authors    walk      1"));
  CHECK_THAT(output, Contains("GP-LVM               3   20 per-frame  -         1"));
  CHECK_THAT(output, Contains("GP-LVM               3   20 sequence   walk      1"));
  CHECK_THAT(output, Contains("dynamics for gen_08: walk") && Contains("labelled walk"));
  CHECK_THAT(output, Contains("spread (RMS distance from the mean)") && Contains("dynamics walk: rbf.inverse_width"));
  CHECK_THAT(output, Contains("total time"));
  const auto csv = lines(read_all(out / "missing_data.csv"));
  REQUIRE(csv.size() == 5);  // header, nn, gplvm authors, per-frame, sequence
  CHECK(csv[0] == "data,test_sequence,missing_from,method,latent_dim,inducing,reconstruction,dynamics,seed,leg_rms_deg,body_rms_deg,train_seconds");
  const auto baseline = training_mean_rms(data::generated_missing_data());
  const char* procedure[] = {"authors", "per-frame", "sequence"};
  for (int i = 2; i <= 4; ++i) {
    const auto f = fields(csv[i]);
    REQUIRE(f.size() == 12);
    CHECK_THAT(f[0], Contains("embedded generated gait"));
    CHECK(f[1] == "gen_08");
    CHECK(f[3] == "gplvm");
    CHECK(f[4] == "3");
    CHECK(f[5] == "20");
    CHECK(f[6] == procedure[i - 2]);
    CHECK(f[7] == (i == 3 ? "" : "walk"));
    CHECK(f[8] == "1");
    const double leg = std::stod(f[9]), body = std::stod(f[10]), seconds = std::stod(f[11]);
    CHECK(std::isfinite(leg));
    CHECK(std::isfinite(body));
    CHECK(seconds > 0);
    CHECK(leg < baseline[0]);
    CHECK(body < baseline[1]);
  }
  // The trajectories for the plot: 124 frames of each removed column, true + 3 methods.
  const auto traj = lines(read_all(out / "trajectories_q3.csv"));
  CHECK(traj[0] == "set,column,name,frame,true,nn,gplvm_authors,gplvm_per-frame,gplvm_sequence");
  CHECK(traj.size() == 1 + 124 * (7 + 30));
  CHECK_THAT(output, Contains("trajectories_q3.csv"));
}

TEST_CASE("gplvm reconstruction wiring: a test trial seen in training is reconstructed closely", "[missing_data][gplvm]") {
  const data::MissingDataProtocol held_out = data::generated_missing_data();
  // The same task with the test trial also among the training trials.
  data::Dataset training = held_out.training;
  training.trials.push_back(held_out.test);
  const data::MissingDataProtocol seen =
      data::make_missing_data("generated gait, test trial in training", training, held_out.test, held_out.missing_from + 1);
  // More inducing points than the other tests' fast model: with the generated set's
  // spread of speeds, 20 are too few to reproduce a seen trial better than an unseen one.
  auto o = fast_options();
  o.inducing = 60;
  const auto rs = experiments::gplvm(seen, o);
  REQUIRE(rs.size() == 3);
  CHECK(rs[0].reconstruction == "authors");
  CHECK(rs[1].reconstruction == "per-frame");
  CHECK(rs[2].reconstruction == "sequence");
  // The same model trained without the test trial does worse on it: the reconstruction
  // reads the trained model, the right frames and columns, and converts units back.
  const auto unseen = experiments::gplvm(held_out, o);
  const auto baseline = training_mean_rms(seen);
  for (std::size_t k = 0; k < rs.size(); ++k) {
    const auto rms = experiments::score(seen, rs[k]);
    const auto rms_unseen = experiments::score(held_out, unseen[k]);
    INFO(rs[k].reconstruction << ": leg " << rms[0] << " body " << rms[1] << "; unseen " << rms_unseen[0] << " / "
                              << rms_unseen[1] << "; training mean " << baseline[0] << " / " << baseline[1]);
    CHECK(rms[0] < 0.5 * baseline[0]);
    CHECK(rms[1] < 0.5 * baseline[1]);
    CHECK(rms[0] + rms[1] < rms_unseen[0] + rms_unseen[1]);
  }
}

TEST_CASE("gplvm: a held-out run is reconstructed with the run dynamics, a walk with the walk's",
          "[missing_data][gplvm][dynamics]") {
  // The evidence of the complete frames decides (the trial's label is not read). Before the
  // dynamics fit after training, the run dynamics kept a noise variance far above their
  // steps and every CMU-35 run was reconstructed with the walk dynamics.
  const data::Dataset all = data::dataset_from_gait(synth::generate_gait({}));
  for (const int k : {7, 9}) {  // gen_08 (a walk) and gen_10 (a run), as crossval's test holds them out
    data::Dataset training = all;
    training.trials.erase(training.trials.begin() + k);
    const data::Trial& test = all.trials[static_cast<std::size_t>(k)];
    const long T = test.Y.rows();
    const auto p = data::make_missing_data("generated gait", training, test, T - T / 3 + 1);
    auto o = fast_options();
    o.per_frame = o.sequence = false;
    const auto rs = experiments::gplvm(p, o);
    REQUIRE(rs.size() == 1);
    INFO(test.name << " (" << test.activity << ")");
    CHECK(rs[0].dynamics == test.activity);
  }
}

TEST_CASE("gplvm: bad requests are errors naming what is wrong", "[missing_data][gplvm]") {
  const data::MissingDataProtocol p = data::generated_missing_data();
  auto o = fast_options();
  o.authors = o.per_frame = o.sequence = false;
  CHECK_THROWS_WITH(experiments::gplvm(p, o), Contains("no reconstruction procedure"));
  o = fast_options();
  o.device = "gpu";
  CHECK_THROWS_WITH(experiments::gplvm(p, o), Contains("gpu"));
  // A gap from the second frame on leaves one complete frame: no basis to choose the dynamics.
  const data::MissingDataProtocol early =
      data::make_missing_data("generated gait, early gap", p.training, p.test, 2);
  o = fast_options();
  o.iterations = 20;
  o.per_frame = false;
  CHECK_THROWS_WITH(experiments::gplvm(early, o), Contains("1 complete frame"));
}

TEST_CASE("missing_data --metric-weights: the reconstructions weigh the columns as the metric, rows labelled -w",
          "[missing_data][gplvm]") {
  const fs::path out = test::temp_dir("md-gplvm-w");
  const fs::path log = out / "log.txt";
  const std::string cmd = "env -u TCLVM_DATA '" + driver().string() +
                          "' --method gplvm --latent-dims 3 --inducing 20 --iterations 60 --reconstruction-iterations 50"
                          " --metric-weights --device cpu --no-plots --out '" + out.string() + "' > '" + log.string() +
                          "' 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string output = read_all(log);
  INFO(output);
  REQUIRE(WIFEXITED(rc));
  REQUIRE(WEXITSTATUS(rc) == 0);
  const auto csv = lines(read_all(out / "missing_data.csv"));
  REQUIRE(csv.size() == 4);  // header, authors-w, per-frame-w, sequence-w
  const auto baseline = training_mean_rms(data::generated_missing_data());
  const char* procedure[] = {"authors-w", "per-frame-w", "sequence-w"};
  for (int i = 1; i <= 3; ++i) {
    const auto f = fields(csv[i]);
    REQUIRE(f.size() == 12);
    CHECK(f[6] == procedure[i - 1]);
    CHECK(std::stod(f[9]) < baseline[0]);
    CHECK(std::stod(f[10]) < baseline[1]);
  }
}
