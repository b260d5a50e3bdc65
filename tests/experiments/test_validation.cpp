// The validation set of inducing_sweep --select-m: held-out training trials, never the test.
#include <catch2/catch.hpp>

#include "common/validation.h"
#include "data/generated.h"

using Catch::Matchers::Contains;
using namespace tclvm;

TEST_CASE("validation_tasks hold out the last training trials of the test's activity", "[missing_data][validation]") {
  const data::MissingDataProtocol p = data::generated_missing_data();
  const auto tasks = experiments::validation_tasks(p, 2);
  REQUIRE(tasks.size() == 2);
  std::vector<std::string> walks;
  for (const auto& t : p.training.trials)
    if (t.activity == p.test.activity) walks.push_back(t.name);
  REQUIRE(walks.size() >= 2);
  CHECK(tasks[0].test.name == walks[walks.size() - 1]);
  CHECK(tasks[1].test.name == walks[walks.size() - 2]);
  for (const auto& t : tasks) {
    CHECK(t.training.trials.size() == p.training.trials.size() - 2);
    for (const auto& tr : t.training.trials) {
      CHECK(tr.name != tasks[0].test.name);
      CHECK(tr.name != tasks[1].test.name);
      CHECK(tr.name != p.test.name);
    }
    CHECK(t.missing_from == t.test.Y.rows() / 2);
    CHECK(t.missing_sets.size() == p.missing_sets.size());
    // One normalisation for all tasks, fitted on the remaining trials.
    CHECK(t.normalisation.bias == tasks[0].normalisation.bias);
    CHECK(t.normalisation.bias != p.normalisation.bias);
  }
  CHECK_THROWS_WITH(experiments::validation_tasks(p, 1000), Contains("--validation-trials 1000") && Contains("only"));
  CHECK_THROWS_WITH(experiments::validation_tasks(p, 0), Contains("must be >= 1"));
}
