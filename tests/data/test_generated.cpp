// The embedded default: the generated gait as 59-dim trials and the missing-data
// protocol on it.
#include <catch2/catch.hpp>

#include "data/generated.h"
#include "mocap/pose59.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::data;
using Catch::Matchers::Contains;

TEST_CASE("generated: every trial becomes 59-dim rows with phase and contacts on those rows", "[generated]") {
  synth::GaitOptions o;
  o.walk_trials = 2;
  o.run_trials = 1;
  const synth::GeneratedGait gait = synth::generate_gait(o);
  const Dataset d = dataset_from_gait(gait);
  REQUIRE(d.trials.size() == gait.trials.size());
  REQUIRE(d.skeleton.has_value());
  for (std::size_t i = 0; i < d.trials.size(); ++i) {
    const auto& g = gait.trials[i];
    const auto& t = d.trials[i];
    INFO(g.name);
    CHECK(t.name == g.name);
    CHECK(t.activity == g.activity);
    CHECK(t.Y.rows() == g.motion.frame_count() - 1);
    CHECK(t.Y.cols() == 59);
    CHECK(t.Y == mocap::channels_to_pose59(g.motion.channels));
    REQUIRE(t.phase.size() == static_cast<std::size_t>(t.Y.rows()));
    CHECK(t.phase.front() == g.phase[1]);
    // Contacts move one row earlier; one at frame 0 has no row.
    std::vector<long> want;
    for (long f : g.right_contacts)
      if (f >= 1) want.push_back(f - 1);
    CHECK(t.right_contacts == want);
    REQUIRE(t.motion.has_value());
    CHECK(t.motion->channels == g.motion.channels);
  }
  CHECK(generated_test_index(d) == 1);  // the last walk
}

TEST_CASE("generated: several subjects share one data set, or one subject at a time with its own skeleton", "[generated]") {
  synth::GaitOptions o;
  o.subjects = 2;
  o.walk_trials = 1;
  o.run_trials = 1;
  const synth::GeneratedGait gait = synth::generate_gait(o);
  const Dataset all = dataset_from_gait(gait);
  REQUIRE(all.trials.size() == 4);
  CHECK(all.skeleton->name == gait.subjects[0].skeleton.name);
  const Dataset second = dataset_from_gait(gait, 1);
  REQUIRE(second.trials.size() == 2);
  CHECK(second.trials[0].name == "gen_s2_01");
  CHECK(second.trials[1].Y == all.trials[3].Y);
  CHECK(second.skeleton->name == gait.subjects[1].skeleton.name);
  CHECK(second.skeleton->bones[1].length != all.skeleton->bones[1].length);  // lfemur
  CHECK_THROWS_WITH(dataset_from_gait(gait, 2), Contains("no subject 2 (0-based; there are 2)"));
}

TEST_CASE("generated: the protocol holds out the last walk", "[generated]") {
  const MissingDataProtocol p = generated_missing_data();
  const synth::GaitOptions defaults;
  CHECK(p.training.trials.size() == static_cast<std::size_t>(defaults.walk_trials + defaults.run_trials - 1));
  CHECK(p.test.activity == "walk");
  CHECK_THAT(p.source, Contains("generated gait") && Contains(p.test.name));
  for (const auto& t : p.training.trials) CHECK(t.name != p.test.name);
  const long expected_from = p.test.Y.rows() >= 63 ? 62 : p.test.Y.rows() / 2;
  CHECK(p.missing_from == expected_from);
  CHECK(p.missing_rows() > 0);
  CHECK(p.normalisation.scale.allFinite());
  CHECK(p.normalisation.bias.size() == 59);
  const MissingDataProtocol q = generated_missing_data({}, 10);
  CHECK(q.missing_from == 9);
  CHECK_THROWS_WITH(generated_missing_data({}, 100000), Contains("--missing-from 100000"));
}

TEST_CASE("generated: a data set without a walk has no test trial", "[generated]") {
  Dataset d;
  Trial run;
  run.name = std::string("only_run");
  run.activity = std::string("run");
  d.trials.push_back(run);
  CHECK_THROWS_WITH(generated_test_index(d), Contains("no walk"));
}
