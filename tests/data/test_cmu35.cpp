// The CMU-35 layout of the protocol and its missing-data object, on the real files.
#include <catch2/catch.hpp>

#include <fstream>

#include "data/cmu35.h"
#include "data/missing_data_protocol.h"
#include "mocap/pose59.h"
#include "support/paths.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::data;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

TEST_CASE("cmu35: trial lists and activity labels", "[cmu35]") {
  CHECK(cmu35_trials().size() == 33);
  const auto& train = cmu35_training_trials();
  CHECK(train.size() == 31);
  CHECK(std::find(train.begin(), train.end(), 18) == train.end());
  CHECK(std::find(train.begin(), train.end(), 29) == train.end());
  CHECK(train.front() == 1);
  CHECK(train.back() == 34);
  int walks = 0, runs = 0;
  for (int t : cmu35_trials()) (cmu35_activity(t) == "walk" ? walks : runs)++;
  CHECK(walks == 23);  // 01-16, 28-34
  CHECK(runs == 10);   // 17-26
  CHECK(cmu35_activity(16) == "walk");
  CHECK(cmu35_activity(17) == "run");
  CHECK(cmu35_activity(26) == "run");
  CHECK(cmu35_activity(28) == "walk");
  CHECK_THROWS_WITH(cmu35_activity(27), Contains("no trial 27"));
  CHECK_THROWS_WITH(cmu35_activity(35), Contains("no trial 35"));
  CHECK(cmu35_trial_name(7) == "35_07");
  CHECK(cmu35_trial_path("/d", 29) == fs::path("/d/30fps/35_29.amc"));
}

TEST_CASE("cmu35: missing skeleton or trial names the path and what belongs there", "[cmu35]") {
  const fs::path empty = test::temp_dir("cmu35-empty");
  CHECK_THROWS_WITH(load_cmu35(empty, {1}), Contains("missing " + (empty / "35.asf").string()) && Contains("skeleton"));
  // A skeleton of another layout is refused before any trial is read.
  const fs::path tiny = test::temp_dir("cmu35-tiny");
  fs::copy_file(test::fixtures_dir() / "small" / "tiny.asf", tiny / "35.asf");
  CHECK_THROWS_WITH(load_cmu35(tiny, {1}), Contains("CMU subject-35 channel layout"));
}

TEST_CASE("cmu35: the protocol's training and test sets", "[cmu35][shared-data]") {
  TCLVM_REQUIRE_SHARED_DATA(data);
  const fs::path dir = data / "cmu35";
  const MissingDataProtocol p = cmu35_missing_data(dir);
  CHECK(p.training.trials.size() == 31);
  CHECK(p.training.frame_count() == 2613);
  CHECK(p.training.dim() == 59);
  CHECK(p.test.name == "35_29");
  CHECK(p.test.activity == "walk");
  CHECK(p.test.Y.rows() == 124);
  CHECK(p.missing_from == 62);
  CHECK(p.missing_rows() == 62);
  REQUIRE(p.missing_sets.size() == 2);
  CHECK(p.missing_sets[0].name == "leg");
  CHECK(p.missing_sets[0].columns == std::vector<int>{7, 8, 9, 10, 11, 12, 13});
  CHECK(p.missing_sets[1].columns.size() == 30);
  CHECK(p.missing_sets[1].columns.front() == 20);
  CHECK(p.missing_sets[1].columns.back() == 49);
  CHECK(p.present_columns(p.missing_sets[0]).size() == 52);
  // Normalisation fitted on the 2613 training frames, none of them constant.
  const Normalisation n = Normalisation::fit(p.training.concatenate().Y);
  CHECK(p.normalisation.bias == n.bias);
  CHECK(p.normalisation.scale == n.scale);
  CHECK(p.normalisation.constant_columns.empty());
  // Labels: trials 17-26 are runs, 18 is not trained on.
  int runs = 0;
  for (const auto& t : p.training.trials) runs += t.activity == "run";
  CHECK(runs == 9);
  // Starts of the concatenation are the cumulative trial lengths.
  const Sequences s = p.training.concatenate();
  CHECK(s.starts.size() == 32);
  CHECK(s.starts.back() == 2613);
  CHECK(s.length(0) == p.training.trials[0].Y.rows());
}

TEST_CASE("cmu35: other test trials and frames, bad values name the flag", "[cmu35][shared-data]") {
  TCLVM_REQUIRE_SHARED_DATA(data);
  const fs::path dir = data / "cmu35";
  MissingDataOptions o;
  o.test_trial = 5;
  o.missing_from_frame = 10;
  o.keep_channels = true;
  const MissingDataProtocol p = cmu35_missing_data(dir, o);
  CHECK(p.training.trials.size() == 30);
  CHECK(p.test.name == "35_05");
  CHECK(p.missing_from == 9);
  REQUIRE(p.test.motion.has_value());
  CHECK(p.test.motion->frames_per_second == 30.0);
  CHECK(p.test.motion->frame_count() == p.test.Y.rows() + 1);
  // Test 18 (in no list) leaves the 31 training trials as they are.
  o.test_trial = 18;
  o.missing_from_frame = 20;  // a short run: 43 frames
  o.keep_channels = false;
  CHECK(cmu35_missing_data(dir, o).training.trials.size() == 31);
  o.test_trial = 27;
  CHECK_THROWS_WITH(cmu35_missing_data(dir, o), Contains("--test-sequence 27"));
  o.test_trial = 29;
  o.missing_from_frame = 125;
  CHECK_THROWS_WITH(cmu35_missing_data(dir, o), Contains("--missing-from 125") && Contains("1..124"));
  o.missing_from_frame = 0;
  CHECK_THROWS_WITH(cmu35_missing_data(dir, o), Contains("--missing-from 0"));
}

TEST_CASE("cmu35: a folder with a trial missing names that file", "[cmu35][shared-data]") {
  TCLVM_REQUIRE_SHARED_DATA(data);
  const fs::path dir = test::temp_dir("cmu35-partial");
  fs::copy_file(data / "cmu35" / "35.asf", dir / "35.asf");
  fs::create_directories(dir / "30fps");
  CHECK_THROWS_WITH(load_cmu35(dir, {3}), Contains("missing " + (dir / "30fps" / "35_03.amc").string()) &&
                                               Contains("expected trial 35_03 at 30 fps"));
}

TEST_CASE("cmu35: reconstruct_motion renders 59-dim rows from the trial's first frame", "[cmu35][shared-data]") {
  TCLVM_REQUIRE_SHARED_DATA(data);
  const mocap::Skeleton s = read_cmu35_skeleton(data / "cmu35");
  const Trial t = load_cmu35_trial(data / "cmu35", s, 29, true);
  const mocap::Motion m = reconstruct_motion(t, t.Y);
  REQUIRE(m.frame_count() == t.motion->frame_count());
  CHECK(m.channels.row(0) == t.motion->channels.row(0));
  CHECK(m.frames_per_second == 30.0);
  CHECK(m.frame_numbers.back() == m.frame_count());
  // 35_29 has every angle within (-90, 90): the round trip is exact to 1e-9.
  CHECK((m.channels - t.motion->channels).cwiseAbs().maxCoeff() < 1e-9);
  Trial bare = t;
  bare.motion.reset();
  CHECK_THROWS_WITH(reconstruct_motion(bare, t.Y), Contains("kept no channels"));
}
