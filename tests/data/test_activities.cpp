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
  CHECK_THROWS_WITH(apply_activity_map(d, m), Catch::Contains("trial 2 (walk) is not in the data"));
  apply_activity_map(d, parse_activity_map("walk:1,7 run:4"));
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
