#include <catch2/catch.hpp>

#include "data/activities.h"
#include "util/error.h"

using namespace tclvm::data;

TEST_CASE("activity maps parse trial ranges and relabel trials", "[data][activities]") {
  const auto m = parse_activity_map("walk:01-03,07 run:04-05");
  CHECK(m.size() == 6);
  CHECK(m.at(2) == "walk");
  CHECK(m.at(7) == "walk");
  CHECK(m.at(5) == "run");
  Dataset d;
  for (const char* n : {"35_01", "35_04", "35_07", "35_09"}) {
    Trial t;
    t.name = n;
    t.activity = "unknown";
    d.trials.push_back(t);
  }
  // A map may name more trials than the data has (subject 35's trial 18 is no training trial).
  CHECK(apply_activity_map(d, m) == std::vector<int>{2, 3, 5});
  CHECK_THROWS_WITH(apply_activity_map(d, parse_activity_map("walk:20-22")), Catch::Contains("names none of the data's trials"));
  CHECK(apply_activity_map(d, parse_activity_map("walk:1,7 run:4")).empty());
  CHECK(d.trials[0].activity == "walk");
  CHECK(d.trials[1].activity == "run");
  CHECK(d.trials[3].activity == "unknown");
}

TEST_CASE("activity maps reject bad text", "[data][activities][errors]") {
  CHECK_THROWS_WITH(parse_activity_map("walk"), Catch::Contains("ACTIVITY:TRIALS"));
  CHECK_THROWS_WITH(parse_activity_map("walk:5-2"), Catch::Contains("backwards"));
  CHECK_THROWS_WITH(parse_activity_map("walk:1-3 run:3"), Catch::Contains("trial 3 is both walk and run"));
  CHECK_THROWS_WITH(parse_activity_map("walk:x"), Catch::Contains("not a trial number"));
  CHECK_THROWS_WITH(parse_activity_map("  "), Catch::Contains("no ACTIVITY"));
}
